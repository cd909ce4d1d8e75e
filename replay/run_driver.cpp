#include "run_driver.hpp"

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>

#include "build_info.hpp"
#include "checkpoint.hpp"
#include "input_error.hpp"
#include "particles_csv.hpp"
#include "progress.hpp"
#include "state_hash.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_stop_signal(int sig) {
  g_signal = sig;
}

class SignalGuard {
 public:
  explicit SignalGuard(bool on) : on_(on) {
    if (!on_) return;
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalGuard() {
    if (!on_) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;

 private:
  bool on_;
  struct sigaction old_int_ {
  }, old_term_{};
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::uint64_t every(double interval_s, double dt_s) {
  return interval_s > 0.0 ? std::max<std::uint64_t>(1, steps_for(interval_s, dt_s)) : 0;
}

std::string checkpoint_name(std::uint64_t step, std::uint32_t phase) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "ckpt_%012" PRIu64 "_p%u.h5", step, phase);
  return buf;
}

}  // namespace

namespace {

// "line N: 'now' (was 'then')" for the first line where `now` and `then` differ.
std::string first_difference(const std::string& now, const std::string& then) {
  std::size_t line = 1, start = 0;
  for (std::size_t k = 0; k < std::min(now.size(), then.size()) && now[k] == then[k]; ++k)
    if (now[k] == '\n') ++line, start = k + 1;
  const auto line_at = [&](const std::string& t) {
    std::string l = t.substr(start, t.find('\n', start) - start);
    return l.size() > 80 ? l.substr(0, 77) + "..." : l;
  };
  return "line " + std::to_string(line) + ": '" + line_at(now) + "' (was '" + line_at(then) + "')";
}

void require_only_lock_in(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != ".lock")
      throw InputError(dir +
                       ": --out is not empty; choose a new directory (runs are never overwritten)");
}

}  // namespace

void require_fresh_run_dir(const std::string& out_dir) {
  std::error_code ec;
  if (!fs::exists(out_dir, ec)) return;
  if (!fs::is_directory(out_dir, ec))
    throw InputError(out_dir + ": --out exists and is not a directory");
  if (fs::exists(fs::path(out_dir) / ".lock")) RunDirLock probe(out_dir);  // held: names the pid
  require_only_lock_in(out_dir);
}

Run::Run(Config config, Scenario scenario, std::string dir, RunOptions options)
    : config_(std::move(config)),
      config_toml_(resolved_toml(config_)),
      sc_(std::move(scenario)),
      dir_(std::move(dir)),
      options_(options) {
  frame_steps_ = every(config_.frame_every_s, config_.model.dt_s);
  checkpoint_steps_ = every(config_.checkpoint_every_s, config_.model.dt_s);
}

std::unique_ptr<Run> Run::open_new(const Config& config, Scenario scenario, const std::string& dir,
                                   const RunOptions& options) {
  require_fresh_run_dir(dir);
  std::unique_ptr<Run> run(new Run(config, std::move(scenario), dir, options));
  fs::create_directories(dir);
  run->lock_ = std::make_unique<RunDirLock>(dir);
  require_only_lock_in(dir);  // another process may have started in it meanwhile
  fs::create_directories(fs::path(dir) / "checkpoints");
  fs::create_directories(fs::path(dir) / "frames");
  write_file_atomic((fs::path(dir) / "config.toml").string(), run->config_toml_);
  run->log_ = std::make_unique<EventLog>((fs::path(dir) / "events.jsonl").string());
  return run;
}

std::unique_ptr<Run> Run::create(const Config& config, Scenario scenario, const std::string& dir,
                                 const RunOptions& options) {
  std::unique_ptr<Run> run = open_new(config, std::move(scenario), dir, options);
  Simulation& sim = run->sc_.sim;
  run->event("run_started",
             JsonObject()
                 .add("scene", config.scene == Scene::couette ? "couette" : "particles")
                 .add("config", config.path)
                 .add("disks", static_cast<std::uint64_t>(sim.properties().size()))
                 .add("free_disks", static_cast<std::uint64_t>(sim.mobile_ids().size()))
                 .add("dt_s", config.model.dt_s)
                 .add("until_s", config.until_s())
                 .add("threads", options.threads)
                 .add("version", build::version)
                 .add("commit", build::commit)
                 .add("compiler", build::compiler)
                 .add("flags", build::flags));
  enter_phase(sim, 0, run->sc_.plan[0]);
  run->event("phase_started", JsonObject().add("phase", run->sc_.plan[0].name));
  if (run->frame_steps_ > 0) run->frame();
  return run;
}

