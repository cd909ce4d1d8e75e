#include "phase_plan.hpp"

#include <algorithm>
#include <cmath>

namespace shearcell {

std::uint64_t steps_for(double time_s, double dt_s) {
  return static_cast<std::uint64_t>(std::llround(time_s / dt_s));
}

PhasePlan couette_plan(const CouetteProtocol& c, double ring_radius_m, double dt_s) {
  const std::uint64_t compress_steps = steps_for(c.compress_duration_s, dt_s);
  PhasePlan plan;
  plan.push_back({"prepare", 0, c.compress_omega_rad_s, false, 0.0, 0, {}});
  std::uint64_t start = 0;
  if (c.approach_radius_m > 0.0) {
    start = steps_for(c.approach_duration_s, dt_s);
    plan.push_back({"approach", start, c.compress_omega_rad_s, true, c.approach_radius_m, start, {}});
  }
  plan.push_back({"compress", start + compress_steps, c.compress_omega_rad_s, true, ring_radius_m,
                  compress_steps, {}});
  plan.push_back({"shear", kOpenEnded, c.shear_omega_rad_s, false, 0.0, 0, c.shear_drive});
  return plan;
}

PhasePlan particles_plan() {
  return {{"run", kOpenEnded, 0.0, false, 0.0, 0, {}}};
}

void enter_phase(Simulation& sim, std::uint32_t index, const PhaseSpec& phase) {
  sim.set_phase(index);
  if (!sim.wall_geometry().empty()) sim.set_wheel_omega(phase.wheel_omega_rad_s);
  if (phase.ring_ramp) sim.start_ring_ramp(phase.ring_to_m, phase.ring_ramp_steps);
}

void advance_in_phase(Simulation& sim, const PhaseSpec& phase, std::uint64_t steps,
                      WallProbe& probe) {
  advance_driven(sim, phase.drive, phase.wheel_omega_rad_s, steps, probe);
}

void run_plan(Simulation& sim, const PhasePlan& plan, std::uint64_t stop_step,
              const PhaseEvent& on_phase) {
  WallProbe probe;
  while (sim.state().phase < plan.size()) {
    const std::uint32_t ph = sim.state().phase;
    if (sim.state().step >= plan[ph].end_step) {
      if (on_phase) on_phase("phase_finished", plan[ph].name);
      if (ph + 1 == plan.size()) {
        sim.set_phase(ph + 1);
        return;
      }
      enter_phase(sim, ph + 1, plan[ph + 1]);
      if (on_phase) on_phase("phase_started", plan[ph + 1].name);
      continue;
    }
    if (sim.state().step >= stop_step) return;
    advance_in_phase(sim, plan[ph], std::min(plan[ph].end_step, stop_step) - sim.state().step,
                     probe);
  }
}

}  // namespace shearcell
