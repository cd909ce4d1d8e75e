// The neighbour list's one promise: every touching pair is listed at every step, whatever
// the skins (neighbour_list.hpp). The wall disks have a skin of their own, wider than the
// free disks', so that the wheel turns further between rebuilds; a free disk's pair with a
// wall disk is listed within the mean of the two skins.
#include <catch2/catch.hpp>
#include <cstdint>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "engine_fixtures.hpp"
#include "test_support.hpp"

using namespace shearcell;

namespace {

// The pairs of `sim` that touch now, by id (lower first), found by testing every pair.
std::set<std::pair<std::uint32_t, std::uint32_t>> touching_pairs(const Simulation& sim) {
  const DiskState& s = sim.state().disks;
  const DiskProperties& p = sim.properties();
  std::set<std::pair<std::uint32_t, std::uint32_t>> touching;
  for (std::uint32_t i = 0; i < s.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.size(); ++j) {
      if (!is_mobile(p.kind[i]) && !is_mobile(p.kind[j])) continue;
      const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j];
      const double reach = p.radius_m[i] + p.radius_m[j];
      if (dx * dx + dy * dy < reach * reach) touching.insert({i, j});
    }
  return touching;
}

}  // namespace

TEST_CASE("every touching pair is listed at every step, with a wall skin wider than the free "
          "disks'",
          "[forces]") {
  // The engine's own steps, one advance a step, with the walls' skin 5 times the free
  // disks' (6e-4 m). Just after the compression the grains, not the wheel, call for most
  // rebuilds; the test below has walls that outrun resting grains.
  for (const int threads : {1, 2}) {
    test::ThreadsScope scope(threads);
    test::CompressedCell cell =
        test::compressed_small_cell({"shear.omega=2", "neighbours.wall_skin=3e-3"});
    Simulation& sim = cell.sc.sim;
    const std::uint64_t built = sim.neighbours().rebuilds();
    std::size_t missed = 0, touching_seen = 0;
    for (int step = 0; step < 1200; ++step) {
      sim.advance(1);
      const auto listed = sim.listed_pairs();
      const std::set<std::pair<std::uint32_t, std::uint32_t>> in_list(listed.begin(),
                                                                         listed.end());
      for (const auto& pair : touching_pairs(sim)) {
        ++touching_seen;
        missed += in_list.count(pair) == 0 ? 1 : 0;
      }
    }
    INFO(threads << " threads");
    CHECK(touching_seen > 1200 * 250);
    CHECK(sim.neighbours().rebuilds() - built >= 4);
    CHECK(missed == 0);
  }
}

