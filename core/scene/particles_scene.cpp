#include "particles_scene.hpp"

#include <cmath>
#include <string>

#include "scene_error.hpp"

namespace shearcell {

Simulation build_particles(const std::vector<DiskRecord>& disks, const Model& model) {
  const std::size_t n = disks.size();
  if (n == 0) throw SceneError("the particle list has no disks");
  DiskProperties props;
  props.radius_m.assign(n, 0.0);
  props.mass_kg.assign(n, 0.0);
  props.inv_mass.assign(n, 0.0);
  props.inv_inertia.assign(n, 0.0);
  props.kind.assign(n, DiskKind::free);
  State state;
  state.disks.resize(n);
  std::vector<bool> seen(n, false);
  for (const DiskRecord& r : disks) {
    if (r.id < 0 || static_cast<std::size_t>(r.id) >= n || seen[r.id])
      throw SceneError("disk id " + std::to_string(r.id) + ": ids must be 0.." +
                       std::to_string(n - 1) + ", each once");
    if (!(r.diameter > 0.0) || !std::isfinite(r.diameter))
      throw SceneError("disk id " + std::to_string(r.id) + ": diameter must be positive");
    if (!r.fixed && (!(r.mass > 0.0) || !std::isfinite(r.mass)))
      throw SceneError("disk id " + std::to_string(r.id) + ": mass must be positive");
    const auto d = static_cast<std::size_t>(r.id);
    seen[d] = true;
    props.radius_m[d] = 0.5 * r.diameter;
    state.disks.x[d] = r.x;
    state.disks.y[d] = r.y;
    if (r.fixed) {
      props.kind[d] = DiskKind::fixed;
      continue;
    }
    props.mass_kg[d] = r.mass;
    props.inv_mass[d] = 1.0 / r.mass;
    props.inv_inertia[d] = 8.0 / (r.mass * r.diameter * r.diameter);
    state.disks.vx[d] = r.vx;
    state.disks.vy[d] = r.vy;
    state.disks.spin[d] = r.spin;
  }
  Simulation sim(model, std::move(props), WallGeometry{}, std::move(state));
  sim.compute_initial_forces();
  return sim;
}

}  // namespace shearcell
