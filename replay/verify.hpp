#pragma once
// `shearcell replay`: re-execute a run from its checkpoints and recompute every recorded
// state hash (each event's, each frame's, each checkpoint's), comparing frames and
// checkpoints field by field, so a mismatch names the step, the item, the disk, the field
// and both values. Segments between consecutive checkpoints are independent and replay in
// parallel (`jobs`), each from its own start checkpoint; the verdict does not depend on it.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace shearcell {

struct ReplayOptions {
  double from_s = -std::numeric_limits<double>::infinity();
  double to_s = std::numeric_limits<double>::infinity();
  int threads = 1;  // per job
  int jobs = 0;     // 0: one per core
};

struct ReplayFinding {
  std::uint64_t step = 0;
  double time_s = 0.0;
  std::string item;  // what was recorded: "event 12 (checkpoint_written)", "frame ...", ...
  std::string what;  // how it differs
};

struct ReplayReport {
  std::size_t checkpoints = 0, frames = 0, events = 0;  // recomputed and compared
  std::size_t segments = 0, steps = 0;
  int jobs = 1;
  std::vector<ReplayFinding> findings;  // in step order; empty: bit-identical
  std::vector<std::string> warnings;    // e.g. written by another build
  double wall_s = 0.0, original_wall_s = 0.0;
  bool identical() const { return findings.empty(); }
};

// Throws InputError for a directory that is not a run.
ReplayReport replay_run(const std::string& dir, const ReplayOptions& options);

// Time spent stepping by the processes that wrote the run, from its events' wall clock
// (gaps before a `resumed` event are not counted).
double original_wall_s(const std::vector<std::string>& wall_times,
                       const std::vector<std::string>& types);

}  // namespace shearcell
