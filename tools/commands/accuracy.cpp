#include "accuracy.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <vector>

#include "collision_probe.hpp"
#include "config.hpp"
#include "contact_time.hpp"
#include "energy_probe.hpp"
#include "input_error.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

const char* name_of(Integrator i) {
  return i == Integrator::verlet        ? "verlet"
         : i == Integrator::verlet_half ? "verlet_half"
                                        : "gear5";
}

struct ShearRun {
  std::vector<double> x, y;     // free disks at the horizon
  std::vector<double> profile;  // <v_theta> / (Omega R) per 1-d bin, over the window
  double wall_per_sim_s = 0.0;
};

// From `start` (compressed, shearing), step at dt for the window; snapshot at the horizon.
ShearRun shear_from(const Simulation& start, Model model, const WallGeometry& walls,
                    double horizon_s, double window_s, double d_small) {
  State st = start.state();
  st.step = 0;
  st.time_s = 0.0;
  Simulation sim(model, start.properties(), walls, st);
  const double omega = st.walls.wheel_omega_rad_s, R = walls.wheel_radius_m;
  constexpr int kBins = 20;
  std::vector<double> sum(kBins, 0.0);
  std::vector<double> count(kBins, 0.0);
  ShearRun out;
  const auto horizon = steps_for(horizon_s, model.dt_s), window = steps_for(window_s, model.dt_s);
  const auto sample_every = std::max<std::uint64_t>(1, steps_for(0.005, model.dt_s));
  const auto t0 = std::chrono::steady_clock::now();
  for (std::uint64_t k = 1; k <= window; ++k) {
    sim.step();
    const auto& s = sim.state().disks;
    if (k == horizon)
      for (const std::uint32_t d : sim.mobile_ids()) {
        out.x.push_back(s.x[d]);
        out.y.push_back(s.y[d]);
      }
    if (k % sample_every == 0)
      for (const std::uint32_t d : sim.mobile_ids()) {
        const double r = std::hypot(s.x[d], s.y[d]);
        const auto bin = static_cast<long>((r - R) / d_small);
        if (bin < 0 || bin >= kBins) continue;
        sum[bin] += (-s.y[d] * s.vx[d] + s.x[d] * s.vy[d]) / r / (omega * R);
        count[bin] += 1.0;
      }
  }
  out.wall_per_sim_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / window_s;
  for (int b = 0; b < kBins; ++b) out.profile.push_back(count[b] > 0 ? sum[b] / count[b] : 0.0);
  return out;
}

// The errors of one integrator at one step: the two-disk collision's restitution and
// duration against the exact ones, the undamped gas's energy, and the sheared cell's
// positions (at the horizon) and profile (over the window) against the reference run.
struct AccuracyRow {
  Integrator integrator;
  double steps_per_contact = 0.0, dt_s = 0.0, wall_per_sim_s = 0.0;
  double err_e = 0.0, err_tc = 0.0, err_energy = 0.0, err_x = 0.0, err_profile = 0.0;
};

AccuracyRow measure(Integrator integrator, double spc, const Model& base, const PairTiming& exact,
                    const Simulation& start, const ShearRun& ref, const AccuracyOptions& o,
                    double d) {
  const double tc = exact.contact_duration_s;
  Model model = base;
  model.integrator = integrator;
  model.dt_s = tc / spc;
  AccuracyRow row{integrator, spc, model.dt_s};
  Model collision_model = model;
  collision_model.bottom.mu_b = 0.0;
  const CollisionResult c = probe_collision(CollisionSetup{}, collision_model);
  row.err_e = std::fabs(c.restitution / exact.restitution - 1.0);
  row.err_tc = std::fabs(c.contact_duration_s / tc - 1.0);
  row.err_energy = probe_undamped_gas(spc, integrator).worst;
  const ShearRun run = shear_from(start, model, start.wall_geometry(), o.horizon_s, o.window_s, d);
  row.wall_per_sim_s = run.wall_per_sim_s;
  double sq = 0.0;
  for (std::size_t k = 0; k < run.x.size(); ++k)
    sq += (run.x[k] - ref.x[k]) * (run.x[k] - ref.x[k]) +
          (run.y[k] - ref.y[k]) * (run.y[k] - ref.y[k]);
  row.err_x = std::sqrt(sq / static_cast<double>(run.x.size())) / d;
  for (std::size_t b = 0; b < ref.profile.size(); ++b)
    row.err_profile = std::max(row.err_profile, std::fabs(run.profile[b] - ref.profile[b]));
  return row;
}

