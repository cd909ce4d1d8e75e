#include "bench.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "build_info.hpp"
#include "checkpoint.hpp"
#include "config.hpp"
#include "frames.hpp"
#include "input_error.hpp"
#include "json.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"
#include "state_hash.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

std::string until_key(const Config& c) {
  return c.scene == Scene::couette ? "shear.until=" : "particles.until=";
}

// The kernel sets --kernels names, each one this processor runs; the widest when none.
std::vector<Kernels> kernel_sets(const BenchOptions& o) {
  const Kernels widest = widest_kernels();
  std::vector<Kernels> sets;
  for (const std::string& name : o.kernels) {
    Kernels k = Kernels::scalar;
    if (name == "avx512")
      k = Kernels::avx512;
    else if (name == "avx2")
      k = Kernels::avx2;
    else if (name != "scalar")
      throw InputError("--kernels: '" + name + "' is not a kernel set (scalar, avx2, avx512)");
    if (k > widest)
      throw InputError("--kernels: this processor does not run the " + name +
                       " kernels (the widest it runs: " + kernels_name(widest) + ")");
    sets.push_back(k);
  }
  if (sets.empty()) sets.push_back(widest);
  return sets;
}

// A step as --passes names it: the passes, whether the one pass sweeps, and whether one
// thread's sweep may take two steps.
struct StepChoice {
  Passes passes;
  Sweeps sweeps;
  StepPairs pairs = StepPairs::by_size;
};

// The steps --passes names; by the cell's size when none.
std::vector<StepChoice> pass_sets(const BenchOptions& o) {
  std::vector<StepChoice> sets;
  for (const std::string& name : o.passes) {
    if (name == "one")
      sets.push_back({Passes::one, Sweeps::never});
    else if (name == "swept")
      sets.push_back({Passes::one, Sweeps::always, StepPairs::never});
    else if (name == "paired")
      sets.push_back({Passes::one, Sweeps::always, StepPairs::always});
    else if (name == "two")
      sets.push_back({Passes::two, Sweeps::never});
    else
      throw InputError("--passes: '" + name + "' is not a step (one, swept, paired, two)");
  }
  if (sets.empty()) sets.push_back({Passes::by_size, Sweeps::by_size});
  return sets;
}

// A kernel set and step, as bench names them.
struct Variant {
  const char* kernels;
  const char* step;  // one, swept or two: as the timed steps took it
};

