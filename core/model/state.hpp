#pragma once
// The simulation state: everything the next step reads, and nothing else (STYLE.md §1).
// Per-disk arrays are indexed by disk id (structure of arrays).

#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace shearcell {

// An allocator whose arrays start on a cache line: the step's four-disk loads and stores
// of a per-disk array (at slots 4k) then never straddle two lines.
template <typename T>
struct LineAligned {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  LineAligned() = default;
  template <typename U>
  LineAligned(const LineAligned<U>&) {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, kAlign); }
  template <typename U>
  bool operator==(const LineAligned<U>&) const {
    return true;
  }
};

// A per-disk array of doubles (line-aligned).
using DiskDoubles = std::vector<double, LineAligned<double>>;

enum class DiskKind : std::uint8_t {
  free = 0,   // integrated
  fixed = 1,  // immovable (particles scene)
  wheel = 2,  // glued to the rotating inner wheel
  ring = 3,   // glued to the outer ring
};

inline bool is_mobile(DiskKind k) {
  return k == DiskKind::free;
}

// Per-disk constants, fixed when the scene is built.
struct DiskProperties {
  DiskDoubles radius_m;
  DiskDoubles mass_kg;      // 0 for wall and fixed disks (infinite mass)
  DiskDoubles inv_mass;     // 0 for wall and fixed disks
  DiskDoubles inv_inertia;  // 1 / (m d^2 / 8), 0 for wall and fixed disks
  std::vector<DiskKind> kind;
  std::size_t size() const { return radius_m.size(); }
};

// Per-disk dynamic state. Forces and torques are state: velocity Verlet's first half kick
// of the next step reads them. `gear` (gear5 only, else empty): per disk 12 values, the
// scaled derivatives dt^k/k! d^k q/dt^k for k = 2..5 of q = x, y, angle, in that order.
struct DiskState {
  DiskDoubles x, y, vx, vy, angle, spin, fx, fy, torque;
  std::vector<double> gear;
  static constexpr std::size_t kGearValues = 12;
  void resize(std::size_t n) {
    for (auto* v : {&x, &y, &vx, &vy, &angle, &spin, &fx, &fy, &torque}) v->assign(n, 0.0);
  }
  std::size_t size() const { return x.size(); }
};

// Prescribed wall motion: the wheel's angle and rate, and the ring's radius with an
// optional linear ramp (used by compression).
struct WallState {
  double wheel_angle_rad = 0.0;
  double wheel_omega_rad_s = 0.0;
  double ring_radius_m = 0.0;
  double ring_velocity_m_s = 0.0;
  double ramp_from_m = 0.0;
  double ramp_to_m = 0.0;
  std::uint64_t ramp_start_step = 0;
  std::uint64_t ramp_steps = 0;  // 0: no ramp in progress
};

struct State {
  std::uint64_t step = 0;
  double time_s = 0.0;
  std::uint32_t phase = 0;  // index into the scene's phase plan
  std::uint64_t rng = 0;    // generator state (SplitMix64)
  WallState walls;
  DiskState disks;
};

}  // namespace shearcell
