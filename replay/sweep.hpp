#pragma once
// `shearcell sweep`: many runs (and branches of them), each a run directory under the
// sweep's DIR, run locally J at a time or as a Slurm job array, resumable at any point.
// The state of every member is read from its own event log: no database to go stale.
//
//   DIR/members.tsv       the members (name, kind, config, overrides, base, branch point)
//   DIR/<member>/         a run directory
//   DIR/logs/<member>.log what the member's processes printed; <member>.failed: why it failed

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "sweep_file.hpp"

namespace shearcell {

struct MemberStatus {
  std::string name;
  std::string state;  // pending, running, stopped, interrupted, finished, unstable, failed
  double time_s = 0.0, rotations = 0.0, wall_s = 0.0;
  std::string last_event, state_hash, failure;
};

// Members of a sweep directory (from DIR/members.tsv). Throws InputError.
std::vector<SweepMember> read_members(const std::string& dir);
MemberStatus member_status(const std::string& dir, const SweepMember& m);

struct SweepOptions {
  std::string out_dir;
  int jobs = 0;             // 0: cores / threads_per_job
  int threads_per_job = 0;  // 0: the sweep file's, else 1
  bool retry_failed = false;
  std::string binary;  // the shearcell executable the members run in
  std::ostream* progress = nullptr;
};

// Writes DIR/members.tsv (or checks that it is the same sweep), then runs every member
// that is not finished. Returns 0 when every member finished (or ended unstable, which is
// recorded), 1 when some failed, 130 when stopped by SIGINT/SIGTERM (members checkpoint).
int run_sweep(const SweepFile& sweep, const SweepOptions& options);

// Prepare DIR for a sweep (members.tsv, logs/) without running anything.
void prepare_sweep_dir(const SweepFile& sweep, const std::string& dir);

// Run or resume one member in this process's child (a Slurm array task). Returns the
// member process's exit status.
int run_member(const std::string& dir, std::size_t index, int threads, const std::string& binary);

// Choose J and M for `cores` cores; `why` says why.
void default_jobs(int cores, int& jobs, int& threads_per_job, std::string& why);

}  // namespace shearcell
