#pragma once
// Scenes the engine's tests share: random disks, the small cell after its compression, and
// a loop over the kernel sets this processor runs.
#include <cstdint>
#include <string>
#include <vector>

#include "config.hpp"
#include "force_kernel.hpp"
#include "particles_scene.hpp"
#include "rng.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"
#include "test_support.hpp"

namespace shearcell::test {

// n disks at random in a 10 cm square, moving at up to 0.7 m/s and spinning, every third
// large, every 17th fixed, from generator state `rng`.
inline std::vector<DiskRecord> random_disks(long long n, std::uint64_t rng) {
  std::vector<DiskRecord> disks;
  for (long long id = 0; id < n; ++id) {
    const double x = 0.1 * uniform01(rng), y = 0.1 * uniform01(rng);
    disks.push_back({id, x, y, uniform01(rng) - 0.5, uniform01(rng) - 0.5, 10 * (uniform01(rng) - 0.5),
                     id % 3 == 0 ? 8.99e-3 : 7.42e-3, id % 3 == 0 ? 0.49e-3 : 0.275e-3, id % 17 == 0});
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

// f(set) for every kernel set this processor runs, widest first; then the widest again.
template <typename F>
void each_kernel_set(F f) {
  limit_kernels(Kernels::avx512);
  const Kernels widest = kernels();
  for (const Kernels set : {Kernels::avx512, Kernels::avx2, Kernels::scalar}) {
    if (set > widest) continue;
    limit_kernels(set);
    f(set);
  }
  limit_kernels(Kernels::avx512);
}

}  // namespace shearcell::test
