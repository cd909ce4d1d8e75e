#include "verify.hpp"

#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <optional>
#include <ostream>
#include <thread>

#include "branch.hpp"
#include "build_info.hpp"
#include "checkpoint.hpp"
#include "config.hpp"
#include "frames.hpp"
#include "hdf5_file.hpp"
#include "input_error.hpp"
#include "json.hpp"
#include "run_dir.hpp"
#include "scene_setup.hpp"
#include "state_hash.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

std::string exact_text(double v) {
  return number_text(v, 17);
}

// First field where two states differ, as "disk 17 velocity.x: recorded a, replayed b".
std::string first_difference(const State& rec, const State& rep) {
  const auto diff = [](const std::string& what, double a, double b) {
    return what + ": recorded " + exact_text(a) + ", replayed " + exact_text(b);
  };
  if (rec.step != rep.step)
    return "step: recorded " + std::to_string(rec.step) + ", replayed " + std::to_string(rep.step);
  if (rec.phase != rep.phase) return "phase differs";
  if (rec.rng != rep.rng) return "rng state differs";
  const WallState &a = rec.walls, &b = rep.walls;
  const std::pair<const char*, std::pair<double, double>> walls[] = {
      {"walls.wheel_angle_rad", {a.wheel_angle_rad, b.wheel_angle_rad}},
      {"walls.wheel_omega_rad_s", {a.wheel_omega_rad_s, b.wheel_omega_rad_s}},
      {"walls.ring_radius_m", {a.ring_radius_m, b.ring_radius_m}},
      {"walls.ring_velocity_m_s", {a.ring_velocity_m_s, b.ring_velocity_m_s}}};
  for (const auto& [name, v] : walls)
    if (std::memcmp(&v.first, &v.second, sizeof(double)) != 0) return diff(name, v.first, v.second);
  const DiskState &p = rec.disks, &q = rep.disks;
  if (p.size() != q.size()) return "disk count differs";
  const std::pair<const char*, std::pair<const DiskDoubles*, const DiskDoubles*>> fields[] = {
      {"position.x", {&p.x, &q.x}},      {"position.y", {&p.y, &q.y}},
      {"velocity.x", {&p.vx, &q.vx}},    {"velocity.y", {&p.vy, &q.vy}},
      {"angle", {&p.angle, &q.angle}},   {"spin", {&p.spin, &q.spin}},
      {"force.x", {&p.fx, &q.fx}},       {"force.y", {&p.fy, &q.fy}},
      {"torque", {&p.torque, &q.torque}}};
  for (std::size_t k = 0; k < p.size(); ++k)
    for (const auto& [name, v] : fields)
      if (std::memcmp(&(*v.first)[k], &(*v.second)[k], sizeof(double)) != 0)
        return diff("disk " + std::to_string(k) + " " + name, (*v.first)[k], (*v.second)[k]);
  if (p.gear != q.gear) return "gear derivatives differ";
  return "";
}

std::string frame_difference(const Frame& f, const State& s) {
  const DiskState& d = s.disks;
  if (f.spin.size() != d.size()) return "disk count differs";
  if (std::memcmp(&f.time_s, &s.time_s, sizeof(double)) != 0)
    return "time_s: recorded " + exact_text(f.time_s) + ", replayed " + exact_text(s.time_s);
  const auto diff = [](std::size_t k, const char* what, double a, double b) {
    return "disk " + std::to_string(k) + " " + what + ": recorded " + exact_text(a) +
           ", replayed " + exact_text(b);
  };
  const auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (std::size_t k = 0; k < d.size(); ++k) {
    if (!same(f.position[2 * k], d.x[k])) return diff(k, "position.x", f.position[2 * k], d.x[k]);
    if (!same(f.position[2 * k + 1], d.y[k]))
      return diff(k, "position.y", f.position[2 * k + 1], d.y[k]);
    if (!same(f.velocity[2 * k], d.vx[k])) return diff(k, "velocity.x", f.velocity[2 * k], d.vx[k]);
    if (!same(f.velocity[2 * k + 1], d.vy[k]))
      return diff(k, "velocity.y", f.velocity[2 * k + 1], d.vy[k]);
    if (!same(f.spin[k], d.spin[k])) return diff(k, "spin", f.spin[k], d.spin[k]);
  }
  return "";
}

