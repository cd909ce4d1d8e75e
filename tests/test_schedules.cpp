// The oracle matrix: every schedule of the fast step (core/engine/step_plan.hpp) × every kernel
// set this processor runs × 1 and 3 threads × the model's switches (bottom friction,
// attraction clamp, verlet or verlet_half), each held bit for bit to the serial reference
// step (Simulation::use_reference_forces) over enough steps to cross rebuilds of the list.
// Two scenes: the small Couette cell after its compression, its wheel at 2 rev/s (walls,
// rebuilds every 40-50 steps), and a dense random cluster flying apart (fixed disks among
// free ones, no walls).
#include <omp.h>

#include <catch2/catch.hpp>
#include <string>
#include <vector>

#include "engine_fixtures.hpp"
#include "particles_scene.hpp"
#include "state_hash.hpp"
#include "step_plan.hpp"
#include "test_support.hpp"

using namespace shearcell;

namespace {

struct Switches {
  bool bottom, clamp, predict;
};

std::string describe(const Switches& m) {
  return std::string(m.bottom ? "bottom friction" : "no bottom friction") +
         (m.clamp ? ", attraction clamped" : ", attraction allowed") +
         (m.predict ? ", verlet" : ", verlet_half");
}

Model switched(Model m, const Switches& s) {
  m.bottom.mu_b = s.bottom ? (m.bottom.mu_b > 0.0 ? m.bottom.mu_b : 0.1) : 0.0;
  m.contact.clamp_attraction = s.clamp;
  m.integrator = s.predict ? Integrator::verlet : Integrator::verlet_half;
  return m;
}

// The tuning that forces schedule s (several steps a sweep: in chunks of 64 pairs, so that
// a small cell's sweep has chunks enough to run behind each other).
EngineTuning forcing_schedule(Schedule s) {
  EngineTuning t = test::current_tuning();
  t.passes = s == Schedule::two_passes ? Passes::two : Passes::one;
  t.sweeps = s == Schedule::swept || s == Schedule::several ? Sweeps::always : Sweeps::never;
  t.sweep_chunk = 64;
  t.step_pairs = s == Schedule::several ? StepPairs::always : StepPairs::never;
  return t;
}

// `start` stepped `steps` steps in advances of `advance` by every schedule, kernel set and
// thread count, each against the reference step from the same state.
void hold_to_reference(const Simulation& start, std::uint64_t steps, std::uint64_t advance,
                       const std::string& scene) {
  Simulation ref(start.model(), start.properties(), start.wall_geometry(), start.state());
  ref.use_reference_forces(true);
  ref.advance(steps);
  const std::uint64_t ref_hash = state_hash(ref.state(), ref.properties());
  int runs = 0;
  test::each_kernel_set([&](Kernels set) {
    for (const int threads : {1, 3}) {
      test::ThreadsScope scope(threads);
      for (const Schedule s :
           {Schedule::two_passes, Schedule::one_pass, Schedule::swept, Schedule::several}) {
        Simulation fast(start.model(), start.properties(), start.wall_geometry(), start.state());
        fast.set_tuning(forcing_schedule(s));
        const StepPlan plan = fast.plan(static_cast<std::size_t>(threads));
        const std::uint64_t built = fast.neighbours().rebuilds();
        for (std::uint64_t k = 0; k < steps; k += advance)
          fast.advance(std::min(advance, steps - k));
        INFO(scene << ": "
                   << describe({start.model().bottom.enabled(),
                                start.model().contact.clamp_attraction,
                                start.model().integrator == Integrator::verlet})
                   << "; " << kernels_name(set) << " kernels, " << threads << " threads, "
                   << schedule_name(s) << " (planned: " << schedule_name(plan.schedule) << ")");
        CHECK(plan.kernels == set);
        // Several steps a sweep are for one thread; on three the plan sweeps one at a time.
        CHECK(plan.schedule == (s == Schedule::several && threads > 1 ? Schedule::swept : s));
        CHECK(fast.swept() == plan.swept());
        if (plan.several()) CHECK(fast.paired_steps() > 0);
        CHECK(fast.neighbours().rebuilds() - built > 2);
        CHECK(state_hash(fast.state(), fast.properties()) == ref_hash);
        ++runs;
      }
    }
  });
  CHECK(runs >=
        16);  // scalar and AVX2 at least: every x86-64 machine, 4 schedules, 2 thread counts
}

}  // namespace

TEST_CASE(
    "every schedule, kernel set and thread count gives the reference step's bits, with "
    "every model switch",
    "[schedules]") {
  const test::CompressedCell cell = test::compressed_small_cell({"shear.omega=2"});
  std::vector<DiskRecord> cluster = test::random_disks(150, 7);
  Model cluster_model;
  cluster_model.dt_s = 4e-5;
  cluster_model.skin_m = 1e-3;
  const Simulation cluster_start = build_particles(cluster, cluster_model);
  for (const bool bottom : {true, false})
    for (const bool clamp : {false, true})
      for (const bool predict : {true, false}) {
        const Switches sw{bottom, clamp, predict};
        const Simulation& c = cell.sc.sim;
        Simulation sheared(switched(c.model(), sw), c.properties(), c.wall_geometry(), c.state());
        hold_to_reference(sheared, 300, 70, "the small cell sheared at 2 rev/s");
        Simulation flying(switched(cluster_start.model(), sw), cluster_start.properties(),
                          cluster_start.wall_geometry(), cluster_start.state());
        hold_to_reference(flying, 1500, 400, "150 disks flying apart");
      }
}
