#pragma once
// `shearcell diff`: two runs of the same scene compared frame by frame: their common
// ancestry, the first recorded state where they differ, and per common frame the max and
// RMS separation of the free disks' positions (in d), velocities (in Omega R) and spins
// (in Omega), with the exponential growth rate of the separation.

#include <cstdint>
#include <string>
#include <vector>

#include "separation_growth.hpp"

namespace shearcell {

struct DiffRow {
  std::uint64_t step = 0;
  double time_s = 0.0;
  bool same_state = true;  // equal state hashes
  double max_position = 0, rms_position = 0, max_velocity = 0, rms_velocity = 0;
  double max_spin = 0, rms_spin = 0;
  std::uint64_t farthest_disk = 0;
};

struct DiffReport {
  std::string dir_a, dir_b;
  std::string ancestry;  // how the two runs are related, readable
  std::size_t common_frames = 0, common_checkpoints = 0;
  bool identical = true;
  bool differs = false;
  std::uint64_t first_difference_step = 0;
  double first_difference_time_s = 0.0;
  std::string first_difference_item;
  std::vector<DiffRow> rows;  // one per common frame
  GrowthFit growth;           // of the RMS position separation after the first difference
  double length_m = 1.0, velocity_m_s = 1.0, rate_1_s = 1.0;  // the units
  std::string length_unit = "d", velocity_unit = "Omega R", rate_unit = "Omega";
};

// Throws InputError when a directory is not a run or the two are not of the same scene.
DiffReport diff_runs(const std::string& dir_a, const std::string& dir_b);

// One row per common frame, with a header naming columns and units.
void write_diff_csv(const DiffReport& report, const std::string& path);

}  // namespace shearcell