std::unique_ptr<Run> Run::create_branch(const Config& config, Scenario scenario,
                                        const std::string& dir, const RunOptions& options,
                                        const JsonObject& branched) {
  std::unique_ptr<Run> run = open_new(config, std::move(scenario), dir, options);
  run->event("branched", branched);
  // The branch point is the first frame and the first checkpoint of the new run.
  if (run->frame_steps_ > 0) run->frame();
  run->checkpoint("branch point");
  return run;
}

namespace {

// The checkpoint a resume continues from, and what the log keeps of its events.
struct ResumePoint {
  Checkpoint c;
  fs::path file;
  std::string rel;                // checkpoints/<name>
  std::size_t keep = 0;           // the log's events kept: up to the checkpoint's (and its end)
  bool logged = false;            // the log says the checkpoint was written
  std::vector<fs::path> damaged;  // the newer checkpoints passed over: set aside as .bad
  std::string notes;
};

// Why checkpoint `c` cannot be resumed from against the log and config.toml ("" when it
// can); `keep` and `logged` as for ResumePoint.
std::string why_not(const Checkpoint& c, const std::string& rel, const std::string& log_text,
                    const LogCheck& log, const std::string& toml, std::size_t& keep, bool& logged) {
  // The log must continue the checkpoint's own copy, and (when it got that far) say the
  // checkpoint was written, with the same hash.
  if (log_text.compare(0, c.events.size(), c.events) != 0 ||
      check_event_log(c.events).events.size() > log.events.size())
    return "events.jsonl does not continue it, " + first_difference(log_text, c.events);
  keep = check_event_log(c.events).events.size();
  logged = false;
  if (keep < log.events.size() && log.events[keep].type == "checkpoint_written" &&
      log.events[keep].payload.find("\"" + rel + "\"") != std::string::npos) {
    if (log.events[keep].state_hash != c.state_hash) return "its hash differs from the event log's";
    ++keep;
    logged = true;
    // A run that ended cleanly (finished or stopped by a signal) keeps its closing event.
    if (keep + 1 == log.events.size() &&
        (log.events[keep].type == "run_finished" || log.events[keep].type == "stopped"))
      ++keep;
  }
  // Either config.toml was changed (then no checkpoint matches it) or this checkpoint's copy
  // of the config was damaged (then an older one matches).
  if (toml != c.config_toml) return "its config differs from config.toml";
  return "";
}

// The newest checkpoint of `root` that the log and config.toml agree with, the newer ones
// passed over with the reasons; reads, changes no file. InputError when none will do.
ResumePoint choose_checkpoint(const fs::path& root, const std::string& log_text,
                              const LogCheck& log, const std::string& toml) {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(root / "checkpoints"))
    if (e.path().extension() == ".h5") files.push_back(e.path());
  std::sort(files.rbegin(), files.rend());
  ResumePoint r;
  std::string config_mismatch;  // where config.toml differs from the checkpoint's copy
  for (const fs::path& file : files) {
    try {
      r.c = read_checkpoint(file.string());
    } catch (const CheckpointError& e) {
      if (std::string(e.what()).find("format version") != std::string::npos ||
          std::string(e.what()).find("not a shearcell checkpoint") != std::string::npos)
        throw InputError(e.what());
      r.notes += "warning: skipping " + file.string() + ": " + e.what() + "\n";
      r.damaged.push_back(file);
      continue;
    }
    r.rel = "checkpoints/" + file.filename().string();
    const std::string why = why_not(r.c, r.rel, log_text, log, toml, r.keep, r.logged);
    if (why.empty()) {
      r.file = file;
      return r;
    }
    r.notes += "warning: skipping " + file.string() + ": " + why + "\n";
    r.damaged.push_back(file);
    if (why == "its config differs from config.toml" && config_mismatch.empty())
      config_mismatch = first_difference(toml, r.c.config_toml);
  }
  if (!config_mismatch.empty())
    throw InputError((root / "config.toml").string() + ": " + config_mismatch +
                     " differs from the config the run was started with; a run's config "
                     "cannot change on resume (branch the run instead)");
  // The error first, then why each checkpoint was passed over.
  std::string notes = r.notes;
  if (!notes.empty() && notes.back() == '\n') notes.pop_back();
  throw InputError(root.string() + ": no valid checkpoint to resume from" +
                   (notes.empty() ? "" : "\n" + notes));
}