// What one segment replays: from a start (a checkpoint, or the config for a new run's
// first events) through the events after it up to and including the next checkpoint's.
struct Segment {
  int start_checkpoint = -1;  // index into the loaded checkpoints; -1: from the config
  std::size_t first_event = 0, last_event = 0;  // inclusive range of events to check
  std::vector<const Frame*> frames;             // frames within the segment, by step
  int end_checkpoint = -1;                      // the checkpoint its last event writes
};

struct SegmentResult {
  std::vector<ReplayFinding> findings;
  std::size_t events = 0, frames = 0, checkpoints = 0, steps = 0;
};

struct Loaded {
  const RunRecord* rec = nullptr;
  const Config* config = nullptr;
  std::vector<std::optional<Checkpoint>> checkpoints;  // aligned with rec->checkpoints
  std::vector<bool> can_start;                         // content is what the log recorded
};

// A segment's replay: a simulation from the segment's start, advanced through its events,
// each event's hash, each frame and the checkpoint that ends the segment checked against
// the replayed state.
class SegmentReplay {
 public:
  SegmentReplay(const Loaded& L, const Segment& seg) : L_(L), seg_(seg) {
    if (seg.start_checkpoint >= 0) {
      const Checkpoint& c = *L.checkpoints[static_cast<std::size_t>(seg.start_checkpoint)];
      sc_.emplace(restore_scenario(*L.config, c.state, c.props));
      entered_ = static_cast<int>(c.state.phase);
    } else {
      sc_.emplace(build_scenario(*L.config));
      sc_->sim.compute_initial_forces();
    }
  }

  SegmentResult run() {
    const auto& events = L_.rec->log.events;
    for (std::size_t k = seg_.first_event; k <= seg_.last_event && k < events.size(); ++k)
      if (!replay_event(k)) break;
    check_frames_through(sim().state().step);
    return out_;
  }

 private:
  Simulation& sim() { return sc_->sim; }

  void found(const std::string& item, const std::string& what) {
    out_.findings.push_back({sim().state().step, sim().state().time_s, item, what});
  }

  // Steps to `step`, entering each phase of the plan where it begins.
  void advance_to(std::uint64_t step) {
    const PhasePlan& plan = sc_->plan;
    const std::uint64_t from = sim().state().step;
    while (sim().state().step < step && sim().state().phase < plan.size()) {
      const std::uint32_t ph = sim().state().phase;
      if (sim().state().step >= plan[ph].end_step) {
        if (ph + 1 == plan.size()) break;
        enter_phase(sim(), ph + 1, plan[ph + 1]);
        entered_ = static_cast<int>(ph + 1);
        continue;
      }
      advance_in_phase(sim(), plan[ph], std::min(plan[ph].end_step, step) - sim().state().step,
                       probe_);
    }
    out_.steps += sim().state().step - from;
  }

  // Every frame not yet checked up to `step`: its hash and its data.
  void check_frames_through(std::uint64_t step) {
    for (; next_frame_ < seg_.frames.size() && seg_.frames[next_frame_]->step <= step;
         ++next_frame_) {
      const Frame& f = *seg_.frames[next_frame_];
      advance_to(f.step);
      ++out_.frames;
      const std::string item = "frame " + std::to_string(f.index) + " of frames/" + f.file;
      const std::uint64_t h = state_hash(sim().state(), sim().properties());
      const std::string data = frame_difference(f, sim().state());
      if (h != f.state_hash || !data.empty())
        found(item, (h != f.state_hash ? "state hash recorded " + hash_hex(f.state_hash) +
                                             ", replayed " + hash_hex(h)
                                       : std::string("state hash matches")) +
                        (data.empty() ? "; its data match the replayed state"
                                      : "; first difference: " + data));
    }
  }

