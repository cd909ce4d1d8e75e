// The fast force kernel against the plain O(N^2) reference loop, bit for bit.
#include <omp.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include "config.hpp"
#include "elementary.hpp"
#include "engine_fixtures.hpp"
#include "forces.hpp"
#include "particles_scene.hpp"
#include "rng.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"
#include "state_hash.hpp"
#include "test_support.hpp"

using namespace shearcell;

namespace {

bool same_bits(const DiskDoubles& a, const DiskDoubles& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void require_kernels_agree(const Simulation& sim) {
  DiskState fast = sim.state().disks, ref = sim.state().disks;
  NeighbourList list(sim.model().skin_m);
  list.build(sim.properties(), fast);
  fast_forces(sim.model(), sim.properties(), list, fast);
  reference_forces(sim.model(), sim.properties(), ref);
  REQUIRE(contact_stats(sim.properties(), fast, sim.listed_pairs()).contacts > 0);
  CHECK(same_bits(fast.fx, ref.fx));
  CHECK(same_bits(fast.fy, ref.fy));
  CHECK(same_bits(fast.torque, ref.torque));
}

// The state hashes of the two scenes the kernel tests run: the Couette cell (walls, bottom
// friction) to t = 1.2 s, and a particles scene of n random disks (every 17th fixed) for
// 2,000 steps.
std::pair<std::uint64_t, std::uint64_t> scene_hashes(long long n, std::uint64_t rng) {
  const Config c =
      load_config(test::source_path("tests/data/small_cell.toml"), {"shear.until=1.2"});
  Scenario sc = test::tuned(build_scenario(c));
  enter_phase(sc.sim, 0, sc.plan[0]);
  run_plan(sc.sim, sc.plan, steps_for(1.2, c.model.dt_s));
  const std::vector<DiskRecord> disks = test::random_disks(n, rng);
  Model model;
  model.dt_s = 4e-5;
  model.skin_m = 1e-3;
  Simulation p = test::tuned(build_particles(disks, model));
  p.advance(2000);
  return {state_hash(sc.sim.state(), sc.sim.properties()), state_hash(p.state(), p.properties())};
}

// f(set, threads) for every kernel set this processor runs, on 1 and 3 threads; then the
// widest set and 2 threads again.
template <typename F>
void each_kernel_set_on_1_and_3_threads(F f) {
  test::each_kernel_set([&](Kernels set) {
    for (const int threads : {1, 3}) {
      test::ThreadsScope scope(threads);
      f(set, threads);
    }
  });
}

}  // namespace

TEST_CASE("the fast force kernel equals the reference loop on a compressed Couette packing",
          "[forces][slow]") {
  const Config c = load_config(test::source_path("configs/paper/nu0804.toml"), {"shear.until=2.2"});
  Scenario sc = build_scenario(c);
  enter_phase(sc.sim, 0, sc.plan[0]);
  run_plan(sc.sim, sc.plan, steps_for(2.2, c.model.dt_s));
  require_kernels_agree(sc.sim);
  // The other kernel variants (attraction clamped, bottom friction off) on the same state.
  Model m = sc.sim.model();
  m.contact.clamp_attraction = true;
  m.bottom.mu_b = 0.0;
  require_kernels_agree(Simulation(m, sc.sim.properties(), sc.sim.wall_geometry(), sc.sim.state()));
}

namespace {

// A dense random cluster of 150 disks, some fixed, flying apart and colliding.
std::vector<DiskRecord> random_cluster() {
  return test::random_disks(150, 7);
}

Model cluster_model() {
  Model model;
  model.dt_s = 4e-5;
  model.skin_m = 1e-3;
  return model;
}

}  // namespace

TEST_CASE("re-sorting the pairs by touching moves each pair's slots and table places together",
          "[forces]") {
  Simulation sim = build_particles(random_cluster(), cluster_model());
  NeighbourList list(sim.model().skin_m);
  DiskState disks = sim.state().disks;
  list.build(sim.properties(), disks);
  const std::size_t np = list.pair_count(), block = NeighbourList::kPairBlock;
  REQUIRE(np > 3 * block);
  std::vector<std::uint8_t> live = test::random_flags(np, 5);
  using Pair = test::ListedPair;
  const auto pairs = [&] { return test::pairs_with_places(list, live); };
  const std::vector<Pair> before = pairs();
  const std::size_t begin = 3, end = np - 5;  // the first and the last block are not whole
  list.sort_blocks(live.data(), begin, end);
  const std::vector<Pair> after = pairs();
  std::vector<Pair> expected = before;
  for (std::size_t b = block; b + block <= end; b += block)
    std::stable_partition(expected.begin() + static_cast<std::ptrdiff_t>(b),
                          expected.begin() + static_cast<std::ptrdiff_t>(b + block),
                          [](const Pair& q) { return std::get<4>(q) == 1; });
  CHECK(after == expected);
  CHECK(after != before);
}

TEST_CASE("stepping with the fast kernel and with the reference loop gives the same state",
          "[forces]") {
  Simulation fast = build_particles(random_cluster(), cluster_model());
  Simulation ref = build_particles(random_cluster(), cluster_model());
  ref.use_reference_forces(true);
  fast.advance(3000);
  ref.advance(3000);
  CHECK(fast.neighbours().rebuilds() > 1);
  CHECK(state_hash(fast.state(), fast.properties()) == state_hash(ref.state(), ref.properties()));
}

TEST_CASE(
    "the fast step rebuilds the list at the steps a test of every disk at every step "
    "gives",
    "[forces]") {
  // The reference loop tests every disk's distance from its anchor at every step; the fast
  // step only when its bound on the free disks' travel nears half the skin. Both must
  // rebuild exactly as often, on one and two passes, on 1 and 3 threads, in one advance or
  // in many (each advance starts by measuring the distances).
  Simulation ref = build_particles(random_cluster(), cluster_model());
  ref.use_reference_forces(true);  // which builds the list again, in id order
  const std::uint64_t ref_built = ref.neighbours().rebuilds();
  std::vector<std::uint64_t> rebuilds_at;  // the reference's rebuilds after each 100 steps
  for (int chunk = 0; chunk < 30; ++chunk) {
    ref.advance(100);
    rebuilds_at.push_back(ref.neighbours().rebuilds() - ref_built);
  }
  REQUIRE(rebuilds_at.back() > 10);
  for (const bool one_pass : {false, true})
    for (const int threads : {1, 3}) {
      test::TuningScope tuning(
          test::forcing(&EngineTuning::passes, one_pass ? Passes::one : Passes::two));
      test::ThreadsScope scope(threads);
      Simulation fast = test::tuned(build_particles(random_cluster(), cluster_model()));
      const std::uint64_t built = fast.neighbours().rebuilds();
      for (int chunk = 0; chunk < 30; ++chunk) {
        fast.advance(chunk % 3 == 0 ? 100 : 1);
        if (chunk % 3 != 0) fast.advance(99);
        CHECK(fast.neighbours().rebuilds() - built == rebuilds_at[chunk]);
      }
      CHECK(state_hash(fast.state(), fast.properties()) ==
            state_hash(ref.state(), ref.properties()));
    }
}

TEST_CASE(
    "the pair pass takes the radii by class, or by slot beyond 16 radii, with the "
    "reference loop's bits on every kernel set",
    "[forces]") {
  // The random cluster as it is (two radii) and with 40 radii (masses as d^2): stepped
  // with the fast kernel and with the reference loop, through rebuilds.
  std::vector<DiskRecord> many = random_cluster();
  for (std::size_t k = 0; k < many.size(); ++k) {
    many[k].diameter = 7.0e-3 + 5e-5 * static_cast<double>(k % 40);
    many[k].mass = 0.275e-3 * std::pow(many[k].diameter / 7.42e-3, 2);
  }
  for (const bool by_class : {true, false}) {
    const std::vector<DiskRecord> disks = by_class ? random_cluster() : many;
    Simulation ref = build_particles(disks, cluster_model());
    ref.use_reference_forces(true);
    ref.advance(2000);
    each_kernel_set_on_1_and_3_threads([&](Kernels set, int threads) {
      INFO((by_class ? "2 radii" : "40 radii")
           << ", kernel set " << static_cast<int>(set) << ", " << threads << " threads");
      Simulation fast = test::tuned(build_particles(disks, cluster_model()));
      CHECK((fast.neighbours().radii().pair_class != nullptr) == by_class);
      // One step's forces first: a wrong radius fails here, before the cluster blows up.
      DiskState kernel = fast.state().disks, loop = kernel;
      NeighbourList list(cluster_model().skin_m);
      list.build(fast.properties(), kernel);
      CHECK((list.radii().pair_class != nullptr) == by_class);
      fast_forces(cluster_model(), fast.properties(), list, kernel, set);
      reference_forces(cluster_model(), fast.properties(), loop);
      REQUIRE(contact_stats(fast.properties(), kernel, fast.listed_pairs()).contacts > 0);
      REQUIRE(same_bits(kernel.fx, loop.fx));
      REQUIRE(same_bits(kernel.fy, loop.fy));
      REQUIRE(same_bits(kernel.torque, loop.torque));
      fast.advance(2000);
      CHECK(fast.neighbours().rebuilds() > 1);
      CHECK(state_hash(fast.state(), fast.properties()) ==
            state_hash(ref.state(), ref.properties()));
    });
  }
}

TEST_CASE("the kernels of every processor give the same bits: scalar, AVX2, AVX-512", "[forces]") {
  // The Couette cell and the particles scene (fixed disks among free ones): every stage of
  // the step, on 2 threads, with each kernel set this machine runs.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> hashes;
  test::each_kernel_set([&](Kernels) { hashes.push_back(scene_hashes(150, 11)); });
  REQUIRE(hashes.size() >= 2);  // scalar and AVX2 at least: every x86-64 machine CI runs on
  for (std::size_t k = 1; k < hashes.size(); ++k) {
    INFO("kernel set " << k << " against the scalar kernels");
    CHECK(hashes[k].first == hashes[0].first);
    CHECK(hashes[k].second == hashes[0].second);
  }
}

TEST_CASE("a term that is off costs nothing and changes nothing: bottom friction with mu_b = 0",
          "[forces]") {
  const Config c = load_config(test::source_path("tests/data/small_cell.toml"),
                               {"bottom.mu=0", "shear.until=1.2"});
  Scenario lean = build_scenario(c), full = build_scenario(c);
  full.sim.force_bottom_friction_term();  // the loop with the bottom-friction term, mu_b = 0
  for (Scenario* sc : {&lean, &full}) {
    enter_phase(sc->sim, 0, sc->plan[0]);
    run_plan(sc->sim, sc->plan, steps_for(1.2, c.model.dt_s));
  }
  CHECK(state_hash(lean.sim.state(), lean.sim.properties()) ==
        state_hash(full.sim.state(), full.sim.properties()));
}

TEST_CASE("renumbering the disks' slots in space at rebuilds changes no bit", "[forces]") {
  const Config c =
      load_config(test::source_path("tests/data/small_cell.toml"), {"shear.until=1.4"});
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    Scenario spatial = build_scenario(c), by_id = build_scenario(c);
    CHECK_FALSE(spatial.sim.slots_are_ids());  // renumbered at construction
    by_id.sim.keep_id_order();
    CHECK(by_id.sim.slots_are_ids());
    std::uint64_t rebuilds[2];  // while stepping
    for (Scenario* sc : {&spatial, &by_id}) {
      const std::uint64_t before = sc->sim.neighbours().rebuilds();
      enter_phase(sc->sim, 0, sc->plan[0]);
      run_plan(sc->sim, sc->plan, steps_for(1.4, c.model.dt_s));
      rebuilds[sc == &by_id] = sc->sim.neighbours().rebuilds() - before;
    }
    INFO(threads << " threads");
    CHECK_FALSE(spatial.sim.slots_are_ids());
    CHECK(by_id.sim.slots_are_ids());
    CHECK(rebuilds[0] > 2 * 32);  // renumbered every 32nd rebuild
    CHECK(rebuilds[0] == rebuilds[1]);
    CHECK(state_hash(spatial.sim.state(), spatial.sim.properties()) ==
          state_hash(by_id.sim.state(), by_id.sim.properties()));
    // The same pairs listed, named by id.
    auto a = spatial.sim.listed_pairs(), b = by_id.sim.listed_pairs();
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    CHECK(a == b);
    // Back to id order, the reference loop takes over from the renumbered state.
    spatial.sim.use_reference_forces(true);
    CHECK(spatial.sim.slots_are_ids());
    spatial.sim.advance(20);
    by_id.sim.advance(20);
    CHECK(state_hash(spatial.sim.state(), spatial.sim.properties()) ==
          state_hash(by_id.sim.state(), by_id.sim.properties()));
  }
  omp_set_num_threads(2);
}