// The run's config, with its end moved to until_s when that is set.
Config resumed_config(const fs::path& root, double until_s) {
  const std::string path = (root / "config.toml").string();
  Config config = load_config(path);
  if (until_s <= 0.0) return config;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", until_s);
  return load_config(
      path,
      {std::string(config.scene == Scene::couette ? "shear.until=" : "particles.until=") + buf});
}

}  // namespace

std::unique_ptr<Run> Run::resume(const std::string& dir, double until_s,
                                 const RunOptions& options) {
  const fs::path root(dir);
  if (!fs::is_directory(root)) throw InputError(dir + ": no such run directory");
  for (const char* need : {"config.toml", "events.jsonl", "checkpoints"})
    if (!fs::exists(root / need))
      throw InputError(dir + ": not a shearcell run directory (no " + std::string(need) + ")");
  auto lock = std::make_unique<RunDirLock>(dir);  // before anything is read or changed

  const std::string log_text = read_file(root / "events.jsonl");
  const LogCheck log = check_event_log(log_text);
  // A crash leaves at most a last line cut short; any other break was made by an edit, and
  // resuming past it would silently drop what the log recorded (tests/fuzz.py's oracle).
  if (!log.error.empty() && log.error.find("is incomplete (no newline)") == std::string::npos)
    throw InputError((root / "events.jsonl").string() + ": " + log.error +
                     ": not what a crash leaves (it cuts only the last line short); the log "
                     "was edited, so resume refuses (`shearcell log " +
                     dir + "` shows the break, `replay` verifies what precedes it)");
  const std::string head_path = event_head_path((root / "events.jsonl").string());
  const std::string head_error = check_event_head(log, read_file(head_path));
  // events.head is replaced atomically after each append, so a crash leaves the log at most
  // one line past it, which agrees: a head that disagrees was edited, or the log's end was.
  if (!head_error.empty())
    throw InputError((root / "events.jsonl").string() + " and " + head_path + ": " + head_error +
                     ": not what a crash leaves, so resume refuses (`shearcell log " + dir +
                     "` shows it)");
  const std::string toml = read_file(root / "config.toml");
  ResumePoint r = choose_checkpoint(root, log_text, log, toml);
  std::string notes = r.notes;
  const Checkpoint& c = r.c;
  const Config config = resumed_config(root, until_s);
  const double old_until = load_config((root / "config.toml").string()).until_s();
  Scenario sc = restore_scenario(config, c.state, c.props);  // refuses a mismatch, changing nothing
  if (until_s > 0.0 && steps_for(until_s, config.model.dt_s) < c.state.step)
    throw InputError(dir + ": --until " + std::to_string(until_s) +
                     " s is before the newest checkpoint (t = " + std::to_string(c.state.time_s) +
                     " s)");
  if (c.state.step >= steps_for(config.until_s(), config.model.dt_s))
    throw RunAlreadyFinished("the run finished at t = " + std::to_string(c.state.time_s) +
                             " s; nothing to do (resume with a later --until to go on)");

  // The files the choice implies: the checkpoints passed over set aside, the log cut after
  // the checkpoint's events, the frames after it and any half-written checkpoint removed.
  for (const fs::path& other : r.damaged) fs::rename(other, other.string() + ".bad");
  std::unique_ptr<Run> run(new Run(config, std::move(sc), dir, options));
  run->lock_ = std::move(lock);
  run->config_toml_ = toml;  // the run's config stays the one it was started with
  std::string kept;
  for (std::size_t k = 0; k < r.keep; ++k) kept += log.events[k].text + "\n";
  const bool crashed = r.keep < log.events.size() || !log.error.empty() || !head_error.empty();
  run->log_ = EventLog::continue_after((root / "events.jsonl").string(), kept);
  remove_segments_from((root / "frames").string(), c.state.step);
  for (const auto& e : fs::directory_iterator(root / "checkpoints"))
    if (e.path().extension() == ".tmp") fs::remove(e.path());
  run->log_resumed(r.rel, c, r.logged, crashed, log.events.size() - r.keep, until_s, old_until,
                   notes);
  return run;
}

