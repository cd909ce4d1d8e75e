#include "state_hash.hpp"

#include <xxhash.h>

#include <cstdio>

namespace shearcell {
namespace {

struct Hasher {
  XXH64_state_t* s = XXH64_createState();
  Hasher() { XXH64_reset(s, 0x5348454152ULL); }
  ~Hasher() { XXH64_freeState(s); }
  Hasher(const Hasher&) = delete;
  Hasher& operator=(const Hasher&) = delete;
  template <class T>
  void add(const T& v) {
    XXH64_update(s, &v, sizeof v);
  }
  template <class T, class A>
  void add_array(const std::vector<T, A>& v) {
    add(static_cast<std::uint64_t>(v.size()));
    XXH64_update(s, v.data(), v.size() * sizeof(T));
  }
};

}  // namespace

std::uint64_t state_hash(const State& st, const DiskProperties& props) {
  Hasher h;
  h.add(st.step);
  h.add(st.time_s);
  h.add(st.phase);
  h.add(st.rng);
  const WallState& w = st.walls;
  h.add(w.wheel_angle_rad);
  h.add(w.wheel_omega_rad_s);
  h.add(w.ring_radius_m);
  h.add(w.ring_velocity_m_s);
  h.add(w.ramp_from_m);
  h.add(w.ramp_to_m);
  h.add(w.ramp_start_step);
  h.add(w.ramp_steps);
  const DiskState& d = st.disks;
  for (const auto* v : {&d.x, &d.y, &d.vx, &d.vy, &d.angle, &d.spin, &d.fx, &d.fy, &d.torque})
    h.add_array(*v);
  if (!d.gear.empty()) h.add_array(d.gear);  // only gear5 states carry it
  h.add_array(props.radius_m);
  h.add_array(props.mass_kg);
  h.add_array(props.kind);
  return XXH64_digest(h.s);
}

std::string hash_hex(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

}  // namespace shearcell