TEST_CASE("the one pass of a large cell's step gives the two passes' bits", "[forces]") {
  // Forced on for small scenes: the Couette cell and the particles scene (its last group
  // of four is not full), on 1 and 3 threads, with every kernel set this processor runs.
  each_kernel_set_on_1_and_3_threads([](Kernels set, int threads) {
    std::pair<std::uint64_t, std::uint64_t> hashes[2];
    for (const bool one_pass : {false, true}) {
      test::TuningScope tuning(
          test::forcing(&EngineTuning::passes, one_pass ? Passes::one : Passes::two));
      hashes[one_pass] = scene_hashes(151, 13);
    }
    INFO(kernels_name(set) << " kernels, " << threads << " threads");
    CHECK(hashes[0].first == hashes[1].first);
    CHECK(hashes[0].second == hashes[1].second);
  });
}

TEST_CASE("the one pass writes every position back before a rebuild the wheel calls for",
          "[forces]") {
  // The one pass keeps the free disks' positions in the hot lines alone. A wheel turning at
  // 2 rev/s moves its disks half the skin every few tens of steps, so the wheel calls for
  // nearly every rebuild, long before the free disks' travel bound asks for their
  // distances (which writes the positions back too): the rebuild must bin the free disks
  // where they are, not where the last write-back left them, or the list misses pairs.
  const Config c = load_config(test::source_path("tests/data/small_cell.toml"),
                               {"shear.omega=2", "neighbours.wall_skin=6e-4"});
  for (const int threads : {1, 3}) {
    test::ThreadsScope scope(threads);
    std::uint64_t hashes[2], rebuilds[2];
    for (const bool one_pass : {false, true}) {
      Scenario sc = build_scenario(c);
      enter_phase(sc.sim, 0, sc.plan[0]);
      const std::uint64_t compressed = sc.plan[sc.plan.size() - 2].end_step;
      run_plan(sc.sim, sc.plan, compressed);
      sc.sim.set_tuning(test::forcing(&EngineTuning::passes, one_pass ? Passes::one : Passes::two));
      const std::uint64_t built = sc.sim.neighbours().rebuilds();
      run_plan(sc.sim, sc.plan, compressed + 5000);  // in one advance
      rebuilds[one_pass] = sc.sim.neighbours().rebuilds() - built;
      hashes[one_pass] = state_hash(sc.sim.state(), sc.sim.properties());
    }
    INFO(threads << " threads");
    CHECK(rebuilds[0] > 100);
    CHECK(rebuilds[1] == rebuilds[0]);
    CHECK(hashes[1] == hashes[0]);
  }
}

