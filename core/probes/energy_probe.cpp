#include "energy_probe.hpp"

#include <cmath>
#include <vector>

#include "contact_time.hpp"
#include "elementary.hpp"
#include "particles_scene.hpp"
#include "rng.hpp"

namespace shearcell {

double total_energy(const Simulation& sim, std::uint64_t* contacts) {
  const auto& p = sim.properties();
  const auto& s = sim.state().disks;
  double e = 0.0;
  for (const std::uint32_t d : sim.mobile_ids())
    e += 0.5 * p.mass_kg[d] * (s.vx[d] * s.vx[d] + s.vy[d] * s.vy[d]) +
         0.5 * s.spin[d] * s.spin[d] / p.inv_inertia[d];
  std::uint64_t n = 0;
  for (const auto& [i, j] : sim.listed_pairs()) {
    const double overlap = p.radius_m[i] + p.radius_m[j] - length(s.x[i] - s.x[j], s.y[i] - s.y[j]);
    if (overlap > 0) {
      e += 0.5 * sim.model().contact.k_n_N_m * overlap * overlap;
      ++n;
    }
  }
  if (contacts) *contacts = n;
  return e;
}

EnergyRun probe_undamped_gas(double steps_per_contact, Integrator integrator) {
  Model model;
  model.contact.gamma_n_kg_s = 0.0;
  model.contact.gamma_t_kg_s = 0.0;
  model.bottom.mu_b = 0.0;
  model.skin_m = 1e-3;
  model.integrator = integrator;
  const double m = 0.275e-3, d = 7.42e-3;
  model.dt_s = pair_timing(model.contact, m, m).contact_duration_s / steps_per_contact;
  std::vector<DiskRecord> disks;
  const double ring_r = 0.05, wall_d = 2.5e-3;
  const int n_wall = static_cast<int>(2 * M_PI * ring_r / wall_d);  // touching: nothing escapes
  std::uint64_t rng = 42;
  long long id = 0;
  while (disks.size() < 30) {  // random non-overlapping disks well inside the ring
    const double x = (2 * uniform01(rng) - 1) * 0.045, y = (2 * uniform01(rng) - 1) * 0.045;
    if (length(x, y) > 0.045) continue;
    bool clear = true;
    for (const auto& o : disks) clear &= length(x - o.x, y - o.y) > d * 1.05;
    if (!clear) continue;
    const double a = 2 * M_PI * uniform01(rng);
    disks.push_back({id++, x, y, 0.5 * cos_ieee(a), 0.5 * sin_ieee(a), 0.0, d, m, false});
  }
  for (int k = 0; k < n_wall; ++k) {
    const double a = 2 * M_PI * k / n_wall;
    disks.push_back({id++, ring_r * cos_ieee(a), ring_r * sin_ieee(a), 0, 0, 0, wall_d, 0, true});
  }
  Simulation sim = build_particles(disks, model);
  const double e0 = total_energy(sim);
  EnergyRun run;
  std::uint64_t prev_contacts = 0;
  const auto steps = static_cast<std::uint64_t>(200000 * steps_per_contact / 50);
  for (std::uint64_t k = 0; k < steps; ++k) {
    sim.step();
    std::uint64_t contacts = 0;
    const double e = total_energy(sim, &contacts);
    if (contacts > prev_contacts) run.collisions += contacts - prev_contacts;
    prev_contacts = contacts;
    run.worst = std::max(run.worst, std::fabs(e / e0 - 1.0));
  }
  run.final_change = total_energy(sim) / e0 - 1.0;
  run.steps = steps;
  return run;
}

}  // namespace shearcell
