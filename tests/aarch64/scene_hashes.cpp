// The state hash of one scene stepped to its `until`, with no run directory: the engine,
// the config reader and the scene builder alone, so that it builds wherever the engine
// does (tests/aarch64/check_aarch64.sh cross-compiles it for ARM64 and runs it under
// qemu-user; the same hashes as `shearcell run` gives, tests/data/reference_hashes.txt).
//
//   scene_hashes CONFIG [--set key=value ...] [--threads N] [--final-csv FILE]
// prints "state_hash = <16 hex digits>"; --final-csv writes the final state as
// final_state.csv (the particles scene's input).

#include <omp.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "config.hpp"
#include "input_error.hpp"
#include "particles_csv.hpp"
#include "phase_plan.hpp"
#include "scene_setup.hpp"
#include "state_hash.hpp"

using namespace shearcell;

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(
        stderr,
        "usage: scene_hashes CONFIG [--set key=value ...] [--threads N] [--final-csv FILE]\n");
    return 2;
  }
  std::vector<std::string> sets;
  std::string final_csv;
  int threads = 1;
  for (int a = 2; a < argc; ++a) {
    const bool has_value = a + 1 < argc;
    if (std::strcmp(argv[a], "--set") == 0 && has_value)
      sets.emplace_back(argv[++a]);
    else if (std::strcmp(argv[a], "--threads") == 0 && has_value)
      threads = std::stoi(argv[++a]);
    else if (std::strcmp(argv[a], "--final-csv") == 0 && has_value)
      final_csv = argv[++a];
    else {
      std::fprintf(stderr, "scene_hashes: unknown argument %s\n", argv[a]);
      return 2;
    }
  }
  try {
    omp_set_num_threads(threads);
    const Config config = load_config(argv[1], sets);
    Scenario sc = build_scenario(config);
    run_plan(sc.sim, sc.plan, steps_for(config.until_s(), config.model.dt_s));
    if (!final_csv.empty()) std::ofstream(final_csv) << particles_csv(sc.sim);
    std::printf("steps = %llu\nstate_hash = %s\n",
                static_cast<unsigned long long>(sc.sim.state().step),
                hash_hex(state_hash(sc.sim.state(), sc.sim.properties())).c_str());
  } catch (const InputError& e) {
    std::fprintf(stderr, "scene_hashes: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "scene_hashes: %s\n", e.what());
    return 1;
  }
  return 0;
}
