#pragma once
// `shearcell branch`: a new run seeded from another run's checkpoint, with some config
// keys changed (e.g. the wheel rate) and optionally every free disk displaced a little.
// The new run's log starts with `branched` (parent, checkpoint, changes, ancestry).

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "config.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"

namespace shearcell {

struct BranchRequest {
  std::string parent_dir;
  std::string at = "end";  // simulated time in s, or "end" (the newest checkpoint)
  std::string out_dir;
  std::vector<std::string> sets;  // key=value
  double until_s = 0.0;           // > 0: sets shear.until / particles.until
  double perturb_d = 0.0;         // displacement of every free disk, in small diameters
  std::uint64_t perturb_seed = 1;
};

struct ConfigChange {
  std::string key, from, to;  // values as TOML text
};

// The keys whose values differ between the parent's config and the branch's. Throws
// InputError for a key that may not change on a branch, naming it and why.
std::vector<ConfigChange> branch_changes(const Config& parent, const Config& child);

// The branch state: the parent's checkpoint with the changes applied (a new wheel rate
// takes effect now if the checkpoint is in the shear phase, else when shear starts).
// Shared by branch and by replay, which re-derives a branch's first checkpoint.
Scenario branch_scenario(const Config& child, const Checkpoint& parent,
                         const std::vector<ConfigChange>& changes, double perturb_d,
                         std::uint64_t perturb_seed);

// Validates everything before anything is written; `notes` says which checkpoint was used.
std::unique_ptr<Run> branch_run(const BranchRequest& request, const RunOptions& options,
                                std::string& notes);

}  // namespace shearcell
