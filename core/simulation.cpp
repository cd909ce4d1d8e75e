#include "simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "integrator_stages.hpp"

namespace shearcell {
namespace {

constexpr std::size_t kFlagStride = 64;
constexpr std::size_t kReachStride = 8;  // doubles: a cache line per thread
// The fraction of half the skin that the free disks' travel bound may reach before their
// distances from the anchors are measured: far more margin than the bound's own rounding
// (relative 1e-16 per step) needs.
constexpr double kMeasureAt = 0.99;
// The threads' disk ranges start at a multiple of 8 slots: a cache line of each per-disk
// array of doubles (they start on lines), so that no line is written by two threads and
// the eight-lane loads and stores never straddle two lines; also a group of the sum table.
constexpr std::size_t kRangeAlign = 8;
static_assert(kRangeAlign % kSumLanes == 0);
// Steps between rebalancings of the threads' shares (thread_shares.hpp).
constexpr std::uint64_t kRebalanceEvery = 128;
// Steps between re-sorts of the pairs by touching (NeighbourList::sort_blocks).
constexpr std::uint64_t kSortPairsEvery = 64;
// The pair pass counts each group's live terms, and the one pass reads the sum table only
// where they are, when fewer than one listed pair in kSparseSums touched at the rebuild:
// a packing mostly at rest (a large cell far from its wheel). Speed only, never bits.
constexpr std::size_t kSparseSums = 20;
// Cells from this many free disks per thread of the step take the swept step
// (sweep_plan.hpp) when their table is not sparse: a thread's part of the table, about 120
// bytes a disk, then outgrows what this project's VM caches for it. Speed only, never bits.
// Measured there at rest (configs/scaling/*_slow.toml; bench, swept/one pass, twice each):
// 1 thread, 29,210 free disks 1.05, 1.08, 0.99, 1.01; 58,420 0.94, 0.95, 0.88, 0.82; 97,367
// 0.70, 0.72; 292,100 0.77 on 2 threads, but 97,367 on 2 threads (48,700 each) 1.05, 1.05
// and 58,420 1.07, 1.16: two threads each have a cache of their own.
constexpr std::size_t kSweepFromPerThread = 55000;

Passes passes_setting = Passes::by_size;
Sweeps sweeps_setting = Sweeps::by_size;
std::size_t sweep_chunk = SweepPlan::kChunk;

}  // namespace

void set_passes(Passes p) { passes_setting = p; }
void set_sweeps(Sweeps s, std::size_t chunk) {
  sweeps_setting = s;
  sweep_chunk = chunk;
}
bool takes_one_pass(std::size_t free_disks) {
  switch (passes_setting) {
    case Passes::one: return true;
    case Passes::two: return false;
    case Passes::by_size: break;
  }
  return free_disks >= (kernels() >= Kernels::avx512 ? kOnePassFrom : kOnePassFromAvx2);
}

Simulation::Simulation(Model model, DiskProperties props, WallGeometry walls, State state)
    : model_(model),
      props_(std::move(props)),
      walls_(std::move(walls)),
      state_(std::move(state)),
      slot_props_(props_),
      list_(model.skin_m) {
  classes_.assign(slot_props_);
  const std::size_t n = props_.size();
  if (state_.disks.size() != n) throw std::invalid_argument("state and disk properties differ in size");
  for (std::size_t d = 0; d < n; ++d)
    if (is_mobile(props_.kind[d])) mobile_.push_back(static_cast<std::uint32_t>(d));
  mobile_slots_ = mobile_;
  order_.reset(n);
  renumbered_ = n;
  for (const auto* ids : {&walls_.wheel_ids, &walls_.ring_ids})
    for (const std::uint32_t d : *ids) {
      if (!mobile_.empty() && d < mobile_.back())
        throw std::invalid_argument("wall disks must be numbered after every free disk");
      renumbered_ = std::min<std::size_t>(renumbered_, d);
    }
  // The kernel is assembled once: a term that is off is not in the loop (SPEC.md §6).
  select_step(model_.bottom.enabled());
  place_wall_disks(walls_, state_.walls, state_.disks);
  if (model_.integrator == Integrator::gear5 && state_.disks.gear.empty()) start_gear();
  const DiskState& s = state_.disks;
  hot_.resize(n);
  for (std::size_t d = 0; d < n; ++d)
    hot_[d] = {s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d]};
  // The slots in space from the start, as after a rebuild: a state restored from a
  // checkpoint (by id) would otherwise be stepped with its neighbours scattered in memory
  // until its first rebuild (at 300k, a hundred steps or more). gear5 keeps id order.
  if (model_.integrator != Integrator::gear5) renumber_in_space();
  list_.build(slot_props_, state_.disks, order_.id.data());
  reset_sums();
  note_partners();
}

