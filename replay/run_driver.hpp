#pragma once
// A run directory (SPEC.md §4) and the loop that fills it: config.toml, events.jsonl,
// checkpoints/, frames/, final_state.csv. A new run and a resumed one go through the same
// loop, so a resumed run is the run that never stopped.

#include <csignal>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <stdexcept>
#include <string>

#include "checkpoint.hpp"
#include "config.hpp"
#include "event_log.hpp"
#include "frames.hpp"
#include "run_dir.hpp"
#include "scene_setup.hpp"

namespace shearcell {

class Progress;
struct Instability;

struct RunOptions {
  int threads = 1;
  std::ostream* progress = nullptr;  // null: silent
  bool progress_is_terminal = false;
  bool handle_signals = true;  // SIGINT/SIGTERM: finish the step, checkpoint, stop
};

enum class RunEnd { finished, stopped_by_signal, unstable };

struct RunResult {
  RunEnd end = RunEnd::finished;
  std::uint64_t state_hash = 0;
  std::uint64_t steps = 0;
  double time_s = 0.0;
  double wall_s = 0.0;
  int signal = 0;
  std::string instability;  // what the watchdog saw
};

// Resuming a run that has nothing left to do (not an error: exit status 0).
class RunAlreadyFinished : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Refuses (InputError) a directory that exists and is not empty.
void require_fresh_run_dir(const std::string& out_dir);

class Run {
 public:
  // A new run in `dir`; nothing is written before the scenario exists.
  static std::unique_ptr<Run> create(const Config& config, Scenario scenario,
                                     const std::string& dir, const RunOptions& options);
  // A new run in `dir` seeded from another run's state (replay/branch.cpp builds the
  // scenario and the `branched` payload); its first checkpoint is that state.
  static std::unique_ptr<Run> create_branch(const Config& config, Scenario scenario,
                                            const std::string& dir, const RunOptions& options,
                                            const JsonObject& branched);
  // Continue `dir` from its newest valid checkpoint; until_s > 0 moves the end time.
  // Throws InputError for a directory that is not a run or cannot be resumed.
  static std::unique_ptr<Run> resume(const std::string& dir, double until_s,
                                     const RunOptions& options);

  RunResult execute();
  bool finished() const;  // nothing left to run
  const Simulation& simulation() const { return sc_.sim; }
  const std::string& notes() const { return notes_; }  // what resume found and did

 private:
  Run(Config config, Scenario scenario, std::string dir, RunOptions options);
  // Create `dir`, lock it, write config.toml and open a new event log.
  static std::unique_ptr<Run> open_new(const Config& config, Scenario scenario,
                                       const std::string& dir, const RunOptions& options);
  void event(const std::string& type, const JsonObject& payload = {});
  void log_resumed(const std::string& rel, const Checkpoint& c, bool logged, bool crashed,
                   std::size_t dropped, double until_s, double old_until, std::string notes);
  void checkpoint(const std::string& why);
  void frame();
  void close_segment();
  bool stop_requested() const;
  bool enter_next_phase(std::uint32_t phase);
  void write_due(std::uint32_t phase, std::uint64_t target);
  RunResult conclude(bool stopped, const Instability* unstable, const Progress& progress);

  Config config_;
  std::string config_toml_;
  Scenario sc_;
  std::string dir_;
  RunOptions options_;
  std::unique_ptr<RunDirLock> lock_;  // held while this process writes the directory
  std::unique_ptr<EventLog> log_;
  std::unique_ptr<FrameSegment> segment_;
  WallProbe probe_;  // the torque-limited wheel's and the frames' wall reactions
  std::uint64_t frame_steps_ = 0, checkpoint_steps_ = 0;
  std::string notes_;
};

}  // namespace shearcell
