#include "stress.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "config.hpp"
#include "contact_time.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"
#include "watchdog.hpp"

namespace shearcell {
namespace {

struct Outcome {
  std::string verdict = "stable";
  double time_s = 0.0, max_overlap_d = 0.0, max_speed_m_s = 0.0, kinetic_J = 0.0;
  std::uint64_t escaped = 0;
};

// Run the scene through compression and `shear_s` of shear, watching every 20 steps.
Outcome stress_run(Config c, double shear_s) {
  Outcome out;
  Scenario sc = build_scenario(c);
  Simulation& sim = sc.sim;
  enter_phase(sim, 0, sc.plan[0]);
  const std::uint64_t stop = sc.plan[1].end_step + steps_for(shear_s, c.model.dt_s);
  WatchdogLimits lim = c.watchdog;
  const double d = std::min(c.couette.small.diameter_m, c.couette.large.diameter_m);
  while (sim.state().step < stop) {
    run_plan(sim, sc.plan, std::min(stop, sim.state().step + 20));
    const auto stats = contact_stats(sim.properties(), sim.state().disks, sim.listed_pairs());
    out.max_overlap_d = std::max(out.max_overlap_d, stats.max_overlap_m / d);
    if (auto bad = check_stability(sim, lim)) {
      out.verdict = bad->cause + " (disk " + std::to_string(bad->disk) + ")";
      break;
    }
  }
  out.time_s = sim.state().time_s;
  const auto& s = sim.state().disks;
  const auto& p = sim.properties();
  for (const std::uint32_t k : sim.mobile_ids()) {
    const double v2 = s.vx[k] * s.vx[k] + s.vy[k] * s.vy[k];
    out.kinetic_J += 0.5 * p.mass_kg[k] * v2;
    out.max_speed_m_s = std::max(out.max_speed_m_s, std::sqrt(v2));
    const double r = std::hypot(s.x[k], s.y[k]);
    if (r < c.couette.wheel_radius_m || r > sim.state().walls.ring_radius_m) ++out.escaped;
  }
  return out;
}

void row(const std::string& what, const Config& c, const Outcome& o) {
  const double m = c.couette.n_small > 0 ? c.couette.small.mass_kg : c.couette.large.mass_kg;
  const PairTiming t = pair_timing(c.model.contact, m, m);
  std::printf("%-34s %10.3e %8.3f %-22s %9.3f %10.4f %9.3f %11.3e %8llu\n", what.c_str(),
              c.model.dt_s, t.undamped_omega_rad_s * c.model.dt_s, o.verdict.c_str(), o.time_s,
              o.max_overlap_d, o.max_speed_m_s, o.kinetic_J,
              static_cast<unsigned long long>(o.escaped));
  std::fflush(stdout);
}

}  // namespace

int run_stress(const StressOptions& o) {
  const std::string source = std::string(SHEARCELL_TOOLS_DIR) + "/..";
  const std::string cell = source + "/tests/data/small_cell.toml";
  std::printf(
      "# velocity Verlet is stable for omega_0 dt < 2 (omega_0 of the stiffest pair, "
      "small-small)\n");
  std::printf("%-34s %10s %8s %-22s %9s %10s %9s %11s %8s\n", "run", "dt_s", "w0*dt", "outcome",
              "t_end_s", "max_ovl/d", "max_v", "kinetic_J", "escaped");
  // Time step, past the limit (set directly: `check` refuses it as input).
  const std::vector<double> steps =
      o.quick ? std::vector<double>{50.0, 1.4}
              : std::vector<double>{50.0, 20.0, 10.0, 5.0, 3.0, 2.0, 1.6, 1.4};
  for (const double spc : steps) {
    Config c = load_config(cell);
    c.model.dt_s = pair_timing(c.model.contact, c.couette.small.mass_kg, c.couette.small.mass_kg)
                       .contact_duration_s /
                   spc;
    row("small cell, dt = t_c/" + std::to_string(static_cast<int>(spc * 10) / 10.0).substr(0, 4), c,
        stress_run(c, o.shear_s));
  }
  if (o.quick) return 0;
  // Stiffness at the default dt (the dt of k_n = 352.1 N/m).
  for (const double factor : {1.0, 10.0, 100.0, 400.0, 800.0, 1000.0}) {
    Config c = load_config(cell);
    c.model.contact.k_n_N_m *= factor;
    row("small cell, k_n x " + std::to_string(static_cast<int>(factor)), c,
        stress_run(c, o.shear_s));
  }
  // Wheel rate up to 1/s, and beyond.
  for (const char* omega : {"0.1", "0.3", "1.0", "3.0", "10.0"}) {
    Config c = load_config(cell, {std::string("shear.omega=") + omega});
    row(std::string("small cell, Omega = ") + omega + " 1/s", c, stress_run(c, o.shear_s));
  }
  // Packing fraction, to the blocked 0.828, at Omega = 1/s.
  for (const char* nu : {"nu0804", "nu0819", "nu0828"}) {
    Config c = load_config(source + "/configs/paper/" + nu + ".toml", {"shear.omega=1.0"});
    row(std::string(nu) + ", Omega = 1 1/s", c, stress_run(c, o.shear_s));
  }
  return 0;
}

}  // namespace shearcell