const State& Simulation::state() const {
  if (!view_fresh_) {
    // Every field of State; the disks from slots to ids.
    view_.step = state_.step;
    view_.time_s = state_.time_s;
    view_.phase = state_.phase;
    view_.rng = state_.rng;
    view_.walls = state_.walls;
    disks_by_id(state_.disks, order_, view_.disks);
    view_fresh_ = true;
  }
  return view_;
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> Simulation::listed_pairs() const {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs(list_.pair_count());
  for (std::size_t k = 0; k < pairs.size(); ++k)
    pairs[k] = {order_.id[list_.pair_i()[k]], order_.id[list_.pair_j()[k]]};
  return pairs;
}

// Slot k takes what slot from[k] held, in every per-slot array.
void Simulation::renumber_slots(const std::vector<std::uint32_t>& from) {
  renumber(state_.disks, from);
  renumber(slot_props_, from);
  classes_.assign(slot_props_);
  renumber(hot_, from);
  order_.renumber(from);
  mobile_slots_.clear();
  for (std::size_t k = 0; k < slot_props_.size(); ++k)
    if (is_mobile(slot_props_.kind[k])) mobile_slots_.push_back(static_cast<std::uint32_t>(k));
}

// At construction and then at every kRenumberEvery-th rebuild: the slots below every wall
// disk in cell order. Between rebuilds a disk moves half a skin at most, so the order decays
// slowly, and renumbering (some twenty arrays moved) costs about a step. The arrays keep
// their addresses.
void Simulation::renumber_in_space() {
  constexpr std::uint64_t kRenumberEvery = 32;
  if (renumbered_ == 0) return;  // no free disk
  renumber_slots(list_.cell_order(slot_props_, state_.disks, renumbered_));
  next_renumber_ = list_.rebuilds() + kRenumberEvery;
}

void Simulation::restore_id_order() {
  if (order_.is_identity()) return;
  renumber_slots(std::vector<std::uint32_t>(order_.slot.begin(),
                                            order_.slot.begin() + static_cast<std::ptrdiff_t>(renumbered_)));
  list_.build(slot_props_, state_.disks, order_.id.data());
  reset_sums();
  note_partners();
}

// A table for the list just built: +0.0 in the rows' unused lanes, which no pair writes.
void Simulation::reset_sums() {
  sweep_.forget();
  sums_.reset(list_.sum_table_size(), list_.pair_count(), sparse_sums() ? list_.sum_groups() : 0);
}

std::size_t Simulation::slot_cut(std::size_t t, std::size_t threads) const {
  const std::size_t m = mobile_slots_.size();
  if (m == 0 || t == 0) return 0;
  if (t == threads) return mobile_slots_[m - 1] + 1;
  const auto k = static_cast<std::size_t>(static_cast<double>(m) * shares_.cut(ThreadShares::disks, t));
  return mobile_slots_[std::min(k, m - 1)] / kRangeAlign * kRangeAlign;
}

// (A swept table is never counted: the plan lays it out without the groups' counts.)
bool Simulation::wants_sweep(bool one_pass, std::size_t threads) const {
  if (!one_pass) return false;
  switch (sweeps_setting) {
    case Sweeps::always: return true;
    case Sweeps::never: return false;
    case Sweeps::by_size: break;
  }
  return !sparse_sums() && mobile_slots_.size() >= kSweepFromPerThread * threads;
}

bool Simulation::sparse_sums() const {
  return list_.touching_at_build() * kSparseSums < list_.pair_count();
}

// The table laid out for a sweep by `threads` threads by their shares, all +0.0 and no
// pair live (the table is all +0.0 between steps anyway, each one pass clearing what it
// read, but for the rows no one reads); nothing to do when it is laid out so already (for
// as many steps a sweep). Where it cannot be, the list's own layout.
void Simulation::plan_sweep(std::size_t threads) {
  std::vector<std::size_t> cut(threads + 1);
  for (std::size_t t = 0; t <= threads; ++t) cut[t] = slot_cut(t, threads);
  const bool several = takes_several(threads);
  if (sweep_.active() && sweep_.slot_cut() == cut && sweep_.pairs_steps() == several) return;
  if (sweep_.plan(list_, cut, sweep_chunk, several)) {
    sums_.reset(sweep_.table_size(), list_.pair_count(), 0);
    tables_.resize(sweep_.pairs_steps() ? kSweepSteps - 1 : 0);
    for (SumTable& t : tables_) t.reset(sweep_.table_size(), 0, 0);
  } else {
    sweep_.unplan(list_);
    reset_sums();
  }
}

void Simulation::unsweep() {
  if (!sweep_.active()) return;
  sweep_.unplan(list_);
  reset_sums();
}

void Simulation::use_reference_forces(bool on) {
  if (on) restore_id_order();
  reference_ = on;
}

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

void Simulation::force_bottom_friction_term() {
  select_step(true);
}

void Simulation::compute_initial_forces() {
  view_fresh_ = false;
  fast_forces(model_, slot_props_, list_, state_.disks);
  if (model_.integrator == Integrator::gear5) start_gear();
}

void Simulation::advance(std::uint64_t steps) {
  if (model_.integrator == Integrator::gear5)
    for (std::uint64_t k = 0; k < steps; ++k) step_gear();
  else if (reference_)
    for (std::uint64_t k = 0; k < steps; ++k) step_reference();
  else if (steps > 0)
    (this->*run_fn_)(steps);
}

void Simulation::move_walls() {
  if (walls_.empty()) return;
  advance_walls(state_.walls, state_.step + 1, model_.dt_s);
  place_wall_disks(walls_, state_.walls, state_.disks);
}

// The walls to next_step (the walls' own state counts their angle step by step) and their
// disks into the hot lines; whether one moved half the skin since the last rebuild.
// The ring's disks only when the ring's radius or velocity changed: a still ring's
// positions and hot lines already hold what placing it again would write, and a ring disk
// that has not moved cannot have moved far.
bool Simulation::move_wall_disks(std::uint64_t next_step) {
  if (walls_.empty()) return false;
  DiskState& s = state_.disks;
  const auto refresh = [&](const std::vector<std::uint32_t>& ids) {
    bool moved = false;
    for (const std::uint32_t d : ids) {
      hot_[d] = {s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d]};
      moved |= list_.moved_far(d, s.x[d], s.y[d]);
    }
    return moved;
  };
  advance_walls(state_.walls, next_step, model_.dt_s);
  place_wheel_disks(walls_, state_.walls, s);
  bool moved = refresh(walls_.wheel_ids);
  if (!ring_in_hot(state_.walls)) {
    place_ring_disks(walls_, state_.walls, s);
    moved |= refresh(walls_.ring_ids);
    ring_hot_[0] = state_.walls.ring_radius_m;
    ring_hot_[1] = state_.walls.ring_velocity_m_s;
    ring_in_hot_ = true;
  }
  return moved;
}

