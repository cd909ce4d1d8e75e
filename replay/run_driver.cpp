#include "run_driver.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "build_info.hpp"
#include "input_error.hpp"
#include "particles_csv.hpp"
#include "state_hash.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

// Write `text` to `path` atomically: temporary name, fsync, rename, fsync the directory.
void write_file_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(tmp.string() + ": cannot create");
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t w = ::write(fd, text.data() + done, text.size() - done);
      if (w < 0) {
        ::close(fd);
        throw std::runtime_error(tmp.string() + ": write failed");
      }
      done += static_cast<std::size_t>(w);
    }
    ::fsync(fd);
    ::close(fd);
  }
  fs::rename(tmp, path);
  const int dfd = ::open(path.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
}

std::string clock_text(double s) {
  if (!std::isfinite(s) || s < 0) return "--:--:--";
  const auto t = static_cast<long long>(s + 0.5);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld", t / 3600, (t / 60) % 60, t % 60);
  return buf;
}

class Progress {
 public:
  Progress(const RunOptions& o, double interval_s, std::uint64_t end_step, double dt_s)
      : out_(o.progress), tty_(o.progress_is_terminal), interval_s_(tty_ ? 0.5 : interval_s),
        end_step_(end_step), dt_s_(dt_s), start_(clock::now()), last_(start_) {}

  void maybe_report(const State& s, const std::string& phase) {
    if (!out_) return;
    const auto now = clock::now();
    if (std::chrono::duration<double>(now - last_).count() < interval_s_) return;
    const double since = std::chrono::duration<double>(now - last_).count();
    const double rate = static_cast<double>(s.step - last_step_) / since;
    last_ = now;
    last_step_ = s.step;
    const double left = static_cast<double>(end_step_ - s.step) / rate;
    char buf[256];
    std::snprintf(buf, sizeof buf, "t = %.3f s of %.3f s | %s | rotations %.3f | %.0f steps/s | left %s",
                  s.time_s, static_cast<double>(end_step_) * dt_s_, phase.c_str(),
                  s.walls.wheel_angle_rad / (2.0 * M_PI), rate, clock_text(left).c_str());
    if (tty_)
      *out_ << "\r" << buf << "\x1b[K" << std::flush;
    else
      *out_ << buf << "\n" << std::flush;
  }
  void finish() {
    if (out_ && tty_) *out_ << "\n";
  }
  double elapsed_s() const { return std::chrono::duration<double>(clock::now() - start_).count(); }

 private:
  using clock = std::chrono::steady_clock;
  std::ostream* out_;
  bool tty_;
  double interval_s_;
  std::uint64_t end_step_;
  double dt_s_;
  clock::time_point start_, last_;
  std::uint64_t last_step_ = 0;
};

}  // namespace

void require_fresh_run_dir(const std::string& out_dir) {
  std::error_code ec;
  if (!fs::exists(out_dir, ec)) return;
  if (!fs::is_directory(out_dir, ec))
    throw InputError(out_dir + ": --out exists and is not a directory");
  if (!fs::is_empty(out_dir, ec))
    throw InputError(out_dir + ": --out is not empty; choose a new directory (runs are never overwritten)");
}

void run_plan(Simulation& sim, const PhasePlan& plan, const PhaseEvent& on_phase,
              const std::function<void()>& on_chunk) {
  constexpr std::uint64_t kChunk = 1000;  // steps between progress looks
  while (sim.state().phase < plan.size()) {
    const std::uint32_t ph = sim.state().phase;
    if (sim.state().step >= plan[ph].end_step) {
      on_phase("phase_finished", plan[ph].name);
      if (ph + 1 == plan.size()) {
        sim.set_phase(ph + 1);
        break;
      }
      enter_phase(sim, ph + 1, plan[ph + 1]);
      on_phase("phase_started", plan[ph + 1].name);
      continue;
    }
    sim.advance(std::min(kChunk, plan[ph].end_step - sim.state().step));
    on_chunk();
  }
}

RunResult run_new(const Config& config, Scenario scenario, const RunOptions& o) {
  require_fresh_run_dir(o.out_dir);
  const fs::path dir(o.out_dir);
  fs::create_directories(dir);
  write_file_atomic(dir / "config.toml", resolved_toml(config));

  Simulation& sim = scenario.sim;
  const PhasePlan& plan = scenario.plan;
  EventLog log((dir / "events.jsonl").string());
  const auto hash = [&] { return hash_hex(state_hash(sim.state(), sim.properties())); };
  const auto event = [&](const std::string& type, const JsonObject& payload) {
    log.append(type, sim.state().step, sim.state().time_s, hash(), payload);
  };

  JsonObject started;
  started.add("scene", config.scene == Scene::couette ? "couette" : "particles")
      .add("config", config.path)
      .add("disks", static_cast<std::uint64_t>(sim.properties().size()))
      .add("free_disks", static_cast<std::uint64_t>(sim.mobile_ids().size()))
      .add("dt_s", config.model.dt_s)
      .add("threads", o.threads)
      .add("version", build::version)
      .add("commit", build::commit)
      .add("compiler", build::compiler)
      .add("flags", build::flags);
  event("run_started", started);

  Progress progress(o, config.progress_every_s, plan.back().end_step, config.model.dt_s);
  enter_phase(sim, 0, plan[0]);
  event("phase_started", JsonObject().add("phase", plan[0].name));
  run_plan(
      sim, plan,
      [&](const std::string& type, const std::string& phase) {
        event(type, JsonObject().add("phase", phase));
      },
      [&] {
        const std::size_t ph = std::min<std::size_t>(sim.state().phase, plan.size() - 1);
        progress.maybe_report(sim.state(), plan[ph].name);
      });
  progress.finish();

  RunResult result;
  result.wall_s = progress.elapsed_s();
  result.steps = sim.state().step;
  result.state_hash = state_hash(sim.state(), sim.properties());
  write_file_atomic(dir / "final_state.csv", particles_csv(sim));
  event("run_finished", JsonObject()
                            .add("steps", result.steps)
                            .add("wall_s", result.wall_s)
                            .add("neighbour_rebuilds", sim.neighbours().rebuilds()));
  return result;
}

}  // namespace shearcell
