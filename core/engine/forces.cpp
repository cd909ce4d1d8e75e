#include "forces.hpp"

#include <algorithm>

#include "contact_law.hpp"
#include "force_kernel.hpp"

namespace shearcell {
namespace {

DiskKinematics kinematics(const DiskProperties& props, const DiskState& s, std::size_t d) {
  return {s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d], props.radius_m[d]};
}

template <bool kClampAttraction>
void reference_forces_impl(const Model& model, const DiskProperties& props, DiskState& s) {
  const std::size_t n = props.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!is_mobile(props.kind[i])) {
      s.fx[i] = s.fy[i] = s.torque[i] = 0.0;
      continue;
    }
    double fx = 0.0, fy = 0.0, torque = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const std::size_t lo = std::min(i, j), hi = std::max(i, j);
      PairForce f;
      if (!contact_force<kClampAttraction>(model.contact, kinematics(props, s, lo),
                                           kinematics(props, s, hi), f))
        continue;
      if (i == lo) {
        fx += f.fx;
        fy += f.fy;
        torque += f.torque_i;
      } else {
        fx -= f.fx;
        fy -= f.fy;
        torque += f.torque_j;
      }
    }
    finish_disk_forces(model, props, i, fx, fy, torque, s);
  }
}

}  // namespace

void fast_forces(const Model& model, const DiskProperties& props, const NeighbourList& list,
                 DiskState& s, Kernels kernels) {
  const std::size_t n = props.size();
  HotLines hot(n);
  for (std::size_t d = 0; d < n; ++d) hot[d] = {s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d]};
  SumTable sums;
  sums.reset(list.sum_table_size(), list.pair_count(), 0);  // gathered disk by disk: not counted
  pair_pass_all(kernels, model.contact, hot.data(), list, sums.terms());
  for (std::size_t d = 0; d < n; ++d) {
    if (!is_mobile(props.kind[d])) {
      s.fx[d] = s.fy[d] = s.torque[d] = 0.0;
      continue;
    }
    double fx, fy, torque;
    gather(list, sums.values(), static_cast<std::uint32_t>(d), fx, fy, torque);
    finish_disk_forces(model, props, d, fx, fy, torque, s);
  }
}

void reference_forces(const Model& model, const DiskProperties& props, DiskState& disks) {
  if (model.contact.clamp_attraction)
    reference_forces_impl<true>(model, props, disks);
  else
    reference_forces_impl<false>(model, props, disks);
}

void finish_disk_forces(const Model& model, const DiskProperties& props, std::size_t d, double fx,
                        double fy, double torque, DiskState& s) {
  if (model.bottom.enabled()) {
    lanes::scalar::add_bottom_force(lanes::scalar::bottom_lanes<double>(model.bottom),
                                    props.mass_kg[d], s.vx[d], s.vy[d], fx, fy);
  }
  s.fx[d] = fx;
  s.fy[d] = fy;
  s.torque[d] = torque;
}

ForceStats contact_stats(const DiskProperties& props, const DiskState& s,
                         const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  ForceStats stats;
  for (const auto& [i, j] : pairs) {
    const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
    const double reach = props.radius_m[i] + props.radius_m[j];
    const double d2 = dx * dx + dy * dy;
    if (d2 < reach * reach) {
      ++stats.contacts;
      stats.max_overlap_m = std::max(stats.max_overlap_m, reach - std::sqrt(d2));
    }
  }
  return stats;
}

}  // namespace shearcell
