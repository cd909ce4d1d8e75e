#pragma once
// From a validated config to a ready simulation and its phase plan.
#include <string>
#include <utility>
#include <vector>

#include "config.hpp"
#include "phase_plan.hpp"
#include "simulation.hpp"
#include "state.hpp"

namespace shearcell {

struct Scenario {
  Simulation sim;
  PhasePlan plan;
};

// Builds the scene (placement included); throws InputError when it cannot be built.
Scenario build_scenario(const Config& config);

// The simulation of a run from its config and a checkpoint of it (resume, replay, branch).
Scenario restore_scenario(const Config& config, const State& state, const DiskProperties& props);

// What `shearcell check` prints: key = value lines.
std::vector<std::pair<std::string, std::string>> check_report(const Config& config);

}  // namespace shearcell
