#pragma once
// Runs a scenario through its phase plan into a run directory (SPEC.md §4): config.toml,
// events.jsonl, final_state.csv. Resume and branch will enter the same loop.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <string>

#include "config.hpp"
#include "event_log.hpp"
#include "scene_setup.hpp"

namespace shearcell {

struct RunOptions {
  std::string out_dir;
  int threads = 1;
  std::ostream* progress = nullptr;  // null: silent
  bool progress_is_terminal = false;
};

struct RunResult {
  std::uint64_t state_hash = 0;
  std::uint64_t steps = 0;
  double wall_s = 0.0;
};

// Refuses (InputError) an out_dir that exists and is not an empty directory.
void require_fresh_run_dir(const std::string& out_dir);

// A new run: builds nothing on disk until the scenario exists (bad input writes nothing).
RunResult run_new(const Config& config, Scenario scenario, const RunOptions& options);

// Step through the plan from the current state to its end, reporting phase boundaries.
using PhaseEvent = std::function<void(const std::string& type, const std::string& phase)>;
void run_plan(Simulation& sim, const PhasePlan& plan, const PhaseEvent& on_phase,
              const std::function<void()>& on_chunk);

}  // namespace shearcell
