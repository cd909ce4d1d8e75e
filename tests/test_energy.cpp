// An undamped, frictionless gas of disks in a closed ring of fixed disks conserves energy.
#include <catch2/catch.hpp>
#include <cmath>

#include <limits>

#include "energy_probe.hpp"
#include "engine_fixtures.hpp"
#include "particles_scene.hpp"

using namespace shearcell;

TEST_CASE("undamped frictionless disks in a closed ring conserve energy", "[energy]") {
  const EnergyRun coarse = probe_undamped_gas(50), fine = probe_undamped_gas(100);
  INFO("dt = t_c/50: " << coarse.collisions << " collisions, worst |dE/E| " << coarse.worst);
  INFO("dt = t_c/100: " << fine.collisions << " collisions, worst |dE/E| " << fine.worst);
  CHECK(coarse.collisions > 5000);
  CHECK(fine.collisions > 5000);
  // Stated bound: at dt = t_c/50 the energy stays within 5e-3 of its start through
  // thousands of collisions (measured 2.8e-3) and does not drift; the error is second
  // order in dt (measured ratio 4.0 for dt halved).
  CHECK(coarse.worst < 5e-3);
  CHECK(fine.worst < 1.5e-3);
  CHECK(coarse.worst / fine.worst > 2.5);
  // No drift: after the 8.7 s the energy is back within a fraction of its excursions (a
  // symplectic integrator oscillates about it; a drift would end at the worst). Measured
  // -4.9e-4 at t_c/50 and 8.8e-5 at t_c/100.
  INFO("final dE/E: " << coarse.final_change << " at t_c/50, " << fine.final_change << " at t_c/100");
  CHECK(std::fabs(coarse.final_change) < 1e-3);
  CHECK(std::fabs(fine.final_change) < 3e-4);
  CHECK(std::fabs(coarse.final_change) < 0.5 * coarse.worst);
}

namespace {

bool subnormal(double v) { return v != 0.0 && std::fabs(v) < std::numeric_limits<double>::min(); }

}  // namespace

TEST_CASE("a lone disk sliding below v_reg comes exactly to rest, never through subnormal "
          "numbers",
          "[energy]") {
  // Below v_reg the regularised bottom friction slows a disk as dv/dt = -(mu_b g / v_reg) v:
  // from 1e-6 m/s to the rest speed 1e-30 m/s (law.inl, at_rest) in ln(1e24) / (mu_b g dt /
  // v_reg) steps, 70,400 at the paper's mu_b and v_reg with dt = 4e-5 s; then exactly 0.
  // Measured: step 70,416 (70,415.4 expected).
  Model model;
  model.dt_s = 4e-5;
  model.skin_m = 1e-3;
  Simulation sim = build_particles({{0, 0.0, 0.0, 1e-6, 0.0, 0.0, 7.42e-3, 0.275e-3, false}}, model);
  const double rate = model.bottom.mu_b * model.bottom.g_m_s2 / model.bottom.v_reg_m_s;
  const double expected = std::log(1e-6 / 1e-30) / (rate * model.dt_s);
  std::uint64_t at_rest = 0, subnormals = 0;
  for (std::uint64_t k = 1; k <= 80000; ++k) {
    sim.advance(1);
    const double v = sim.state().disks.vx[0];
    subnormals += subnormal(v) ? 1 : 0;
    if (v == 0.0 && at_rest == 0) at_rest = k;
    if (at_rest != 0 && v != 0.0) FAIL("moved again at step " << k);
  }
  INFO("at rest from step " << at_rest << "; expected about " << expected);
  CHECK(static_cast<double>(at_rest) > 0.98 * expected);
  CHECK(static_cast<double>(at_rest) < 1.02 * expected);
  CHECK(subnormals == 0);
  CHECK(sim.state().disks.vy[0] == 0.0);
  CHECK(sim.state().disks.spin[0] == 0.0);
}

TEST_CASE("a cell come to rest has no subnormal velocity or spin", "[energy]") {
  // 150 disks flying apart under a strong bottom friction (mu_b = 0.3, v_reg = 1 mm/s) stop
  // within 0.2 s; after 0.8 s every velocity and spin is either exactly 0 or a normal
  // number, on every kernel set (without the rest rule, thousands are subnormal by then).
  Model model;
  model.dt_s = 4e-5;
  model.skin_m = 1e-3;
  model.bottom.mu_b = 0.3;
  model.bottom.v_reg_m_s = 1e-3;
  test::each_kernel_set([&](Kernels set) {
    Simulation sim = test::tuned(build_particles(test::random_disks(150, 7), model));
    sim.advance(20000);
    const DiskState& s = sim.state().disks;
    std::size_t zeros = 0, tiny = 0;
    for (std::size_t d = 0; d < s.vx.size(); ++d)
      for (const double v : {s.vx[d], s.vy[d], s.spin[d]}) {
        zeros += v == 0.0 ? 1 : 0;
        tiny += subnormal(v) ? 1 : 0;
      }
    INFO(kernels_name(set) << " kernels: " << zeros << " exact zeros");
    CHECK(tiny == 0);
    CHECK(zeros > 200);  // measured 271 of 450 (the fixed disks give 27)
  });
}
