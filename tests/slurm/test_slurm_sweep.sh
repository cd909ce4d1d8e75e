#!/usr/bin/env bash
# A real Slurm in the tests (issue 9): starts a single-node cluster (cluster.sh), submits a
# 3-member sweep of small cells as a job array whose time limit stops the long member, so
# its task checkpoints on Slurm's warning signal and requeues itself, and checks that every
# member ends with the state hashes of the same sweep run locally. Stops its daemons and
# removes its files whether it passes or fails.
#   usage: test_slurm_sweep.sh SHEARCELL SOURCE_DIR
set -u
bin=$1
src=$2
work=$(mktemp -d /tmp/shearcell-slurm-XXXXXX)
cleanup() {
  [ -n "${jobid:-}" ] && scancel "$jobid" 2>/dev/null
  bash "$src/tests/slurm/cluster.sh" stop "$work/cluster"
  rm -rf "$work"
}
trap cleanup EXIT
failed=0
passed=0
check() {  # check DESCRIPTION COMMAND...
  local what=$1
  shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $what"; fi
}

bash "$src/tests/slurm/cluster.sh" start "$work/cluster" || exit 1
export SLURM_CONF=$work/cluster/slurm.conf
cd "$work"
for k in a b; do sed 's/^until = .*/until = 2.0/' "$src/tests/data/sweep/cell_$k.toml" > "cell_$k.toml"; done
# The long member must outlast the time Slurm grants before its signal (the limit is 1 min,
# the warning 50 s before it, and Slurm checks limits every 30 s or so: the signal comes 10 to
# 40 s in), on any machine: its length is set from this machine's speed, about 75 s of
# computing on one core.
sed 's/^until = .*/until = 5.0/' "$src/tests/data/sweep/cell_c.toml" > probe.toml
t0=$(date +%s%N)
"$bin" run probe.toml --out probe --threads 1 > /dev/null 2>&1
t1=$(date +%s%N)
until_long=$(awk -v ns=$((t1 - t0)) 'BEGIN {u = 75 / (ns / 1e9 / 5); if (u < 100) u = 100; printf "%.0f", u}')
echo "long member: until = $until_long s (5 s of it took $(((t1 - t0) / 1000000)) ms)"
sed "s/^until = .*/until = $until_long.0/" "$src/tests/data/sweep/cell_c.toml" > cell_long.toml
rm -rf probe probe.toml
printf '[sweep]\nconfigs = ["cell_*.toml"]\n' > sweep.toml

start=$SECONDS
"$bin" sweep sweep.toml --out on-slurm --slurm --time 00:01:00 --signal-before 50 > submit.out 2>&1
jobid=$(sed -n 's/^slurm_job_id = //p' submit.out)
check "sbatch accepted the sweep" test -n "$jobid"
# Wait for the array; a requeued task would wait 2 min for its BeginTime (Slurm's default
# after a requeue): release it after a few seconds.
# The array is done when squeue answers with no job three times in a row: a busy slurmctld
# may fail to answer, and a task between its end and its requeue may be briefly absent.
empty=0
while [ -n "$jobid" ] && [ "$empty" -lt 3 ]; do
  if queue=$(squeue -h -j "$jobid" 2>/dev/null) && [ -z "$queue" ]; then
    empty=$((empty + 1))
  else
    empty=0
  fi
  # Released one poll (2 s) after it was first seen held: started within the second of its
  # requeue, slurmd would refuse it ("Job credential revoked").
  held_now=$(squeue -h -j "$jobid" -t PD -o "%i %r" 2>/dev/null | awk '$2 == "BeginTime" {print $1}')
  for task in $held_now; do
    if grep -qx "$task" <<< "${held_before:-}"; then scontrol update JobId="$task" StartTime=now; fi
  done
  held_before=$held_now
  if [ $((SECONDS - start)) -gt 400 ]; then echo "FAIL: the array did not finish in 400 s"; squeue; break; fi
  sleep 2
done
echo "slurm sweep: $((SECONDS - start)) s"
"$bin" sweep on-slurm --status
"$bin" sweep sweep.toml --out local --jobs 2 > local.out 2>&1
check "the local sweep finished" grep -q "finished = 3" local.out

hashes() {  # hashes RUN: "step hash" of every checkpoint, and "end hash"
  sed -n 's/.*"type":"checkpoint_written","step":\([0-9]*\),.*"state_hash":"\([0-9a-f]*\)".*/\1 \2/p' "$1/events.jsonl" | sort -u
  sed -n 's/.*"type":"run_finished",.*"state_hash":"\([0-9a-f]*\)".*/end \1/p' "$1/events.jsonl"
}
for m in cell_a cell_b cell_long; do
  check "$m finished on Slurm" grep -q '"type":"run_finished"' "on-slurm/$m/events.jsonl"
  n=$(hashes "local/$m" | grep -c .)
  check "$m: the local run logged its checkpoints and its end ($n hashes)" test "$n" -ge 2
  check "$m: every checkpoint and the end as in the local sweep" \
    test -z "$(comm -23 <(hashes "local/$m" | sort) <(hashes "on-slurm/$m" | sort))"
done
check "the long member was stopped by Slurm's signal and requeued" \
  grep -q "requeueing" on-slurm/logs/slurm-*_2.out
check "it checkpointed when stopped" grep -q '"type":"stopped"' on-slurm/cell_long/events.jsonl
check "and resumed" grep -q '"type":"resumed"' on-slurm/cell_long/events.jsonl
echo "slurm: $passed passed, $failed failed"
if [ "$failed" -ne 0 ]; then  # what the tasks and the controller said
  tail -n 20 on-slurm/logs/slurm-*.out
  tail -n 30 "$work"/cluster/*ctld*.log 2>/dev/null
fi
[ "$failed" -eq 0 ] && [ "$passed" -ge 14 ]
