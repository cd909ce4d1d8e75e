#include "forces.hpp"

#include <algorithm>

#include "contact_law.hpp"

namespace shearcell {
namespace {

DiskKinematics kinematics(const DiskProperties& props, const DiskState& s, std::size_t d) {
  return {s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d], props.radius_m[d]};
}

template <bool kClampAttraction, bool kBottomFriction>
void fast_forces(const Model& model, const DiskProperties& props,
                 const std::vector<std::uint32_t>& mobile, const NeighbourList& list,
                 DiskState& s, ForceScratch& scratch) {
  const auto& pi = list.pair_i();
  const auto& pj = list.pair_j();
  const auto npairs = static_cast<std::ptrdiff_t>(pi.size());
  scratch.fx.resize(pi.size());
  scratch.fy.resize(pi.size());
  scratch.torque_i.resize(pi.size());
  scratch.torque_j.resize(pi.size());
  double* pfx = scratch.fx.data();
  double* pfy = scratch.fy.data();
  double* pti = scratch.torque_i.data();
  double* ptj = scratch.torque_j.data();
  const ContactLaw law = model.contact;

#pragma omp parallel
  {
#pragma omp for schedule(static)
    for (std::ptrdiff_t p = 0; p < npairs; ++p) {
      PairForce f;
      if (contact_force<kClampAttraction>(law, kinematics(props, s, pi[p]),
                                          kinematics(props, s, pj[p]), f)) {
        pfx[p] = f.fx;
        pfy[p] = f.fy;
        pti[p] = f.torque_i;
        ptj[p] = f.torque_j;
      } else {
        pfx[p] = pfy[p] = pti[p] = ptj[p] = 0.0;  // adding +0.0 equals skipping
      }
    }

    const auto* offset = list.gather_offset().data();
    const auto* entry = list.gather_entry().data();
    const auto nmobile = static_cast<std::ptrdiff_t>(mobile.size());
#pragma omp for schedule(static)
    for (std::ptrdiff_t m = 0; m < nmobile; ++m) {
      const std::uint32_t d = mobile[m];
      double fx = 0.0, fy = 0.0, torque = 0.0;
      for (std::uint32_t k = offset[d]; k < offset[d + 1]; ++k) {
        const std::uint32_t p = entry[k] >> 1;
        if ((entry[k] & 1u) == 0) {
          fx += pfx[p];
          fy += pfy[p];
          torque += pti[p];
        } else {
          fx -= pfx[p];
          fy -= pfy[p];
          torque += ptj[p];
        }
      }
      if constexpr (kBottomFriction) {
        double bx, by;
        bottom_friction_force(model.bottom, props.mass_kg[d], s.vx[d], s.vy[d], bx, by);
        fx += bx;
        fy += by;
      }
      s.fx[d] = fx;
      s.fy[d] = fy;
      s.torque[d] = torque;
    }
  }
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
    if (model.bottom.enabled()) {
      double bx, by;
      bottom_friction_force(model.bottom, props.mass_kg[i], s.vx[i], s.vy[i], bx, by);
      fx += bx;
      fy += by;
    }
    s.fx[i] = fx;
    s.fy[i] = fy;
    s.torque[i] = torque;
  }
}

}  // namespace

ForceKernel select_force_kernel(const Model& model) {
  const bool clamp = model.contact.clamp_attraction;
  const bool bottom = model.bottom.enabled();
  if (clamp) return bottom ? &fast_forces<true, true> : &fast_forces<true, false>;
  return bottom ? &fast_forces<false, true> : &fast_forces<false, false>;
}

void reference_forces(const Model& model, const DiskProperties& props, DiskState& disks) {
  if (model.contact.clamp_attraction)
    reference_forces_impl<true>(model, props, disks);
  else
    reference_forces_impl<false>(model, props, disks);
}

ForceStats contact_stats(const DiskProperties& props, const DiskState& s,
                         const NeighbourList& list) {
  ForceStats stats;
  for (std::size_t p = 0; p < list.pair_count(); ++p) {
    const std::uint32_t i = list.pair_i()[p], j = list.pair_j()[p];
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