TEST_CASE("the swept step gives the one pass's bits, through rebuilds, re-plans and a restore",
          "[forces]") {
  // The small cell sheared fast (the wheel at 2 rev/s) rebuilds its list every 40-50 steps,
  // and each rebuild plans the sweep again; on 3 threads so does every rebalancing of the
  // threads' shares (every 128 steps), and the groups at the cuts wait for the threads to
  // meet. Chunks of 64 pairs give small rings that wrap around.
  each_kernel_set_on_1_and_3_threads([&](Kernels set, int threads) {
    test::CompressedCell cell =
        test::compressed_small_cell({"shear.omega=2", "neighbours.wall_skin=6e-4"});
    const Scenario& start = cell.sc;
    const std::uint64_t compressed = cell.compressed_step;
    struct Variant {
      Sweeps sweeps;
      std::size_t chunk;
    };
    std::vector<std::uint64_t> hashes;
    std::vector<SweepPlan::Counts> counts;
    std::uint64_t resumed_hash = 0, rebuilds = 0;
    for (const Variant v : {Variant{Sweeps::never, SweepPlan::kChunk}, Variant{Sweeps::always, 64},
                            Variant{Sweeps::always, SweepPlan::kChunk}}) {
      EngineTuning tuning = test::forcing(&EngineTuning::passes, Passes::one);
      tuning.sweeps = v.sweeps;
      tuning.sweep_chunk = v.chunk;
      Scenario sc = start;
      sc.sim.set_tuning(tuning);
      std::optional<Simulation> resumed;  // from the state half-way, as a restore builds it
      for (int k = 1; k <= 4; ++k) {      // in four advances
        run_plan(sc.sim, sc.plan, compressed + 1250 * static_cast<std::uint64_t>(k));
        if (resumed) resumed->advance(1250);
        if (k == 2 && v.chunk == 64) {
          resumed.emplace(sc.sim.model(), sc.sim.properties(), sc.sim.wall_geometry(),
                          sc.sim.state());
          resumed->set_tuning(tuning);
        }
      }
      CHECK(sc.sim.swept() == (v.sweeps == Sweeps::always));
      hashes.push_back(state_hash(sc.sim.state(), sc.sim.properties()));
      counts.push_back(sc.sim.sweep_counts());
      if (resumed) resumed_hash = state_hash(resumed->state(), resumed->properties());
      rebuilds = sc.sim.neighbours().rebuilds() - start.sim.neighbours().rebuilds();
    }
    INFO(kernels_name(set) << " kernels, " << threads << " threads");
    CHECK(rebuilds > 100);
    CHECK(hashes[1] == hashes[0]);
    CHECK(hashes[2] == hashes[0]);
    CHECK(resumed_hash == hashes[0]);
    CHECK(counts[1].ring_groups > 100);
    CHECK(counts[2].ring_groups > 100);
    if (threads > 1) CHECK(counts[1].own_groups > 0);  // the groups at the cuts
  });
}

