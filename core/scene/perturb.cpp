#include "perturb.hpp"

#include <cmath>

#include "rng.hpp"

namespace shearcell {

void perturb_free_disks(DiskState& disks, const DiskProperties& props, double distance_m,
                        std::uint64_t seed) {
  std::uint64_t rng = seed;
  for (std::size_t k = 0; k < props.size(); ++k) {
    if (props.kind[k] != DiskKind::free) continue;
    double ux = 0.0, uy = 0.0, r2 = 0.0;
    do {
      ux = 2.0 * uniform01(rng) - 1.0;
      uy = 2.0 * uniform01(rng) - 1.0;
      r2 = ux * ux + uy * uy;
    } while (r2 > 1.0 || r2 < 1e-6);
    const double scale = distance_m / std::sqrt(r2);
    disks.x[k] += scale * ux;
    disks.y[k] += scale * uy;
  }
}

}  // namespace shearcell