  // Event k: the frames before it, the steps to it, the phase it starts, its hash and, when
  // it writes the segment's last checkpoint, that checkpoint's state. False: the event lies
  // before the replayed step, and nothing after it can be checked.
  bool replay_event(std::size_t k) {
    const EventLine& e = L_.rec->log.events[k];
    const std::string item = "event " + std::to_string(k) + " (" + e.type + ")";
    if (e.step < sim().state().step) {
      found(item, "its step " + std::to_string(e.step) + " is before the replayed step");
      return false;
    }
    // A frame is written before the events that close its step (a new run's first frame
    // follows run_started and phase_started).
    const bool closes_step = e.type == "phase_finished" || e.type == "checkpoint_written" ||
                             e.type == "run_finished" || e.type == "stopped" ||
                             e.type == "instability_detected";
    if (closes_step || e.step > 0) check_frames_through(closes_step ? e.step : e.step - 1);
    advance_to(e.step);
    if (e.type == "phase_started") enter_named_phase(json_field(e.payload, "phase"));
    ++out_.events;
    const std::string h = hash_hex(state_hash(sim().state(), sim().properties()));
    const std::string stored_diff = e.type == "checkpoint_written" ? check_end_checkpoint(k) : "";
    if (h != e.state_hash)
      found(item, "state hash recorded " + e.state_hash + ", replayed " + h +
                      (stored_diff.empty() && e.type == "checkpoint_written"
                           ? " (the checkpoint itself matches the replayed state: the log was "
                             "edited)"
                           : ""));
    return true;
  }

  // A phase_started event enters the plan's next phase when that is the phase it names.
  void enter_named_phase(const std::string& name) {
    const PhasePlan& plan = sc_->plan;
    const auto idx = static_cast<std::size_t>(entered_ + 1);
    if (idx < plan.size() && plan[idx].name == name) {
      enter_phase(sim(), static_cast<std::uint32_t>(idx), plan[idx]);
      entered_ = static_cast<int>(idx);
    }
  }

  // When event k writes the checkpoint that ends the segment: its state against the
  // replayed one (the first difference, "" when they agree or it could not be read).
  std::string check_end_checkpoint(std::size_t k) {
    if (seg_.end_checkpoint < 0) return "";
    const auto end = static_cast<std::size_t>(seg_.end_checkpoint);
    if (L_.rec->checkpoints[end].event != k) return "";
    ++out_.checkpoints;
    const auto& c = L_.checkpoints[end];
    const std::string diff = c ? first_difference(c->state, sim().state()) : "";
    if (!diff.empty())
      found(L_.rec->checkpoints[end].file,
            "its state differs from the replayed state; first difference: " + diff);
    return diff;
  }

  const Loaded& L_;
  const Segment& seg_;
  std::optional<Scenario> sc_;
  int entered_ = -1;  // the plan's last phase entered
  WallProbe probe_;
  std::size_t next_frame_ = 0;
  SegmentResult out_;
};

SegmentResult replay_segment(const Loaded& L, const Segment& seg, int threads) {
  omp_set_num_threads(threads);
  return SegmentReplay(L, seg).run();
}

std::time_t parse_utc(const std::string& s, double& frac) {
  std::tm tm{};
  int ms = 0;
  if (std::sscanf(s.c_str(), "%d-%d-%dT%d:%d:%d.%dZ", &tm.tm_year, &tm.tm_mon, &tm.tm_mday,
                  &tm.tm_hour, &tm.tm_min, &tm.tm_sec, &ms) < 6)
    return -1;
  tm.tm_year -= 1900;
  tm.tm_mon -= 1;
  frac = ms / 1000.0;
  return timegm(&tm);
}

}  // namespace

