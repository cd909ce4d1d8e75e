#pragma once
// A list of disks with the same contact laws and no walls (SPEC.md §1, "particles").

#include <vector>

#include "simulation.hpp"

namespace shearcell {

struct DiskRecord {
  long long id;
  double x, y, vx, vy, spin, diameter, mass;
  bool fixed;  // immovable: its velocity and spin are taken as zero
};

// Disk ids must be 0..N-1, each once (any order). Throws SceneError otherwise.
Simulation build_particles(const std::vector<DiskRecord>& disks, const Model& model);

}  // namespace shearcell
