#include "event_log.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <xxhash.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace shearcell {
namespace {

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1,
                tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
  return buf;
}

}  // namespace

std::string line_hash(const std::string& line) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx",
                static_cast<unsigned long long>(XXH64(line.data(), line.size(), 0)));
  return buf;
}

EventLog::EventLog(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot create the event log: " + std::strerror(errno));
}

EventLog::~EventLog() {
  if (fd_ >= 0) ::close(fd_);
}

void EventLog::append(const std::string& type, std::uint64_t step, double time_s,
                      const std::string& state_hash, const JsonObject& payload) {
  JsonObject e;
  e.add("seq", seq_).add("type", type).add("step", step).add("time", time_s);
  e.add("wall_time", utc_now()).add("state_hash", state_hash);
  e.add_raw("payload", payload.str()).add("prev", prev_);
  const std::string line = e.str();
  const std::string out = line + "\n";
  std::size_t done = 0;
  while (done < out.size()) {
    const ssize_t w = ::write(fd_, out.data() + done, out.size() - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(path_ + ": cannot append to the event log: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(w);
  }
  ::fsync(fd_);
  prev_ = line_hash(line);
  ++seq_;
}

}  // namespace shearcell