// Whether the ring's disks and hot lines hold the ring `w` places: its radius and velocity,
// by their bits (also those of 0.0).
bool Simulation::ring_in_hot(const WallState& w) const {
  const double ring[2] = {w.ring_radius_m, w.ring_velocity_m_s};
  return ring_in_hot_ && std::memcmp(ring, ring_hot_, sizeof ring) == 0;
}

stages::DiskArrays Simulation::disk_arrays() {
  DiskState& s = state_.disks;
  return {s.x.data(),  s.y.data(),      s.vx.data(),     s.vy.data(),
          s.angle.data(), s.spin.data(), s.fx.data(),     s.fy.data(),
          s.torque.data(), slot_props_.inv_mass.data(), slot_props_.inv_inertia.data()};
}

void Simulation::finish_step() {
  view_fresh_ = false;
  ++state_.step;
  state_.time_s = static_cast<double>(state_.step) * model_.dt_s;
}

// The one pass of runs [from, to) (when `last`, their gather and kick alone); the largest
// |v(t+dt/2)|^2 it gives.
template <bool kBottomFriction, bool kPredict>
double Simulation::finish_runs(const SweepPlan::Run* from, const SweepPlan::Run* to, bool last,
                               const stages::DiskArrays& arrays, const stages::FinishInputs& in) {
  double fastest2 = 0.0;
  for (const SweepPlan::Run* r = from; r != to; ++r) {
    if (last)
      stages::gather_kick<kBottomFriction>(arrays, hot_.data(), in.table, in.rows, in.kind, in.mass,
                                           in.bottom, in.dt, r->begin, r->end);
    else
      fastest2 = std::max(fastest2, stages::finish<kPredict, kBottomFriction>(arrays, hot_.data(), in,
                                                                              r->begin, r->end));
  }
  return fastest2;
}
template double Simulation::finish_runs<false, false>(const SweepPlan::Run*, const SweepPlan::Run*, bool,
                                                      const stages::DiskArrays&, const stages::FinishInputs&);
