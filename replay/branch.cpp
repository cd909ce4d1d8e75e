#include "branch.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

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
      key == "neighbours.wall_skin" || starts_with(key, "output.") || starts_with(key, "watchdog."))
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

namespace {

// --at as a time (or the newest checkpoint for 'end'), refused outside the run's
// checkpoints; `slack` allows the time's rounding.
struct BranchPoint {
  bool at_end = false;
  double at = 0.0, slack = 0.0;
};

BranchPoint branch_point(const BranchRequest& rq, const RunRecord& parent) {
  BranchPoint p;
  p.at_end = rq.at == "end";
  p.at = p.at_end ? 0.0 : parse_at(rq.at);
  const LoggedCheckpoint& first = parent.checkpoints.front();
  const LoggedCheckpoint& last = parent.checkpoints.back();
  p.slack = 1e-9 * std::max(1.0, p.at);
  if (!p.at_end && p.at < first.time_s - p.slack)
    throw InputError("--at " + rq.at + " s is before the run's first checkpoint (t = " +
                     number_text(first.time_s) + " s)");
  if (!p.at_end && p.at > last.time_s + p.slack)
    throw InputError("--at " + rq.at + " s is after the run's newest checkpoint (t = " +
                     number_text(last.time_s) + " s): the run has no state there");
  return p;
}

// The child's config: the parent's with the --set changes and --until.
Config child_config(const BranchRequest& rq, const Config& parent_config) {
  std::vector<std::string> sets = rq.sets;
  if (rq.until_s > 0.0)
    sets.push_back(
        std::string(parent_config.scene == Scene::couette ? "shear.until=" : "particles.until=") +
        config_value_text(rq.until_s));
  return load_config(rq.parent_dir + "/config.toml", sets);
}

// The checkpoint at `path` when it reads and its hash is the log's; otherwise a warning
// in `notes`, and none.
std::optional<Checkpoint> intact_checkpoint(const std::string& path, const std::string& hash,
                                            std::string& notes) {
  Checkpoint c;
  try {
    c = read_checkpoint(path);
  } catch (const CheckpointError& e) {
    notes += std::string("warning: skipping ") + e.what() + "\n";
    return std::nullopt;
  }
  if (c.state_hash != hash) {
    notes += "warning: skipping " + path + ": its hash differs from the event log's\n";
    return std::nullopt;
  }
  return c;
}

// The changes and the perturbation in words ("key from -> to; ..."), and the changes as
// a JSON array.
std::pair<std::string, std::string> describe_changes(const std::vector<ConfigChange>& changes,
                                                     const BranchRequest& rq) {
  std::string summary, json = "[";
  for (const ConfigChange& ch : changes) {
    summary += (summary.empty() ? "" : "; ") + ch.key + " " + ch.from + " -> " + ch.to;
    json += std::string(json.size() > 1 ? "," : "") +
            JsonObject().add("key", ch.key).add("from", ch.from).add("to", ch.to).str();
  }
  json += "]";
  if (rq.perturb_d > 0.0)
    summary += (summary.empty() ? "" : "; ") + std::string("perturb ") + number_text(rq.perturb_d) +
               " d (seed " + std::to_string(rq.perturb_seed) + ")";
  if (summary.empty()) summary = "no changes";
  return {summary, json};
}

}  // namespace

std::unique_ptr<Run> branch_run(const BranchRequest& rq, const RunOptions& options,
                                std::string& notes) {
  const RunRecord parent = read_run_record(rq.parent_dir);
  if (!std::isfinite(rq.perturb_d) || rq.perturb_d < 0.0)
    throw InputError("--perturb must be a finite distance >= 0 (in small diameters d)");
  if (parent.checkpoints.empty())
    throw InputError(rq.parent_dir + ": the run has no checkpoint to branch from");
  require_fresh_run_dir(rq.out_dir);
  const BranchPoint point = branch_point(rq, parent);
  const Config parent_config = load_config(rq.parent_dir + "/config.toml");
  const Config child = child_config(rq, parent_config);
  const std::vector<ConfigChange> changes = branch_changes(parent_config, child);

  // The newest logged checkpoint at or before --at whose file is intact.
  for (auto it = parent.checkpoints.rbegin(); it != parent.checkpoints.rend(); ++it) {
    if (!point.at_end && it->time_s > point.at + point.slack) continue;
    const std::string path = rq.parent_dir + "/" + it->file;
    const std::optional<Checkpoint> c = intact_checkpoint(path, it->state_hash, notes);
    if (!c) continue;
    if (c->state.step >= steps_for(child.until_s(), child.model.dt_s))
      throw InputError("the branch would end (t = " + number_text(child.until_s()) +
                       " s) at or before its branch point (t = " + number_text(c->state.time_s) +
                       " s); give a later --until");
    Scenario sc = branch_scenario(child, *c, changes, rq.perturb_d, rq.perturb_seed);
    const auto [summary, changes_json] = describe_changes(changes, rq);
    const JsonObject payload =
        JsonObject()
            .add("parent_dir", fs::absolute(rq.parent_dir).lexically_normal().string())
            .add("parent_run_id", parent.run_id)
            .add("parent_checkpoint", it->file)
            .add("parent_step", c->state.step)
            .add("parent_time", c->state.time_s)
            .add("parent_state_hash", c->state_hash)
            .add("perturb_d", rq.perturb_d)
            .add("perturb_seed", rq.perturb_seed)
            .add("summary", summary)
            .add_raw("changes", changes_json)
            .add_raw("ancestry", ancestry_json(parent.ancestry));
    notes += "branching from " + path + " (step " + std::to_string(c->state.step) +
             ", t = " + number_text(c->state.time_s) + " s): " + summary + "\n";
    return Run::create_branch(child, std::move(sc), rq.out_dir, options, payload);
  }
  throw InputError(notes + rq.parent_dir + ": no intact checkpoint at or before --at " + rq.at);
}

}  // namespace shearcell
