#include "bench.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "build_info.hpp"
#include "config.hpp"
#include "json.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"
#include "state_hash.hpp"

namespace shearcell {

int run_bench(const BenchOptions& o) {
  char until[64];
  std::snprintf(until, sizeof until, "%.17g", o.warmup_s + 1e6);
  std::vector<std::string> sets = o.sets;
  const Config probe = load_config(o.config_path, sets);
  sets.push_back(std::string(probe.scene == Scene::couette ? "shear.until=" : "particles.until=") + until);
  const Config config = load_config(o.config_path, sets);
  Scenario sc = build_scenario(config);

  // Warm up through the plan (compression included) to the timing window.
  const std::uint64_t warm_steps = steps_for(o.warmup_s, config.model.dt_s);
  enter_phase(sc.sim, 0, sc.plan[0]);
  run_plan(sc.sim, sc.plan, warm_steps);

  const double omega = sc.sim.state().walls.wheel_omega_rad_s;
  const std::size_t n = sc.sim.properties().size();
  if (!o.json)
    std::printf("# %s: %zu disks (%zu free), dt = %.6g s, warm-up %.3g s, %llu timed steps\n",
                o.config_path.c_str(), n, sc.sim.mobile_ids().size(), config.model.dt_s, o.warmup_s, o.steps);
  if (!o.json)
    std::printf("%8s %12s %16s %16s %10s %10s %10s %18s\n", "threads", "us/step", "particle-steps/s",
                "s/rotation", "rebuilds", "pairs", "contacts", "state_hash");
  for (const int t : o.threads) {
    omp_set_num_threads(t);
    Simulation sim = sc.sim;
    const std::uint64_t rebuilds0 = sim.neighbours().rebuilds();
    const auto start = std::chrono::steady_clock::now();
    sim.advance(o.steps);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double us = 1e6 * wall / static_cast<double>(o.steps);
    const double per_rotation =
        omega > 0 ? 2 * M_PI / (omega * config.model.dt_s) * wall / static_cast<double>(o.steps) : 0.0;
    const auto contacts = contact_stats(sim.properties(), sim.state().disks, sim.neighbours()).contacts;
    const std::string hash = hash_hex(state_hash(sim.state(), sim.properties()));
    const std::uint64_t rebuilds = sim.neighbours().rebuilds() - rebuilds0;
    if (o.json) {
      std::cout << JsonObject()
                       .add("config", o.config_path)
                       .add("disks", static_cast<std::uint64_t>(n))
                       .add("threads", t)
                       .add("steps", static_cast<std::uint64_t>(o.steps))
                       .add("us_per_step", us)
                       .add("particle_steps_per_s", static_cast<double>(n) * 1e6 / us)
                       .add("s_per_rotation", per_rotation)
                       .add("neighbour_rebuilds", rebuilds)
                       .add("listed_pairs", static_cast<std::uint64_t>(sim.neighbours().pair_count()))
                       .add("contacts", contacts)
                       .add("state_hash", hash)
                       .add("commit", build::commit)
                       .str()
                << "\n";
    } else {
      std::printf("%8d %12.2f %16.4g %16.1f %10llu %10zu %10llu %18s\n", t, us,
                  static_cast<double>(n) * 1e6 / us, per_rotation, static_cast<unsigned long long>(rebuilds),
                  sim.neighbours().pair_count(), static_cast<unsigned long long>(contacts), hash.c_str());
    }
    if (!o.csv_path.empty()) {
      std::ofstream csv(o.csv_path, std::ios::app);
      csv << build::commit << "," << o.config_path << "," << n << "," << t << "," << o.steps << "," << us
          << "," << per_rotation << "," << rebuilds << "," << contacts << "," << hash << "\n";
    }
  }
  return 0;
}

}  // namespace shearcell
