#include "step_plan.hpp"

#include <algorithm>

namespace shearcell {
namespace {

bool one_pass(const CellFacts& cell, Kernels kernels, const EngineTuning& t) {
  switch (t.passes) {
    case Passes::one:
      return true;
    case Passes::two:
      return false;
    case Passes::by_size:
      break;
  }
  return cell.free_disks >= (kernels >= Kernels::avx512 ? t.one_pass_from : t.one_pass_from_narrow);
}

// A sparse table is never swept: the sweep lays its table out without the groups' counts.
bool sweeps(const CellFacts& cell, bool sparse, const EngineTuning& t) {
  switch (t.sweeps) {
    case Sweeps::always:
      return true;
    case Sweeps::never:
      return false;
    case Sweeps::by_size:
      break;
  }
  return !sparse && cell.free_disks >= t.sweep_from_per_thread * cell.threads;
}

// Several steps a sweep: one thread sweeping.
bool several(const CellFacts& cell, const EngineTuning& t) {
  if (cell.threads != 1) return false;
  switch (t.step_pairs) {
    case StepPairs::always:
      return true;
    case StepPairs::never:
      return false;
    case StepPairs::by_size:
      break;
  }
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
  switch (s) {
    case Schedule::two_passes:
      return "two passes";
    case Schedule::one_pass:
      return "one pass";
    case Schedule::swept:
      return "swept";
    case Schedule::several:
      return "several steps a sweep";
  }
  return "?";
}

}  // namespace shearcell
