#pragma once
// `shearcell bench`: µs per step and wall time per rotation of a scene, for a list of
// thread counts, measured from one warmed-up state (SPEC.md §6).
#include <string>
#include <vector>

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
};

int run_bench(const BenchOptions& options);

}  // namespace shearcell
