#pragma once
// Analytic contact duration and restitution of the linear spring-dashpot law
// (SPEC.md §1): t_c = π / sqrt(k/m_r − (γ/2m_r)²), e = exp(−γ t_c / 2m_r).

#include <cmath>
#include <limits>

#include "model.hpp"

namespace shearcell {

struct PairTiming {
  double reduced_mass_kg;
  double contact_duration_s;  // +inf when overdamped
  double restitution;         // 0 when overdamped
  double undamped_omega_rad_s;
  // Velocity Verlet is stable for ω0 dt < 2 (undamped harmonic oscillator).
  double dt_limit_s() const { return 2.0 / undamped_omega_rad_s; }
};

// m_b = +inf for a disk against an immovable one.
inline PairTiming pair_timing(const ContactLaw& law, double m_a, double m_b) {
  const double m_r = std::isinf(m_b) ? m_a : m_a * m_b / (m_a + m_b);
  const double w0sq = law.k_n_N_m / m_r;
  const double decay = law.gamma_n_kg_s / (2.0 * m_r);
  const double wsq = w0sq - decay * decay;
  PairTiming t{m_r, std::numeric_limits<double>::infinity(), 0.0, std::sqrt(w0sq)};
  if (wsq > 0.0) {
    t.contact_duration_s = M_PI / std::sqrt(wsq);
    t.restitution = std::exp(-decay * t.contact_duration_s);
  }
  return t;
}

}  // namespace shearcell