TEST_CASE(
    "the one pass, swept or not, picks the disks' masses by class, or from the arrays, with the "
    "same bits",
    "[forces]") {
  // The random cluster takes three classes (two species and the fixed disks' zeros); with
  // five masses for its free disks, seven, more than a register's four lanes hold.
  for (const bool many : {false, true}) {
    std::vector<DiskRecord> disks = random_cluster();
    if (many)
      for (DiskRecord& d : disks) d.mass *= 1.0 + 0.1 * static_cast<double>(d.id % 5);
    each_kernel_set_on_1_and_3_threads([&](Kernels set, int threads) {
      std::uint64_t
          hashes[3];  // two passes, one pass, one pass swept (its fixed disks among the free)
      for (const int step : {0, 1, 2}) {
        EngineTuning tuning =
            test::forcing(&EngineTuning::passes, step == 0 ? Passes::two : Passes::one);
        tuning.sweeps = step == 2 ? Sweeps::always : Sweeps::never;
        tuning.sweep_chunk = 64;
        test::TuningScope scope(tuning);
        Simulation sim = test::tuned(build_particles(disks, cluster_model()));
        CHECK(sim.masses_by_class() == !many);
        sim.advance(1500);
        CHECK(sim.swept() == (step == 2));
        hashes[step] = state_hash(sim.state(), sim.properties());
      }
      INFO(kernels_name(set) << " kernels, " << threads << " threads, "
                             << (many ? "seven" : "three") << " classes");
      CHECK(hashes[0] == hashes[1]);
      CHECK(hashes[0] == hashes[2]);
    });
  }
}

