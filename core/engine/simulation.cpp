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

// The threads' disk ranges start at a multiple of 8 slots: a cache line of each per-disk
// array of doubles (they start on lines), so that no line is written by two threads and
// the eight-lane loads and stores never straddle two lines; also a group of the sum table.
constexpr std::size_t kRangeAlign = 8;
static_assert(kRangeAlign % kSumLanes == 0);
}  // namespace

Simulation::Simulation(Model model, DiskProperties props, WallGeometry walls, State state)
    : model_(model),
      props_(std::move(props)),
      walls_(std::move(walls)),
      state_(std::move(state)),
      slot_props_(props_),
      list_(model.skin_m, model.wall_skin_m) {
  classes_.assign(slot_props_);
  const std::size_t n = props_.size();
  if (state_.disks.size() != n)
    throw std::invalid_argument("state and disk properties differ in size");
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
  for (std::size_t d = 0; d < n; ++d) hot_[d] = {s.x[d], s.y[d], s.vx[d], s.vy[d], s.spin[d]};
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
  renumber_slots(std::vector<std::uint32_t>(
      order_.slot.begin(), order_.slot.begin() + static_cast<std::ptrdiff_t>(renumbered_)));
  list_.build(slot_props_, state_.disks, order_.id.data());
  reset_sums();
  note_partners();
}

// A table for the list just built: +0.0 in the rows' unused lanes, which no pair writes.
void Simulation::reset_sums() {
  sweep_.forget();
  sums_.reset(list_.sum_table_size(), list_.pair_count(),
              plan(1).sparse_table ? list_.sum_groups() : 0);
}

std::size_t Simulation::slot_cut(std::size_t t, std::size_t threads) const {
  const std::size_t m = mobile_slots_.size();
  if (m == 0 || t == 0) return 0;
  if (t == threads) return mobile_slots_[m - 1] + 1;
  const auto k =
      static_cast<std::size_t>(static_cast<double>(m) * shares_.cut(t));
  return mobile_slots_[std::min(k, m - 1)] / kRangeAlign * kRangeAlign;
}

void Simulation::set_tuning(const EngineTuning& tuning) {
  tuning_ = tuning;
  unsweep();  // the table laid out afresh by the next advance's plan
  reset_sums();
}

StepPlan Simulation::plan(std::size_t threads) const {
  CellFacts cell;
  cell.free_disks = mobile_slots_.size();
  cell.threads = threads;
  cell.listed_pairs = list_.pair_count();
  cell.touching_at_build = list_.touching_at_build();
  cell.mass_classes = classes_.usable();
  if (after_each_ == nullptr) return plan_step(cell, widest_kernels(), tuning_);
  EngineTuning read_each_step = tuning_;  // every step's end in the disks' arrays
  read_each_step.passes = Passes::two;
  read_each_step.sweeps = Sweeps::never;
  read_each_step.step_pairs = StepPairs::never;
  return plan_step(cell, widest_kernels(), read_each_step);
}

// The table laid out for a sweep by `threads` threads by their shares, all +0.0 and no
// pair live (the table is all +0.0 between steps anyway, each one pass clearing what it
// read, but for the rows no one reads); nothing to do when it is laid out so already (for
// as many steps a sweep). Where it cannot be, the list's own layout.
void Simulation::plan_sweep(std::size_t threads) {
  std::vector<std::size_t> cut(threads + 1);
  for (std::size_t t = 0; t <= threads; ++t) cut[t] = slot_cut(t, threads);
  const bool several = plan_.several();
  if (sweep_.active() && sweep_.slot_cut() == cut && sweep_.pairs_steps() == several) return;
  if (sweep_.plan(list_, cut, tuning_.sweep_chunk, several)) {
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

void Simulation::force_bottom_friction_term() {
  select_step(true);
}

void Simulation::compute_initial_forces() {
  view_fresh_ = false;
  fast_forces(model_, slot_props_, list_, state_.disks, plan(1).kernels);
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

void Simulation::advance(std::uint64_t steps, const AfterStep& after_each) {
  if (model_.integrator == Integrator::gear5 || reference_) {
    for (std::uint64_t k = 0; k < steps; ++k) {
      advance(1);
      after_each(*this);
    }
    return;
  }
  struct Scope {
    const AfterStep*& hook;
    ~Scope() { hook = nullptr; }
  } scope{after_each_};
  after_each_ = &after_each;
  advance(steps);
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
      moved |= list_.wall_moved_far(d, s.x[d], s.y[d]);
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
  return {s.x.data(),
          s.y.data(),
          s.vx.data(),
          s.vy.data(),
          s.angle.data(),
          s.spin.data(),
          s.fx.data(),
          s.fy.data(),
          s.torque.data(),
          slot_props_.inv_mass.data(),
          slot_props_.inv_inertia.data()};
}

void Simulation::finish_step() {
  view_fresh_ = false;
  ++state_.step;
  state_.time_s = static_cast<double>(state_.step) * model_.dt_s;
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
