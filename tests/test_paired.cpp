// Several steps in one sweep (core/engine/simulation_paired.cpp): the bits of one step per sweep,
// and the drift bound that lets the later steps go without testing the list
// (core/engine/step_bound.hpp) held against the exact motion of a collision.
#include <omp.h>

#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "config.hpp"
#include "engine_fixtures.hpp"
#include "particles_scene.hpp"
#include "rng.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"
#include "state_hash.hpp"
#include "step_bound.hpp"
#include "test_support.hpp"

using namespace shearcell;

namespace {

// The state hash after `advance` on `threads` threads, with one sweep per step or up to two,
// in chunks of 64 pairs; and how many steps were paired.
struct Ended {
  std::uint64_t hash, paired, rebuilds;
};
template <typename Advance>
Ended swept_run(Simulation start, int threads, bool pairs, Advance advance) {
  test::ThreadsScope scope(threads);
  EngineTuning tuning = test::forcing(&EngineTuning::passes, Passes::one);
  tuning.sweeps = Sweeps::always;
  tuning.sweep_chunk = 64;
  tuning.step_pairs = pairs ? StepPairs::always : StepPairs::never;
  start.set_tuning(tuning);
  const std::uint64_t built = start.neighbours().rebuilds();
  advance(start);
  return {state_hash(start.state(), start.properties()), start.paired_steps(),
          start.neighbours().rebuilds() - built};
}

}  // namespace

TEST_CASE(
    "steps taken several in one sweep give one step per sweep's bits, through collisions and "
    "rebuilds",
    "[forces]") {
  // The small cell sheared fast (the wheel at 2 rev/s: its disks move 0.1 m/s, the list is
  // rebuilt every 40-50 steps) after its compression, in advances of 1,250 steps; and 150
  // random disks flying apart at up to 0.7 m/s and colliding, some fixed.
  const test::CompressedCell cell = test::compressed_small_cell({"shear.omega=2"});
  const std::uint64_t compressed = cell.compressed_step;
  Model model;
  model.dt_s = 4e-5;
  model.skin_m = 1e-3;
  const Simulation cluster = build_particles(test::random_disks(150, 11), model);
  const auto cell_steps = [&](Simulation& sim) {
    for (int k = 1; k <= 4; ++k)
      run_plan(sim, cell.sc.plan, compressed + 1250 * static_cast<std::uint64_t>(k));
  };
  // The same in advances of 7 steps: a sweep often takes an advance's last step, whose one
  // pass ends with the kick (the next step's first kick and drift come with the next
  // advance).
  const auto short_steps = [&](Simulation& sim) {
    for (std::uint64_t k = 1; k <= 500; ++k) run_plan(sim, cell.sc.plan, compressed + 7 * k);
  };
  const auto cluster_steps = [](Simulation& sim) { sim.advance(3000); };
  test::each_kernel_set([&](Kernels set) {
    INFO(kernels_name(set) << " kernels");
    const Ended one = swept_run(cell.sc.sim, 1, false, cell_steps);
    const Ended two = swept_run(cell.sc.sim, 1, true, cell_steps);
    const Ended three_threads = swept_run(cell.sc.sim, 3, true, cell_steps);
    CHECK(one.rebuilds > 100);
    CHECK(two.rebuilds == one.rebuilds);  // the bound is tight enough to rebuild no earlier
    CHECK(one.paired == 0);
    CHECK(two.paired > 4000);
    CHECK(two.hash == one.hash);
    CHECK(three_threads.paired == 0);  // one thread's sweep alone pairs its steps
    CHECK(three_threads.hash == one.hash);
    // Stopped half-way and restored from its state, as a resume builds it, then on: the
    // same hash as the run that did not stop.
    const Ended resumed = swept_run(cell.sc.sim, 1, true, [&](Simulation& sim) {
      run_plan(sim, cell.sc.plan, compressed + 2500);
      Simulation again(sim.model(), sim.properties(), sim.wall_geometry(), sim.state());
      again.set_tuning(sim.tuning());
      run_plan(again, cell.sc.plan, compressed + 5000);
      sim = again;
    });
    CHECK(resumed.hash == one.hash);
    CHECK(resumed.paired > 2000);  // (counted since the restore)
    const Ended short_one = swept_run(cell.sc.sim, 1, false, short_steps);
    const Ended short_several = swept_run(cell.sc.sim, 1, true, short_steps);
    CHECK(short_several.paired > 2000);
    CHECK(short_several.hash == short_one.hash);
    const Ended apart = swept_run(cluster, 1, false, cluster_steps);
    const Ended paired = swept_run(cluster, 1, true, cluster_steps);
    CHECK(apart.rebuilds > 50);
    CHECK(paired.paired > 1500);
    CHECK(paired.hash == apart.hash);
  });
}

