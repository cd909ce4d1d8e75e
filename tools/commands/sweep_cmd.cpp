#include "sweep_cmd.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include "analyze.hpp"
#include "config.hpp"
#include "input_error.hpp"
#include "plot_script.hpp"
#include "run_dir.hpp"
#include "sweep.hpp"

namespace shearcell {
namespace fs = std::filesystem;

namespace {

// The shearcell executable members run in: this one when it is shearcell, else the build's.
std::string shearcell_binary() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && self.filename() == "shearcell") return self.string();
  return SHEARCELL_BINARY_DEFAULT;
}

int print_status(const std::string& dir) {
  const auto members = read_members(dir);
  char line[512];
  std::snprintf(line, sizeof line, "%-28s %-12s %12s %10s %10s  %s\n", "member", "state", "t_s",
                "rotations", "wall_s", "last_event");
  std::cout << line;
  std::map<std::string, int> counts;
  for (const SweepMember& m : members) {
    const MemberStatus s = member_status(dir, m);
    ++counts[s.state];
    std::snprintf(line, sizeof line, "%-28s %-12s %12.3f %10.3f %10.1f  %s\n", s.name.c_str(),
                  s.state.c_str(), s.time_s, s.rotations, s.wall_s, s.last_event.c_str());
    std::cout << line;
  }
  for (const auto& [state, n] : counts) std::cout << state << " = " << n << "\n";
  return 0;
}

// The sweep file's analysis settings, as prepare_sweep_dir wrote them to analysis.txt.
struct AnalysisSettings {
  std::string window = "180:360";
  double every = 0.0;  // > 0: relaxation windows of this length, s
};

AnalysisSettings read_analysis_settings(const std::string& dir) {
  AnalysisSettings a;
  std::ifstream in(fs::path(dir) / "analysis.txt");
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("window = ", 0) == 0) a.window = l.substr(9);
    if (l.rfind("every = ", 0) == 0) a.every = std::stod(l.substr(8));
  }
  return a;
}

// A run's analyze keys over `window`, without figures.
std::map<std::string, std::string> analyze_keys(const std::string& run, const std::string& window) {
  AnalyzeOptions opt;
  opt.window = window;
  opt.plots = false;
  std::map<std::string, std::string> k;
  for (const auto& [key, v] : analyze_run(run, opt)) k[key] = v;
  return k;
}

// summary.csv: each member's analyze keys, kinematics then mechanics (README "Mechanics"),
// its state and final hash; the number of members analysed.
std::size_t write_member_table(const std::string& dir, const std::vector<SweepMember>& members,
                               const std::string& window) {
  const std::vector<const char*> columns = keys_around_band(
      {"nu_check", "omega_rad_s", "regime"},
      {"first_bin_v_theta_norm", "wheel_torque_Nm", "wheel_torque_Nm_err", "ring_torque_Nm",
       "bottom_torque_Nm", "bottom_slide_torque_Nm", "wheel_pressure_N_m", "ring_pressure_N_m",
       "ring_pressure_N_m_err", "mu_eff_wheel", "z_mean", "torque_balance_residual",
       "wheel_omega_mean_rad_s", "wheel_stalled_fraction", "window_s"});
  std::ofstream out(fs::path(dir) / "summary.csv");
  out << "member";
  for (const char* c : columns) out << "," << c;
  out << ",state,final_state_hash\n";
  std::size_t done = 0;
  for (const SweepMember& m : members) {
    const MemberStatus st = member_status(dir, m);
    std::map<std::string, std::string> k;
    if (st.state == "finished") {
      try {
        k = analyze_keys((fs::path(dir) / m.name).string(), window);
        ++done;
      } catch (const InputError& e) {
        std::cerr << m.name << ": not analyzed: " << e.what() << "\n";
      }
    }
    out << m.name;
    for (const char* c : columns) out << "," << k[c];
    out << "," << st.state << "," << st.state_hash << "\n";
  }
  return done;
}

