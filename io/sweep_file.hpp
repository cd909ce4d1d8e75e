#pragma once
// Sweep files (TOML, configs/sweeps/; every key in configs/README.md): which configs run,
// with which overrides, and optional branch scans from each run's checkpoint.
//
//   [sweep]
//   configs = ["../paper/nu*.toml"]   # paths or globs (*, ?), relative to the sweep file
//   set = ["shear.until=360"]         # overrides for every run member (optional)
//   threads_per_job = 1               # optional default of --threads-per-job
//   [branch]                          # optional: one branch member per value and run
//   at = 180                          # branch time, s
//   key = "shear.omega"               # the key that changes
//   values = [0.01, 0.03, 0.1, 0.3, 1.0]
//   until = 360                       # the branches' end, s
//   [analysis]                        # optional: the summary's analysis window(s)
//   window = "180:360"
//   every = 0                         # > 0: also windows of this length over the run, s

#include <string>
#include <vector>

namespace shearcell {

struct SweepMember {
  std::string name;    // directory name under the sweep's DIR
  std::string config;  // absolute path (run members)
  std::vector<std::string> sets;
  std::string base;  // branch members: the run member they branch from
  double branch_at_s = 0.0, branch_until_s = 0.0;
  std::string branch_set;  // key=value
};

struct SweepFile {
  std::string path;
  std::vector<SweepMember> members;  // run members first, then branch members
  int threads_per_job = 0;           // 0: not given
  std::string window = "180:360";
  double window_every_s = 0.0;
};

// Throws InputError naming the file, key and rule (unknown keys, wrong types, a config
// list that matches nothing, a bad branch section).
SweepFile load_sweep(const std::string& path);

}  // namespace shearcell
