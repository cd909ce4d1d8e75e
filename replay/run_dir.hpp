#pragma once
// What a run directory says about itself (SPEC.md §4): its event log, its run id, its
// ancestry (the runs it was branched from), the checkpoints the log records; and the lock
// that makes one process at a time the writer of a run directory.

#include <cstdint>
#include <string>
#include <vector>

#include "config.hpp"
#include "event_log.hpp"
#include "state.hpp"

namespace shearcell {

// One run this run descends from, and the point where the line of descent left it.
struct Ancestor {
  std::string run_id;
  std::string dir;         // where it was when the branch was made
  std::string checkpoint;  // relative to that directory
  std::uint64_t step = 0;
  double time_s = 0.0;
  std::string state_hash;  // of that checkpoint
  std::string changes;     // what the branch changed, readable
};

struct LoggedCheckpoint {
  std::string file;  // relative to the run directory
  std::uint64_t step = 0;
  double time_s = 0.0;
  std::string state_hash;
  std::size_t event = 0;  // index of its checkpoint_written event
};

struct RunRecord {
  std::string dir;
  std::string log_text;
  LogCheck log;
  std::string run_id;                         // hash of the run's first event line
  std::vector<Ancestor> ancestry;             // oldest first; empty for a run that was not branched
  std::vector<LoggedCheckpoint> checkpoints;  // in log order
};

// The ancestry a run's first event records (empty unless it is `branched`).
std::vector<Ancestor> ancestry_of(const EventLine& first);

// Throws InputError when `dir` is not a run directory or its log has no first event.
RunRecord read_run_record(const std::string& dir);

std::string read_text_file(const std::string& path);

// The disks' properties of a run, from its first readable logged checkpoint. Throws
// InputError when none can be read.
DiskProperties run_properties(const RunRecord& record);

// The ancestry as JSON text (the `ancestry` of a `branched` event) and back.
std::string ancestry_json(const std::vector<Ancestor>& ancestry);
std::vector<Ancestor> ancestry_from_json(const std::string& array);

// The length unit of profiles and separations: the small diameter of a Couette cell, the
// smallest free diameter of a particles scene.
double length_unit_m(const Config& config, const DiskProperties& props);

// An advisory lock on DIR/.lock, held for the object's life and released by the kernel on
// any death of the process. Throws InputError naming the holder's pid when taken.
class RunDirLock {
 public:
  explicit RunDirLock(const std::string& dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace shearcell
