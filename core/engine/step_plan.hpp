#pragma once
// The one place that chooses how the fast step runs (core/README.md, "Schedules"). Every
// schedule gives the same bits (tests/test_schedules.cpp holds each to the reference
// step); the choice is speed only.
//
//   two passes   pair pass | gather and kick; kick and drift     small cells
//   one pass     pair pass | gather, kick, next kick and drift   from one_pass_from disks
//   swept        the pair pass and the one pass in one sweep     from sweep_from_per_thread
//                of the pairs, chunk by chunk (sweep_plan.hpp)   free disks per thread
//   several      up to 8 steps in one sweep (simulation_paired)  one thread, several_from
//
// Beside the schedule: the kernel set (cpu_features.hpp), whether the pair pass counts
// each group's live terms so that the one pass reads only those (a sparse table), and
// whether the one pass takes the masses by class (mass_classes.hpp).

#include <cstddef>

#include "cpu_features.hpp"
#include "sweep_plan.hpp"

namespace shearcell {

enum class Passes { by_size, one, two };
enum class Sweeps { by_size, always, never };
enum class StepPairs { by_size, always, never };

// What a Simulation is told about its schedule: forced modes (tests, bench --passes and
// --kernels) and the size thresholds (bench --tune measures them on the machine at hand;
// the defaults were measured on this project's 2-core VM, tools/bench/README.md). Changes no bit.
struct EngineTuning {
  Kernels widest = Kernels::avx512;  // the widest kernel set the step may run
  Passes passes = Passes::by_size;
  Sweeps sweeps = Sweeps::by_size;
  std::size_t sweep_chunk = SweepPlan::kChunk;  // pairs a sweep's chunk
  StepPairs step_pairs = StepPairs::by_size;
  // From how many free disks the one pass runs, with the AVX-512 kernels and with narrower.
  std::size_t one_pass_from = 2000;
  std::size_t one_pass_from_narrow = 10000;
  // From how many free disks per thread the step sweeps (the table then outgrows the cache
  // a thread has), unless the table is sparse.
  std::size_t sweep_from_per_thread = 55000;
  // From how many free disks one thread's sweep takes several steps (below, the later
  // steps' tables crowd the cache out).
  std::size_t several_from = 200000;
  // The table is sparse when fewer than one listed pair in sparse_one_in touched at the
  // list's build (a packing mostly at rest).
  std::size_t sparse_one_in = 20;
};

// What the plan is chosen from: the cell as its list was last built, and the threads.
struct CellFacts {
  std::size_t free_disks = 0;
  std::size_t threads = 1;
  std::size_t listed_pairs = 0;
  std::size_t touching_at_build = 0;
  bool mass_classes = false;  // the free disks take few enough distinct masses
};

enum class Schedule { two_passes, one_pass, swept, several };

struct StepPlan {
  Kernels kernels = Kernels::scalar;
  Schedule schedule = Schedule::two_passes;
  // The pair pass counts each group's live terms (a swept step lays its table out without).
  bool sparse_table = false;
  bool by_class = false;  // the one pass takes the masses by class
  // One thread bounds each step's drift (step_bound.hpp), so that a sweep may take several.
  bool bounded = false;
  bool one_pass() const { return schedule != Schedule::two_passes; }
  bool swept() const { return schedule == Schedule::swept || schedule == Schedule::several; }
  bool several() const { return schedule == Schedule::several; }
};

// The plan for a cell: `processor` is the widest kernel set this processor runs.
StepPlan plan_step(const CellFacts& cell, Kernels processor, const EngineTuning& tuning);

const char* schedule_name(Schedule s);

}  // namespace shearcell
