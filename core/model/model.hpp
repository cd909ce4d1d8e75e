#pragma once
// The physical model a scene runs with: contact laws and time stepping (SPEC.md §1).
// Pure configuration: nothing here changes while a run steps.

#include "fp_contract.hpp"  // refuses a fast-math build of anything that includes the model

namespace shearcell {

// Linear spring-dashpot normal force and viscous tangential force with a Coulomb cap
// (SPEC.md §1, paper Table I).
struct ContactLaw {
  double k_n_N_m = 352.1;
  double gamma_n_kg_s = 0.19;
  double gamma_t_kg_s = 0.15;
  double mu = 0.44;
  // The linear law f_n = k δ + γ δ' turns attractive at the end of a damped contact.
  // Default false: the law as written, whose t_c and e are the analytic ones.
  bool clamp_attraction = false;
};

// Sliding friction with the base plate, |f| = μ_b m g opposing the velocity; below
// v_reg it falls linearly to zero so that the force is continuous at v = 0.
struct BottomFriction {
  double mu_b = 2e-5;
  double g_m_s2 = 9.81;
  double v_reg_m_s = 1e-5;
  bool enabled() const { return mu_b > 0.0; }
};

// Velocity Verlet, in two variants of what the velocity-dependent forces (dashpots,
// tangential and bottom friction) see:
//   verlet       the predicted end-of-step velocity v(t) + dt a(t): second order in dt
//                for the damped collision (the default);
//   verlet_half  the half-step velocity v(t + dt/2), as LAMMPS's gran/hooke does: first
//                order (the damping lags half a step).
// and gear5, the 6-value Gear predictor-corrector for second-order equations (Allen &
// Tildesley; corrector 3/16, 251/360, 1, 11/18, 1/6, 1/60), which the paper's group used;
// it carries the scaled 2nd..5th derivatives of x, y and the angle in the state.
enum class Integrator { verlet, verlet_half, gear5 };

struct Model {
  ContactLaw contact;
  BottomFriction bottom;
  Integrator integrator = Integrator::verlet;
  double dt_s = 0.0;
  double skin_m = 0.0;       // Verlet-list skin of the free disks
  double wall_skin_m = 0.0;  // ... of the others (wall and fixed disks); 0: skin_m
};

}  // namespace shearcell
