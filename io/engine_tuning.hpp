#pragma once
// The engine's size thresholds (core/engine/step_plan.hpp) from the environment, as
// `shearcell bench --tune` measures them on the machine at hand and prints them:
//   SHEARCELL_ONE_PASS_FROM  SHEARCELL_ONE_PASS_FROM_NARROW  SHEARCELL_SWEEP_FROM_PER_THREAD
//   SHEARCELL_SEVERAL_FROM   SHEARCELL_SPARSE_ONE_IN
// Each a count (a positive integer); unset: the default. They choose the schedule of the
// step, never a bit of its result (ctest schedules).

#include <string>
#include <vector>

#include "step_plan.hpp"

namespace shearcell {

struct TuningKey {
  const char* variable;
  std::size_t EngineTuning::*field;
};
const std::vector<TuningKey>& tuning_keys();

// The default tuning with the environment's thresholds; InputError naming the variable
// when one is not a positive integer.
EngineTuning tuning_from_environment();

}  // namespace shearcell