TEST_CASE("the drift bound holds at every step of a collision that speeds a light disk up",
          "[forces]") {
  // A heavy disk (4.9 g, ten times a large one) at speed v hits a small one (0.275 g) at
  // rest, off centre, both spinning: the small one leaves faster than the heavy one came
  // ((1 + e) M/(M + m) v), so the fastest speed grows during the contact and the bound must
  // see it coming. At each step, before its pair pass: the bound on the drifts to the next
  // positions against the drifts that happened over the next one to four steps, stepped as
  // the step does (begin_step, drifts, end_step).
  constexpr double kHeavy = 4.9e-3;
  for (const bool bottom : {false, true}) {
    for (const double v : {0.05, 0.5, 3.0}) {
      Model model;
      model.dt_s = 4e-5;
      model.skin_m = 1e-3;
      model.bottom.mu_b = bottom ? 0.1 : 0.0;  // far more than the paper's: its term counts
      const std::vector<DiskRecord> disks = {
          {0, 0.0, 0.0, v, 0.0, 20.0, 8.99e-3, kHeavy, false},
          {1, 0.0086, 0.0015, 0.0, 0.0, -10.0, 7.42e-3, 0.275e-3, false}};
      Simulation sim = build_particles(disks, model);
      omp_set_num_threads(1);
      StepBound bound;
      ForceLimits& l = bound.limits();
      l = law_limits(model);
      l.inv_mass = 1.0 / 0.275e-3;
      l.partners = 1;
      const auto state_of = [&] { return sim.state().disks; };
      const auto half_speed =
          [&](const DiskState& s) {  // the next first kick's |v(t+dt/2)|, largest
            double fastest = 0.0;
            for (std::size_t d = 0; d < 2; ++d) {
              const double w = 1.0 / (d == 0 ? kHeavy : 0.275e-3);
              const double vx = s.vx[d] + 0.5 * l.dt * s.fx[d] * w,
                           vy = s.vy[d] + 0.5 * l.dt * s.fy[d] * w;
              fastest = std::max(fastest, std::hypot(vx, vy));
            }
            return fastest;
          };
      DiskState s0 = state_of();
      double push = 0.0;
      for (std::size_t d = 0; d < 2; ++d)
        push = std::max(push, std::hypot(s0.fx[d], s0.fy[d]) / (d == 0 ? kHeavy : 0.275e-3));
      bound.start(push);
      sim.advance(1);
      DiskState s1 = state_of();
      double grew = 0.0, tightest = 1e300;
      int touching = 0;
      constexpr int kSteps = 4000, kAhead = 4;
      std::vector<std::array<double, kAhead + 1>> limits(
          kSteps);                                        // before step k: the next c drifts
      std::vector<std::array<double, 2>> drifts(kSteps);  // step k's, per disk
      for (int k = 0; k < kSteps; ++k) {
        bound.begin_step(half_speed(s0));
        for (int c = 1; c <= kAhead; ++c) limits[k][c] = bound.drifts(c);  // from s1 on
        sim.advance(1);
        const DiskState s2 = state_of();
        for (std::size_t d = 0; d < 2; ++d)
          drifts[k][d] = std::hypot(s2.x[d] - s1.x[d], s2.y[d] - s1.y[d]);
        const double gap = std::hypot(s1.x[0] - s1.x[1], s1.y[0] - s1.y[1]);
        const double overlap = 0.5 * (8.99e-3 + 7.42e-3) - gap;
        touching += overlap > 0 ? 1 : 0;
        bound.end_step(std::max(overlap, 0.0));
        grew = std::max(grew, half_speed(s2) / v);
        s0 = s1;
        s1 = s2;
      }
      // Each disk's drifts over the next c steps, summed, within what the bound said.
      int beyond = 0, first_beyond = -1;
      for (int k = 0; k + kAhead <= kSteps; ++k)
        for (std::size_t d = 0; d < 2; ++d) {
          double sum = 0.0;
          for (int c = 1; c <= kAhead; ++c) {
            sum += drifts[k + c - 1][d];
            if (sum > limits[k][c]) {
              ++beyond;
              if (first_beyond < 0) first_beyond = k;
            }
            if (c == 1) tightest = std::min(tightest, limits[k][1] / std::max(sum, 1e-300));
          }
        }
      INFO("first beyond at step " << first_beyond);
      CHECK(beyond == 0);
      INFO("v = " << v << (bottom ? ", bottom friction" : ""));
      CHECK(touching > 20);  // a whole contact, 50 steps per t_c
      if (!bottom || v >= 0.5)
        CHECK(grew > 1.05);   // the small disk left faster than the large one came
      CHECK(tightest < 1.5);  // and the bound is close to what happened
    }
  }
}
