#pragma once
// `shearcell stress`: raise dt, k_n, Omega (to 1/s) and the packing fraction (to the
// blocked 0.828) until a run breaks, and report where and how (watchdog cause, largest
// overlap, kinetic energy, escaped disks) against velocity Verlet's limit omega_0 dt < 2.
namespace shearcell {

struct StressOptions {
  double shear_s = 0.5;  // simulated shear after compression, per run
  bool quick = false;    // two time steps only: t_c/50 (stable) and t_c/1.4 (past the limit)
};

int run_stress(const StressOptions& options);

}  // namespace shearcell
