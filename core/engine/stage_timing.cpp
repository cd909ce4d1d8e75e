// Each stage of the fast step timed alone (benchmarks: `shearcell bench RUN_DIR --stages`).
// A stage is timed on a copy of the simulation, one thread, again and again on the same
// data; the fastest run is the figure, since on a shared machine every slower run is the
// same work plus interference.

#include <algorithm>
#include <chrono>
#include <limits>

#include "integrator_stages.hpp"
#include "simulation.hpp"

namespace shearcell {
namespace {

template <typename F>
double fastest_us(int reps, F&& stage) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < reps; ++r) {
    const auto start = std::chrono::steady_clock::now();
    stage();
    const auto stop = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::micro>(stop - start).count());
  }
  return best;
}

}  // namespace

Simulation::StageTimes Simulation::time_stages(int reps) const {
  Simulation sim = *this;
  sim.advance(1);  // the hot lines, the list and the table as a step leaves them
  sim.unsweep();   // the stages as the unswept step runs them
  const stages::DiskArrays arrays = sim.disk_arrays();
  const std::size_t n = sim.mobile_slots_.empty() ? 0 : sim.mobile_slots_.back() + 1;
  const double dt = model_.dt_s;
  HotDisk* hot = sim.hot_.data();
  const NeighbourList& list = sim.list_;
  StageTimes t;
  const Kernels k = sim.plan(1).kernels;
  // The pair pass leaves the table as it found it: the same positions give the same terms.
  t.pair_pass_us =
      fastest_us(reps, [&] { pair_pass_all(k, model_.contact, hot, list, sim.sums_.terms()); });
  // The next two change velocities and positions by a step's worth each time: the same work.
  t.gather_kick_us = fastest_us(reps, [&] {
    if (model_.bottom.enabled())
      stages::gather_kick<true>(
          k, arrays, hot, sim.sums_.values(), SumRows::packed(list.sum_rows().data()),
          sim.slot_props_.kind.data(), sim.slot_props_.mass_kg.data(), model_.bottom, dt, 0, n);
    else
      stages::gather_kick<false>(
          k, arrays, hot, sim.sums_.values(), SumRows::packed(list.sum_rows().data()),
          sim.slot_props_.kind.data(), sim.slot_props_.mass_kg.data(), model_.bottom, dt, 0, n);
  });
  t.kick_drift_us = fastest_us(reps, [&] {
    if (model_.integrator == Integrator::verlet)
      stages::kick_drift_best<true>(k, arrays, hot, dt, 0, n);
    else
      stages::kick_drift_best<false>(k, arrays, hot, dt, 0, n);
  });
  std::uint64_t step = sim.state_.step;
  t.walls_us = fastest_us(reps, [&] { sim.move_wall_disks(++step); });
  return t;
}

}  // namespace shearcell