// The resume's events (the checkpoint when the log did not say it was written, `resumed`,
// a moved end) and what it tells the user.
void Run::log_resumed(const std::string& rel, const Checkpoint& c, bool logged, bool crashed,
                      std::size_t dropped, double until_s, double old_until, std::string notes) {
  if (!logged)
    event("checkpoint_written", JsonObject()
                                    .add("file", rel)
                                    .add("state_hash", c.state_hash)
                                    .add("reason", "recovered on resume"));
  event("resumed", JsonObject()
                       .add("checkpoint", rel)
                       .add("checkpoint_state_hash", c.state_hash)
                       .add("after_crash", crashed)
                       .add("dropped_events", static_cast<std::uint64_t>(dropped))
                       .add("threads", options_.threads)
                       .add("checkpoint_build", c.build_commit + " " + c.build_compiler)
                       .add("this_build", std::string(build::commit) + " " + build::compiler));
  if (c.build_version != build::version || c.build_commit != build::commit ||
      c.build_compiler != build::compiler || c.build_flags != build::flags)
    notes += "warning: the checkpoint was written by build " + c.build_version + " " +
             c.build_commit + " (" + c.build_compiler + "); this is " + build::commit + " (" +
             build::compiler + "): results may differ from the run that never stopped\n";
  if (until_s > 0.0 && until_s != old_until)
    event("parameter_changed",
          JsonObject().add("key", "until_s").add("from", old_until).add("to", until_s));
  if (crashed) notes += "resumed after an interrupted run: events after " + rel + " were dropped\n";
  notes += "resuming from " + rel + " (step " + std::to_string(c.state.step) +
           ", t = " + std::to_string(c.state.time_s) + " s)\n";
  notes_ = notes;
}

bool Run::finished() const {
  return sc_.sim.state().phase >= sc_.plan.size() ||
         sc_.sim.state().step >= steps_for(config_.until_s(), config_.model.dt_s);
}

void Run::event(const std::string& type, const JsonObject& payload) {
  const Simulation& sim = sc_.sim;
  log_->append(type, sim.state().step, sim.state().time_s,
               hash_hex(state_hash(sim.state(), sim.properties())), payload);
}

void Run::frame() {
  const Simulation& sim = sc_.sim;
  if (!segment_)
    segment_ = std::make_unique<FrameSegment>((fs::path(dir_) / "frames").string(),
                                              sim.state().step, sim.properties().size());
  const WallReactions walls = probe_.measure(sim);
  segment_->append(sim.state(), state_hash(sim.state(), sim.properties()),
                   mechanics_row(walls, sim.state().walls));
}

void Run::close_segment() {
  if (!segment_) return;
  segment_->close();
  segment_.reset();
}

void Run::checkpoint(const std::string& why) {
  const Simulation& sim = sc_.sim;
  const std::string rel = "checkpoints/" + checkpoint_name(sim.state().step, sim.state().phase);
  const fs::path path = fs::path(dir_) / rel;
  if (fs::exists(path)) return;  // this very state is already saved
  close_segment();
  const std::string hash =
      write_checkpoint(path.string(), sim.state(), sim.properties(), config_toml_,
                       read_file(fs::path(dir_) / "events.jsonl"));
  event("checkpoint_written",
        JsonObject().add("file", rel).add("state_hash", hash).add("reason", why));
}

bool Run::stop_requested() const {
  return options_.handle_signals && g_signal != 0;
}

// The phase `ph` has ended: the next one entered, logged and checkpointed; false after the
// plan's last phase.
bool Run::enter_next_phase(std::uint32_t ph) {
  Simulation& sim = sc_.sim;
  const PhasePlan& plan = sc_.plan;
  event("phase_finished", JsonObject().add("phase", plan[ph].name));
  if (ph + 1 == plan.size()) {
    sim.set_phase(ph + 1);
    return false;
  }
  enter_phase(sim, ph + 1, plan[ph + 1]);
  event("phase_started", JsonObject().add("phase", plan[ph + 1].name));
  checkpoint("phase boundary");
  return true;
}

// The frame and the periodic checkpoint due at the step reached, `target` (a phase's end
// takes its checkpoint at the boundary instead).
void Run::write_due(std::uint32_t ph, std::uint64_t target) {
  const std::uint64_t step = sc_.sim.state().step;
  if (step != target) return;
  if (frame_steps_ && step % frame_steps_ == 0) frame();
  if (checkpoint_steps_ && step % checkpoint_steps_ == 0 && step < sc_.plan[ph].end_step)
    checkpoint("periodic");
}

