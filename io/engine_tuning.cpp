#include "engine_tuning.hpp"

#include <cstdlib>

#include "input_error.hpp"

namespace shearcell {

const std::vector<TuningKey>& tuning_keys() {
  static const std::vector<TuningKey> keys = {
      {"SHEARCELL_ONE_PASS_FROM", &EngineTuning::one_pass_from},
      {"SHEARCELL_ONE_PASS_FROM_NARROW", &EngineTuning::one_pass_from_narrow},
      {"SHEARCELL_SWEEP_FROM_PER_THREAD", &EngineTuning::sweep_from_per_thread},
      {"SHEARCELL_SEVERAL_FROM", &EngineTuning::several_from},
      {"SHEARCELL_SPARSE_ONE_IN", &EngineTuning::sparse_one_in},
  };
  return keys;
}

EngineTuning tuning_from_environment() {
  EngineTuning t;
  for (const TuningKey& key : tuning_keys()) {
    const char* text = std::getenv(key.variable);
    if (text == nullptr) continue;
    const std::string s(text);
    const bool digits =
        !s.empty() && s.size() <= 12 && s.find_first_not_of("0123456789") == std::string::npos;
    if (!digits || std::stoull(s) == 0)
      throw InputError(std::string("environment: ") + key.variable + " = '" + s +
                       "' is not a positive integer (a count of disks; bench --tune prints it)");
    t.*key.field = static_cast<std::size_t>(std::stoull(s));
  }
  return t;
}

}  // namespace shearcell
