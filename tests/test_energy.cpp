// An undamped, frictionless gas of disks in a closed ring of fixed disks conserves energy.
#include <catch2/catch.hpp>
#include <cmath>

#include "energy_probe.hpp"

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
