#pragma once
// The paper's Couette cell (SPEC.md §1): bidisperse disks between a rough wheel of
// radius R and a rough ring of radius R_o, prepared in an expanded ring, compressed,
// then sheared.

#include <cstdint>

#include "model.hpp"
#include "simulation.hpp"

namespace shearcell {

struct Species {
  double diameter_m;
  double mass_kg;
};

struct CouetteParams {
  std::uint32_t n_small = 2511;
  std::uint32_t n_large = 410;
  Species small{7.42e-3, 0.275e-3};
  Species large{8.99e-3, 0.490e-3};
  double wheel_radius_m = 0.10049;
  double ring_radius_m = 0.2524;
  double prepare_radius_m = 0.34;
  double wall_disk_diameter_m = 2.5e-3;
  double wall_spacing_m = 6.91e-3;
  std::uint64_t seed = 1;

  std::size_t n_free() const { return std::size_t{n_small} + n_large; }
};

struct CouetteLayout {
  std::uint32_t n_wheel = 0;  // wall disks on the wheel
  std::uint32_t n_ring = 0;   // wall disks on the ring
  double annulus_area_m2 = 0.0;
  // Paper's rule: free disks count whole, wall disks by half their area.
  double packing_fraction = 0.0;
  double wall_packing_fraction = 0.0;
};

CouetteLayout couette_layout(const CouetteParams& p);

// Disk ids: free disks numbered along the ring (by angular sector, then radius), then
// wheel disks, then ring disks. The ring starts at prepare_radius; free disks are placed
// at random without overlap (seeded).
// Throws SceneError when the disks cannot be placed.
Simulation build_couette(const CouetteParams& p, const Model& model);

// The wall geometry of the cell, its wall disks numbered from n_free on.
WallGeometry couette_walls(const CouetteParams& p, std::size_t n_free);

}  // namespace shearcell
