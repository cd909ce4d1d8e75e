#pragma once
// Measures one binary collision as the engine integrates it: contact duration and normal
// restitution, with contact onset and end located between steps by linear interpolation
// of the overlap. Shared by the tests and the accuracy benchmark.

#include "model.hpp"

namespace shearcell {

struct CollisionSetup {
  double diameter_a_m = 7.42e-3, mass_a_kg = 0.275e-3;
  double diameter_b_m = 7.42e-3, mass_b_kg = 0.275e-3;
  bool b_fixed = false;
  double approach_speed_m_s = 0.1;  // relative normal speed before contact
  double impact_parameter_m = 0.0;  // 0: head-on; offset of b's path from a's centre
  double spin_a_rad_s = 0.0;
};

struct CollisionResult {
  double contact_duration_s = 0.0;
  double restitution = 0.0;             // -v_n,after / v_n,before
  double normal_impulse_N_s = 0.0;      // on a, along the line of centres at first touch
  double tangential_impulse_N_s = 0.0;  // on a, perpendicular to it
  double spin_a_after_rad_s = 0.0, spin_b_after_rad_s = 0.0;
  double vt_a_after_m_s = 0.0;  // a's velocity along the initial tangent, after
  double angular_momentum_before = 0.0, angular_momentum_after = 0.0;  // about the origin
  bool completed = false;
};

CollisionResult probe_collision(const CollisionSetup& setup, const Model& model);

}  // namespace shearcell
