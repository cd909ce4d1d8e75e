#pragma once
// The `shearcell sweep` command: local runs, Slurm job arrays, --status and --summary.
#include <string>
#include <vector>

namespace shearcell {

struct SweepCommand {
  std::string target;  // SWEEP.toml, or DIR for --status, --summary, --member
  std::string out_dir;
  int jobs = 0, threads_per_job = 0;
  bool retry_failed = false, status = false, summary = false;
  long member = -1;    // a Slurm array task: run or resume this member
  bool check = false;  // with member: exit 0 when it has nothing left to do
  bool slurm = false, dry_run = false;
  std::string partition, time_limit = "24:00:00";
  int signal_before_s = 120;
  std::vector<std::string> sbatch_args;
};

int run_sweep_command(const SweepCommand& command);

// How many whole relaxation windows of `every_s` fit between `start_s` and a run's end at
// `end_s`. A run ends on the step nearest its `until` (up to half a step of `dt_s` before
// it), so a window that ends within one step after `end_s` counts as whole.
int relaxation_windows(double start_s, double every_s, double end_s, double dt_s);

}  // namespace shearcell
