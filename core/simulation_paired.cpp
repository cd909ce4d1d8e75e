// Two steps in one sweep, for a cell swept by one thread (sweep_plan.hpp): the first step
// runs its chunks as the swept step does; behind it, the second step runs each chunk as
// soon as the first has moved every disk the chunk's pairs read (SweepPlan::ready). Each
// disk's arrays and hot line are then read by the second step while the first has just
// left them in cache, instead of crossing memory again the next step.
//
// The same operations in the same order for every disk and pair, so the same bits as two
// swept steps: the second step's terms go to a table of their own (sums_b_, the same
// layout); the pairs' live flags are shared, each pair being computed first by the first
// step, then by the second. What cannot wait for the first step to end is the test of
// the list between the two steps: it is answered before, by a bound on the first step's
// drift (step_bound.hpp), and the wheel's disks for the second step are placed before too,
// each moved into its hot line once the first step has read it last.

#include <cmath>
#include <cstring>

#include "simulation.hpp"

namespace shearcell {
namespace {
bool pairs_setting = true;
}  // namespace

void set_step_pairs(bool on) { pairs_setting = on; }
bool step_pairs() { return pairs_setting; }

// The limits that do not change during an advance: the law, the lightest free disk, the
// fastest wall disk, the most partners; and the forces the first kick adds, from the state.
void Simulation::start_bound() {
  ForceLimits& l = bound_.limits();
  l.dt = model_.dt_s;
  l.k_n = model_.contact.k_n_N_m;
  l.gamma_n = model_.contact.gamma_n_kg_s;
  l.mu = model_.contact.mu;
  l.bottom = model_.bottom.enabled() ? model_.bottom.mu_b * model_.bottom.g_m_s2 : 0.0;
  l.predict = model_.integrator == Integrator::verlet;
  const DiskState& s = state_.disks;
  double inv_mass = 0.0, push = 0.0, wall2 = 0.0;
  for (const std::uint32_t d : mobile_slots_) {
    const double w = slot_props_.inv_mass[d];
    inv_mass = std::max(inv_mass, w);
    push = std::max(push, std::sqrt(s.fx[d] * s.fx[d] + s.fy[d] * s.fy[d]) * w);
  }
  for (const auto* ids : {&walls_.wheel_ids, &walls_.ring_ids})
    for (const std::uint32_t d : *ids) wall2 = std::max(wall2, s.vx[d] * s.vx[d] + s.vy[d] * s.vy[d]);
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
  for (std::size_t g = 0; g < free_groups && g + 1 < rows.size(); ++g) most = std::max(most, rows[g + 1] - rows[g]);
  bound_.limits().partners = most;
}

// The wheel's disks for step `next_step` into the state's arrays (not their hot lines:
// sweep_two moves each there once the first step has read it last), the walls' state to
// that step. False, and the walls' state unchanged, when the ring moves (its disks would
// need two places too) or a wheel disk would have moved half the skin since the build.
bool Simulation::stage_second_walls(std::uint64_t next_step) {
  if (walls_.empty()) return true;
  WallState w = state_.walls;
  advance_walls(w, next_step, model_.dt_s);
  const double ring[2] = {w.ring_radius_m, w.ring_velocity_m_s};
  if (!ring_in_hot_ || std::memcmp(ring, ring_hot_, sizeof ring) != 0) return false;
  DiskState& s = state_.disks;
  place_wheel_disks(walls_, w, s);  // what move_wall_disks places again when this fails
  for (const std::uint32_t d : walls_.wheel_ids)
    if (list_.moved_far(d, s.x[d], s.y[d])) return false;
  state_.walls = w;
  return true;
}

template <bool kClampAttraction, bool kBottomFriction, bool kPredict>
void Simulation::sweep_two(bool last, const stages::DiskArrays& arrays, const stages::FinishInputs& in_a,
                           const stages::FinishInputs& in_b, PairedSweep& out) {
  const std::size_t begin = sweep_.pair_begin(0), end = sweep_.pair_end(0);
  const std::size_t c0 = sweep_.first_chunk(0), c1 = sweep_.last_chunk(0), chunk = sweep_.chunk();
  SumTerms terms_a = sums_.terms(0);
  terms_a.deepest = &out.deepest_a;
  SumTerms terms_b = sums_b_.terms(0);
  terms_b.live = terms_a.live;
  terms_b.deepest = &out.deepest_b;
  const DiskState& s = state_.disks;
  const auto pairs_of = [&](std::size_t c, SumTerms terms) {
    pair_pass_best<kClampAttraction>(model_.contact, hot_.data(), list_, std::max(begin, c * chunk),
                                     std::min(end, (c + 1) * chunk), terms);
  };
  std::size_t cb = c0;  // the second step's next chunk
  for (std::size_t ca = c0; ca < c1; ++ca) {
    pairs_of(ca, terms_a);
    out.fastest_a = std::max(out.fastest_a, finish_runs<kBottomFriction, kPredict>(
                                                sweep_.runs(0, ca), sweep_.runs_end(0, ca), false, arrays, in_a));
    for (const std::uint32_t* w = sweep_.walls_after(ca); w != sweep_.walls_after_end(ca); ++w)
      hot_[*w] = {s.x[*w], s.y[*w], s.vx[*w], s.vy[*w], s.spin[*w]};
    for (; cb < c1 && sweep_.ready(cb) <= ca; ++cb) {
      pairs_of(cb, terms_b);
      out.fastest_b = std::max(out.fastest_b, finish_runs<kBottomFriction, kPredict>(
                                                  sweep_.runs(0, cb), sweep_.runs_end(0, cb), last, arrays, in_b));
    }
  }
  // The groups without pairs: the first step's one pass, then the second's.
  const std::vector<SweepPlan::Run>& after = sweep_.runs_after(0);
  out.fastest_a = std::max(out.fastest_a, finish_runs<kBottomFriction, kPredict>(
                                              after.data(), after.data() + after.size(), false, arrays, in_a));
  out.fastest_b = std::max(out.fastest_b, finish_runs<kBottomFriction, kPredict>(
                                              after.data(), after.data() + after.size(), last, arrays, in_b));
}

#define SHEARCELL_SWEEP_TWO(C, B, P)                                                                  \
  template void Simulation::sweep_two<C, B, P>(bool, const stages::DiskArrays&, const stages::FinishInputs&, \
                                               const stages::FinishInputs&, PairedSweep&);
SHEARCELL_SWEEP_TWO(false, false, false)
SHEARCELL_SWEEP_TWO(false, false, true)
SHEARCELL_SWEEP_TWO(false, true, false)
SHEARCELL_SWEEP_TWO(false, true, true)
SHEARCELL_SWEEP_TWO(true, false, false)
SHEARCELL_SWEEP_TWO(true, false, true)
SHEARCELL_SWEEP_TWO(true, true, false)
SHEARCELL_SWEEP_TWO(true, true, true)
#undef SHEARCELL_SWEEP_TWO

}  // namespace shearcell
