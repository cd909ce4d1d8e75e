#include "event_log.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <xxhash.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "checkpoint.hpp"
#include "fault_point.hpp"

namespace shearcell {
namespace {

std::string utc_now() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, static_cast<int>(ms));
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
  if (fd_ < 0)
    throw std::runtime_error(path + ": cannot create the event log: " + std::strerror(errno));
}

std::unique_ptr<EventLog> EventLog::continue_after(const std::string& path,
                                                   const std::string& kept) {
  const LogCheck check = check_event_log(kept);
  if (!check.error.empty()) throw std::runtime_error(path + ": " + check.error);
  auto log = std::make_unique<EventLog>();
  log->path_ = path;
  log->fd_ = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (log->fd_ < 0 || ::ftruncate(log->fd_, static_cast<off_t>(kept.size())) != 0)
    throw std::runtime_error(path + ": cannot cut the event log: " + std::strerror(errno));
  ::fsync(log->fd_);
  ::close(log->fd_);
  log->fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (log->fd_ < 0)
    throw std::runtime_error(path + ": cannot open the event log: " + std::strerror(errno));
  log->seq_ = check.events.size();
  if (!check.events.empty()) log->prev_ = line_hash(check.events.back().text);
  log->write_head();
  return log;
}

LogCheck check_event_log(const std::string& text) {
  LogCheck out;
  std::string prev = "0000000000000000";
  std::size_t begin = 0, line_no = 0;
  while (begin < text.size()) {
    const auto end = text.find('\n', begin);
    ++line_no;
    if (end == std::string::npos) {
      out.error =
          "line " + std::to_string(line_no) + " is incomplete (no newline): a write was cut short";
      return out;
    }
    EventLine e;
    e.text = text.substr(begin, end - begin);
    begin = end + 1;
    try {
      e.seq = std::stoull(json_field(e.text, "seq"));
      e.step = std::stoull(json_field(e.text, "step"));
      e.time_s = std::stod(json_field(e.text, "time"));
    } catch (const std::exception&) {
      out.error = "line " + std::to_string(line_no) + " is not an event";
      return out;
    }
    e.type = json_field(e.text, "type");
    e.state_hash = json_field(e.text, "state_hash");
    e.prev = json_field(e.text, "prev");
    e.payload = json_field(e.text, "payload");
    e.wall_time = json_field(e.text, "wall_time");
    if (e.seq != out.events.size()) {
      out.error = "line " + std::to_string(line_no) + " has sequence number " +
                  std::to_string(e.seq) + ", expected " + std::to_string(out.events.size());
      return out;
    }
    if (e.prev != prev) {
      out.error = "line " + std::to_string(line_no) + " (seq " + std::to_string(e.seq) +
                  ") breaks the hash chain: the line before it was edited, removed or reordered";
      return out;
    }
    prev = line_hash(e.text);
    out.events.push_back(std::move(e));
  }
  return out;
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
  const std::size_t half = out.size() / 2;
  std::size_t done = 0;
  while (done < out.size()) {
    const std::size_t upto = done < half ? half : out.size();  // a fault point halfway
    const ssize_t w = ::write(fd_, out.data() + done, upto - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(path_ + ": cannot append to the event log: " + std::strerror(errno));
    }
    done += static_cast<std::size_t>(w);
    if (done == half) fault_point("event.half_written");
  }
  ::fsync(fd_);
  prev_ = line_hash(line);
  ++seq_;
  fault_point("event.unheaded");
  write_head();
}

std::string event_head_path(const std::string& log_path) {
  return (std::filesystem::path(log_path).parent_path() / "events.head").string();
}

void EventLog::write_head() const {
  const std::string head = event_head_path(path_);
  if (seq_ == 0) {
    std::error_code ec;
    std::filesystem::remove(head, ec);
    return;
  }
  write_file_atomic(head,
                    "{\"seq\":" + std::to_string(seq_ - 1) + ",\"hash\":\"" + prev_ + "\"}\n");
}

std::string check_event_head(const LogCheck& log, const std::string& head_text) {
  if (head_text.empty() || !log.error.empty()) return "";
  std::uint64_t seq = 0;
  try {
    seq = std::stoull(json_field(head_text, "seq"));
  } catch (const std::exception&) {
    return "events.head is not readable: its line 1 has no number 'seq'";
  }
  const std::string hash = json_field(head_text, "hash");
  const std::size_t n = log.events.size();
  if (seq + 1 == n && line_hash(log.events.back().text) == hash) return "";
  if (seq + 2 == n && log.events.back().prev == hash) return "";  // crash between the writes
  if (seq + 1 > n)
    return "the log ends at line " + std::to_string(n) + " but events.head says it had " +
           std::to_string(seq + 1) + " lines: lines were removed from its end";
  return "line " + std::to_string(seq + 1) +
         " differs from events.head: the last lines were edited or added";
}

}  // namespace shearcell
