#include "cli.hpp"

#include <omp.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "accuracy.hpp"
#include "analyze.hpp"
#include "bench.hpp"
#include "branch.hpp"
#include "config.hpp"
#include "diff.hpp"
#include "export_vtk.hpp"
#include "input_error.hpp"
#include "json.hpp"
#include "plot_script.hpp"
#include "run_dir.hpp"
#include "run_driver.hpp"
#include "scene_setup.hpp"
#include "state_hash.hpp"
#include "stress.hpp"
#include "sweep_cmd.hpp"
#include "verify.hpp"

namespace shearcell {
namespace {

constexpr int kBadInput = 2;

std::vector<std::string> with_until(const Config& probe, std::vector<std::string> sets,
                                    double until) {
  if (until > 0.0) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", until);
    sets.push_back(
        std::string(probe.scene == Scene::couette ? "shear.until=" : "particles.until=") + buf);
  }
  return sets;
}

int cmd_check(const std::string& path, const std::vector<std::string>& sets) {
  const Config config = load_config(path, sets);
  build_scenario(config);  // placement too: "more disks than fit" is found here
  for (const auto& [k, v] : check_report(config)) std::cout << k << " = " << v << "\n";
  return 0;
}

RunOptions run_options(int threads) {
  if (threads < 1) throw InputError("--threads must be at least 1");
  omp_set_num_threads(threads);
  RunOptions options;
  options.threads = threads;
  options.progress = &std::cerr;
  options.progress_is_terminal = ::isatty(STDERR_FILENO) != 0;
  return options;
}

int report(const std::string& dir, const RunResult& r) {
  if (r.end == RunEnd::unstable) {
    std::cerr << "shearcell: instability: " << r.instability
              << "; the run stopped, its last good checkpoint is kept (" << dir
              << "/checkpoints)\n";
    std::cout << "state_hash = " << hash_hex(r.state_hash) << "\n";
    return 3;
  }
  if (r.end == RunEnd::stopped_by_signal)
    std::cerr << "stopped by " << (r.signal == SIGINT ? "SIGINT" : "SIGTERM")
              << " at t = " << r.time_s << " s with a checkpoint; continue with: shearcell resume "
              << dir << "\n";
  std::cerr << "results in " << dir
            << "/: config.toml, events.jsonl, checkpoints/, frames/, final_state.csv\n";
  std::cout << "run_dir = " << dir << "\n";
  std::cout << "steps = " << r.steps << "\n";
  std::cout << "time_s = " << r.time_s << "\n";
  std::cout << "wall_s = " << r.wall_s << "\n";
  std::cout << "state_hash = " << hash_hex(r.state_hash) << "\n";
  return 0;
}

int cmd_run(const std::string& path, const std::string& out, double until, int threads,
            const std::vector<std::string>& sets) {
  const Config probe = load_config(path, sets);
  const Config config = load_config(path, with_until(probe, sets, until));
  require_fresh_run_dir(out);
  const RunOptions options = run_options(threads);
  auto run = Run::create(config, build_scenario(config), out, options);
  return report(out, run->execute());
}

int cmd_resume(const std::string& dir, double until, int threads) {
  const RunOptions options = run_options(threads);
  std::unique_ptr<Run> run;
  try {
    run = Run::resume(dir, until, options);
  } catch (const RunAlreadyFinished& e) {
    std::cerr << dir << ": " << e.what() << "\n";
    return 0;
  }
  std::cerr << run->notes();
  return report(dir, run->execute());
}

int cmd_branch(const BranchRequest& request, int threads) {
  const RunOptions options = run_options(threads);
  std::string notes;
  auto run = branch_run(request, options, notes);
  std::cerr << notes;
  return report(request.out_dir, run->execute());
}

int cmd_replay(const std::string& dir, const ReplayOptions& options) {
  if (options.threads < 1) throw InputError("--threads must be at least 1");
  if (options.jobs < 0) throw InputError("--jobs must be at least 1 (0: one per core)");
  const ReplayReport r = replay_run(dir, options);
  for (const std::string& w : r.warnings) std::cerr << "warning: " << w << "\n";
  for (const ReplayFinding& f : r.findings)
    std::cerr << "mismatch at step " << f.step << " (t = " << f.time_s << " s): " << f.item << ": "
              << f.what << "\n";
  std::cout << "run_dir = " << dir << "\n";
  std::cout << "segments = " << r.segments << "\n";
  std::cout << "jobs = " << r.jobs << "\n";
  std::cout << "steps = " << r.steps << "\n";
  std::cout << "checkpoints = " << r.checkpoints << "\n";
  std::cout << "frames = " << r.frames << "\n";
  std::cout << "events = " << r.events << "\n";
  std::cout << "other_build = " << (r.warnings.empty() ? "no" : "yes") << "\n";
  std::cout << "mismatches = " << r.findings.size() << "\n";
  if (!r.identical()) {
    const ReplayFinding& f = r.findings.front();
    std::cout << "first_mismatch_step = " << f.step << "\n";
    std::cout << "first_mismatch_time_s = " << f.time_s << "\n";
    std::cout << "first_mismatch_item = " << f.item << "\n";
    std::cout << "first_mismatch = " << f.what << "\n";
  }
  std::cout << "result = " << (r.identical() ? "bit-identical" : "mismatch") << "\n";
  std::cout << "wall_s = " << r.wall_s << "\n";
  std::cout << "original_wall_s = " << r.original_wall_s << "\n";
  return r.identical() ? 0 : 1;
}

int cmd_diff(const std::string& a, const std::string& b, const std::string& csv,
             const std::string& plot) {
  const DiffReport r = diff_runs(a, b);
  const std::string table = csv.empty() ? "diff.csv" : csv;
  write_diff_csv(r, table);
  std::cout << "ancestry = " << r.ancestry << "\n";
  std::cout << "units = position " << r.length_unit << " (" << r.length_m << " m), velocity "
            << r.velocity_unit << " (" << r.velocity_m_s << " m/s), spin " << r.rate_unit << "\n";
  char line[256];
  std::snprintf(line, sizeof line, "%10s %12s %5s %12s %12s %12s %12s %12s %8s\n", "step", "time_s",
                "same", "max_pos", "rms_pos", "max_vel", "rms_vel", "rms_spin", "farthest");
  std::cout << line;
  const std::size_t n = r.rows.size(), every = n > 40 ? (n + 39) / 40 : 1;
  for (std::size_t k = 0; k < n; ++k) {
    if (k % every != 0 && k + 1 != n) continue;
    const DiffRow& x = r.rows[k];
    std::snprintf(line, sizeof line, "%10llu %12.6f %5s %12.4e %12.4e %12.4e %12.4e %12.4e %8llu\n",
                  static_cast<unsigned long long>(x.step), x.time_s, x.same_state ? "yes" : "no",
                  x.max_position, x.rms_position, x.max_velocity, x.rms_velocity, x.rms_spin,
                  static_cast<unsigned long long>(x.farthest_disk));
    std::cout << line;
  }
  if (r.growth.fitted)
    std::cout << "growth_fit = ln(rms_pos) linear in t from " << r.growth.t_begin_s << " to "
              << r.growth.t_end_s << " s (" << r.growth.points << " frames, r2 = " << r.growth.r2
              << ")\n";
  std::cout << "identical = " << (r.identical ? "true" : "false") << "\n";
  std::cout << "common_frames = " << r.common_frames << "\n";
  std::cout << "common_checkpoints = " << r.common_checkpoints << "\n";
  std::cout << "first_difference_step = "
            << (r.differs ? std::to_string(r.first_difference_step) : "") << "\n";
  char t[64] = "";
  if (r.differs) std::snprintf(t, sizeof t, "%.10g", r.first_difference_time_s);
  std::cout << "first_difference_time_s = " << t << "\n";
  std::cout << "first_difference_item = " << r.first_difference_item << "\n";
  std::snprintf(t, sizeof t, "%.6g", r.growth.rate_per_s);
  std::cout << "growth_rate_per_s = " << (r.growth.fitted ? t : "") << "\n";
  std::snprintf(t, sizeof t, "%.3g", r.growth.rate_err_per_s);
  std::cout << "growth_rate_err_per_s = " << (r.growth.fitted ? t : "") << "\n";
  std::snprintf(t, sizeof t, "%.6g", r.growth.saturation_time_s);
  std::cout << "saturation_time_s = " << (r.growth.saturated ? t : "") << "\n";
  std::cout << "csv = " << table << "\n";
  if (!plot.empty()) {
    if (run_plot_script("plot_diff.py", {table, plot}) != 0)
      throw InputError("tools/plots/plot_diff.py could not draw " + plot);
    std::cout << "plot = " << plot << "\n";
  }
  return r.identical ? 0 : 1;
}

void print_lineage(const std::vector<EventLine>& events) {
  if (events.empty()) return;
  const EventLine& first = events.front();
  const std::string id = line_hash(first.text);
  std::cout << "lineage:\n";
  for (const Ancestor& a : ancestry_of(first)) {
    std::cout << "  run " << a.run_id << "  " << a.dir << "\n";
    std::cout << "    branched at step " << a.step << " (t = " << a.time_s << " s) from "
              << a.checkpoint << " [" << a.state_hash << "]: " << a.changes << "\n";
  }
  std::cout << "  run " << id << "  this run" << (first.type == "branched" ? "" : " (not a branch)")
            << "\n\n";
}

int cmd_log(const std::string& dir, bool json) {
  const std::string path = dir + "/events.jsonl";
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(dir + ": not a shearcell run directory (no events.jsonl)");
  std::stringstream ss;
  ss << in.rdbuf();
  LogCheck check = check_event_log(ss.str());
  if (check.error.empty())
    check.error = check_event_head(check, read_text_file(event_head_path(path)));
  if (json) {
    for (const EventLine& e : check.events) std::cout << e.text << "\n";
    if (!check.error.empty()) std::cerr << "event log broken: " << check.error << "\n";
    return check.error.empty() ? 0 : 1;
  }
  print_lineage(check.events);
  for (const EventLine& e : check.events) {
    char head[128];
    std::snprintf(head, sizeof head, "%5llu  step %10llu  t = %11.6f s  %-18s",
                  static_cast<unsigned long long>(e.seq), static_cast<unsigned long long>(e.step),
                  e.time_s, e.type.c_str());
    std::cout << head << " " << e.state_hash << "  " << e.wall_time << "  " << e.payload << "\n";
  }
  if (!check.error.empty()) {
    std::cout << "event log broken: " << check.error << "\n";
    return 1;
  }
  std::cout << check.events.size() << " events, hash chain intact\n";
  return 0;
}

// A command of the command line: its subcommand, and what running it does once parsed.
struct Command {
  CLI::App* sub;
  std::function<int()> action;
};
using Commands = std::vector<Command>;

// What run, resume and check share: a config, overrides, an end time, threads.
struct RunArgs {
  std::string config_path, out_dir, run_dir;
  std::vector<std::string> sets;
  double until = 0.0;
  int threads = omp_get_max_threads();
};

void add_check(CLI::App& app, Commands& commands) {
  auto a = std::make_shared<RunArgs>();
  auto* check =
      app.add_subcommand("check", "validate a config and print what it implies; writes nothing");
  check->add_option("CONFIG", a->config_path, "scene config (TOML)")->required();
  check->add_option("--set", a->sets, "override a config key, key=value (repeatable)");
  commands.push_back({check, [a] { return cmd_check(a->config_path, a->sets); }});
}

void add_run(CLI::App& app, Commands& commands) {
  auto a = std::make_shared<RunArgs>();
  auto* run = app.add_subcommand("run", "run a scene into a new run directory");
  run->add_option("CONFIG", a->config_path, "scene config (TOML)")->required();
  run->add_option("--out", a->out_dir, "run directory to create (must not exist or be empty)")
      ->required();
  run->add_option("--until", a->until,
                  "simulated time to stop at, s (sets shear.until / particles.until)");
  run->add_option("--threads", a->threads,
                  "threads of the force loop (results do not depend on it)");
  run->add_option("--set", a->sets, "override a config key, key=value (repeatable)");
  commands.push_back({run, [a] {
                        if (a->until < 0.0) throw InputError("--until must not be negative");
                        return cmd_run(a->config_path, a->out_dir, a->until, a->threads, a->sets);
                      }});
}

void add_resume(CLI::App& app, Commands& commands) {
  auto a = std::make_shared<RunArgs>();
  auto* resume = app.add_subcommand("resume", "continue a run from its newest valid checkpoint");
  resume->add_option("DIR", a->run_dir, "run directory")->required();
  resume->add_option("--until", a->until,
                     "simulated time to stop at, s (later than the run's end: go on)");
  resume->add_option("--threads", a->threads,
                     "threads of the force loop (results do not depend on it)");
  commands.push_back({resume, [a] {
                        if (a->until < 0.0) throw InputError("--until must not be negative");
                        return cmd_resume(a->run_dir, a->until, a->threads);
                      }});
}

void add_branch(CLI::App& app, Commands& commands) {
  auto rq = std::make_shared<BranchRequest>();
  auto threads = std::make_shared<int>(omp_get_max_threads());
  auto* branch = app.add_subcommand(
      "branch", "start a new run from a run's checkpoint, with changed keys or a perturbation");
  branch->add_option("DIR", rq->parent_dir, "the parent run directory")->required();
  branch
      ->add_option("--at", rq->at,
                   "simulated time, s: the newest checkpoint at or before it ('end': the newest)")
      ->required();
  branch->add_option("--out", rq->out_dir, "run directory to create (must not exist or be empty)")
      ->required();
  branch->add_option("--set", rq->sets,
                     "change a key, key=value (shear.omega, shear.until, contact.mu, bottom.mu, "
                     "output.*, watchdog.*, neighbours.skin, neighbours.wall_skin)");
  branch->add_option("--until", rq->until_s, "simulated time to stop at, s");
  branch->add_option(
      "--perturb", rq->perturb_d,
      "displace every free disk by this many small diameters d, in random directions");
  branch->add_option("--perturb-seed", rq->perturb_seed, "seed of the perturbation's directions");
  branch->add_option("--threads", *threads,
                     "threads of the force loop (results do not depend on it)");
  commands.push_back({branch, [rq, threads] {
                        if (rq->until_s < 0.0) throw InputError("--until must not be negative");
                        return cmd_branch(*rq, *threads);
                      }});
}

void add_replay(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<ReplayOptions>();
  auto dir = std::make_shared<std::string>();
  auto* replay = app.add_subcommand(
      "replay", "re-execute a run from its checkpoints and verify every recorded state hash");
  replay->add_option("DIR", *dir, "run directory")->required();
  replay->add_option("--from", o->from_s, "verify from this simulated time, s");
  replay->add_option("--to", o->to_s, "verify up to this simulated time, s");
  replay->add_option("--threads", o->threads, "threads per job (default 1)");
  replay->add_option(
      "--jobs", o->jobs,
      "segments replayed at once, each from its own checkpoint (default: one per core)");
  commands.push_back({replay, [o, dir] { return cmd_replay(*dir, *o); }});
}

void add_diff(CLI::App& app, Commands& commands) {
  struct Args {
    std::string a, b, csv, plot;
  };
  auto d = std::make_shared<Args>();
  auto* diff = app.add_subcommand("diff", "compare two runs of the same scene frame by frame");
  diff->add_option("DIR_A", d->a, "first run directory")->required();
  diff->add_option("DIR_B", d->b, "second run directory")->required();
  diff->add_option("--csv", d->csv, "the table of one row per common frame (default diff.csv)");
  diff->add_option("--plot", d->plot, "draw the separation against time (PNG)");
  commands.push_back({diff, [d] { return cmd_diff(d->a, d->b, d->csv, d->plot); }});
}

void add_analyze(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto no_plots = std::make_shared<bool>(false);
  auto* analyze = app.add_subcommand(
      "analyze", "profiles, distributions, shear band and flow regime of runs, with figures");
  analyze->add_option("DIR", o->dirs, "run directories")->required();
  analyze->add_option("--window", o->window,
                      "T0:T1, simulated s (default 180:360, clipped to the run)");
  analyze->add_option("--bin", o->bin_d, "radial bin width, in small diameters d");
  analyze->add_option("--threads", o->threads, "threads over frames");
  analyze->add_option("--compare", o->compare_out,
                      "with several runs: OUT/summary.csv and one figure per profile");
  analyze->add_flag("--no-plots", *no_plots, "numbers only, no figures");
  commands.push_back({analyze, [o, no_plots] {
                        o->plots = !*no_plots;
                        return run_analyze(*o);
                      }});
}

void add_export(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<ExportOptions>();
  auto* exp = app.add_subcommand("export", "frames for ParaView: VTK .vtp files and a .pvd series");
  exp->add_option("DIR", o->dir, "run directory")->required();
  exp->add_option("--vtk", o->out_dir, "directory to write (must not exist or be empty)")
      ->required();
  exp->add_option("--every", o->every, "export every K-th frame");
  commands.push_back({exp, [o] { return run_export_vtk(*o); }});
}

void add_sweep(CLI::App& app, Commands& commands) {
  auto c = std::make_shared<SweepCommand>();
  auto* sweep = app.add_subcommand(
      "sweep", "many runs (Table II, Omega scans): locally J at a time or as a Slurm job array");
  sweep->add_option("TARGET", c->target, "SWEEP.toml, or a sweep DIR with --status/--summary")
      ->required();
  sweep->add_option("--out", c->out_dir, "the sweep's directory");
  sweep->add_option("--jobs", c->jobs, "members at a time (default: cores / threads per job)");
  sweep->add_option("--threads-per-job", c->threads_per_job, "threads of each member");
  sweep->add_flag("--retry-failed", c->retry_failed, "run failed members again");
  sweep->add_flag("--status", c->status, "one line per member, from its event log");
  sweep->add_flag("--summary", c->summary, "analyze finished members: summary.csv, figures");
  sweep->add_option("--member", c->member, "run or resume this member (a Slurm task)");
  sweep->add_flag("--check", c->check, "with --member: exit 0 when it has nothing left to do");
  sweep->add_flag("--slurm", c->slurm, "write DIR/sweep.sbatch and submit it with sbatch");
  sweep->add_flag("--dry-run", c->dry_run, "with --slurm: write the script, do not submit");
  sweep->add_option("--partition", c->partition, "Slurm partition");
  sweep->add_option("--time", c->time_limit, "Slurm time limit per task, HH:MM:SS");
  sweep->add_option("--signal-before", c->signal_before_s,
                    "seconds before the limit at which a task checkpoints and requeues");
  sweep->add_option("--sbatch-arg", c->sbatch_args, "extra #SBATCH line (repeatable)");
  commands.push_back({sweep, [c] { return run_sweep_command(*c); }});
}

void add_log(CLI::App& app, Commands& commands) {
  auto dir = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto* log = app.add_subcommand("log", "print a run's lineage and events, check the hash chain");
  log->add_option("DIR", *dir, "run directory")->required();
  log->add_flag("--json", *json, "the events as JSON lines, for scripts");
  commands.push_back({log, [dir, json] { return cmd_log(*dir, *json); }});
}

void add_accuracy(CLI::App& app, Commands& commands) {
  auto acc = std::make_shared<AccuracyOptions>();
  auto* accuracy =
      app.add_subcommand("accuracy", "run time against error for each integrator and time step");
  accuracy->add_option("--config", acc->config_path,
                       "couette scene to measure the shear-cell errors on");
  accuracy->add_option("--out", acc->out_dir,
                       "directory for accuracy.csv (must not exist or be empty)");
  accuracy->add_option("--horizon", acc->horizon_s, "time after which positions are compared, s");
  accuracy->add_option("--window", acc->window_s,
                       "time over which the velocity profile is compared, s");
  accuracy->add_flag("--quick", acc->quick,
                     "velocity Verlet at t_c/20 and t_c/50 on the small test cell, horizon "
                     "0.01 s, window 0.02 s (about ten seconds)");
  commands.push_back({accuracy, [acc, accuracy] {
                        if (acc->quick) {
                          if (accuracy->count("--config") == 0)
                            acc->config_path =
                                std::string(SHEARCELL_TOOLS_DIR) + "/../tests/data/small_cell.toml";
                          if (accuracy->count("--horizon") == 0) acc->horizon_s = 0.01;
                          if (accuracy->count("--window") == 0) acc->window_s = 0.02;
                        }
                        return run_accuracy(*acc);
                      }});
}

void add_stress(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<StressOptions>();
  auto* stress = app.add_subcommand(
      "stress", "raise dt, k_n, Omega and density until runs break (run from the source tree)");
  stress->add_option("--shear", o->shear_s, "simulated shear per run after compression, s");
  stress->add_flag("--quick", o->quick,
                   "two runs only: dt = t_c/50 (stable) and t_c/1.4 (past the limit)");
  commands.push_back({stress, [o] { return run_stress(*o); }});
}

void add_keys(CLI::App& app, Commands& commands) {
  auto* keys = app.add_subcommand("keys", "print the reference of every config key (Markdown)");
  commands.push_back({keys, [] {
                        std::cout << schema_markdown();
                        return 0;
                      }});
}

void add_bench(CLI::App& app, Commands& commands) {
  auto o = std::make_shared<BenchOptions>();
  auto* bench = app.add_subcommand("bench", "time a scene: us per step, wall time per rotation");
  bench
      ->add_option("CONFIG", o->config_path,
                   "scene config (TOML), or a run directory: timed from its newest checkpoint")
      ->required();
  bench->add_option("--threads", o->threads, "thread counts to time, e.g. --threads 1 2")
      ->delimiter(',');
  bench->add_option("--steps", o->steps, "timed steps per thread count");
  bench->add_option("--warmup", o->warmup_s,
                    "run to this simulated time before timing, s (from a run directory: "
                    "nothing when its checkpoint is later)");
  bench->add_option("--set", o->sets, "override a config key, key=value (repeatable)");
  bench->add_option("--csv", o->csv_path, "append the results to this CSV file");
  bench->add_flag("--json", o->json, "one JSON object per thread count");
  bench->add_flag("--output", o->output, "also time checkpoint and frame writes");
  bench
      ->add_option("--kernels", o->kernels,
                   "kernel sets to time, e.g. --kernels avx512,avx2,scalar (default: the "
                   "widest this processor runs); all give the same bits")
      ->delimiter(',');
  bench
      ->add_option("--passes", o->passes,
                   "steps to time, e.g. --passes one,swept,paired,two: each disk's step ended "
                   "and the next begun in one pass over the disks, that pass swept with the pair "
                   "pass (a large cell's), the same with several steps a sweep when one thread "
                   "sweeps, or in two passes (default: by the cell's size, as a run does); all "
                   "give the same bits")
      ->delimiter(',');
  bench->add_flag("--tune", o->tune,
                  "measure the engine's size thresholds on this machine (CONFIG's model) and "
                  "print them as environment variables; they change no bit");
  bench->add_option("--tune-sizes", o->tune_sizes, "disk counts --tune measures at")
      ->delimiter(',');
  bench
      ->add_option("--stages", o->stages,
                   "also time each stage of the step alone (1 thread), the fastest of N runs")
      ->check(CLI::Range(1, 1000000));
  commands.push_back({bench, [o] { return run_bench(*o); }});
}

}  // namespace

int cli_main(const std::vector<std::string>& args) {
  CLI::App app{"shearcell: a deterministic DEM simulator of the 2D granular Couette shear cell",
               "shearcell"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "shearcell 0.1.0");
  Commands commands;
  for (const auto add :
       {add_check, add_run, add_resume, add_branch, add_replay, add_diff, add_analyze, add_export,
        add_sweep, add_log, add_accuracy, add_stress, add_keys, add_bench})
    add(app, commands);

  std::vector<std::string> argv_rev(args.rbegin(), args.rend());
  try {
    app.parse(argv_rev);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  }
  try {
    for (const Command& c : commands)
      if (c.sub->parsed()) return c.action();
  } catch (const InputError& e) {
    std::cerr << "shearcell: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    // Unreadable files, a full disk, a failed HDF5 call: a message and a status, never an
    // abort.
    std::cerr << "shearcell: error: " << e.what() << "\n";
    return kBadInput;
  }
  return kBadInput;
}

}  // namespace shearcell