TEST_CASE("walls sliding past resting grains: every touching pair is listed at every step",
          "[forces]") {
  // A row of wall disks slides past a lattice of resting free disks, 0.05 mm a step, as
  // the wheel past the grains of a cell at rest: only the walls call for rebuilds, every
  // 60 steps with S = 6 mm. A wall disk 1.9 mm below a grain's row touches it within
  // 0.62 mm along the row; a pair listed only within the free skin (0.6 mm of gap, 1.76 mm
  // along) would touch after the walls moved 1.14 mm, before the rebuild at 3 mm. Pairs
  // are listed up to 5.3 mm apart, two of the grid's 2.6 mm cells.
  constexpr double r = 1e-3, s = 0.6e-3, wall_s = 6e-3, step = 0.05e-3;
  DiskProperties props;
  DiskState disks;
  disks.resize(0);
  const auto add = [&](DiskKind kind, double x, double y) {
    props.radius_m.push_back(r);
    props.kind.push_back(kind);
    disks.x.push_back(x);
    disks.y.push_back(y);
  };
  for (int row = 0; row < 8; ++row)
    for (int col = 0; col < 40; ++col) add(DiskKind::free, 2.05e-3 * col, 2.05e-3 * row);
  const std::size_t walls_from = disks.x.size();
  for (int k = 0; k < 30; ++k) add(DiskKind::wheel, -20e-3 + 3.1e-3 * k, -1.9e-3);
  for (auto* v : {&disks.vx, &disks.vy, &disks.angle, &disks.spin, &disks.fx, &disks.fy,
                  &disks.torque})
    v->assign(disks.x.size(), 0.0);
  NeighbourList list(s, wall_s);
  list.build(props, disks);
  std::size_t missed = 0, touching_seen = 0;
  const std::uint64_t built = list.rebuilds();
  for (int k = 0; k < 400; ++k) {
    for (std::size_t d = walls_from; d < disks.x.size(); ++d) disks.x[d] += step;
    list.update(props, disks);
    std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
    for (std::size_t p = 0; p < list.pair_count(); ++p)
      listed.insert({list.pair_i()[p], list.pair_j()[p]});
    for (std::uint32_t i = 0; i < disks.x.size(); ++i)
      for (std::uint32_t j = i + 1; j < disks.x.size(); ++j) {
        const double dx = disks.x[i] - disks.x[j], dy = disks.y[i] - disks.y[j];
        if (dx * dx + dy * dy >= 4 * r * r) continue;
        ++touching_seen;
        missed += listed.count({i, j}) == 0 ? 1 : 0;
      }
  }
  CHECK(touching_seen > 400 * 5);
  CHECK(list.rebuilds() - built >= 5);
  CHECK(list.rebuilds() - built <= 7);
  CHECK(missed == 0);
}

TEST_CASE("a free disk's pair with a wall disk is listed within the mean of the two skins, "
          "and each disk is rebuilt for at half its own",
          "[forces]") {
  // Disks of 1 mm radius; the free skin s = 0.6 mm, the walls' S = 1.8 mm: a free-wall pair
  // is listed within 1.2 mm, a free pair within 0.6 mm; walls never meet walls.
  constexpr double r = 1e-3, s = 0.6e-3, wall_s = 1.8e-3;
  DiskProperties props;
  props.radius_m.assign(4, r);
  props.kind = {DiskKind::free, DiskKind::wheel, DiskKind::free, DiskKind::wheel};
  DiskState disks;
  disks.resize(4);
  disks.x[1] = 2 * r + 1.0e-3;     // wall, 1.0 mm from disk 0: listed
  disks.y[2] = 2 * r + 0.9e-3;     // free, 0.9 mm from disk 0: not
  disks.x[3] = -(2 * r + 1.3e-3);  // wall, 1.3 mm from disk 0: not
  NeighbourList list(s, wall_s);
  list.build(props, disks);
  REQUIRE(list.pair_count() == 1);
  CHECK(list.pair_i()[0] == 0);
  CHECK(list.pair_j()[0] == 1);
  // A free disk: half its skin, 0.3 mm; a wall disk: half the walls', 0.9 mm.
  CHECK_FALSE(list.moved_far(0, 0.29e-3, 0.0));
  CHECK(list.moved_far(0, 0.31e-3, 0.0));
  CHECK_FALSE(list.wall_moved_far(1, disks.x[1] + 0.89e-3, 0.0));
  CHECK(list.wall_moved_far(1, disks.x[1] + 0.91e-3, 0.0));
  CHECK_FALSE(list.needs_rebuild(props, disks));
  disks.x[3] -= 0.89e-3;
  CHECK_FALSE(list.needs_rebuild(props, disks));
  disks.x[2] = 0.31e-3;
  CHECK(list.needs_rebuild(props, disks));
  disks.x[2] = 0.0;
  disks.y[3] = 0.91e-3;
  CHECK(list.needs_rebuild(props, disks));
  // No wall skin given: the walls take the free disks'.
  NeighbourList one_skin(s);
  one_skin.build(props, disks);
  CHECK(one_skin.pair_count() == 0);
  CHECK(one_skin.wall_skin_m() == s);
}