// relaxation.csv: the shear band in consecutive windows of `every` seconds over each
// finished member.
void write_relaxation(const std::string& dir, const std::vector<SweepMember>& members,
                      double every) {
  std::ofstream rel(fs::path(dir) / "relaxation.csv");
  const std::vector<const char*> rel_columns = keys_around_band(
      {"regime"}, {"first_bin_v_theta_norm", "wheel_torque_Nm", "wheel_torque_Nm_err",
                   "ring_pressure_N_m", "ring_pressure_N_m_err", "mu_eff_wheel", "z_mean"});
  rel << "member,window_start_s,window_end_s,rotations";
  for (const char* col : rel_columns) rel << "," << col;
  rel << "\n";
  for (const SweepMember& m : members) {
    const MemberStatus st = member_status(dir, m);
    if (st.state != "finished") continue;
    const std::string run = (fs::path(dir) / m.name).string();
    const Config c = load_config(run + "/config.toml");
    // Window n starts n windows from the compression's end (no sum of rounded steps).
    const double start = c.protocol.compress_duration_s;
    const int windows = relaxation_windows(start, every, st.time_s, c.model.dt_s);
    for (int n = 0; n < windows; ++n) {
      const double t0 = start + n * every;
      char w[96];
      std::snprintf(w, sizeof w, "%.10g:%.10g", t0, t0 + every);
      std::map<std::string, std::string> k = analyze_keys(run, w);
      rel << m.name << "," << t0 << "," << t0 + every << ","
          << c.protocol.shear_omega_rad_s * (t0 + every - start) / (2 * M_PI);
      for (const char* col : rel_columns) rel << "," << k[col];
      rel << "\n";
    }
  }
}

// The sweep's figures, and every analysed member's profiles in one plot each (the paper's
// Figs. 4 and 5; for an Omega scan, rate (in)dependence).
void draw_sweep(const std::string& dir, const std::vector<SweepMember>& members) {
  if (run_plot_script("plot_sweep.py", {dir + "/summary.csv", dir}) != 0)
    throw InputError("tools/plots/plot_sweep.py could not draw the sweep's figures");
  std::vector<std::string> args = {dir};
  for (const SweepMember& m : members)
    if (fs::exists(fs::path(dir) / m.name / "analysis" / "summary.toml"))
      args.push_back((fs::path(dir) / m.name / "analysis").string());
  if (args.size() > 2 && run_plot_script("plot_compare.py", args) != 0)
    throw InputError("tools/plots/plot_compare.py could not draw the sweep's profiles");
}

int write_summary(const std::string& dir) {
  const auto members = read_members(dir);
  const AnalysisSettings settings = read_analysis_settings(dir);
  const std::size_t done = write_member_table(dir, members, settings.window);
  if (settings.every > 0.0) {
    write_relaxation(dir, members, settings.every);
    std::cout << "relaxation = " << dir << "/relaxation.csv\n";
  }
  std::cout << "summary = " << dir << "/summary.csv\nanalyzed = " << done << "\n";
  if (done > 0) draw_sweep(dir, members);
  return 0;
}

}  // namespace

int relaxation_windows(double start_s, double every_s, double end_s, double dt_s) {
  const double slack = std::max(1e-6 * every_s, dt_s);
  int n = 0;
  while (start_s + (n + 1) * every_s <= end_s + slack) ++n;
  return n;
}