RunResult Run::execute() {
  SignalGuard guard(options_.handle_signals);
  Simulation& sim = sc_.sim;
  const PhasePlan& plan = sc_.plan;
  const std::uint64_t stop_step = steps_for(config_.until_s(), config_.model.dt_s);
  Progress progress(options_.progress, options_.progress_is_terminal, config_.progress_every_s,
                    stop_step, config_.model.dt_s, sim.state().step);
  const auto phase_name = [&] {
    return plan[std::min<std::size_t>(sim.state().phase, plan.size() - 1)].name;
  };
  // Steps where something is written: frames and periodic checkpoints fall on multiples of
  // their intervals in absolute steps, so a resumed run writes them where the original did.
  const auto next_multiple = [](std::uint64_t step, std::uint64_t every_steps) {
    return every_steps == 0 ? UINT64_MAX : (step / every_steps + 1) * every_steps;
  };
  bool stopped = false;
  std::optional<Instability> unstable;
  const std::uint64_t chunk = config_.watchdog_every > 0 ? config_.watchdog_every : 1000;
  while (sim.state().phase < plan.size() && !stopped && !unstable) {
    const std::uint32_t ph = sim.state().phase;
    if (sim.state().step >= plan[ph].end_step) {
      if (!enter_next_phase(ph)) break;
      continue;
    }
    if (sim.state().step >= stop_step) break;  // `until` inside a phase (compression)
    const std::uint64_t target =
        std::min({plan[ph].end_step, stop_step, next_multiple(sim.state().step, frame_steps_),
                  next_multiple(sim.state().step, checkpoint_steps_)});
    while (sim.state().step < target && !stopped && !unstable) {
      advance_in_phase(sim, plan[ph], std::min<std::uint64_t>(chunk, target - sim.state().step),
                       probe_);
      progress.maybe_report(sim.state(), phase_name());
      stopped = stop_requested();
      if (config_.watchdog_every > 0) unstable = check_stability(sim, config_.watchdog);
    }
    if (!unstable) write_due(ph, target);
  }
  progress.finish();
  if (stopped && finished()) stopped = false;  // the signal came as the run ended anyway
  return conclude(stopped, unstable ? &*unstable : nullptr, progress);
}

// The run's end as the loop left it: an instability logged (and no checkpoint of the bad
// state), a stop checkpointed and logged, or the end checkpoint and final_state.csv.
RunResult Run::conclude(bool stopped, const Instability* unstable, const Progress& progress) {
  const Simulation& sim = sc_.sim;
  RunResult result;
  if (unstable) {
    // The last good checkpoint stays the newest.
    result.end = RunEnd::unstable;
    const Instability& u = *unstable;
    result.instability = u.cause + " at step " + std::to_string(u.step) + ", disk " +
                         std::to_string(u.disk) + " (value " + std::to_string(u.value) +
                         ", limit " + std::to_string(u.limit) + ")";
    event("instability_detected", JsonObject()
                                      .add("cause", u.cause)
                                      .add("disk", static_cast<std::uint64_t>(u.disk))
                                      .add("value", u.value)
                                      .add("limit", u.limit));
    segment_.reset();  // the open segment stays a .part file: it is past the last checkpoint
  } else if (stopped) {
    result.end = RunEnd::stopped_by_signal;
    result.signal = g_signal;
    checkpoint(g_signal == SIGINT ? "SIGINT" : "SIGTERM");
    event("stopped", JsonObject().add("signal", g_signal == SIGINT ? "SIGINT" : "SIGTERM"));
  } else {
    checkpoint("end");
    write_file_atomic((fs::path(dir_) / "final_state.csv").string(), particles_csv(sim));
    event("run_finished", JsonObject()
                              .add("steps", sim.state().step)
                              .add("wall_s", progress.elapsed_s())
                              .add("neighbour_rebuilds", sim.neighbours().rebuilds()));
  }
  close_segment();
  result.wall_s = progress.elapsed_s();
  result.steps = sim.state().step;
  result.time_s = sim.state().time_s;
  result.state_hash = state_hash(sim.state(), sim.properties());
  return result;
}

}  // namespace shearcell
