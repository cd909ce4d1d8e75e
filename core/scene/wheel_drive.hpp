#pragma once
// How the wheel is driven in a phase (README "Mechanics", SPEC.md §1):
//   rate            the wheel turns at the phase's Ω whatever the grains do (the default);
//   torque_limited  a motor of at most `max_torque_Nm` holds the wheel, a rigid body of
//                   moment of inertia `inertia_kg_m2`, at Ω: while the grains resist with
//                   less than the limit it turns at Ω exactly; beyond it the wheel is
//                   accelerated by the limit and the grains' torque alone, and slows,
//                   stalls, or sticks and slips.
// The wheel's angle and rate are the state's (WallState): checkpointed, hashed, replayed.

#include <cstdint>
#include <vector>

#include "contacts.hpp"
#include "simulation.hpp"
#include "wall_reactions.hpp"

namespace shearcell {

enum class DriveKind : std::uint8_t { rate, torque_limited };

struct WheelDrive {
  DriveKind kind = DriveKind::rate;
  double max_torque_Nm = 0.0;
  double inertia_kg_m2 = 0.0;
};

// The wall reactions of a simulation's current state (wall_reactions.hpp), its contacts
// found among the neighbour list's pairs: the same bits on any thread count and kernel
// set. A probe keeps the list's pairs between rebuilds.
class WallProbe {
 public:
  WallReactions measure(const Simulation& sim);
  // The torque the grains exert on the wheel now: −measure(sim).wheel_torque_Nm to the bit
  // (the same contacts in the same order), from the wheel's pairs alone, read from the
  // simulation's slots: what a torque-limited wheel asks every step.
  double grains_on_wheel(const Simulation& sim);

 private:
  void refresh(const Simulation& sim);
  std::uint64_t rebuilds_ = ~std::uint64_t{0};
  std::size_t pair_count_ = 0;
  std::vector<DiskPair> all_, wheel_;  // wheel_: ascending (i, j)
};

// The motor's step: the wheel's rate after a step that ended with the grains exerting
// `grains_on_wheel_Nm` on the wheel, at rate `omega` and target `target`:
//   motor = clamp(I (target − ω)/dt − grains_on_wheel, −max, max)
//   ω' = ω + dt (grains_on_wheel + motor) / I
// (semi-implicit Euler). While the limit is not reached ω' = target; at ω = target, to the
// bit (the grains' torque and the motor's cancel exactly).
double driven_omega(const WheelDrive& drive, double omega, double target,
                    double grains_on_wheel_Nm, double dt_s);

// The motor's step after a step: the wheel's rate from the grains' torque on it now
// (driven_omega), set when it changed; whether it changed.
bool motor_step(Simulation& sim, const WheelDrive& drive, double target, WallProbe& probe);

// Advance `steps` steps in a phase whose wheel turns at `target` under `drive`: one
// advance for either; a torque-limited wheel's rate is set after each step from the
// grains' torque on it (Simulation::advance's after_each).
void advance_driven(Simulation& sim, const WheelDrive& drive, double target,
                    std::uint64_t steps, WallProbe& probe);

}  // namespace shearcell