TEST_CASE("the one pass reading only the sum table's live groups gives the two passes' bits",
          "[forces]") {
  // A loose lattice of 900 disks at rest, gaps of 0.2-1.8 mm under a 1 mm skin, with a
  // fast disk in every 29th place: contacts form and break around the fast ones while
  // most listed pairs never touch, so the pair pass counts the groups' live terms; as the
  // collisions spread, more pairs touch, and from some rebuild on it no longer does.
  std::vector<DiskRecord> disks;
  std::uint64_t rng = 29;
  for (long long id = 0; id < 900; ++id) {
    const double angle = 2 * 3.141592653589793 * uniform01(rng);
    const double speed = id % 29 == 3 ? 0.5 : 0.0;
    disks.push_back({id, 9.2e-3 * static_cast<double>(id % 30),
                     9.2e-3 * static_cast<double>(id / 30), speed * cos_ieee(angle),
                     speed * sin_ieee(angle), 0.0, id % 2 ? 7.42e-3 : 8.99e-3,
                     id % 2 ? 0.275e-3 : 0.49e-3, false});
  }
  Model model;
  model.dt_s = 4e-5;
  model.skin_m = 1e-3;
  std::vector<std::uint64_t> one_pass_hashes;  // of every kernel set and thread count
  each_kernel_set_on_1_and_3_threads([&](Kernels set, int threads) {
    std::uint64_t hashes[2], resumed_hash = 0;
    int counted = 0, touching = 0;  // of the one pass's 20 advances
    for (const bool one_pass : {false, true}) {
      test::TuningScope tuning(
          test::forcing(&EngineTuning::passes, one_pass ? Passes::one : Passes::two));
      Simulation sim = test::tuned(build_particles(disks, model));
      std::optional<Simulation> resumed;  // built from the state at step 1,000, as a restore does
      for (int k = 0; k < 20; ++k) {
        sim.advance(100);
        if (!one_pass) continue;
        if (resumed) resumed->advance(100);
        if (k == 9) {
          resumed.emplace(sim.model(), sim.properties(), sim.wall_geometry(), sim.state());
          resumed->set_tuning(sim.tuning());
        }
        counted += sim.sums_counted() ? 1 : 0;
        touching +=
            contact_stats(sim.properties(), sim.state().disks, sim.listed_pairs()).contacts > 0;
      }
      hashes[one_pass] = state_hash(sim.state(), sim.properties());
      if (resumed) resumed_hash = state_hash(resumed->state(), resumed->properties());
    }
    INFO(kernels_name(set) << " kernels, " << threads << " threads");
    CHECK(counted >= 10);
    CHECK(counted < 20);
    CHECK(touching == 20);
    CHECK(hashes[0] == hashes[1]);
    CHECK(resumed_hash == hashes[1]);
    one_pass_hashes.push_back(hashes[1]);
  });
  REQUIRE(one_pass_hashes.size() >= 4);  // scalar and AVX2 at least, on 1 and 3 threads
  for (const std::uint64_t h : one_pass_hashes) CHECK(h == one_pass_hashes[0]);
}

