#pragma once
// The phases of a run (SPEC.md §1): each ends at a step and sets the walls' motion when it
// starts. The plan is derived from the config; the current phase index is state.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "simulation.hpp"
#include "wheel_drive.hpp"

namespace shearcell {

struct PhaseSpec {
  std::string name;  // "prepare", "compress", "shear", "run"
  std::uint64_t end_step = 0;
  double wheel_omega_rad_s = 0.0;
  bool ring_ramp = false;  // start a linear ring move when the phase starts
  double ring_to_m = 0.0;
  std::uint64_t ring_ramp_steps = 0;
  WheelDrive drive;  // how the wheel is held at wheel_omega_rad_s (wheel_drive.hpp)
};

using PhasePlan = std::vector<PhaseSpec>;

// The last phase of a plan has no end of its own: a run stops at its `until` time, and a
// later `until` (resume) simply goes on in it.
inline constexpr std::uint64_t kOpenEnded = ~std::uint64_t{0};

struct CouetteProtocol {
  double compress_omega_rad_s = 0.1;
  double compress_duration_s = 2.0;
  // Optional: before the compression, an "approach" in which the ring closes from
  // R_prepare to approach_radius_m in approach_duration_s (0: none, as the paper): a large
  // cell's dilute start then costs less time, while the dense end still closes at the
  // paper's speed.
  double approach_radius_m = 0.0;
  double approach_duration_s = 0.0;
  double shear_omega_rad_s = 0.1;
  WheelDrive shear_drive;  // the shear phase's (the earlier phases turn the wheel at a rate)
  double until_s = 360.0;
};

std::uint64_t steps_for(double time_s, double dt_s);

// prepare (ends at step 0), [approach (ring to the approach radius),] compress (ring to
// R_o), shear (open-ended). A run stops at `until`, also when that falls inside compression.
PhasePlan couette_plan(const CouetteProtocol& protocol, double ring_radius_m, double dt_s);
PhasePlan particles_plan();

// Apply a phase's wall settings at its start.
void enter_phase(Simulation& sim, std::uint32_t index, const PhaseSpec& phase);

// Advance `steps` steps inside phase `phase`, its wheel driven as the phase says.
void advance_in_phase(Simulation& sim, const PhaseSpec& phase, std::uint64_t steps,
                      WallProbe& probe);

// Step through the plan from the current state to `stop_step`, entering phases as they
// come (for tools and tests that need no run directory).
using PhaseEvent = std::function<void(const std::string& type, const std::string& phase)>;
void run_plan(Simulation& sim, const PhasePlan& plan, std::uint64_t stop_step,
              const PhaseEvent& on_phase = {});

}  // namespace shearcell