namespace {

// A job array over members [first, last] (their indices in members.tsv).
std::string sbatch_script(const SweepCommand& c, const std::string& dir, std::size_t first,
                          std::size_t last, int threads, const std::string& bin) {
  const std::string adir = fs::absolute(dir).string();
  std::string s = "#!/bin/bash\n# shearcell sweep as a Slurm job array: one task per member.\n";
  s += "#SBATCH --job-name=shearcell-sweep\n";
  s += "#SBATCH --array=" + std::to_string(first) + "-" + std::to_string(last) + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(threads) + "\n#SBATCH --ntasks=1\n";
  s += "#SBATCH --time=" + c.time_limit + "\n";
  // SIGTERM to this script before the limit: the member checkpoints, the task requeues.
  s += "#SBATCH --signal=B:TERM@" + std::to_string(c.signal_before_s) + "\n";
  s += "#SBATCH --requeue\n#SBATCH --open-mode=append\n";
  s += "#SBATCH --output=" + adir + "/logs/slurm-%A_%a.out\n";
  if (!c.partition.empty()) s += "#SBATCH --partition=" + c.partition + "\n";
  for (const std::string& a : c.sbatch_args) s += "#SBATCH " + a + "\n";
  s += "set -u\nbin='" + bin + "'\ndir='" + adir + "'\n";
  s += "\"$bin\" sweep \"$dir\" --member \"$SLURM_ARRAY_TASK_ID\" --threads-per-job " +
       std::to_string(threads) + " &\nchild=$!\n";
  s += "trap 'kill -TERM $child 2>/dev/null' TERM\n";
  s += "wait $child; status=$?\n";
  s += "while kill -0 $child 2>/dev/null; do wait $child; status=$?; done\n";
  s += "if \"$bin\" sweep \"$dir\" --member \"$SLURM_ARRAY_TASK_ID\" --check; then exit 0; fi\n";
  s += "echo \"member $SLURM_ARRAY_TASK_ID stopped (status $status); requeueing\"\n";
  s += "scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\"\n";
  return s;
}

// `--member K`: a Slurm array task runs (or resumes) member K; with `--check`, exits 0 when
// the member has nothing left to do.
int member_command(const SweepCommand& c, const std::string& bin) {
  const auto members = read_members(c.target);
  const auto k = static_cast<std::size_t>(c.member);
  if (c.check) {
    if (k >= members.size()) throw InputError("no member " + std::to_string(k));
    const std::string s = member_status(c.target, members[k]).state;
    return s == "finished" || s == "unstable" || s == "failed" ? 0 : 1;
  }
  return run_member(c.target, k, c.threads_per_job > 0 ? c.threads_per_job : 1, bin);
}

// Submits `file` through sbatch; its job id.
std::string sbatch_submit(const std::string& extra, const std::string& file) {
  const std::string cmd = "sbatch --parsable " + extra + " '" + file + "'";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) throw InputError("sbatch: cannot run");
  char buf[256] = "";
  const bool got = std::fgets(buf, sizeof buf, p) != nullptr;
  const int rc = pclose(p);
  if (!got || rc != 0) throw InputError("sbatch failed to submit " + file);
  std::string id = buf;
  while (!id.empty() && (id.back() == '\n' || id.back() == '\r')) id.pop_back();
  return id.substr(0, id.find(';'));
}

// `--slurm`: run members in one job array, branch members (if any) in a second that starts
// when every task of the first has completed successfully.
int slurm_sweep(const SweepCommand& c, const SweepFile& sweep, const std::string& bin) {
  prepare_sweep_dir(sweep, c.out_dir);
  const int threads = c.threads_per_job > 0
                          ? c.threads_per_job
                          : (sweep.threads_per_job > 0 ? sweep.threads_per_job : 1);
  std::size_t runs = 0;
  while (runs < sweep.members.size() && sweep.members[runs].base.empty()) ++runs;
  const bool has_branches = runs < sweep.members.size();
  const std::string script = (fs::path(c.out_dir) / "sweep.sbatch").string();
  const std::string branches = (fs::path(c.out_dir) / "sweep_branches.sbatch").string();
  std::ofstream(script) << sbatch_script(c, c.out_dir, 0, runs - 1, threads, bin);
  std::cout << "sbatch_script = " << script << "\n";
  if (has_branches) {
    std::ofstream(branches) << sbatch_script(c, c.out_dir, runs, sweep.members.size() - 1,
                                             threads, bin);
    std::cout << "sbatch_branches_script = " << branches << "\n";
  }
  if (c.dry_run) return 0;
  const std::string id = sbatch_submit("", script);
  std::cout << "slurm_job_id = " << id << "\n";
  if (has_branches)
    std::cout << "slurm_branches_job_id = " << sbatch_submit("--dependency=afterok:" + id, branches)
              << "\n";
  return 0;
}

// The sweep on this machine: its members as local processes, then the status and summary.
int local_sweep(const SweepCommand& c, const SweepFile& sweep, const std::string& bin) {
  SweepOptions o;
  o.out_dir = c.out_dir;
  o.jobs = c.jobs;
  o.threads_per_job = c.threads_per_job;
  o.retry_failed = c.retry_failed;
  o.binary = bin;
  o.progress = &std::cerr;
  const int rc = run_sweep(sweep, o);
  print_status(c.out_dir);
  if (rc == 130) {
    std::cerr << "sweep stopped; every member checkpointed. Run the same command to go on.\n";
    return 0;
  }
  write_summary(c.out_dir);
  return rc;
}

}  // namespace

int run_sweep_command(const SweepCommand& c) {
  const std::string bin = shearcell_binary();
  if (c.status) return print_status(c.target);
  if (c.summary) return write_summary(c.target);
  if (c.member >= 0) return member_command(c, bin);
  if (c.out_dir.empty()) throw InputError("sweep: --out DIR is required to run a sweep");
  const SweepFile sweep = load_sweep(c.target);
  return c.slurm ? slurm_sweep(c, sweep, bin) : local_sweep(c, sweep, bin);
}

}  // namespace shearcell
