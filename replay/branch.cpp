#include "branch.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "input_error.hpp"
#include "json.hpp"
#include "perturb.hpp"
#include "run_dir.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

bool starts_with(const std::string& s, const char* prefix) {
  return s.rfind(prefix, 0) == 0;
}

// Why a key may not change on a branch ("" when it may).
std::string why_fixed(const std::string& key) {
  if (key == "shear.omega" || key == "shear.until" || key == "shear.drive" ||
      key == "shear.max_torque" || key == "shear.wheel_inertia" || key == "particles.until" ||
      key == "contact.mu" || key == "bottom.mu" || key == "neighbours.skin" ||
      key == "neighbours.wall_skin" ||
      starts_with(key, "output.") || starts_with(key, "watchdog."))
    return "";
  if (starts_with(key, "disks.") || starts_with(key, "walls.") || key == "seed" || key == "scene" ||
      key == "particles.file")
    return "the disks, walls and initial placement of a branch are the parent's checkpoint; "
           "another value describes another scene (start a new run instead)";
  if (starts_with(key, "compress."))
    return "it moves the phase boundaries the checkpoint's phase and wall motion belong to";
  if (starts_with(key, "time."))
    return "the state the integrator carries (forces at the predicted velocity v + dt a, gear "
           "derivatives scaled by dt) belongs to the parent's time step and integrator";
  return "the time step was chosen for the parent's contact law (dt = t_c / "
         "time.steps_per_contact) and the relaxed packing's overlaps and forces are its; only "
         "the friction coefficients contact.mu and bottom.mu may change";
}

double parse_at(const std::string& at) {
  std::size_t used = 0;
  double t = 0.0;
  try {
    t = std::stod(at, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != at.size() || !std::isfinite(t) || t < 0.0)
    throw InputError("--at '" + at + "': expected a simulated time in s (>= 0) or 'end'");
  return t;
}

}  // namespace

std::vector<ConfigChange> branch_changes(const Config& parent, const Config& child) {
  std::vector<ConfigChange> out;
  for (const auto& [key, value] : child.values) {
    const auto it = parent.values.find(key);
    if (it != parent.values.end() && it->second == value) continue;
    const std::string from = it == parent.values.end() ? "" : config_value_text(it->second);
    const std::string why = why_fixed(key);
    if (!why.empty()) throw InputError("--set " + key + ": may not change on a branch: " + why);
    out.push_back({key, from, config_value_text(value)});
  }
  return out;
}

Scenario branch_scenario(const Config& child, const Checkpoint& parent,
                         const std::vector<ConfigChange>& changes, double perturb_d,
                         std::uint64_t perturb_seed) {
  State state = parent.state;
  if (perturb_d > 0.0)
    perturb_free_disks(state.disks, parent.props, perturb_d * length_unit_m(child, parent.props),
                       perturb_seed);
  Scenario sc = restore_scenario(child, state, parent.props);
  for (const ConfigChange& c : changes)
    if (c.key == "shear.omega" && state.phase < sc.plan.size() &&
        sc.plan[state.phase].name == "shear")
      sc.sim.set_wheel_omega(child.protocol.shear_omega_rad_s);
  return sc;
}

std::unique_ptr<Run> branch_run(const BranchRequest& rq, const RunOptions& options,
                                std::string& notes) {
  const RunRecord parent = read_run_record(rq.parent_dir);
  if (!std::isfinite(rq.perturb_d) || rq.perturb_d < 0.0)
    throw InputError("--perturb must be a finite distance >= 0 (in small diameters d)");
  if (parent.checkpoints.empty())
    throw InputError(rq.parent_dir + ": the run has no checkpoint to branch from");
  require_fresh_run_dir(rq.out_dir);

  // The newest logged checkpoint at or before --at whose file is intact.
  const bool at_end = rq.at == "end";
  const double at = at_end ? 0.0 : parse_at(rq.at);
  const LoggedCheckpoint& first = parent.checkpoints.front();
  const LoggedCheckpoint& last = parent.checkpoints.back();
  const double slack = 1e-9 * std::max(1.0, at);
  if (!at_end && at < first.time_s - slack)
    throw InputError("--at " + rq.at + " s is before the run's first checkpoint (t = " +
                     number_text(first.time_s) + " s)");
  if (!at_end && at > last.time_s + slack)
    throw InputError("--at " + rq.at + " s is after the run's newest checkpoint (t = " +
                     number_text(last.time_s) + " s): the run has no state there");
  const Config parent_config = load_config(rq.parent_dir + "/config.toml");
  std::vector<std::string> sets = rq.sets;
  if (rq.until_s > 0.0)
    sets.push_back(
        std::string(parent_config.scene == Scene::couette ? "shear.until=" : "particles.until=") +
        config_value_text(rq.until_s));
  const Config child = load_config(rq.parent_dir + "/config.toml", sets);
  const std::vector<ConfigChange> changes = branch_changes(parent_config, child);

  for (auto it = parent.checkpoints.rbegin(); it != parent.checkpoints.rend(); ++it) {
    if (!at_end && it->time_s > at + slack) continue;
    const std::string path = rq.parent_dir + "/" + it->file;
    Checkpoint c;
    try {
      c = read_checkpoint(path);
    } catch (const CheckpointError& e) {
      notes += std::string("warning: skipping ") + e.what() + "\n";
      continue;
    }
    if (c.state_hash != it->state_hash) {
      notes += "warning: skipping " + path + ": its hash differs from the event log's\n";
      continue;
    }
    if (c.state.step >= steps_for(child.until_s(), child.model.dt_s))
      throw InputError("the branch would end (t = " + number_text(child.until_s()) +
                       " s) at or before its branch point (t = " + number_text(c.state.time_s) +
                       " s); give a later --until");
    Scenario sc = branch_scenario(child, c, changes, rq.perturb_d, rq.perturb_seed);

    std::string summary, changes_json = "[";
    for (const ConfigChange& ch : changes) {
      summary += (summary.empty() ? "" : "; ") + ch.key + " " + ch.from + " -> " + ch.to;
      changes_json += std::string(changes_json.size() > 1 ? "," : "") +
                      JsonObject().add("key", ch.key).add("from", ch.from).add("to", ch.to).str();
    }
    changes_json += "]";
    if (rq.perturb_d > 0.0)
      summary += (summary.empty() ? "" : "; ") + std::string("perturb ") +
                 number_text(rq.perturb_d) + " d (seed " + std::to_string(rq.perturb_seed) + ")";
    if (summary.empty()) summary = "no changes";
    const JsonObject payload =
        JsonObject()
            .add("parent_dir", fs::absolute(rq.parent_dir).lexically_normal().string())
            .add("parent_run_id", parent.run_id)
            .add("parent_checkpoint", it->file)
            .add("parent_step", c.state.step)
            .add("parent_time", c.state.time_s)
            .add("parent_state_hash", c.state_hash)
            .add("perturb_d", rq.perturb_d)
            .add("perturb_seed", rq.perturb_seed)
            .add("summary", summary)
            .add_raw("changes", changes_json)
            .add_raw("ancestry", ancestry_json(parent.ancestry));
    notes += "branching from " + path + " (step " + std::to_string(c.state.step) +
             ", t = " + number_text(c.state.time_s) + " s): " + summary + "\n";
    return Run::create_branch(child, std::move(sc), rq.out_dir, options, payload);
  }
  throw InputError(notes + rq.parent_dir + ": no intact checkpoint at or before --at " + rq.at);
}

}  // namespace shearcell
