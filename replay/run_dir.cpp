#include "run_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "checkpoint.hpp"
#include "input_error.hpp"
#include "json.hpp"

namespace shearcell {
namespace fs = std::filesystem;

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ancestry_json(const std::vector<Ancestor>& ancestry) {
  std::string out = "[";
  for (const Ancestor& a : ancestry) {
    if (out.size() > 1) out += ",";
    out += JsonObject()
               .add("run_id", a.run_id)
               .add("dir", a.dir)
               .add("checkpoint", a.checkpoint)
               .add("branch_step", a.step)
               .add("branch_time", a.time_s)
               .add("checkpoint_state_hash", a.state_hash)
               .add("changes", a.changes)
               .str();
  }
  return out + "]";
}

std::vector<Ancestor> ancestry_from_json(const std::string& array) {
  std::vector<Ancestor> out;
  for (const std::string& item : json_array_items(array)) {
    Ancestor a;
    a.run_id = json_field(item, "run_id");
    a.dir = json_field(item, "dir");
    a.checkpoint = json_field(item, "checkpoint");
    a.step = std::strtoull(json_field(item, "branch_step").c_str(), nullptr, 10);
    a.time_s = std::strtod(json_field(item, "branch_time").c_str(), nullptr);
    a.state_hash = json_field(item, "checkpoint_state_hash");
    a.changes = json_field(item, "changes");
    out.push_back(std::move(a));
  }
  return out;
}

std::vector<Ancestor> ancestry_of(const EventLine& first) {
  if (first.type != "branched") return {};
  std::vector<Ancestor> line = ancestry_from_json(json_field(first.payload, "ancestry"));
  Ancestor parent;
  parent.run_id = json_field(first.payload, "parent_run_id");
  parent.dir = json_field(first.payload, "parent_dir");
  parent.checkpoint = json_field(first.payload, "parent_checkpoint");
  parent.step = std::strtoull(json_field(first.payload, "parent_step").c_str(), nullptr, 10);
  parent.time_s = std::strtod(json_field(first.payload, "parent_time").c_str(), nullptr);
  parent.state_hash = json_field(first.payload, "parent_state_hash");
  parent.changes = json_field(first.payload, "summary");
  line.push_back(std::move(parent));
  return line;
}

RunRecord read_run_record(const std::string& dir) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw InputError(dir + ": no such run directory");
  for (const char* need : {"config.toml", "events.jsonl", "checkpoints"})
    if (!fs::exists(root / need))
      throw InputError(dir + ": not a shearcell run directory (no " + std::string(need) + ")");
  RunRecord r;
  r.dir = dir;
  r.log_text = read_text_file((root / "events.jsonl").string());
  r.log = check_event_log(r.log_text);
  if (r.log.error.empty())
    r.log.error =
        check_event_head(r.log, read_text_file(event_head_path((root / "events.jsonl").string())));
  if (r.log.events.empty())
    throw InputError((root / "events.jsonl").string() + ": no readable first event" +
                     (r.log.error.empty() ? "" : " (" + r.log.error + ")"));
  const EventLine& first = r.log.events.front();
  r.run_id = line_hash(first.text);
  r.ancestry = ancestry_of(first);
  for (std::size_t k = 0; k < r.log.events.size(); ++k) {
    const EventLine& e = r.log.events[k];
    if (e.type != "checkpoint_written") continue;
    r.checkpoints.push_back({json_field(e.payload, "file"), e.step, e.time_s, e.state_hash, k});
  }
  return r;
}

DiskProperties run_properties(const RunRecord& r) {
  for (const LoggedCheckpoint& c : r.checkpoints) {
    try {
      return read_checkpoint(r.dir + "/" + c.file).props;
    } catch (const CheckpointError&) {
    }
  }
  throw InputError(r.dir + ": no readable checkpoint to take the disks' properties from");
}

double length_unit_m(const Config& config, const DiskProperties& props) {
  if (config.scene == Scene::couette) return config.couette.small.diameter_m;
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < props.size(); ++k)
    if (props.kind[k] == DiskKind::free) d = std::min(d, 2.0 * props.radius_m[k]);
  return std::isfinite(d) ? d : 1.0;
}

RunDirLock::RunDirLock(const std::string& dir) {
  const std::string path = (fs::path(dir) / ".lock").string();
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0)
    throw InputError(dir + ": cannot open the run directory's lock file " + path + " (" +
                     std::strerror(errno) + "): the directory must be writable");
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const std::string holder = read_text_file(path);
    ::close(fd_);
    fd_ = -1;
    throw InputError(dir + ": the run directory is in use by another process (pid " +
                     (holder.empty() ? std::string("unknown") : holder) +
                     "); one writer at a time");
  }
  const std::string pid = std::to_string(::getpid());
  if (::ftruncate(fd_, 0) == 0 && ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The pid is only for the message of a second writer; the lock holds without it.
  }
}

RunDirLock::~RunDirLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

}  // namespace shearcell
