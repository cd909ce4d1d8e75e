#pragma once
// Scenes the engine's tests share: random disks, the small cell after its compression, a
// loop over the kernel sets this processor runs, and the listed pairs as a reordering of
// them must carry them.
#include <omp.h>

#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "config.hpp"
#include "force_kernel.hpp"
#include "neighbour_list.hpp"
#include "particles_scene.hpp"
#include "rng.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"
#include "step_plan.hpp"
#include "test_support.hpp"

namespace shearcell::test {

// n disks at random in a 10 cm square, moving at up to 0.7 m/s and spinning, every third
// large, every 17th fixed, from generator state `rng`.
inline std::vector<DiskRecord> random_disks(long long n, std::uint64_t rng) {
  std::vector<DiskRecord> disks;
  for (long long id = 0; id < n; ++id) {
    const double x = 0.1 * uniform01(rng), y = 0.1 * uniform01(rng);
    disks.push_back({id, x, y, uniform01(rng) - 0.5, uniform01(rng) - 0.5,
                     10 * (uniform01(rng) - 0.5), id % 3 == 0 ? 8.99e-3 : 7.42e-3,
                     id % 3 == 0 ? 0.49e-3 : 0.275e-3, id % 17 == 0});
  }
  return disks;
}

// tests/data/small_cell.toml with `overrides`, run to the end of its compression (the step
// the shear phase starts at: compressed_step).
struct CompressedCell {
  Scenario sc;
  std::uint64_t compressed_step;
};
inline CompressedCell compressed_small_cell(const std::vector<std::string>& overrides) {
  const Config c = load_config(source_path("tests/data/small_cell.toml"), overrides);
  CompressedCell cell{build_scenario(c), 0};
  enter_phase(cell.sc.sim, 0, cell.sc.plan[0]);
  cell.compressed_step = cell.sc.plan[cell.sc.plan.size() - 2].end_step;
  run_plan(cell.sc.sim, cell.sc.plan, cell.compressed_step);
  return cell;
}

// The tuning the engine tests give each Simulation they build (tuned), set for a scope by
// a TuningScope, which puts the one before back however the scope ends (a failed
// REQUIRE too), so that no forced mode outlives its test.
inline EngineTuning& current_tuning() {
  static EngineTuning tuning;
  return tuning;
}
class TuningScope {
 public:
  explicit TuningScope(const EngineTuning& t) : saved_(current_tuning()) { current_tuning() = t; }
  ~TuningScope() { current_tuning() = saved_; }
  TuningScope(const TuningScope&) = delete;
  TuningScope& operator=(const TuningScope&) = delete;

 private:
  EngineTuning saved_;
};
// The current tuning with one change, e.g. forcing(&EngineTuning::passes, Passes::one).
template <typename T>
EngineTuning forcing(T EngineTuning::*field, T value) {
  EngineTuning t = current_tuning();
  t.*field = value;
  return t;
}
inline Simulation tuned(Simulation sim) {
  sim.set_tuning(current_tuning());
  return sim;
}
inline Scenario tuned(Scenario sc) {
  sc.sim.set_tuning(current_tuning());
  return sc;
}

// The threads OpenMP gives a parallel region, for a scope.
class ThreadsScope {
 public:
  explicit ThreadsScope(int threads) : saved_(omp_get_max_threads()) {
    omp_set_num_threads(threads);
  }
  ~ThreadsScope() { omp_set_num_threads(saved_); }
  ThreadsScope(const ThreadsScope&) = delete;
  ThreadsScope& operator=(const ThreadsScope&) = delete;

 private:
  int saved_;
};

// f(set) for every kernel set this processor runs, widest first, each in a TuningScope
// that allows it; a set the processor cannot run is named in the output as not run.
template <typename F>
void each_kernel_set(F f) {
  for (const Kernels set : {Kernels::avx512, Kernels::avx2, Kernels::scalar}) {
    if (set > widest_kernels()) {
      WARN("kernel set " << kernels_name(set) << " not run: this processor does not run it");
      continue;
    }
    TuningScope scope(forcing(&EngineTuning::widest, set));
    f(set);
  }
}

// A live flag per pair, each 0 or 1 at random from generator state `rng`.
inline std::vector<std::uint8_t> random_flags(std::size_t pairs, std::uint64_t rng) {
  std::vector<std::uint8_t> live(pairs);
  for (std::uint8_t& f : live) f = uniform01(rng) < 0.5 ? 1 : 0;
  return live;
}

// Each listed pair as (i, j, its two table places, its flag in `live`), in the list's order:
// what a reordering of the pairs (sort_blocks, partition_pairs) must move together.
using ListedPair =
    std::tuple<std::uint32_t, std::uint32_t, std::uint32_t, std::uint32_t, std::uint8_t>;
inline std::vector<ListedPair> pairs_with_places(const NeighbourList& list,
                                                 const std::vector<std::uint8_t>& live) {
  std::vector<ListedPair> out;
  for (std::size_t p = 0; p < list.pair_count(); ++p)
    out.emplace_back(list.pair_i()[p], list.pair_j()[p], list.sum_at()[2 * p],
                     list.sum_at()[2 * p + 1], live[p]);
  return out;
}

}  // namespace shearcell::test