TEST_CASE("1, 2, 3 and 4 threads give the same bits", "[forces]") {
  const Config c =
      load_config(test::source_path("tests/data/small_cell.toml"), {"shear.until=1.2"});
  std::vector<std::uint64_t> hashes;
  for (const int threads : {1, 2, 3, 4}) {
    omp_set_num_threads(threads);
    Scenario sc = build_scenario(c);
    enter_phase(sc.sim, 0, sc.plan[0]);
    run_plan(sc.sim, sc.plan, steps_for(1.2, c.model.dt_s));
    hashes.push_back(state_hash(sc.sim.state(), sc.sim.properties()));
  }
  omp_set_num_threads(2);
  CHECK(hashes[1] == hashes[0]);
  CHECK(hashes[2] == hashes[0]);
  CHECK(hashes[3] == hashes[0]);
}

namespace {

// |a - b| in units of the last place of b.
double ulps(double a, double b) {
  const double u = std::nextafter(std::fabs(b), INFINITY) - std::fabs(b);
  return std::fabs(a - b) / u;
}

}  // namespace

TEST_CASE("sin, cos and atan2 from IEEE operations agree with the libm to 1-4 ulp", "[forces]") {
  // The state never sees the libm (its last bit depends on the processor's code path); these
  // replace it, and must still be the functions they claim to be.
  std::uint64_t rng = 12;
  for (const double range : {7.0, 1000.0, 1.6e6}) {
    double worst_sin = 0.0, worst_cos = 0.0, worst_unit = 0.0;
    for (int k = 0; k < 200000; ++k) {
      const double x = range * (2.0 * uniform01(rng) - 1.0);
      double s, c;
      sincos_ieee(x, s, c);
      worst_sin = std::max(worst_sin, ulps(s, std::sin(x)));
      worst_cos = std::max(worst_cos, ulps(c, std::cos(x)));
      worst_unit = std::max(worst_unit, std::fabs(s * s + c * c - 1.0));
    }
    INFO("|x| <= " << range);
    CHECK(worst_sin <= (range <= 1000.0 ? 1.0 : 2.0));
    CHECK(worst_cos <= (range <= 1000.0 ? 1.0 : 2.0));
    CHECK(worst_unit < 5e-16);
  }
  double worst_atan = 0.0;
  for (int k = 0; k < 200000; ++k) {
    const double y = 2.0 * uniform01(rng) - 1.0;
    const double x = (2.0 * uniform01(rng) - 1.0) * (k % 3 == 0 ? 1e-6 : 1.0);
    worst_atan = std::max(worst_atan, ulps(atan2_ieee(y, x), std::atan2(y, x)));
  }
  CHECK(worst_atan <= 4.0);
  CHECK(atan2_ieee(0.0, 0.0) == 0.0);
  CHECK(atan2_ieee(0.0, -1.0) == std::atan2(0.0, -1.0));  // pi
  CHECK(sin_ieee(0.0) == 0.0);
  CHECK(cos_ieee(0.0) == 1.0);
  CHECK(std::isnan(sin_ieee(NAN)));
}
