#include "step_plan.hpp"

#include <algorithm>
#include <optional>

namespace shearcell {
namespace {

// What a forced mode says: true (on), false (off), or nothing (by the cell's size).
template <typename Mode>
std::optional<bool> forced(Mode mode, Mode on, Mode off) {
  if (mode == on) return true;
  if (mode == off) return false;
  return std::nullopt;
}

bool one_pass(const CellFacts& cell, Kernels kernels, const EngineTuning& t) {
  if (const auto f = forced(t.passes, Passes::one, Passes::two)) return *f;
  return cell.free_disks >= (kernels >= Kernels::avx512 ? t.one_pass_from : t.one_pass_from_narrow);
}

// A sparse table is never swept: the sweep lays its table out without the groups' counts.
bool sweeps(const CellFacts& cell, bool sparse, const EngineTuning& t) {
  if (const auto f = forced(t.sweeps, Sweeps::always, Sweeps::never)) return *f;
  return !sparse && cell.free_disks >= t.sweep_from_per_thread * cell.threads;
}

// Several steps a sweep: one thread sweeping.
bool several(const CellFacts& cell, const EngineTuning& t) {
  if (cell.threads != 1) return false;
  if (const auto f = forced(t.step_pairs, StepPairs::always, StepPairs::never)) return *f;
  return cell.free_disks >= t.several_from;
}

}  // namespace

StepPlan plan_step(const CellFacts& cell, Kernels processor, const EngineTuning& tuning) {
  StepPlan plan;
  plan.kernels = std::min(processor, tuning.widest);
  plan.sparse_table = cell.touching_at_build * tuning.sparse_one_in < cell.listed_pairs;
  plan.by_class = cell.mass_classes;
  plan.bounded = several(cell, tuning);
  if (!one_pass(cell, plan.kernels, tuning))
    plan.schedule = Schedule::two_passes;
  else if (!sweeps(cell, plan.sparse_table, tuning))
    plan.schedule = Schedule::one_pass;
  else
    plan.schedule = plan.bounded ? Schedule::several : Schedule::swept;
  return plan;
}

const char* schedule_name(Schedule s) {
  static constexpr const char* kNames[] = {"two passes", "one pass", "swept", "several steps a sweep"};
  return kNames[static_cast<int>(s)];
}

}  // namespace shearcell
