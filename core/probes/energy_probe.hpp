#pragma once
// An undamped, frictionless gas: 30 small disks at 0.5 m/s inside a ring of 125 touching
// fixed disks, for 8.7 s (thousands of collisions). Its energy is conserved exactly by
// the physics, so any change is the integrator's. Shared by the tests and the accuracy
// benchmark.

#include <cstdint>

#include "model.hpp"
#include "simulation.hpp"

namespace shearcell {

struct EnergyRun {
  std::uint64_t collisions = 0;
  double worst = 0.0;  // largest |E(t)/E(0) - 1|
  double final_change = 0.0;
  std::uint64_t steps = 0;
};

// Kinetic (translation and rotation) plus elastic energy k δ²/2 of every contact.
double total_energy(const Simulation& sim, std::uint64_t* contacts = nullptr);

EnergyRun probe_undamped_gas(double steps_per_contact, Integrator integrator = Integrator::verlet);

}  // namespace shearcell
