#include "couette_scene.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "elementary.hpp"
#include "rng.hpp"
#include "scene_error.hpp"

namespace shearcell {
namespace {

std::uint32_t wall_count(double radius_m, double spacing_m) {
  return static_cast<std::uint32_t>(std::lround(2.0 * M_PI * radius_m / spacing_m));
}

// Random sequential placement on a uniform grid: each disk tries random points (uniform
// in area) until it overlaps nothing placed so far.
class Placer {
 public:
  Placer(double extent_m, double cell_m)
      : cell_(cell_m),
        n_(static_cast<std::size_t>(std::ceil(2.0 * extent_m / cell_m)) + 1),
        origin_(-extent_m),
        cells_(n_ * n_) {}

  bool fits(double x, double y, double r) const {
    const auto [cx, cy] = cell_of(x, y);
    for (std::size_t yy = (cy == 0 ? 0 : cy - 1); yy <= std::min(cy + 1, n_ - 1); ++yy)
      for (std::size_t xx = (cx == 0 ? 0 : cx - 1); xx <= std::min(cx + 1, n_ - 1); ++xx)
        for (const std::uint32_t k : cells_[yy * n_ + xx]) {
          const double dx = x - xs_[k], dy = y - ys_[k], reach = r + rs_[k];
          if (dx * dx + dy * dy < reach * reach) return false;
        }
    return true;
  }
  void add(double x, double y, double r) {
    const auto [cx, cy] = cell_of(x, y);
    cells_[cy * n_ + cx].push_back(static_cast<std::uint32_t>(xs_.size()));
    xs_.push_back(x);
    ys_.push_back(y);
    rs_.push_back(r);
  }

