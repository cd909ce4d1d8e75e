#pragma once
// How far a free disk can drift in the steps about to run, before their forces are
// computed: what lets one sweep take several steps (simulation_paired.cpp). A later step's
// pair pass starts while the earlier ones are still moving disks, so the test of the list
// that would run between them (has some disk moved half the skin?) must be answered before
// the sweep: by the distance the disks have travelled since the build plus a bound on the
// drifts of the steps before the last.
//
// The bound, from what the last steps measured (pure arithmetic, no state):
// - the drift of step k is dt |v(k+1/2)|, and v(k+1/2) = v(k-1/2) + dt F(k)/m;
// - |F(k)| <= partners (1 + mu) (k_n delta + gamma_n |v*_i - v*_j|) + mu_b m g over the
//   disk's touching pairs (linear law, |f_t| <= mu |f_n|), at most `partners` of them (the
//   list's most partners of a free disk: every touching pair is listed);
// - the deepest overlap of step k is at most step k-1's (measured by its pair pass) plus
//   what two disks drifted toward each other between them;
// - |v*| <= |v(k-1/2)| + dt/2 |F(k-1)|/m (the predicted velocity the forces see).
// The bits of the state never depend on it: the list it keeps valid gives the same sums
// whenever it is rebuilt (every touching pair listed; a pair apart adds +0.0).

#include <algorithm>
#include <cstddef>
#include <limits>

#include "model.hpp"

namespace shearcell {

struct ForceLimits {
  double dt = 0.0;
  double k_n = 0.0, gamma_n = 0.0, mu = 0.0;
  double bottom = 0.0;       // mu_b g, or 0 without bottom friction
  double inv_mass = 0.0;     // of the lightest free disk
  double wall_speed = 0.0;   // the fastest wall disk's speed
  std::size_t partners = 0;  // the most listed partners of a free disk
  bool predict = true;       // the forces see v* = v(t+dt/2) + dt/2 F/m
};

// The limits the model sets (the law, bottom friction, the integrator); the disks' and the
// walls' are the caller's to fill in.
inline ForceLimits law_limits(const Model& m) {
  ForceLimits l;
  l.dt = m.dt_s;
  l.k_n = m.contact.k_n_N_m;
  l.gamma_n = m.contact.gamma_n_kg_s;
  l.mu = m.contact.mu;
  l.bottom = m.bottom.enabled() ? m.bottom.mu_b * m.bottom.g_m_s2 : 0.0;
  l.predict = m.integrator == Integrator::verlet;
  return l;
}

class StepBound {
 public:
  static constexpr double kUnknown = std::numeric_limits<double>::infinity();

  ForceLimits& limits() { return limits_; }
  // Nothing known: the next bound is infinite until a step has been measured.
  void forget() {
    push_ = kUnknown;
    deepest_ = kUnknown;
  }
  // The largest |F|/m of the forces the next first kick adds (exact, from the state).
  void start(double push) {
    push_ = push;
    deepest_ = kUnknown;
  }
  // Before a step's pair pass: the fastest |v(t-dt/2)| of the drift that brought the disks
  // here (sqrt of the last one pass's result).
  void begin_step(double fastest) {
    fastest_ = fastest;
    vstar_ = fastest + (limits_.predict ? 0.5 * limits_.dt * push_ : 0.0);
  }
  // A bound on the sum of the next `count` steps' drifts, dt |v(t+dt/2)| each, for every
  // free disk: this step's and the count - 1 after it, each step's forces bounded from the
  // bounds of the one before.
  double drifts(int count) const {
    const ForceLimits& l = limits_;
    double fastest = fastest_, vstar = vstar_, deepest = deepest_, total = 0.0;
    for (int i = 0; i < count; ++i) {
      deepest += l.dt * (fastest + std::max(fastest, l.wall_speed));
      const double a = acceleration(deepest, vstar);
      fastest += l.dt * a;  // |v(t+dt/2)| of this step's drift
      total += l.dt * fastest;
      vstar = fastest + (l.predict ? 0.5 * l.dt * a : 0.0);
    }
    return total;
  }
  // After the pair pass: the deepest overlap it measured (0 when none touch).
  void end_step(double deepest) {
    deepest_ = deepest;
    push_ = acceleration(deepest, vstar_);
  }

 private:
  // The largest |F|/m over the free disks for overlaps up to `deepest` and velocities v*
  // up to `vstar`, with a relative margin for the rounding of these few operations.
  double acceleration(double deepest, double vstar) const {
    const ForceLimits& l = limits_;
    const double closing = vstar + std::max(vstar, l.wall_speed);
    const double pair = l.k_n * std::max(deepest, 0.0) + l.gamma_n * closing;
    const double a = static_cast<double>(l.partners) * (1.0 + l.mu) * pair * l.inv_mass + l.bottom;
    return a * (1.0 + 1e-9);
  }

  ForceLimits limits_;
  double push_ = kUnknown, deepest_ = kUnknown, fastest_ = 0.0, vstar_ = kUnknown;
};

}  // namespace shearcell