// What one timing of `steps` steps from a state measured.
struct Timing {
  int threads = 0;
  double us = 0.0;            // per step
  double per_rotation = 0.0;  // wall seconds per wheel rotation (0 when the wheel stands)
  std::uint64_t rebuilds = 0, contacts = 0;
  std::size_t pairs = 0;
  std::uint64_t paired = 0;  // steps taken two in one sweep
  std::string hash;
  bool swept = false;  // the steps ended swept (sweep_plan.hpp), so:
  SweepPlan::Counts sweep{};
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// `steps` steps of a copy of `start` on `threads` threads, through its phases as a run
// takes them (a torque-limited wheel's motor included).
Timing time_steps(const Simulation& start, const PhasePlan& plan, int threads,
                  unsigned long long steps, double omega, double dt) {
  omp_set_num_threads(threads);
  Simulation sim = start;
  const std::uint64_t rebuilds0 = sim.neighbours().rebuilds(), paired0 = sim.paired_steps();
  const std::uint64_t stop = sim.state().step + steps;
  const auto t0 = std::chrono::steady_clock::now();
  run_plan(sim, plan, stop);
  if (sim.state().step < stop) sim.advance(stop - sim.state().step);  // past the last phase
  const double wall = seconds_since(t0);
  Timing t;
  t.threads = threads;
  t.swept = sim.swept();
  t.sweep = sim.sweep_counts();
  t.us = 1e6 * wall / static_cast<double>(steps);
  t.per_rotation = omega > 0 ? 2 * M_PI / (omega * dt) * wall / static_cast<double>(steps) : 0.0;
  t.contacts = contact_stats(sim.properties(), sim.state().disks, sim.listed_pairs()).contacts;
  t.hash = hash_hex(state_hash(sim.state(), sim.properties()));
  t.rebuilds = sim.neighbours().rebuilds() - rebuilds0;
  t.pairs = sim.neighbours().pair_count();
  t.paired = sim.paired_steps() - paired0;
  return t;
}

// One timing as a JSON object or a table row, and as a CSV row when asked for.
void report(const BenchOptions& o, std::size_t n, const Variant& v, const Timing& t) {
  const double rate = static_cast<double>(n) * 1e6 / t.us;
  if (o.json) {
    std::cout << JsonObject()
                     .add("config", o.config_path)
                     .add("disks", static_cast<std::uint64_t>(n))
                     .add("threads", t.threads)
                     .add("steps", static_cast<std::uint64_t>(o.steps))
                     .add("us_per_step", t.us)
                     .add("particle_steps_per_s", rate)
                     .add("s_per_rotation", t.per_rotation)
                     .add("neighbour_rebuilds", t.rebuilds)
                     .add("listed_pairs", static_cast<std::uint64_t>(t.pairs))
                     .add("contacts", t.contacts)
                     .add("state_hash", t.hash)
                     .add("kernels", std::string(v.kernels))
                     .add("passes", std::string(v.step))
                     .add("commit", build::commit)
                     .str()
              << "\n";
  } else {
    std::printf("%8d %12.2f %16.4g %16.1f %10llu %10zu %10llu %18s\n", t.threads, t.us, rate,
                t.per_rotation, static_cast<unsigned long long>(t.rebuilds), t.pairs,
                static_cast<unsigned long long>(t.contacts), t.hash.c_str());
  }
  if (o.csv_path.empty()) return;
  // The sets column: the --set overrides, and the kernels and step when asked for by name.
  std::vector<std::string> parts = o.sets;
  if (!o.kernels.empty()) parts.push_back(std::string("kernels=") + v.kernels);
  if (!o.passes.empty()) parts.push_back(std::string("passes=") + v.step);
  std::string sets_text;
  for (const std::string& part : parts) sets_text += (sets_text.empty() ? "" : ";") + part;
  std::ofstream csv(o.csv_path, std::ios::app);
  csv << build::commit << "," << o.config_path << "," << sets_text << "," << o.warmup_s << "," << n
      << "," << t.threads << "," << o.steps << "," << t.us << "," << t.per_rotation << ","
      << t.rebuilds << "," << t.contacts << "," << t.hash << "\n";
}

}  // namespace

Scenario bench_scenario(const std::string& path, std::vector<std::string> sets, double until_s,
                        Config& config) {
  char until[64];
  std::snprintf(until, sizeof until, "%.17g", until_s);
  const fs::path dir(path);
  if (!fs::is_directory(dir)) {
    sets.push_back(until_key(load_config(path, sets)) + until);
    config = load_config(path, sets);
    return build_scenario(config);
  }
  const fs::path toml = dir / "config.toml";
  if (!fs::is_regular_file(toml)) throw InputError(path + ": not a run directory (no config.toml)");
  sets.push_back(until_key(load_config(toml.string(), sets)) + until);
  config = load_config(toml.string(), sets);
  std::vector<fs::path> files;
  if (fs::is_directory(dir / "checkpoints"))
    for (const auto& e : fs::directory_iterator(dir / "checkpoints"))
      if (e.path().extension() == ".h5") files.push_back(e.path());
  if (files.empty()) throw InputError(path + ": no checkpoint in checkpoints/");
  const Checkpoint c = read_checkpoint(std::max_element(files.begin(), files.end())->string());
  return restore_scenario(config, c.state, c.props);
}

