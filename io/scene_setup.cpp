#include "scene_setup.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "contact_time.hpp"
#include "engine_tuning.hpp"
#include "input_error.hpp"
#include "json.hpp"
#include "particles_csv.hpp"
#include "scene_error.hpp"

namespace shearcell {
namespace {

// The scenario's engine takes the environment's thresholds (engine_tuning.hpp).
Scenario tuned(Scenario sc) {
  sc.sim.set_tuning(tuning_from_environment());
  return sc;
}

}  // namespace

Scenario build_scenario(const Config& c) {
  const EngineTuning tuning = tuning_from_environment();  // refused before anything is built
  try {
    if (c.scene == Scene::couette) {
      Simulation sim = build_couette(c.couette, c.model);
      sim.set_tuning(tuning);
      return {std::move(sim), couette_plan(c.protocol, c.couette.ring_radius_m, c.model.dt_s)};
    }
    Simulation sim = build_particles(read_particles_csv(c.particles_file), c.model);
    sim.set_tuning(tuning);
    return {std::move(sim), particles_plan()};
  } catch (const SceneError& e) {
    throw InputError(c.path + ": " + e.what());
  }
}

Scenario restore_scenario(const Config& c, const State& state, const DiskProperties& props) {
  if (c.scene == Scene::couette) {
    const std::size_t n_free = c.couette.n_free();
    WallGeometry walls = couette_walls(c.couette, n_free);
    if (props.size() != n_free + walls.wheel_ids.size() + walls.ring_ids.size())
      throw InputError(c.path + ": the checkpoint's disk count does not match the config");
    return tuned({Simulation(c.model, props, std::move(walls), state),
                  couette_plan(c.protocol, c.couette.ring_radius_m, c.model.dt_s)});
  }
  return tuned({Simulation(c.model, props, WallGeometry{}, state), particles_plan()});
}

std::vector<std::pair<std::string, std::string>> check_report(const Config& c) {
  std::vector<std::pair<std::string, std::string>> r;
  r.emplace_back("config", c.path);
  r.emplace_back("scene", c.scene == Scene::couette ? "couette" : "particles");
  const double inf = std::numeric_limits<double>::infinity();
  if (c.scene == Scene::couette) {
    const CouetteParams& p = c.couette;
    const CouetteLayout L = couette_layout(p);
    r.emplace_back("packing_fraction", number_text(L.packing_fraction));
    r.emplace_back("wall_packing_fraction", number_text(L.wall_packing_fraction));
    r.emplace_back("n_small", std::to_string(p.n_small));
    r.emplace_back("n_large", std::to_string(p.n_large));
    r.emplace_back("n_wall_inner", std::to_string(L.n_wheel));
    r.emplace_back("n_wall_outer", std::to_string(L.n_ring));
    r.emplace_back("annulus_area_m2", number_text(L.annulus_area_m2));
    // Shortest pair kind: small-small has the smallest reduced mass of the cell.
    const double m_min = p.n_small > 0 ? p.small.mass_kg : p.large.mass_kg;
    const PairTiming shortest = pair_timing(c.model.contact, m_min, m_min);
    r.emplace_back("shortest_pair", p.n_small > 0 ? "small-small" : "large-large");
    r.emplace_back("contact_duration_s", number_text(shortest.contact_duration_s));
    r.emplace_back("restitution", number_text(shortest.restitution));
    const PairTiming wall = pair_timing(c.model.contact, m_min, inf);
    r.emplace_back("contact_duration_wall_s", number_text(wall.contact_duration_s));
    r.emplace_back("restitution_wall", number_text(wall.restitution));
    r.emplace_back("dt_s", number_text(c.model.dt_s));
    r.emplace_back("dt_limit_s", number_text(shortest.dt_limit_s()));
    const double omega = c.protocol.shear_omega_rad_s;
    r.emplace_back(
        "steps_per_rotation",
        omega > 0 ? number_text(std::round(2.0 * M_PI / (omega * c.model.dt_s))) : "inf");
    const PhasePlan plan = couette_plan(c.protocol, p.ring_radius_m, c.model.dt_s);
    const std::uint64_t stop = steps_for(c.protocol.until_s, c.model.dt_s);
    std::string phases;
    std::uint64_t begin = 0;
    for (const PhaseSpec& ph : plan) {
      if (begin > stop) break;
      if (!phases.empty()) phases += ", ";
      const std::uint64_t end = std::min(ph.end_step, stop);
      phases += ph.name + " " + number_text(static_cast<double>(begin) * c.model.dt_s) + "-" +
                number_text(static_cast<double>(end) * c.model.dt_s) + " s";
      begin = ph.end_step;
    }
    r.emplace_back("phases", phases);
    r.emplace_back("total_steps", std::to_string(stop));
  } else {
    const auto disks = read_particles_csv(c.particles_file);
    std::size_t fixed = 0;
    for (const auto& d : disks) fixed += d.fixed ? 1 : 0;
    r.emplace_back("n_disks", std::to_string(disks.size()));
    r.emplace_back("n_fixed", std::to_string(fixed));
    r.emplace_back("dt_s", number_text(c.model.dt_s));
    r.emplace_back("total_steps", std::to_string(steps_for(c.particles_until_s, c.model.dt_s)));
  }
  return r;
}

}  // namespace shearcell