template double Simulation::finish_runs<false, true>(const SweepPlan::Run*, const SweepPlan::Run*, bool,
                                                     const stages::DiskArrays&, const stages::FinishInputs&);
template double Simulation::finish_runs<true, false>(const SweepPlan::Run*, const SweepPlan::Run*, bool,
                                                     const stages::DiskArrays&, const stages::FinishInputs&);
template double Simulation::finish_runs<true, true>(const SweepPlan::Run*, const SweepPlan::Run*, bool,
                                                    const stages::DiskArrays&, const stages::FinishInputs&);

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
    pair_pass_best<kClampAttraction>(model_.contact, hot_.data(), list_, p0, p1, terms);
    fastest2 = std::max(fastest2, finish_runs<kBottomFriction, kPredict>(
                                      sweep_.runs(tid, c), sweep_.runs_end(tid, c), last, arrays, in));
  }
  return fastest2;
}

// `steps` velocity-Verlet steps in one parallel region. Each thread keeps a range of disks;
// between the stages that read other threads' disks (the pair pass reads every hot line,
// the gather every pair) the threads meet at a barrier (meet_, spin_barrier.hpp; the rare
// rebuilds and rebalancings use OpenMP's).
template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
void Simulation::run_fast(std::uint64_t steps) {
  DiskState& s = state_.disks;
  const stages::DiskArrays arrays = disk_arrays();
  const double dt = model_.dt_s;
  const std::uint64_t first = state_.step;
  HotDisk* hot = hot_.data();
  const double* mass = slot_props_.mass_kg.data();
  moved_.assign(static_cast<std::size_t>(omp_get_max_threads()) * kFlagStride, 0);
  reach_.assign(static_cast<std::size_t>(omp_get_max_threads()) * kReachStride, 0.0);
  // A large cell's arrays do not stay in cache from the gather to the drift: one pass.
  const bool one_pass = takes_one_pass(mobile_slots_.size());

#pragma omp parallel
  {
    const auto threads = static_cast<std::size_t>(omp_get_num_threads());
    const auto tid = static_cast<std::size_t>(omp_get_thread_num());
#pragma omp single
    {
      shares_.resize(threads);
      meet_.reset(threads);
      sums_.use_sets(threads);
      if (!wants_sweep(one_pass, threads))
        unsweep();
      else
        plan_sweep(threads);
      if (takes_several(threads))
        start_bound();
      else
        bound_.forget();
    }  // implicit barrier
    // One thread bounds each step's drift (step_bound.hpp), so that a sweep may take several.
    const bool bounded = takes_several(threads);
    // Disk ranges by the threads' shares of the free disks (the wall disks at the end are
    // placed by the wall stage, not drifted or gathered), each starting at a multiple of
    // kRangeAlign; taken again after a rebuild renumbered them or the shares changed.
    const auto bound = [&](std::size_t t) { return slot_cut(t, threads); };
    const auto pair_bound = [&](std::size_t t, std::size_t np) -> std::size_t {
      if (t == threads) return np;
      return std::min(np, static_cast<std::size_t>(static_cast<double>(np) *
                                                   shares_.cut(ThreadShares::pairs, t)));
    };
    const auto now_us = [] {
      return std::chrono::duration<double, std::micro>(
                 std::chrono::steady_clock::now().time_since_epoch())
          .count();
    };
    double busy_from = now_us();
    std::size_t d0 = bound(tid), d1 = bound(tid + 1);
    // The last thread moves the walls: their disks come after every free disk, so no other
    // thread touches them while it does.
    const bool walls = tid + 1 == threads;

    // When to rebuild: when a wall disk (moved_far, tested as the walls move) or a free disk
    // moved more than half the skin since the last build. For the free disks, `travel`
    // bounds that distance: the farthest one's when last measured, plus dt times each
    // step's largest speed since. Their distances are measured again only when it nears
    // half the skin, so the list is rebuilt at the very steps a test of every disk at every
    // step would give. Every thread computes the same travel from the same numbers.
    double travel = std::numeric_limits<double>::infinity();  // not known yet: measure
    const double half_skin = std::sqrt(list_.limit2());

    // The first step's kick_drift; each later one follows the gather of the step before.
    bool moved = walls && move_wall_disks(first + 1);
    double fastest2 = stages::kick_drift_best<kPredict>(arrays, hot, dt, d0, d1);
    for (std::uint64_t k = 0; k < steps; ++k) {
      moved_[tid * kFlagStride] = moved ? 1 : 0;
      reach_[tid * kReachStride] = fastest2;
      shares_.add_busy(ThreadShares::disks, tid, now_us() - busy_from);
      meet_.wait(tid);
      if ((first + k) % kRebalanceEvery == 0) {
#pragma omp single
        {
          shares_.rebalance();
          if (sweep_.active()) plan_sweep(threads);  // its groups by the new shares
        }  // implicit barrier
        d0 = bound(tid);
        d1 = bound(tid + 1);
      }
      // Every thread reads the same flags and speeds, so all take the same branches (an OR
      // and a max: order-free). They are written again only after the barrier behind the
      // pair pass.
      bool stale = false;
      double all_fastest2 = 0.0;
      for (std::size_t t = 0; t < threads; ++t) {
        stale |= moved_[t * kFlagStride] != 0;
        all_fastest2 = std::max(all_fastest2, reach_[t * kReachStride]);
      }
      travel += dt * std::sqrt(all_fastest2);
      if (!stale && travel > kMeasureAt * half_skin) {
        if (one_pass) stages::sync_positions(arrays, hot, d0, d1);
        reach_[tid * kReachStride + 1] = list_.farthest2(s.x.data(), s.y.data(), d0, d1);
        meet_.wait(tid);
        double far2 = 0.0;
        for (std::size_t t = 0; t < threads; ++t) far2 = std::max(far2, reach_[t * kReachStride + 1]);
        stale = far2 > list_.limit2();
        travel = std::sqrt(far2);
      }
      if (stale) {
        travel = 0.0;
        if (one_pass) {  // every disk's position, before one thread renumbers and bins them
          stages::sync_positions(arrays, hot, d0, d1);
#pragma omp barrier
        }
#pragma omp single
        {
          if (renumber_ && list_.rebuilds() >= next_renumber_) renumber_in_space();
          list_.begin_build(slot_props_, s, threads, order_.id.data());
        }  // implicit barrier
        d0 = bound(tid);
        d1 = bound(tid + 1);
        list_.scan(slot_props_, s, tid, threads);
#pragma omp barrier
#pragma omp single
        {
          list_.finish_build();
          note_partners();
          sweep_.forget();  // the list's own layout again
          if (wants_sweep(one_pass, threads))
            plan_sweep(threads);
          else
            reset_sums();
        }  // implicit barrier
      }

      if (sweep_.active()) {
        // The pair pass and the one pass in one sweep; the groups another thread's pairs
        // touch after the threads meet, and the walls then.
        const stages::FinishInputs in{sums_.values(), sweep_.rows(), sums_.counts(),
                                      slot_props_.kind.data(), mass,
                                      classes_.usable() ? &classes_ : nullptr, model_.bottom, dt};
        const bool last = k + 1 == steps;
        busy_from = now_us();
        if (bounded) bound_.begin_step(std::sqrt(all_fastest2));
        // Up to kSweepSteps steps in this sweep (simulation_paired.cpp), as many as no disk
        // can move half the skin before the last of them and no rebalancing falls within.
        SweptSteps several;
        several.count = 1;
        if (bounded && !last && sweep_.pairs_steps()) {
          const auto most = static_cast<int>(std::min<std::uint64_t>(kSweepSteps, steps - k));
          while (several.count < most && (first + k + static_cast<std::uint64_t>(several.count)) % kRebalanceEvery != 0 &&
                 travel + bound_.drifts(several.count) <= kMeasureAt * half_skin)
            ++several.count;
          if (several.count > 1) several.count = 1 + stage_walls(first + k + 2, several.count - 1);
        }
        if (several.count > 1) {
          const int m = several.count;
          const bool last_m = k + static_cast<std::uint64_t>(m) == steps;
          sweep_steps<kClampAttraction, kBottomFriction, kPredict>(last_m, arrays, in, several);
          bool sort = false;
          for (int j = 0; j < m; ++j) {
            bound_.end_step(several.deepest[j]);
            sort |= (first + k + static_cast<std::uint64_t>(j)) % kSortPairsEvery == 0;
            if (j + 1 == m) break;
            bound_.begin_step(std::sqrt(several.fastest[j]));
            travel += dt * std::sqrt(several.fastest[j]);
          }
          if (sort) list_.sort_blocks(sums_.terms(tid).live, sweep_.pair_begin(tid), sweep_.pair_end(tid));
          paired_ += static_cast<std::uint64_t>(m);
          k += static_cast<std::uint64_t>(m - 1);
          fastest2 = several.fastest[m - 1];
          if (last_m) break;
          moved = walls && move_wall_disks(first + k + 2);
          continue;
        }
        double deepest = 0.0;
        fastest2 = sweep_pairs<kClampAttraction, kBottomFriction, kPredict>(tid, last, arrays, in,
                                                                           bounded ? &deepest : nullptr);
        if (bounded) bound_.end_step(deepest);
        if ((first + k) % kSortPairsEvery == 0)
          list_.sort_blocks(sums_.terms(tid).live, sweep_.pair_begin(tid), sweep_.pair_end(tid));
        shares_.add_busy(ThreadShares::disks, tid, now_us() - busy_from);
        meet_.wait(tid);
        busy_from = now_us();
        const std::vector<SweepPlan::Run>& after = sweep_.runs_after(tid);
        fastest2 = std::max(fastest2, finish_runs<kBottomFriction, kPredict>(
                                          after.data(), after.data() + after.size(), last, arrays, in));
        if (last) break;
        moved = walls && move_wall_disks(first + k + 2);
        continue;
      }
      const std::size_t np = list_.pair_count();
      busy_from = now_us();
      double deepest = 0.0;
      SumTerms terms = sums_.terms(tid);
      if (bounded) {
        bound_.begin_step(std::sqrt(all_fastest2));
        terms.deepest = &deepest;
      }
      pair_pass_best<kClampAttraction>(model_.contact, hot, list_, pair_bound(tid, np),
                                       pair_bound(tid + 1, np), terms);
      if (bounded) bound_.end_step(deepest);
      if ((first + k) % kSortPairsEvery == 0)
        list_.sort_blocks(sums_.terms(tid).live, pair_bound(tid, np), pair_bound(tid + 1, np));
      shares_.add_busy(ThreadShares::pairs, tid, now_us() - busy_from);
      meet_.wait(tid);
      busy_from = now_us();
      const bool last = k + 1 == steps;
      // The end of step k: gather and second kick; unless it is the last, the start of step
      // k + 1 (walls, first kick and drift), in one pass over the disks for a large cell.
      if (!one_pass || last)
        stages::gather_kick<kBottomFriction>(arrays, hot, sums_.values(), SumRows::packed(list_.sum_rows().data()),
                                             slot_props_.kind.data(), mass, model_.bottom, dt, d0, d1);
      if (last) break;
      moved = walls && move_wall_disks(first + k + 2);
      if (one_pass)
        fastest2 = stages::finish<kPredict, kBottomFriction>(
            arrays, hot,
            {sums_.values(), SumRows::packed(list_.sum_rows().data()), sums_.counts(), slot_props_.kind.data(),
             mass, classes_.usable() ? &classes_ : nullptr, model_.bottom, dt},
            d0, d1);
      else
        fastest2 = stages::kick_drift_best<kPredict>(arrays, hot, dt, d0, d1);
    }
    // The last drift is behind the last step's first barrier; every disk is in some range.
    if (one_pass) stages::sync_positions(arrays, hot, d0, d1);
  }
  state_.step = first + steps - 1;
  finish_step();
}

void Simulation::set_wheel_omega(double omega_rad_s) {
  view_fresh_ = false;
  state_.walls.wheel_omega_rad_s = omega_rad_s;
  place_wall_disks(walls_, state_.walls, state_.disks);
}

void Simulation::start_ring_ramp(double to_m, std::uint64_t steps) {
  view_fresh_ = false;
  shearcell::start_ring_ramp(state_.walls, to_m, state_.step, steps, model_.dt_s);
  place_wall_disks(walls_, state_.walls, state_.disks);
}

}  // namespace shearcell