namespace {

// Times every kernel set and step asked for, on each thread count; the first timing's
// us/step (the base of the output costs).
double time_variants(const BenchOptions& o, const std::vector<Kernels>& sets,
                     const std::vector<StepChoice>& pass_list, Scenario& sc, const Config& config) {
  const double omega = sc.sim.state().walls.wheel_omega_rad_s;
  const std::size_t n = sc.sim.properties().size();
  double first_us = 0.0;
  std::vector<std::pair<Kernels, StepChoice>> variants;
  for (const Kernels set : sets)
    for (const StepChoice pass : pass_list) variants.emplace_back(set, pass);
  for (const auto& [set, pass] : variants) {
    EngineTuning tuning = sc.sim.tuning();
    tuning.widest = set;
    tuning.passes = pass.passes;
    tuning.sweeps = pass.sweeps;
    tuning.step_pairs = pass.pairs;
    sc.sim.set_tuning(tuning);
    Variant v{kernels_name(set), "two"};
    for (std::size_t k = 0; k < o.threads.size(); ++k) {
      const Timing timing =
          time_steps(sc.sim, sc.plan, o.threads[k], o.steps, omega, config.model.dt_s);
      if (first_us == 0.0) first_us = timing.us;
      // The step the timed steps took (a sweep waits for a table that is not sparse).
      v.step = timing.paired > 0                                                ? "paired"
               : timing.swept                                                   ? "swept"
               : sc.sim.plan(static_cast<std::size_t>(o.threads[k])).one_pass() ? "one"
                                                                                : "two";
      if (k == 0 && !o.json && (sets.size() > 1 || !o.kernels.empty() || !o.passes.empty()))
        std::printf("# %s kernels, %s\n", v.kernels, v.step);
      report(o, n, v, timing);
      if (timing.swept && k == 0 && !o.json)
        std::printf(
            "# swept: %zu groups in rings of %zu rows (%.0f KB) in all, %zu with rows of "
            "their own\n",
            timing.sweep.ring_groups, timing.sweep.ring_rows,
            static_cast<double>(timing.sweep.ring_rows * kSumRow * sizeof(double)) / 1024.0,
            timing.sweep.own_groups);
      if (timing.paired > 0 && k == 0 && !o.json)
        std::printf("# paired: %llu of %llu steps several in one sweep\n",
                    static_cast<unsigned long long>(timing.paired), o.steps);
    }
  }
  sc.sim.set_tuning(EngineTuning{});  // the widest again, and the step by size, for what follows
  return first_us;
}

// --stages: the velocity-Verlet step's stages on 1 thread, the fastest of `runs` each.
void print_stages(const Simulation& sim, const Config& config, int runs) {
  if (config.model.integrator == Integrator::gear5)
    throw InputError(
        "bench --stages: times the velocity-Verlet step's stages; this scene "
        "uses time.integrator = 'gear5'");
  omp_set_num_threads(1);
  const Simulation::StageTimes st = sim.time_stages(runs);
  const double sum = st.pair_pass_us + st.gather_kick_us + st.kick_drift_us + st.walls_us;
  std::printf(
      "stages, 1 thread, fastest of %d runs each (us): pair pass %.2f (%.3f ns/pair), "
      "gather+kick %.2f, kick+drift %.2f, walls %.2f; sum %.2f\n",
      runs, st.pair_pass_us,
      1e3 * st.pair_pass_us /
          static_cast<double>(std::max<std::size_t>(sim.neighbours().pair_count(), 1)),
      st.gather_kick_us, st.kick_drift_us, st.walls_us, sum);
}

// A checkpoint of the state written and read back `repeats` times into `scratch`.
struct CheckpointCost {
  double write_s = 0.0, read_s = 0.0;  // each, on average
  std::uintmax_t bytes = 0;
};

CheckpointCost checkpoint_cost(const Simulation& sim, const Config& config, const fs::path& scratch,
                               int repeats) {
  const std::string events = "{}\n";
  const std::string toml = resolved_toml(config);
  CheckpointCost c;
  for (int k = 0; k < repeats; ++k) {
    char name[32];
    std::snprintf(name, sizeof name, "c%d.h5", k);
    const std::string path = (scratch / name).string();
    const auto t0 = std::chrono::steady_clock::now();
    write_checkpoint(path, sim.state(), sim.properties(), toml, events);
    c.write_s += seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    read_checkpoint(path);
    c.read_s += seconds_since(t1);
    c.bytes = fs::file_size(path);
  }
  c.write_s /= repeats;
  c.read_s /= repeats;
  return c;
}

// `frames` frames of the state appended to one segment in `scratch`, each with what a run
// measures for it: seconds per frame and bytes per frame.
std::pair<double, double> frame_cost(Simulation& sim, const fs::path& scratch, int frames) {
  const auto t0 = std::chrono::steady_clock::now();
  {
    FrameSegment seg(scratch.string(), sim.state().step, sim.properties().size());
    WallProbe probe;
    for (int k = 0; k < frames; ++k)
      seg.append(sim.state(), state_hash(sim.state(), sim.properties()),
                 mechanics_row(probe.measure(sim), sim.state().walls));
    seg.close();
  }
  const double frame_s = seconds_since(t0) / frames;
  std::uintmax_t bytes = 0;
  for (const auto& e : fs::directory_iterator(scratch))
    if (e.path().filename().string().rfind("segment_", 0) == 0) bytes = fs::file_size(e.path());
  return {frame_s, static_cast<double>(bytes) / frames};
}

// The walls' reactions alone, as each frame measures them (README "Mechanics"), or as a
// torque-limited wheel measures them every step (its wall pairs only): us each.
double probe_us(Simulation& sim, bool per_step, int repeats) {
  WallProbe probe;
  probe.measure(sim);  // its pairs taken from the list once
  const auto t0 = std::chrono::steady_clock::now();
  for (int k = 0; k < repeats; ++k)
    per_step ? (void)probe.grains_on_wheel(sim) : (void)probe.measure(sim);
  return 1e6 * seconds_since(t0) / repeats;
}

// --output: checkpoint, frame and wall-probe costs on the warmed state, against the
// 1-thread step time `step_us`, into a scratch directory removed afterwards.
void print_output_costs(Simulation& sim, const Config& config, double step_us) {
  const fs::path scratch =
      fs::temp_directory_path() / ("shearcell-bench-" + std::to_string(::getpid()));
  fs::create_directories(scratch);
  constexpr int kRepeats = 5, kFrames = 20;
  const CheckpointCost ck = checkpoint_cost(sim, config, scratch, kRepeats);
  const auto [frame_s, per_frame] = frame_cost(sim, scratch, kFrames);
  const double rate = config.frame_every_s > 0 ? per_frame / config.frame_every_s / 1e6 : 0.0;
  std::printf("checkpoint: %ju bytes, write %.2f ms (fsync included), read+verify %.2f ms\n",
              ck.bytes, 1e3 * ck.write_s, 1e3 * ck.read_s);
  std::printf(
      "frames: %.0f bytes/frame, %.2f ms/frame; at output.frame_every = %g s: %.3f MB per "
      "simulated "
      "second, %.1f MB for 360 s\n",
      per_frame, 1e3 * frame_s, config.frame_every_s, rate, rate * 360.0);
  const double steps_per_s_sim = 1.0 / config.model.dt_s;
  const double frame_probe_us = probe_us(sim, false, kFrames),
               step_probe_us = probe_us(sim, true, kFrames);
  std::printf(
      "wall reactions: %.1f us per frame (%.4f%% of the 1-thread step time at "
      "output.frame_every), %.1f us per step of a torque-limited wheel (%.1f%% of a step)\n",
      frame_probe_us,
      100.0 * frame_probe_us * 1e-6 / (config.frame_every_s * steps_per_s_sim * step_us * 1e-6),
      step_probe_us, 100.0 * step_probe_us / step_us);
  std::printf(
      "output cost at the defaults: checkpoints %.3f%%, frames %.3f%% of the 1-thread step "
      "time\n",
      100.0 * ck.write_s / (config.checkpoint_every_s * steps_per_s_sim * step_us * 1e-6),
      100.0 * frame_s / (config.frame_every_s * steps_per_s_sim * step_us * 1e-6));
  fs::remove_all(scratch);
}

}  // namespace