double original_wall_s(const std::vector<std::string>& wall_times,
                       const std::vector<std::string>& types) {
  double total = 0.0;
  for (std::size_t k = 1; k < wall_times.size(); ++k) {
    if (types[k] == "resumed") continue;
    double fa = 0, fb = 0;
    const std::time_t a = parse_utc(wall_times[k - 1], fa), b = parse_utc(wall_times[k], fb);
    if (a < 0 || b < 0) continue;
    total += std::max(0.0, static_cast<double>(b - a) + fb - fa);
  }
  return total;
}

namespace {

// What the replay found in the files themselves, listed after its own at a step.
struct Findings {
  std::vector<ReplayFinding> list;
  void add(std::uint64_t step, double t, const std::string& item, const std::string& what) {
    list.push_back({step, t, item, what});
  }
};

// The files themselves: each checkpoint against its own hash, the log and the config; a
// checkpoint written by another build is a warning.
void check_checkpoints(const std::string& dir, const RunRecord& rec, const std::string& config_toml,
                       Loaded& L, Findings& findings, std::vector<std::string>& warnings) {
  for (const LoggedCheckpoint& lc : rec.checkpoints) {
    std::optional<Checkpoint> c;
    const std::string path = dir + "/" + lc.file;
    try {
      c = read_checkpoint(path, false);
    } catch (const CheckpointError& e) {
      findings.add(lc.step, lc.time_s, lc.file, std::string("unreadable: ") + e.what());
    }
    if (c && c->computed_hash != c->state_hash)
      findings.add(
          lc.step, lc.time_s, lc.file,
          "its content hashes to " + c->computed_hash + ", not its recorded " + c->state_hash);
    if (c && c->state_hash != lc.state_hash)
      findings.add(lc.step, lc.time_s, lc.file,
                   "recorded hash " + c->state_hash + ", the event log says " + lc.state_hash);
    if (c && c->config_toml != config_toml)
      findings.add(lc.step, lc.time_s, lc.file, "its config differs from config.toml");
    if (c && (c->build_version != build::version || c->build_commit != build::commit ||
              c->build_compiler != build::compiler || c->build_flags != build::flags)) {
      const std::string w = "written by build " + c->build_version + " " + c->build_commit + " (" +
                            c->build_compiler + ", " + c->build_flags + "); this is " +
                            build::commit + " (" + build::compiler + ", " + build::flags + ")";
      if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) warnings.push_back(w);
    }
    // A segment starts only from a checkpoint whose content is what was logged; a damaged
    // one is still compared field by field with the replayed state, to say where.
    L.can_start.push_back(c && c->computed_hash == c->state_hash && c->state_hash == lc.state_hash);
    L.checkpoints.push_back(std::move(c));
  }
}

// Segments: the run's first events (from the config, or the branch point), then one per
// checkpoint up to the next, those that overlap [from, to].
std::vector<Segment> plan_segments(const RunRecord& rec, const Loaded& L, const ReplayOptions& opt,
                                   Findings& findings) {
  const auto& events = rec.log.events;
  std::vector<Segment> segs;
  const std::size_t n_ck = rec.checkpoints.size();
  const auto in_window = [&](double t_begin, double t_end) {
    return t_end >= opt.from_s - 1e-12 && t_begin <= opt.to_s + 1e-12;
  };
  if (n_ck > 0 && in_window(0.0, rec.checkpoints[0].time_s)) {
    Segment s;
    s.first_event = 0;
    s.last_event = rec.checkpoints[0].event;
    s.end_checkpoint = 0;
    if (events.front().type == "branched") s.start_checkpoint = -2;
    segs.push_back(s);
  }
  for (std::size_t k = 0; k < n_ck; ++k) {
    const double t_end = k + 1 < n_ck ? rec.checkpoints[k + 1].time_s : events.back().time_s;
    if (!in_window(rec.checkpoints[k].time_s, t_end)) continue;
    Segment s;
    s.start_checkpoint = static_cast<int>(k);
    s.first_event = rec.checkpoints[k].event + 1;
    s.last_event = k + 1 < n_ck ? rec.checkpoints[k + 1].event : events.size() - 1;
    s.end_checkpoint = k + 1 < n_ck ? static_cast<int>(k + 1) : -1;
    if (!L.can_start[k]) {
      findings.add(rec.checkpoints[k].step, rec.checkpoints[k].time_s, rec.checkpoints[k].file,
                   "cannot start a replay from it; the segment after it is not verified");
      continue;
    }
    segs.push_back(s);
  }
  return segs;
}

