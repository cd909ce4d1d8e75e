// How the fast step's threads split their work: the disks by measured times
// (thread_shares.hpp), and their pairs, those that touch other threads' lines first
// (pair_split.hpp). Which thread computes what never changes a bit: test_forces.cpp and
// test_schedules.cpp hold every thread count to the same hashes.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <vector>

#include "engine_fixtures.hpp"
#include "pair_split.hpp"
#include "test_support.hpp"
#include "thread_shares.hpp"

using namespace shearcell;

TEST_CASE("the threads' shares move halfway to equal finishing times", "[forces]") {
  // The step's split of the disks (and with them their pairs) over threads follows their
  // measured times (thread_shares.hpp); the test above holds every split to the same bits.
  ThreadShares shares;
  shares.resize(2);
  CHECK(shares.cut(1) == 0.5);
  // Thread 1 took three times as long for as many disks: equal times would need 3/4 of
  // them on thread 0, and the share moves halfway there.
  shares.add_busy(0, 10.0);
  shares.add_busy(1, 30.0);
  shares.rebalance();
  CHECK(shares.cut(1) == Approx(0.625).epsilon(1e-12));
  CHECK(shares.cut(2) == 1.0);
  // The times start again from zero: with none recorded, nothing moves.
  shares.rebalance();
  CHECK(shares.cut(1) == Approx(0.625).epsilon(1e-12));
  // A thread that recorded no time: nothing moves.
  shares.add_busy(0, 5.0);
  shares.rebalance();
  CHECK(shares.cut(1) == Approx(0.625).epsilon(1e-12));
  // Times that would move the cut by less than the dead band leave it: 0.625 -> 0.6275.
  shares.add_busy(0, 0.625 / 0.63);
  shares.add_busy(1, 0.375 / 0.37);
  shares.rebalance();
  CHECK(shares.cut(1) == Approx(0.625).epsilon(1e-12));
  // ... and a larger move is made: 0.625 -> 0.6375.
  shares.add_busy(0, 0.625 / 0.65);
  shares.add_busy(1, 0.375 / 0.35);
  shares.rebalance();
  CHECK(shares.cut(1) == Approx(0.6375).epsilon(1e-9));
  // A new thread count starts from even shares.
  shares.resize(4);
  CHECK(shares.cut(1) == 0.25);
  CHECK(shares.cut(3) == 0.75);
}

TEST_CASE("each thread's pairs: those that touch other threads' lines first, every pair once",
          "[forces]") {
  test::CompressedCell cell = test::compressed_small_cell({"shear.omega=2"});
  const Simulation& sim = cell.sc.sim;
  const DiskProperties& props = sim.properties();
  // By id, as the Simulation's slots: the free disks first, the wall disks after them.
  const auto walls = std::find_if(props.kind.begin(), props.kind.end(),
                                  [](DiskKind k) { return k != DiskKind::free; });
  const auto free_end = static_cast<std::size_t>(walls - props.kind.begin());
  REQUIRE(std::all_of(walls, props.kind.end(), [](DiskKind k) { return k != DiskKind::free; }));
  NeighbourList list(sim.model().skin_m);
  list.build(props, sim.state().disks);
  const std::size_t np = list.pair_count();
  std::vector<std::uint8_t> live = test::random_flags(np, 7);
  using Pair = test::ListedPair;
  const auto pairs = [&] { return test::pairs_with_places(list, live); };
  std::vector<Pair> before = pairs();
  const std::vector<std::size_t> cut = {0, free_end / 3 / 8 * 8, 2 * free_end / 3 / 8 * 8,
                                        free_end};
  PairSplit split;
  split.split(list, live.data(), cut);
  std::vector<Pair> after = pairs();
  const std::size_t threads = cut.size() - 1;
  CHECK(split.begin(0) == 0);
  CHECK(split.end(threads - 1) == np);
  std::size_t shared = 0;
  for (std::size_t t = 0; t < threads; ++t) {
    // Thread t's own lines: its free disks', and the walls' for the last thread, which
    // moves them.
    const auto own = [&](std::uint32_t slot) {
      return slot >= cut[t] && (t + 1 == threads || slot < cut[t + 1]);
    };
    CHECK(split.begin(t) <= split.shared_end(t));
    CHECK(split.shared_end(t) <= split.end(t));
    if (t > 0) CHECK(split.begin(t) == split.end(t - 1));
    for (std::size_t p = split.begin(t); p < split.end(t); ++p) {
      const bool touches_others = !own(list.pair_i()[p]) || !own(list.pair_j()[p]);
      CHECK(touches_others == (p < split.shared_end(t)));
    }
    shared += split.shared_end(t) - split.begin(t);
  }
  CHECK(shared > 0);
  // Every pair once, with its slots, table places and flag.
  CHECK(after != before);
  std::sort(before.begin(), before.end());
  std::vector<Pair> sorted = after;
  std::sort(sorted.begin(), sorted.end());
  CHECK(sorted == before);
  // The same cuts again: nothing moves.
  split.split(list, live.data(), cut);
  CHECK(pairs() == after);
}
