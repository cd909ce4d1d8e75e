// The fast path's advance (Simulation::run_fast): the steps of one advance() in one
// parallel region, each step as its named stages in order (core/README.md, "The step"):
//
//   meet        the threads publish what their drifts measured, compute the first half of
//               their own pairs of the next step, and meet
//   rebalance   every kRebalanceEvery steps, the threads' shares of disks and pairs
//   list test   whether some disk moved half the skin since the list was built
//   rebuild     the list, the slots' order and the table, when it did
//   forces      the schedule's pair pass, gather, kick, and the next step's kick and drift:
//                 unswept_step  two passes or one pass (step_plan.hpp)
//                 swept_step    the pair pass and the one pass in one sweep, or several
//                               steps a sweep (simulation_paired.cpp)
//
// Each thread keeps a range of disks and their pairs. The threads meet once a step, after
// the drift (meet_, spin_barrier.hpp; the rare rebuilds and rebalancings use OpenMP's); in
// the unswept schedules each computes first the pairs that touch other threads' lines and
// waits only for the others' such pairs before its gather and drift (shared_done_,
// pair_split.hpp).

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "integrator_stages.hpp"
#include "simulation.hpp"

namespace shearcell {
namespace {

constexpr std::size_t kFlagStride = 64;
constexpr std::size_t kReachStride = 8;  // doubles: a cache line per thread
// The fraction of half the skin that the free disks' travel bound may reach before their
// distances from the anchors are measured: far more margin than the bound's own rounding
// (relative 1e-16 per step) needs.
constexpr double kMeasureAt = 0.99;
// Steps between rebalancings of the threads' shares (thread_shares.hpp).
constexpr std::uint64_t kRebalanceEvery = 128;
// Steps between re-sorts of the pairs by touching (NeighbourList::sort_blocks).
constexpr std::uint64_t kSortPairsEvery = 64;

double now_us() {
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

// One thread's part of an advance: its disks, what its drift measured, and the bound on
// how far the free disks moved since the list was built (every thread computes the same
// bound from the same numbers).
struct Simulation::Worker {
  std::size_t tid = 0, threads = 1;
  std::size_t d0 = 0, d1 = 0;  // its free disks' slots
  bool walls = false;          // the last thread moves the walls: their disks come last
  bool moved = false;          // a wall disk moved half the skin since the build
  bool ahead = false;          // its first own pairs of this step computed before the meet
  double fastest2 = 0.0;       // its disks' largest |v(t+dt/2)|^2 in the last drift
  double travel = std::numeric_limits<double>::infinity();  // not known yet: measure
  double busy_from = 0.0;                                   // when its timed work began (µs)
};

void Simulation::select_step(bool bottom) {
  if (model_.integrator == Integrator::gear5) return;  // advance() steps it one by one
  const bool clamp = model_.contact.clamp_attraction;
  const bool predict = model_.integrator == Integrator::verlet;
  using Run = void (Simulation::*)(std::uint64_t);
  static const Run table[2][2][2] = {
      {{&Simulation::run_fast<false, false, false>, &Simulation::run_fast<false, false, true>},
       {&Simulation::run_fast<false, true, false>, &Simulation::run_fast<false, true, true>}},
      {{&Simulation::run_fast<true, false, false>, &Simulation::run_fast<true, false, true>},
       {&Simulation::run_fast<true, true, false>, &Simulation::run_fast<true, true, true>}}};
  run_fn_ = table[clamp][bottom][predict];
}

// The advance's plan, the table laid out for it, the threads' barrier (one thread; the
// others wait at the implicit barrier after).
void Simulation::begin_advance(std::size_t threads) {
  shares_.resize(threads);
  meet_.reset(threads);
  shared_done_.reset(threads);
  sums_.use_sets(threads);
  plan_ = plan(threads);
  if (plan_.swept())
    plan_sweep(threads);
  else
    unsweep();
  split_pairs(threads);
  if (plan_.bounded)
    start_bound();
  else
    bound_.forget();
}

// Disk ranges by the threads' shares of the free disks (the wall disks at the end are
// placed by the wall stage, not drifted or gathered), each starting at a multiple of
// kRangeAlign; taken again after a rebuild renumbered them or the shares changed.
void Simulation::take_range(Worker& w) const {
  w.d0 = slot_cut(w.tid, w.threads);
  w.d1 = slot_cut(w.tid + 1, w.threads);
}

// The threads' pairs (pair_split.hpp) for their disk ranges as they are now, when the
// step is unswept (a sweep splits its pairs its own way).
void Simulation::split_pairs(std::size_t threads) {
  if (plan_.swept()) return;
  std::vector<std::size_t> cut(threads + 1);
  for (std::size_t t = 0; t <= threads; ++t) cut[t] = slot_cut(t, threads);
  split_.split(list_, sums_.terms().live, cut);
}

// Meet: what the thread's drift measured, published for every thread, then the barrier.
// Between its arrival and its wait the thread computes the first of the next step's pairs
// that touch only its own lines (up to PairSplit::ahead_end), so that it waits only for
// what another thread has not yet done: the same pairs, from the same hot lines, as it
// would compute after the meet. Not when something at the meet may change which pairs are
// its own (a rebalancing) or what they read (an after_each); a rebuild at the meet lays out
// a new table, and what was computed ahead goes with the old one (w.ahead false); the
// rebuild waits at a full barrier first, for every thread's ahead part to end.
template <bool kClampAttraction>
void Simulation::meet_after_drift(Worker& w, std::uint64_t step) {
  moved_[w.tid * kFlagStride] = w.moved ? 1 : 0;
  reach_[w.tid * kReachStride] = w.fastest2;
  meet_.arrive(w.tid);
  w.ahead = w.threads > 1 && !plan_.swept() && after_each_ == nullptr &&
            step % kRebalanceEvery != 0;
  if (w.ahead)
    pair_pass_best<kClampAttraction>(plan_.kernels, model_.contact, hot_.data(), list_,
                                     split_.shared_end(w.tid), split_.ahead_end(w.tid),
                                     sums_.terms(w.tid));
  shares_.add_busy(w.tid, now_us() - w.busy_from);
  meet_.wait_for_others(w.tid);
}

void Simulation::rebalance(Worker& w) {
#pragma omp single
  {
    shares_.rebalance();
    if (sweep_.active()) plan_sweep(w.threads);  // its groups by the new shares
    split_pairs(w.threads);
  }  // implicit barrier
  take_range(w);
}

// The list test: whether a wall disk (moved_far, tested as the walls move) or a free disk
// moved more than half the skin since the last build. For the free disks, `travel` bounds
// that distance: the farthest one's when last measured, plus dt times each step's largest
// speed since. Their distances are measured again only when it nears half the skin, so the
// list is rebuilt at the very steps a test of every disk at every step would give. Every
// thread reads the same flags and speeds, so all take the same branches (an OR and a max:
// order-free). all_fastest2: the largest |v(t+dt/2)|^2 of every thread's disks.
bool Simulation::list_stale(Worker& w, double& all_fastest2) {
  bool stale = false;
  all_fastest2 = 0.0;
  for (std::size_t t = 0; t < w.threads; ++t) {
    stale |= moved_[t * kFlagStride] != 0;
    all_fastest2 = std::max(all_fastest2, reach_[t * kReachStride]);
  }
  w.travel += model_.dt_s * std::sqrt(all_fastest2);
  if (stale || w.travel <= kMeasureAt * half_skin()) return stale;
  DiskState& s = state_.disks;
  if (plan_.one_pass()) stages::sync_positions(disk_arrays(), hot_.data(), w.d0, w.d1);
  reach_[w.tid * kReachStride + 1] = list_.farthest2(s.x.data(), s.y.data(), w.d0, w.d1);
  meet_.wait(w.tid);
  double far2 = 0.0;
  for (std::size_t t = 0; t < w.threads; ++t) far2 = std::max(far2, reach_[t * kReachStride + 1]);
  w.travel = std::sqrt(far2);
  return far2 > list_.limit2();
}

// The rebuild: every disk's position, the slots renumbered in space now and then, the
// cells scanned by all threads, then the plan for the new list and its table.
void Simulation::rebuild(Worker& w) {
  DiskState& s = state_.disks;
  w.travel = 0.0;
  w.ahead = false;
  if (plan_.one_pass()) stages::sync_positions(disk_arrays(), hot_.data(), w.d0, w.d1);
  // Before one thread renumbers and bins them: every disk's position, and no thread still
  // computing its next pairs ahead on the old list (meet_after_drift).
#pragma omp barrier
#pragma omp single
  {
    if (renumber_ && list_.rebuilds() >= next_renumber_) renumber_in_space();
    list_.begin_build(slot_props_, s, w.threads, order_.id.data());
  }  // implicit barrier
  take_range(w);
  list_.scan(slot_props_, s, w.tid, w.threads);
#pragma omp barrier
#pragma omp single
  {
    list_.finish_build();
    note_partners();
    sweep_.forget();  // the list's own layout again
    plan_ = plan(w.threads);
    if (plan_.swept())
      plan_sweep(w.threads);
    else
      reset_sums();
    split_pairs(w.threads);
  }  // implicit barrier
}

// The schedule's inputs of the one pass, from the table as it is laid out now.
stages::FinishInputs Simulation::finish_inputs(const SumRows& rows) {
  return {sums_.values(),
          rows,
          sums_.counts(),
          slot_props_.kind.data(),
          slot_props_.mass_kg.data(),
          plan_.by_class ? &classes_ : nullptr,
          model_.bottom,
          model_.dt_s};
}

// The one pass of runs [from, to) (when `last`, their gather and kick alone); the largest
// |v(t+dt/2)|^2 it gives.
template <bool kBottomFriction, bool kPredict>
double Simulation::finish_runs(const SweepPlan::Run* from, const SweepPlan::Run* to, bool last,
                               const stages::DiskArrays& arrays, const stages::FinishInputs& in) {
  double fastest2 = 0.0;
  for (const SweepPlan::Run* r = from; r != to; ++r) {
    if (last)
      stages::gather_kick<kBottomFriction>(plan_.kernels, arrays, hot_.data(), in.table, in.rows,
                                           in.kind, in.mass, in.bottom, in.dt, r->begin, r->end);
    else
      fastest2 = std::max(fastest2, stages::finish<kPredict, kBottomFriction>(
                                        plan_.kernels, arrays, hot_.data(), in, r->begin, r->end));
  }
  return fastest2;
}
#define SHEARCELL_FINISH_RUNS(B, P)                                                           \
  template double Simulation::finish_runs<B, P>(const SweepPlan::Run*, const SweepPlan::Run*, \
                                                bool, const stages::DiskArrays&,              \
                                                const stages::FinishInputs&);
SHEARCELL_FINISH_RUNS(false, false)
SHEARCELL_FINISH_RUNS(false, true)
SHEARCELL_FINISH_RUNS(true, false)
SHEARCELL_FINISH_RUNS(true, true)
#undef SHEARCELL_FINISH_RUNS

// Thread tid's sweep (sweep_plan.hpp): its pairs a chunk at a time, each chunk followed by
// the one pass of the groups whose last pair was in it; deepest (or null): raised to the
// deepest overlap.
template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
double Simulation::sweep_pairs(std::size_t tid, bool last, const stages::DiskArrays& arrays,
                               const stages::FinishInputs& in, double* deepest) {
  double fastest2 = 0.0;
  const std::size_t begin = sweep_.pair_begin(tid), end = sweep_.pair_end(tid);
  SumTerms terms = sums_.terms(tid);
  terms.deepest = deepest;
  for (std::size_t c = sweep_.first_chunk(tid); c < sweep_.last_chunk(tid); ++c) {
    const std::size_t p0 = std::max(begin, c * sweep_.chunk());
    const std::size_t p1 = std::min(end, (c + 1) * sweep_.chunk());
    pair_pass_best<kClampAttraction>(plan_.kernels, model_.contact, hot_.data(), list_, p0, p1,
                                     terms);
    fastest2 =
        std::max(fastest2, finish_runs<kBottomFriction, kPredict>(
                               sweep_.runs(tid, c), sweep_.runs_end(tid, c), last, arrays, in));
  }
  return fastest2;
}

// Two passes or one pass (step_plan.hpp) of step `step`: the pair pass of the thread's
// pairs, those that touch other threads' lines first (pair_split.hpp); once every thread
// has computed those, the gather and second kick of its disks, and unless it is the last
// step the walls and the next step's kick and drift (in one pass over the disks for the
// one pass).
template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
void Simulation::unswept_step(Worker& w, std::uint64_t step, bool last, double all_fastest2) {
  const stages::DiskArrays arrays = disk_arrays();
  const Kernels k = plan_.kernels;
  const std::size_t p0 = split_.begin(w.tid), shared = split_.shared_end(w.tid);
  const std::size_t p1 = split_.end(w.tid);
  w.busy_from = now_us();
  double deepest = 0.0;
  SumTerms terms = sums_.terms(w.tid);
  if (plan_.bounded) {
    bound_.begin_step(std::sqrt(all_fastest2));
    terms.deepest = &deepest;
  }
  pair_pass_best<kClampAttraction>(k, model_.contact, hot_.data(), list_, p0, shared, terms);
  shared_done_.arrive(w.tid);
  pair_pass_best<kClampAttraction>(k, model_.contact, hot_.data(), list_,
                                   w.ahead ? split_.ahead_end(w.tid) : shared, p1, terms);
  if (plan_.bounded) bound_.end_step(deepest);
  if (step % kSortPairsEvery == 0) {
    list_.sort_blocks(terms.live, p0, shared);
    list_.sort_blocks(terms.live, shared, p1);
  }
  shares_.add_busy(w.tid, now_us() - w.busy_from);
  shared_done_.wait_for_others(w.tid);
  w.busy_from = now_us();
  const SumRows rows = SumRows::packed(list_.sum_rows().data());
  if (!plan_.one_pass() || last)
    stages::gather_kick<kBottomFriction>(k, arrays, hot_.data(), sums_.values(), rows,
                                         slot_props_.kind.data(), slot_props_.mass_kg.data(),
                                         model_.bottom, model_.dt_s, w.d0, w.d1);
  if (after_each_ != nullptr) end_of_step(w);
  if (last) return;
  w.moved = w.walls && move_wall_disks(step + 2);
  if (plan_.one_pass())
    w.fastest2 = stages::finish<kPredict, kBottomFriction>(k, arrays, hot_.data(),
                                                           finish_inputs(rows), w.d0, w.d1);
  else
    w.fastest2 = stages::kick_drift_best<kPredict>(k, arrays, hot_.data(), model_.dt_s, w.d0, w.d1);
}

// advance's after_each, once every thread's gather has ended the step (two passes: the
// disks' arrays then hold it), on the walls' thread, before any thread begins the next.
void Simulation::end_of_step(Worker& w) {
  meet_.wait(w.tid);
  if (w.walls) (*after_each_)(*this);  // the thread that moves the walls next
  meet_.wait(w.tid);
}

// The swept step (sweep_plan.hpp) from step `step`, or up to kSweepSteps steps in one sweep
// (simulation_paired.cpp), as many as no disk can move half the skin before the last of
// them and no rebalancing falls within; `left`: the advance's steps from this one on.
// Returns how many steps it took.
template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
std::uint64_t Simulation::swept_step(Worker& w, std::uint64_t step, std::uint64_t left,
                                     double all_fastest2) {
  const stages::DiskArrays arrays = disk_arrays();
  const stages::FinishInputs in = finish_inputs(sweep_.rows());
  const bool last = left == 1;
  w.busy_from = now_us();
  if (plan_.bounded) bound_.begin_step(std::sqrt(all_fastest2));
  SweptSteps several;
  several.count = 1;
  if (plan_.bounded && !last && sweep_.pairs_steps()) {
    const auto most = static_cast<int>(std::min<std::uint64_t>(kSweepSteps, left));
    while (several.count < most &&
           (step + static_cast<std::uint64_t>(several.count)) % kRebalanceEvery != 0 &&
           w.travel + bound_.drifts(several.count) <= kMeasureAt * half_skin())
      ++several.count;
    if (several.count > 1) several.count = 1 + stage_walls(step + 2, several.count - 1);
  }
  if (several.count > 1)
    return several_steps<kClampAttraction, kBottomFriction, kPredict>(w, step, left, several);
  double deepest = 0.0;
  w.fastest2 = sweep_pairs<kClampAttraction, kBottomFriction, kPredict>(
      w.tid, last, arrays, in, plan_.bounded ? &deepest : nullptr);
  if (plan_.bounded) bound_.end_step(deepest);
  if (step % kSortPairsEvery == 0)
    list_.sort_blocks(sums_.terms(w.tid).live, sweep_.pair_begin(w.tid), sweep_.pair_end(w.tid));
  shares_.add_busy(w.tid, now_us() - w.busy_from);
  meet_.wait(w.tid);
  w.busy_from = now_us();
  // The groups another thread's pairs touch, after the threads meet; the walls then.
  const std::vector<SweepPlan::Run>& after = sweep_.runs_after(w.tid);
  w.fastest2 =
      std::max(w.fastest2, finish_runs<kBottomFriction, kPredict>(
                               after.data(), after.data() + after.size(), last, arrays, in));
  if (!last) w.moved = w.walls && move_wall_disks(step + 2);
  return 1;
}

// `several.count` steps in one sweep from step `step` (one thread), the bound and the
// travel carried through each.
template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
std::uint64_t Simulation::several_steps(Worker& w, std::uint64_t step, std::uint64_t left,
                                        SweptSteps& several) {
  const int m = several.count;
  const bool last = static_cast<std::uint64_t>(m) == left;
  sweep_steps<kClampAttraction, kBottomFriction, kPredict>(last, disk_arrays(),
                                                           finish_inputs(sweep_.rows()), several);
  bool sort = false;
  for (int j = 0; j < m; ++j) {
    bound_.end_step(several.deepest[j]);
    sort |= (step + static_cast<std::uint64_t>(j)) % kSortPairsEvery == 0;
    if (j + 1 == m) break;
    bound_.begin_step(std::sqrt(several.fastest[j]));
    w.travel += model_.dt_s * std::sqrt(several.fastest[j]);
  }
  if (sort)
    list_.sort_blocks(sums_.terms(w.tid).live, sweep_.pair_begin(w.tid), sweep_.pair_end(w.tid));
  paired_ += static_cast<std::uint64_t>(m);
  w.fastest2 = several.fastest[m - 1];
  const auto taken = static_cast<std::uint64_t>(m);
  if (!last) w.moved = w.walls && move_wall_disks(step + taken + 1);
  return taken;
}

// `steps` velocity-Verlet steps in one parallel region: the first step's kick and drift,
// then each step's stages (this file's head); each step's forces end with the next step's
// kick and drift, the last step's with its gather and kick alone.
template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
void Simulation::run_fast(std::uint64_t steps) {
  const std::uint64_t first = state_.step;
  moved_.assign(static_cast<std::size_t>(omp_get_max_threads()) * kFlagStride, 0);
  reach_.assign(static_cast<std::size_t>(omp_get_max_threads()) * kReachStride, 0.0);
#pragma omp parallel
  {
    Worker w;
    w.threads = static_cast<std::size_t>(omp_get_num_threads());
    w.tid = static_cast<std::size_t>(omp_get_thread_num());
    w.walls = w.tid + 1 == w.threads;
#pragma omp single
    begin_advance(w.threads);  // implicit barrier
    take_range(w);
    w.busy_from = now_us();
    w.moved = w.walls && move_wall_disks(first + 1);
    w.fastest2 = stages::kick_drift_best<kPredict>(plan_.kernels, disk_arrays(), hot_.data(),
                                                   model_.dt_s, w.d0, w.d1);
    for (std::uint64_t k = 0; k < steps;) {
      const std::uint64_t step = first + k;
      meet_after_drift<kClampAttraction>(w, step);
      if (step % kRebalanceEvery == 0) rebalance(w);
      double all_fastest2;
      if (list_stale(w, all_fastest2)) rebuild(w);
      if (plan_.swept()) {
        k += swept_step<kClampAttraction, kBottomFriction, kPredict>(w, step, steps - k,
                                                                     all_fastest2);
      } else {
        unswept_step<kClampAttraction, kBottomFriction, kPredict>(w, step, k + 1 == steps,
                                                                  all_fastest2);
        ++k;
      }
    }
    // The last drift is behind the last step's first barrier; every disk is in some range.
    if (plan_.one_pass()) stages::sync_positions(disk_arrays(), hot_.data(), w.d0, w.d1);
  }
  state_.step = first + steps - 1;
  finish_step();
}

}  // namespace shearcell