// Frames to the segment that ends at or after them (a frame at a checkpoint's step was
// written before that checkpoint).
void assign_frames(const std::vector<Frame>& frames, const RunRecord& rec,
                   std::vector<Segment>& segs) {
  const auto& events = rec.log.events;
  for (const Frame& f : frames) {
    for (Segment& s : segs) {
      const std::uint64_t begin =
          s.start_checkpoint >= 0
              ? rec.checkpoints[static_cast<std::size_t>(s.start_checkpoint)].step
              : 0;
      const std::uint64_t end = events[std::min(s.last_event, events.size() - 1)].step;
      const bool first = s.start_checkpoint < 0;
      if ((first ? f.step >= begin : f.step > begin) && f.step <= end) {
        s.frames.push_back(&f);
        break;
      }
    }
  }
}

// A branch's first segment: the branch point re-derived from the parent's checkpoint.
SegmentResult replay_branch_point(const Config& config, const RunRecord& rec, const Loaded& L,
                                  const Segment& seg, std::vector<std::string>& warnings) {
  const auto& events = rec.log.events;
  SegmentResult r;
  const EventLine& b = events.front();
  const std::string parent_path =
      json_field(b.payload, "parent_dir") + "/" + json_field(b.payload, "parent_checkpoint");
  const auto& c0 = L.checkpoints[0];
  std::string derived;
  try {
    const Checkpoint parent = read_checkpoint(parent_path);
    std::vector<ConfigChange> changes;
    for (const std::string& item : json_array_items(json_field(b.payload, "changes")))
      changes.push_back(
          {json_field(item, "key"), json_field(item, "from"), json_field(item, "to")});
    Scenario sc = branch_scenario(
        config, parent, changes, std::strtod(json_field(b.payload, "perturb_d").c_str(), nullptr),
        std::strtoull(json_field(b.payload, "perturb_seed").c_str(), nullptr, 10));
    derived = hash_hex(state_hash(sc.sim.state(), sc.sim.properties()));
    if (c0) {
      const std::string d = first_difference(c0->state, sc.sim.state());
      if (!d.empty())
        r.findings.push_back({b.step, b.time_s, rec.checkpoints[0].file,
                              "differs from the branch point re-derived from " + parent_path +
                                  "; first difference: " + d});
    }
  } catch (const std::exception& e) {
    warnings.push_back("the branch point was not re-derived from the parent (" +
                       std::string(e.what()) + "); checked against " + rec.checkpoints[0].file +
                       " only");
    if (c0) derived = c0->computed_hash;
  }
  for (std::size_t e = seg.first_event; e <= seg.last_event; ++e) {
    ++r.events;
    if (!derived.empty() && events[e].state_hash != derived)
      r.findings.push_back(
          {events[e].step, events[e].time_s,
           "event " + std::to_string(e) + " (" + events[e].type + ")",
           "state hash recorded " + events[e].state_hash + ", branch point " + derived});
  }
  ++r.checkpoints;
  for (const Frame* f : seg.frames) {
    ++r.frames;
    if (c0 && (f->state_hash != std::stoull(c0->state_hash, nullptr, 16) ||
               !frame_difference(*f, c0->state).empty()))
      r.findings.push_back({f->step, f->time_s,
                            "frame " + std::to_string(f->index) + " of frames/" + f->file,
                            "differs from the branch point: " + frame_difference(*f, c0->state)});
  }
  return r;
}

