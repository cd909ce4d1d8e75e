#pragma once
// `shearcell bench`: µs per step and wall time per rotation of a scene, for a list of
// thread counts, measured from one warmed-up state (SPEC.md §6).
#include <string>
#include <vector>

#include "config.hpp"
#include "scene_setup.hpp"

namespace shearcell {

struct BenchOptions {
  std::string config_path;
  std::vector<std::string> sets;
  std::vector<int> threads = {1, 2};
  double warmup_s = 2.5;  // simulated time before timing (through compression)
  unsigned long long steps = 20000;
  bool json = false;
  bool output = false;   // also time checkpoint and frame writes
  int stages = 0;        // also time each stage alone, the fastest of this many runs
  std::string csv_path;  // append rows here when set
  // Kernel sets to time (scalar, avx2, avx512); empty: the widest this processor runs.
  std::vector<std::string> kernels;
  // Steps to time (one, two: the one pass or the two over the disks); empty: by the
  // cell's size, as a run takes it.
  std::vector<std::string> passes;
  // --tune: measure the engine's size thresholds instead (bench_tune.cpp), at these sizes.
  bool tune = false;
  std::vector<std::size_t> tune_sizes;
};

int run_bench(const BenchOptions& options);
int run_bench_tune(const BenchOptions& options, const Config& config);

// The state bench times: the scene of a config built, or a run directory's newest
// checkpoint restored under its config.toml; either way with `until` moved to until_s and
// `sets` applied, the config into `config`. Throws InputError (tools/bench/per_particle too).
Scenario bench_scenario(const std::string& path, std::vector<std::string> sets, double until_s,
                        Config& config);

}  // namespace shearcell
