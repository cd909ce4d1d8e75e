#pragma once
// `shearcell accuracy`: run time against error (SPEC.md §6) for each integrator and time
// step t_c/10 ... t_c/200: binary-collision restitution and contact duration against the
// exact values, energy drift of an undamped gas, and, from one compressed shear-cell state,
// the position error after a short horizon and the velocity-profile difference over a
// window against a reference at t_c/400 (dt/8 of the default t_c/50).
#include <string>

namespace shearcell {

struct AccuracyOptions {
  std::string config_path = "configs/paper/nu0804.toml";
  std::string out_dir = "accuracy";
  double horizon_s = 0.05;
  double window_s = 0.2;
  bool quick = false;  // velocity Verlet at t_c/20 and t_c/50 only, short horizon and window
};

int run_accuracy(const AccuracyOptions& options);

}  // namespace shearcell
