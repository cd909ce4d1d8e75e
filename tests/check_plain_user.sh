#!/usr/bin/env bash
# The entries that once needed root, run as a plain user (issue 29): when the suite runs as
# root, as the system's unprivileged `nobody` (runuser), disk_full (in a user and mount
# namespace of its own) and a Slurm cluster of nobody's own that runs a small cell as a
# batch job to the hash the same run gives locally. Run as a plain user already, the suite's
# own disk_full and slurm_sweep entries are that check: this one then says so and counts as
# skipped (exit 77), never as passed.
#   usage: check_plain_user.sh SHEARCELL SOURCE_DIR
set -u
bin=$1
src=$2
if [ "$(id -u)" -ne 0 ]; then
  echo "SKIPPED: the suite runs as uid $(id -u) already: disk_full and slurm_sweep ran as this plain user"
  exit 77
fi
user=nobody
id "$user" > /dev/null 2>&1 || { echo "SKIPPED: no user '$user' on this machine to run as"; exit 77; }
as_user() { runuser -u "$user" -- env HOME=/tmp PATH="$PATH" "$@"; }
# A checkout under a private home (/root/...) is out of nobody's reach: nothing to check.
as_user test -x "$bin" -a -r "$src/tests/data/small_cell.toml" -a -r "$src/tests/slurm/cluster.sh" ||
  { echo "SKIPPED: $user cannot read this checkout ($src) or run $bin"; exit 77; }
failed=0
as_user bash "$src/tests/check_disk_full.sh" "$bin" "$src/tests/data/small_cell.toml"
status=$?
if [ "$status" -eq 77 ]; then
  echo "SKIPPED: disk_full cannot run as $user here (no unprivileged user namespaces)"
  exit 77
fi
[ "$status" -eq 0 ] || { echo "FAIL: disk_full as $user (exit $status)"; failed=1; }

work=$(as_user mktemp -d /tmp/shearcell-plain-XXXXXX)
cleanup() {
  as_user bash "$src/tests/slurm/cluster.sh" stop "$work/cluster" > /dev/null 2>&1
  rm -rf "$work"
}
trap cleanup EXIT
as_user bash "$src/tests/slurm/cluster.sh" start "$work/cluster" || { echo "FAIL: a Slurm cluster as $user"; exit 1; }
run="$bin run $src/tests/data/small_cell.toml --until 0.3 --threads 1"
as_user env SLURM_CONF="$work/cluster/slurm.conf" timeout 60 sbatch --chdir="$work" --output="$work/job.out" \
  --wrap "$run --out $work/batch" > /dev/null || { echo "FAIL: sbatch as $user"; failed=1; }
for _ in $(seq 300); do grep -q '^state_hash' "$work/job.out" 2>/dev/null && break; sleep 0.2; done
batch=$(sed -n 's/^state_hash = //p' "$work/job.out" 2>/dev/null)
owner=$(stat -c %U "$work/batch/events.jsonl" 2>/dev/null)
local_hash=$($run --out "$work/local" 2>/dev/null | sed -n 's/^state_hash = //p')
echo "slurm as $user: batch job's state_hash '$batch' (written by $owner), local run's '$local_hash'"
[ -n "$batch" ] && [ "$batch" = "$local_hash" ] || { echo "FAIL: the batch job's hash"; failed=1; }
[ "$owner" = "$user" ] || { echo "FAIL: the batch job ran as '$owner', not $user"; failed=1; }
[ "$failed" -eq 0 ] && echo "plain_user: disk_full and a Slurm batch job pass as $user"
exit "$failed"
