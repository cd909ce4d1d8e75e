// Several steps in one sweep, for a cell swept by one thread (sweep_plan.hpp): the first
// step runs its chunks as the swept step does; behind it, each later step runs a chunk as
// soon as the step before has moved every disk the chunk's pairs read (SweepPlan::ready).
// Each disk's arrays and hot line are then read by the later steps while the first has
// just left them in cache, instead of crossing memory again at each step.
//
// The same operations in the same order for every disk and pair, so the same bits as one
// swept step after the other: each later step's terms go to a table of its own (tables_,
// the same layout); the pairs' live flags are shared, each pair being computed by one step
// after the other. What cannot wait for a step to end is the test of the list before the
// next: it is answered before the sweep, by a bound on the steps' drifts (step_bound.hpp),
// and the wheel's disks for the later steps are placed before too, each moved into its
// hot line once the step before has read it last.

#include <algorithm>
#include <cmath>
#include <vector>

#include "simulation.hpp"

namespace shearcell {
// The limits that do not change during an advance: the law, the lightest free disk, the
// fastest wall disk, the most partners; and the forces the first kick adds, from the state.
void Simulation::start_bound() {
  ForceLimits& l = bound_.limits();
  l = law_limits(model_);
  const DiskState& s = state_.disks;
  double inv_mass = 0.0, push = 0.0, wall2 = 0.0;
  for (const std::uint32_t d : mobile_slots_) {
    const double w = slot_props_.inv_mass[d];
    inv_mass = std::max(inv_mass, w);
    push = std::max(push, std::sqrt(s.fx[d] * s.fx[d] + s.fy[d] * s.fy[d]) * w);
  }
  for (const auto* ids : {&walls_.wheel_ids, &walls_.ring_ids})
    for (const std::uint32_t d : *ids)
      wall2 = std::max(wall2, s.vx[d] * s.vx[d] + s.vy[d] * s.vy[d]);
  l.inv_mass = inv_mass;
  l.wall_speed = std::sqrt(wall2) * (1.0 + 1e-9);
  note_partners();
  bound_.start(push * (1.0 + 1e-9));
}

// The most terms of a free disk: its group's rows (sum_table.hpp), every touching pair
// being listed. At every build.
void Simulation::note_partners() {
  const std::vector<std::uint32_t>& rows = list_.sum_rows();
  const std::size_t free_groups =
      mobile_slots_.empty() ? 0 : (mobile_slots_.back() + kSumLanes) / kSumLanes;
  std::uint32_t most = 0;
  for (std::size_t g = 0; g < free_groups && g + 1 < rows.size(); ++g)
    most = std::max(most, rows[g + 1] - rows[g]);
  bound_.limits().partners = most;
}

// The wheel's disks for the `extra` steps from `next_step` on, each step's wall disks' hot
// lines kept in staged_ (sweep_steps moves each into its hot line once the step before
// has read it last), the walls' state to the last staged step. How many were staged: fewer
// when the ring moves (its disks would need places of their own too) or a wheel disk would
// have moved half the skin since the build (the state's wheel disks then back where the
// walls' state has them).
int Simulation::stage_walls(std::uint64_t next_step, int extra) {
  if (walls_.empty()) return extra;
  const std::size_t from = sweep_.slot_cut().back(), n = hot_.size();
  staged_.resize(static_cast<std::size_t>(kSweepSteps - 1) * (n - from));
  DiskState& s = state_.disks;
  WallState w = state_.walls;
  const auto stop = [&](int staged) {
    place_wheel_disks(walls_, state_.walls, s);
    return staged;
  };
  for (int j = 0; j < extra; ++j) {
    advance_walls(w, next_step + static_cast<std::uint64_t>(j), model_.dt_s);
    if (!ring_in_hot(w)) return stop(j);
    place_wheel_disks(walls_, w, s);
    for (const std::uint32_t d : walls_.wheel_ids)
      if (list_.wall_moved_far(d, s.x[d], s.y[d])) return stop(j);
    HotDisk* line = staged_.data() + static_cast<std::size_t>(j) * (n - from);
    for (std::size_t d = from; d < n; ++d)
      line[d - from] = {s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d]};
    state_.walls = w;
  }
  return extra;
}

