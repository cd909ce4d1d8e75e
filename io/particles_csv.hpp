#pragma once
// Disk lists as CSV: id,x,y,vx,vy,spin,diameter,mass,fixed (SI, spin counter-clockwise
// positive, fixed 1 for an immovable disk). Read by the particles scene, written as
// final_state.csv.

#include <string>
#include <vector>

#include "particles_scene.hpp"
#include "simulation.hpp"

namespace shearcell {

inline constexpr const char* kParticlesHeader = "id,x,y,vx,vy,spin,diameter,mass,fixed";

// Throws InputError naming the file, line and column on any malformed content.
std::vector<DiskRecord> read_particles_csv(const std::string& path);

// Every disk, in id order, in round-trip precision (%.17g).
std::string particles_csv(const Simulation& sim);

}  // namespace shearcell