int run_bench(const BenchOptions& o) {
  if (o.tune) {
    const fs::path dir(o.config_path);
    return run_bench_tune(
        o, load_config(fs::is_directory(dir) ? (dir / "config.toml").string() : o.config_path,
                       o.sets));
  }
  const std::vector<Kernels> sets = kernel_sets(o);  // bad names refused before the warm-up
  const std::vector<StepChoice> pass_list = pass_sets(o);
  Config config;
  Scenario sc = bench_scenario(o.config_path, o.sets, o.warmup_s + 1e6, config);

  // Warm up through the plan (compression included) to the timing window.
  const std::uint64_t warm_steps = steps_for(o.warmup_s, config.model.dt_s);
  if (sc.sim.state().step == 0) enter_phase(sc.sim, 0, sc.plan[0]);
  if (warm_steps > sc.sim.state().step) run_plan(sc.sim, sc.plan, warm_steps);

  if (!o.json) {
    std::printf(
        "# %s: %zu disks (%zu free), dt = %.6g s, timed from t = %.3g s, %llu timed steps\n",
        o.config_path.c_str(), sc.sim.properties().size(), sc.sim.mobile_ids().size(),
        config.model.dt_s, sc.sim.state().time_s, o.steps);
    std::printf("%8s %12s %16s %16s %10s %10s %10s %18s\n", "threads", "us/step",
                "particle-steps/s", "s/rotation", "rebuilds", "pairs", "contacts", "state_hash");
  }
  const double first_us = time_variants(o, sets, pass_list, sc, config);
  if (o.stages > 0) print_stages(sc.sim, config, o.stages);
  if (o.output) print_output_costs(sc.sim, config, first_us);
  return 0;
}

}  // namespace shearcell