void print_row(const AccuracyRow& r, std::ofstream& csv) {
  std::printf("%-12s %6.0f %12.4e %14.2f %12.3e %12.3e %12.3e %14.3e %12.3e\n",
              name_of(r.integrator), r.steps_per_contact, r.dt_s, r.wall_per_sim_s, r.err_e,
              r.err_tc, r.err_energy, r.err_x, r.err_profile);
  std::fflush(stdout);
  csv << name_of(r.integrator) << "," << r.steps_per_contact << "," << r.dt_s << ","
      << r.wall_per_sim_s << "," << r.err_e << "," << r.err_tc << "," << r.err_energy << ","
      << r.err_x << "," << r.err_profile << "\n";
}

// The compressed cell the runs start from: compression at the config's dt, then 0.1 s of
// shear.
Scenario compressed_cell(const Config& config) {
  Scenario sc = build_scenario(config);
  enter_phase(sc.sim, 0, sc.plan[0]);
  run_plan(sc.sim, sc.plan, sc.plan[1].end_step + steps_for(0.1, config.model.dt_s));
  return sc;
}

}  // namespace

int run_accuracy(const AccuracyOptions& o) {
  const Config config = load_config(o.config_path);
  if (config.scene != Scene::couette)
    throw InputError(o.config_path + ": accuracy needs a couette scene");
  std::error_code ec;
  if (fs::exists(o.out_dir, ec) && !fs::is_empty(o.out_dir, ec))
    throw InputError(o.out_dir + ": --out is not empty");
  fs::create_directories(o.out_dir);
  const double m = config.couette.small.mass_kg, d = config.couette.small.diameter_m;
  const PairTiming exact = pair_timing(config.model.contact, m, m);
  const double tc = exact.contact_duration_s;

  std::cerr << "accuracy: preparing the compressed cell from " << o.config_path << "\n";
  const Scenario sc = compressed_cell(config);
  const Simulation& start = sc.sim;
  Model ref_model = config.model;
  ref_model.dt_s = tc / 400.0;
  std::cerr << "accuracy: reference run at t_c/400\n";
  const ShearRun ref =
      shear_from(start, ref_model, start.wall_geometry(), o.horizon_s, o.window_s, d);

  std::ofstream csv(fs::path(o.out_dir) / "accuracy.csv");
  csv << "integrator,steps_per_contact,dt_s,wall_s_per_sim_s,restitution_error,contact_duration_"
         "error,"
         "energy_error,position_error_d,profile_error\n";
  std::printf("%-12s %6s %12s %14s %12s %12s %12s %14s %12s\n", "integrator", "t_c/dt", "dt_s",
              "wall_s/sim_s", "err_e", "err_t_c", "err_energy", "err_x/d@hor", "err_profile");
  double recommended = 0.0;
  const std::vector<Integrator> integrators =
      o.quick
          ? std::vector<Integrator>{Integrator::verlet}
          : std::vector<Integrator>{Integrator::verlet, Integrator::verlet_half, Integrator::gear5};
  const std::vector<double> steps = o.quick ? std::vector<double>{20.0, 50.0}
                                            : std::vector<double>{10.0, 20.0, 50.0, 100.0, 200.0};
  for (const Integrator integrator : integrators)
    for (const double spc : steps) {
      const AccuracyRow r = measure(integrator, spc, config.model, exact, start, ref, o, d);
      print_row(r, csv);
      // Recommended: the largest verlet step with collisions within 0.5 % and energy
      // within 5e-3.
      if (integrator == Integrator::verlet && r.err_e < 0.005 && r.err_tc < 0.005 &&
          r.err_energy < 5e-3 && r.dt_s > recommended)
        recommended = r.dt_s;
    }
  csv.close();
  std::printf(
      "recommended dt = %.4e s = t_c/%.0f (verlet: collision errors < 0.5 %%, energy error < "
      "5e-3)\n",
      recommended, recommended > 0 ? tc / recommended : 0.0);
  std::printf("table: %s; plot it with /usr/bin/python3 tools/plots/plot_accuracy.py %s\n",
              (fs::path(o.out_dir) / "accuracy.csv").c_str(),
              (fs::path(o.out_dir) / "accuracy.csv").c_str());
  return 0;
}

}  // namespace shearcell