template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
void Simulation::sweep_steps(bool last, const stages::DiskArrays& arrays,
                             const stages::FinishInputs& in0, SweptSteps& out) {
  const int m = out.count;
  const std::size_t begin = sweep_.pair_begin(0), end = sweep_.pair_end(0);
  const std::size_t c0 = sweep_.first_chunk(0), c1 = sweep_.last_chunk(0), chunk = sweep_.chunk();
  const std::size_t from = sweep_.slot_cut().back(), walls = hot_.size() - from;
  SumTerms terms[kSweepSteps];
  std::vector<stages::FinishInputs> in(static_cast<std::size_t>(m), in0);
  for (int j = 0; j < m; ++j) {
    terms[j] = j == 0 ? sums_.terms(0) : tables_[static_cast<std::size_t>(j - 1)].terms(0);
    terms[j].live = sums_.terms(0).live;  // each pair computed by one step after the other
    terms[j].deepest = &out.deepest[j];
    in[static_cast<std::size_t>(j)].table =
        j == 0 ? sums_.values() : tables_[static_cast<std::size_t>(j - 1)].values();
  }
  // Step j's chunk c: its pairs, the one pass of its groups done, the wall disks it read
  // last to the next step's places.
  const auto run = [&](int j, std::size_t c) {
    pair_pass_best<kClampAttraction>(plan_.kernels, model_.contact, hot_.data(), list_,
                                     std::max(begin, c * chunk), std::min(end, (c + 1) * chunk),
                                     terms[j]);
    out.fastest[j] =
        std::max(out.fastest[j], finish_runs<kBottomFriction, kPredict>(
                                     sweep_.runs(0, c), sweep_.runs_end(0, c), last && j + 1 == m,
                                     arrays, in[static_cast<std::size_t>(j)]));
    if (j + 1 < m) {
      const HotDisk* next = staged_.data() + static_cast<std::size_t>(j) * walls;
      for (const std::uint32_t* w = sweep_.walls_after(c); w != sweep_.walls_after_end(c); ++w)
        hot_[*w] = next[*w - from];
    }
  };
  std::size_t front[kSweepSteps];  // each step's next chunk
  std::fill(front, front + kSweepSteps, c0);
  for (std::size_t c = c0; c < c1; ++c) {
    run(0, c);
    front[0] = c + 1;
    for (int j = 1; j < m; ++j)
      for (; front[j] < c1 && sweep_.ready(front[j]) < front[j - 1]; ++front[j]) run(j, front[j]);
  }
  // The groups without pairs: each step's one pass in turn.
  const std::vector<SweepPlan::Run>& after = sweep_.runs_after(0);
  for (int j = 0; j < m; ++j)
    out.fastest[j] =
        std::max(out.fastest[j], finish_runs<kBottomFriction, kPredict>(
                                     after.data(), after.data() + after.size(), last && j + 1 == m,
                                     arrays, in[static_cast<std::size_t>(j)]));
}

#define SHEARCELL_SWEEP_STEPS(C, B, P)                                            \
  template void Simulation::sweep_steps<C, B, P>(bool, const stages::DiskArrays&, \
                                                 const stages::FinishInputs&, SweptSteps&);
SHEARCELL_SWEEP_STEPS(false, false, false)
SHEARCELL_SWEEP_STEPS(false, false, true)
SHEARCELL_SWEEP_STEPS(false, true, false)
SHEARCELL_SWEEP_STEPS(false, true, true)
SHEARCELL_SWEEP_STEPS(true, false, false)
SHEARCELL_SWEEP_STEPS(true, false, true)
SHEARCELL_SWEEP_STEPS(true, true, false)
SHEARCELL_SWEEP_STEPS(true, true, true)
#undef SHEARCELL_SWEEP_STEPS

}  // namespace shearcell
