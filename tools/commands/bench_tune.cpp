// `shearcell bench CONFIG --tune`: the engine's size thresholds (core/engine/step_plan.hpp)
// measured on this machine. For each size, a hexagonal packing of the config's small disks
// (touching by 0.1 % of d, moving at random by 1 mm/s: every disk in contact, as in a dense
// cell) is stepped by the two schedules a threshold chooses between, in turn, 1 thread; a
// threshold is the smallest size from which the second was faster at that size and every
// larger one measured. It prints the values as environment variables (io/engine_tuning.hpp).
// They change no bit (ctest schedules).

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench.hpp"
#include "engine_tuning.hpp"
#include "particles_scene.hpp"
#include "rng.hpp"

namespace shearcell {
namespace {

// n disks of `s` in rows of a hexagonal packing, touching by 0.1 % of d.
std::vector<DiskRecord> packing(std::size_t n, const Species& s) {
  const double a = 0.999 * s.diameter_m, h = a * std::sqrt(3.0) / 2;
  const auto cols = static_cast<std::size_t>(std::ceil(std::sqrt(static_cast<double>(n))));
  std::vector<DiskRecord> disks;
  std::uint64_t rng = 17;
  for (std::size_t k = 0; k < n; ++k) {
    const double row = static_cast<double>(k / cols), col = static_cast<double>(k % cols);
    disks.push_back({static_cast<long long>(k),
                     (col + 0.5 * static_cast<double>((k / cols) % 2)) * a, row * h,
                     1e-3 * (uniform01(rng) - 0.5), 1e-3 * (uniform01(rng) - 0.5), 0.0,
                     s.diameter_m, s.mass_kg, false});
  }
  return disks;
}

// µs per step of `sim` under `tuning`, the faster of two timings of `steps` steps.
double us_per_step(const Simulation& start, const EngineTuning& tuning, unsigned long long steps) {
  double best = 1e300;
  for (int rep = 0; rep < 2; ++rep) {
    Simulation sim = start;
    sim.set_tuning(tuning);
    sim.advance(2);  // the plan's table laid out
    const auto t0 = std::chrono::steady_clock::now();
    sim.advance(steps);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    best = std::min(best, us / static_cast<double>(steps));
  }
  return best;
}

struct Choice {
  const char* variable;
  const char* what;
  EngineTuning below, above;  // the schedule below the threshold, and from it on
};

std::vector<Choice> choices(Kernels widest) {
  EngineTuning two, one, swept, several;
  two.passes = Passes::two;
  one.passes = Passes::one;
  one.sweeps = Sweeps::never;
  swept = one;
  swept.sweeps = Sweeps::always;
  swept.step_pairs = StepPairs::never;
  several = swept;
  several.step_pairs = StepPairs::always;
  EngineTuning two_narrow = two, one_narrow = one;
  two_narrow.widest = one_narrow.widest = std::min(widest, Kernels::avx2);
  std::vector<Choice> c = {{"SHEARCELL_ONE_PASS_FROM", "two passes -> one pass", two, one}};
  if (widest == Kernels::avx512)
    c.push_back(
        {"SHEARCELL_ONE_PASS_FROM_NARROW", "the same, narrower kernels", two_narrow, one_narrow});
  c.push_back({"SHEARCELL_SWEEP_FROM_PER_THREAD", "one pass -> swept", one, swept});
  c.push_back({"SHEARCELL_SEVERAL_FROM", "swept -> several steps a sweep", swept, several});
  return c;
}

}  // namespace

int run_bench_tune(const BenchOptions& o, const Config& config) {
  std::vector<std::size_t> sizes = o.tune_sizes;
  if (sizes.empty()) sizes = {1000, 2000, 5000, 10000, 30000, 60000, 100000, 200000, 300000};
  std::sort(sizes.begin(), sizes.end());
  omp_set_num_threads(1);
  const std::vector<Choice> list = choices(widest_kernels());
  std::vector<std::vector<double>> ratio(list.size());  // above/below per size
  std::printf("# bench --tune: %s's model, small disks in a dense packing, 1 thread, us/step\n",
              o.config_path.c_str());
  std::printf("%10s", "disks");
  for (const Choice& c : list) std::printf("  %34s", c.what);
  std::printf("\n");
  for (const std::size_t n : sizes) {
    const Simulation start = build_particles(packing(n, config.couette.small), config.model);
    const unsigned long long steps = std::max<unsigned long long>(20, 2000000 / n);
    std::printf("%10zu", n);
    for (std::size_t k = 0; k < list.size(); ++k) {
      const double below = us_per_step(start, list[k].below, steps);
      const double above = us_per_step(start, list[k].above, steps);
      ratio[k].push_back(above / below);
      std::printf("  %12.1f %12.1f  %6.3f", below, above, above / below);
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("# the thresholds (export them, or put them before the command):\n");
  const EngineTuning defaults;
  for (std::size_t k = 0; k < list.size(); ++k) {
    std::size_t from = 0;  // the first size from which every ratio is below 1
    for (std::size_t s = sizes.size(); s-- > 0 && ratio[k][s] < 1.0;) from = sizes[s];
    for (const TuningKey& key : tuning_keys())
      if (std::string(key.variable) == list[k].variable) {
        if (from == 0)
          std::printf("%s=%zu  # never faster up to %zu disks: the default kept\n", key.variable,
                      std::max(defaults.*key.field, sizes.back() + 1), sizes.back());
        else
          std::printf("%s=%zu%s\n", key.variable, from,
                      from == sizes.front() ? "  # faster at every size measured" : "");
      }
  }
  return 0;
}

}  // namespace shearcell
