#pragma once
// analyze's mechanics (README "Mechanics"): the walls' torques and pressures over the
// window, from what each frame recorded (or, for frames without it, recomputed from the
// frame by the engine's law), and the stress across the gap per radial bin
// (contact_stress.hpp), recomputed from the frames.

#include <string>
#include <utility>
#include <vector>

#include "config.hpp"
#include "frames.hpp"
#include "profile_stats.hpp"
#include "ring_profiles.hpp"

namespace shearcell {

struct MechanicsSummary {
  std::vector<std::pair<std::string, std::string>> keys;  // the summary's, in order
};

// `all`: every frame of the run (wall_series.csv is the whole run); `window`: those averaged.
// Writes DIR/analysis/stress.csv and wall_series.csv, and the /stress and /walls groups
// of analysis.h5 (`h5`: its path, already written by analyze).
MechanicsSummary analyze_mechanics(const std::vector<Frame>& all, const std::vector<const Frame*>& window,
                                   const DiskProperties& props, const Config& config,
                                   const RingBins& bins, const ProfileStats& kinematics,
                                   double omega, const std::string& out_dir,
                                   const std::string& h5);

}  // namespace shearcell