 private:
  std::pair<std::size_t, std::size_t> cell_of(double x, double y) const {
    auto c = [this](double v) {
      return std::min(static_cast<std::size_t>((v - origin_) / cell_), n_ - 1);
    };
    return {c(x), c(y)};
  }
  double cell_;
  std::size_t n_;
  double origin_;
  std::vector<std::vector<std::uint32_t>> cells_;
  std::vector<double> xs_, ys_, rs_;
};

// Renumber the free disks so that ids follow space: by angular sector (about two disk
// diameters wide at mid-radius), then by radius. Neighbours then have nearby ids, so the
// force loops touch nearby memory and the threads' id ranges are nearly disjoint in space.
// The compression moves disks mostly radially, which keeps the sectors coherent.
void number_by_sector(DiskProperties& props, DiskState& disks, std::size_t n_free, double width_m) {
  double r_mid = 0.0;
  const auto radius = [&](std::size_t d) { return length(disks.x[d], disks.y[d]); };
  for (std::size_t d = 0; d < n_free; ++d) r_mid += radius(d);
  r_mid /= static_cast<double>(n_free);
  const double sector = 2.0 * width_m / r_mid;
  std::vector<std::pair<std::pair<long, double>, std::uint32_t>> key(n_free);
  for (std::size_t d = 0; d < n_free; ++d) {
    const double angle = atan2_ieee(disks.y[d], disks.x[d]) + M_PI;
    key[d] = {{static_cast<long>(angle / sector), radius(d)}, static_cast<std::uint32_t>(d)};
  }
  std::sort(key.begin(), key.end());  // keys are distinct: the order is unique
  const DiskProperties p0 = props;
  const DiskState s0 = disks;
  for (std::size_t to = 0; to < n_free; ++to) {
    const std::uint32_t from = key[to].second;
    props.radius_m[to] = p0.radius_m[from];
    props.mass_kg[to] = p0.mass_kg[from];
    props.inv_mass[to] = p0.inv_mass[from];
    props.inv_inertia[to] = p0.inv_inertia[from];
    disks.x[to] = s0.x[from];
    disks.y[to] = s0.y[from];
  }
}

}  // namespace

CouetteLayout couette_layout(const CouetteParams& p) {
  CouetteLayout L;
  L.n_wheel = wall_count(p.wheel_radius_m, p.wall_spacing_m);
  L.n_ring = wall_count(p.ring_radius_m, p.wall_spacing_m);
  L.annulus_area_m2 =
      M_PI * (p.ring_radius_m * p.ring_radius_m - p.wheel_radius_m * p.wheel_radius_m);
  const auto disk_area = [](double d) { return M_PI * 0.25 * d * d; };
  const double free_area =
      p.n_small * disk_area(p.small.diameter_m) + p.n_large * disk_area(p.large.diameter_m);
  const double wall_area = 0.5 * (L.n_wheel + L.n_ring) * disk_area(p.wall_disk_diameter_m);
  L.wall_packing_fraction = wall_area / L.annulus_area_m2;
  L.packing_fraction = (free_area + wall_area) / L.annulus_area_m2;
  return L;
}

WallGeometry couette_walls(const CouetteParams& p, std::size_t n_free) {
  const CouetteLayout L = couette_layout(p);
  WallGeometry walls;
  walls.wheel_radius_m = p.wheel_radius_m;
  for (std::uint32_t k = 0; k < L.n_wheel; ++k) {
    const double a = 2.0 * M_PI * k / L.n_wheel;
    walls.wheel_ids.push_back(static_cast<std::uint32_t>(n_free + k));
    walls.wheel_ux.push_back(cos_ieee(a));
    walls.wheel_uy.push_back(sin_ieee(a));
  }
  for (std::uint32_t k = 0; k < L.n_ring; ++k) {
    const double a = 2.0 * M_PI * k / L.n_ring;
    walls.ring_ids.push_back(static_cast<std::uint32_t>(n_free + L.n_wheel + k));
    walls.ring_ux.push_back(cos_ieee(a));
    walls.ring_uy.push_back(sin_ieee(a));
  }
  return walls;
}

namespace {

// The disks' radii, masses and kinds: the free disks first (small, then large), then the
// wheel's and the ring's wall disks, which are immovable (1/m = 0).
DiskProperties couette_properties(const CouetteParams& p, const WallGeometry& walls,
                                  std::size_t n) {
  const std::size_t n_free = p.n_free();
  DiskProperties props;
  props.radius_m.resize(n);
  props.mass_kg.assign(n, 0.0);
  props.inv_mass.assign(n, 0.0);
  props.inv_inertia.assign(n, 0.0);
  props.kind.assign(n, DiskKind::free);
  for (std::size_t d = 0; d < n_free; ++d) {
    const Species& s = d < p.n_small ? p.small : p.large;
    props.radius_m[d] = 0.5 * s.diameter_m;
    props.mass_kg[d] = s.mass_kg;
    props.inv_mass[d] = 1.0 / s.mass_kg;
    props.inv_inertia[d] = 8.0 / (s.mass_kg * s.diameter_m * s.diameter_m);  // I = m d²/8
  }
  const double wall_r = 0.5 * p.wall_disk_diameter_m;
  for (const auto* ids : {&walls.wheel_ids, &walls.ring_ids})
    for (const std::uint32_t d : *ids) props.radius_m[d] = wall_r;
  for (const std::uint32_t d : walls.wheel_ids) props.kind[d] = DiskKind::wheel;
  for (const std::uint32_t d : walls.ring_ids) props.kind[d] = DiskKind::ring;
  return props;
}

// Prepare (SPEC.md §1 phase 1): random non-overlapping positions in the expanded ring,
// large disks first, clear of the wall disks; draws from state.rng.
void place_free_disks(const CouetteParams& p, const DiskProperties& props, State& state) {
  const std::size_t n_free = p.n_free();
  const double wall_r = 0.5 * p.wall_disk_diameter_m;
  Placer placer(p.prepare_radius_m + wall_r, std::max(p.small.diameter_m, p.large.diameter_m));
  constexpr int kAttempts = 200000;
  const auto place = [&](std::size_t d) {
    const double r = props.radius_m[d];
    const double rmin = p.wheel_radius_m + wall_r + r, rmax = p.prepare_radius_m - wall_r - r;
    for (int attempt = 0; attempt < kAttempts; ++attempt) {
      const double u = uniform01(state.rng), v = uniform01(state.rng);
      const double rad = std::sqrt(rmin * rmin + u * (rmax * rmax - rmin * rmin));
      double sin_a, cos_a;
      sincos_ieee(2.0 * M_PI * v, sin_a, cos_a);
      const double x = rad * cos_a, y = rad * sin_a;
      if (placer.fits(x, y, r)) {
        placer.add(x, y, r);
        state.disks.x[d] = x;
        state.disks.y[d] = y;
        return;
      }
    }
    throw SceneError("could not place disk " + std::to_string(d) + " of " + std::to_string(n_free) +
                     " without overlap in the expanded ring after " + std::to_string(kAttempts) +
                     " tries: more disks than fit; raise walls.prepare_radius or use fewer disks");
  };
  for (std::size_t d = p.n_small; d < n_free; ++d) place(d);
  for (std::size_t d = 0; d < p.n_small; ++d) place(d);
}

}  // namespace

Simulation build_couette(const CouetteParams& p, const Model& model) {
  const CouetteLayout L = couette_layout(p);
  const std::size_t n_free = p.n_free();
  const std::size_t n = n_free + L.n_wheel + L.n_ring;
  WallGeometry walls = couette_walls(p, n_free);
  DiskProperties props = couette_properties(p, walls, n);

  State state;
  state.rng = p.seed;
  state.walls.ring_radius_m = p.prepare_radius_m;
  state.disks.resize(n);
  place_free_disks(p, props, state);
  number_by_sector(props, state.disks, n_free, p.large.diameter_m);

  Simulation sim(model, std::move(props), std::move(walls), std::move(state));
  sim.compute_initial_forces();
  return sim;
}

}  // namespace shearcell