// The segments `todo`, `jobs` at a time, each from its own checkpoint; how many ran at once.
int replay_segments(const Loaded& L, const std::vector<Segment>& segs,
                    const std::vector<std::size_t>& todo, const ReplayOptions& opt,
                    std::vector<SegmentResult>& results, std::vector<std::string>& errors) {
  int jobs_used = 1;
  const int jobs =
      std::max(1, opt.jobs > 0 ? opt.jobs : static_cast<int>(std::thread::hardware_concurrency()));
  jobs_used = std::min<int>(jobs, std::max<int>(1, static_cast<int>(todo.size())));
  std::atomic<std::size_t> next{0};  // hands out work only; results do not depend on it
  const auto worker = [&] {
    for (std::size_t i = next++; i < todo.size(); i = next++) {
      try {
        results[todo[i]] = replay_segment(L, segs[todo[i]], opt.threads);
      } catch (const std::exception& e) {
        errors[todo[i]] = e.what();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs_used; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  return jobs_used;
}

}  // namespace

ReplayReport replay_run(const std::string& dir, const ReplayOptions& opt) {
  if (!(opt.from_s <= opt.to_s))
    throw InputError("--from " + number_text(opt.from_s) + " and --to " + number_text(opt.to_s) +
                     ": expected from <= to (simulated seconds)");
  const auto t0 = std::chrono::steady_clock::now();
  ReplayReport report;
  const RunRecord rec = read_run_record(dir);
  const std::string config_path = dir + "/config.toml";
  const Config config = load_config(config_path);
  const std::string config_toml = read_text_file(config_path);
  const auto& events = rec.log.events;
  Findings findings;
  if (!rec.log.error.empty())
    findings.add(events.back().step, events.back().time_s, "events.jsonl",
                 rec.log.error + " (events after it are not verified)");
  Loaded L;
  L.rec = &rec;
  L.config = &config;
  check_checkpoints(dir, rec, config_toml, L, findings, report.warnings);
  std::vector<Frame> frames;
  try {
    frames = read_frames(dir + "/frames");
  } catch (const Hdf5Error& e) {
    findings.add(0, 0.0, "frames/", std::string("unreadable: ") + e.what());
  }
  std::vector<Segment> segs = plan_segments(rec, L, opt, findings);
  assign_frames(frames, rec, segs);

  std::vector<SegmentResult> results(segs.size());
  std::vector<std::size_t> todo;
  for (std::size_t k = 0; k < segs.size(); ++k)
    if (segs[k].start_checkpoint == -2)
      results[k] = replay_branch_point(config, rec, L, segs[k], report.warnings);
    else
      todo.push_back(k);
  std::vector<std::string> errors(segs.size());
  report.jobs = replay_segments(L, segs, todo, opt, results, errors);

  for (std::size_t k = 0; k < segs.size(); ++k) {
    if (!errors[k].empty()) findings.add(0, 0.0, "segment " + std::to_string(k), errors[k]);
    const SegmentResult& r = results[k];
    report.events += r.events;
    report.frames += r.frames;
    report.checkpoints += r.checkpoints;
    report.steps += r.steps;
    report.findings.insert(report.findings.end(), r.findings.begin(), r.findings.end());
  }
  report.segments = segs.size();
  report.findings.insert(report.findings.end(), findings.list.begin(), findings.list.end());
  std::stable_sort(report.findings.begin(), report.findings.end(),
                   [](const ReplayFinding& a, const ReplayFinding& b) { return a.step < b.step; });
  std::vector<std::string> walls, types;
  for (const EventLine& e : events) walls.push_back(e.wall_time), types.push_back(e.type);
  report.original_wall_s = original_wall_s(walls, types);
  report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace shearcell
