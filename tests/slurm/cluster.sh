#!/usr/bin/env bash
# A single-node Slurm cluster on this machine for the sweep tests: munged with a fresh key,
# slurmctld and slurmd as plain background processes (no systemd), their config, socket,
# state and logs all under DIR, run as the invoking user (root or not: a plain user's
# cluster runs that user's jobs). `stop` ends exactly the processes `start` started.
#   tests/slurm/cluster.sh start DIR   (then: export SLURM_CONF=DIR/slurm.conf)
#   tests/slurm/cluster.sh stop DIR
set -u
cmd=${1:?usage: cluster.sh start|stop DIR}
dir=$(mkdir -p "${2:?usage: cluster.sh start|stop DIR}" && cd "$2" && pwd)
host=$(hostname -s)
cpus=$(nproc)

stop() {
  for p in slurmd slurmctld munged; do
    [ -f "$dir/$p.pid" ] || continue
    pid=$(cat "$dir/$p.pid")
    kill "$pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
    rm -f "$dir/$p.pid"
  done
}

start() {
  mkdir -p "$dir/state" "$dir/spool" "$dir/munge"
  chmod 700 "$dir/munge"
  dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$dir/munge/munge.key"
  munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/munge.sock" \
    --pid-file="$dir/munged.pid" --log-file="$dir/munge/munged.log" \
    --seed-file="$dir/munge/munge.seed" || { echo "cluster: munged failed to start"; exit 1; }
  for _ in $(seq 50); do [ -S "$dir/munge/munge.sock" ] && break; sleep 0.1; done
  port=$((17000 + RANDOM % 2000))
  cat > "$dir/slurm.conf" <<CONF
ClusterName=shearcelltest
SlurmctldHost=$host
AuthType=auth/munge
AuthInfo=socket=$dir/munge/munge.sock
CredType=cred/munge
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SwitchType=switch/none
MpiDefault=none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
KillWait=10
OverTimeLimit=0
MinJobAge=600
NodeName=$host CPUs=$cpus State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$dir/slurm.conf" -i || { echo "cluster: slurmctld failed"; cat "$dir/slurmctld.log"; stop; exit 1; }
  slurmd -f "$dir/slurm.conf" || { echo "cluster: slurmd failed"; cat "$dir/slurmd.log"; stop; exit 1; }
  # Up within 30 s, or not at all (each sinfo bounded too: one that cannot reach slurmctld
  # waits out its timeouts).
  local deadline=$((SECONDS + 30))
  while [ "$SECONDS" -lt "$deadline" ]; do
    timeout 3 sinfo -h -o %T 2>/dev/null | grep -qE '^(idle|mixed|allocated)' && { echo "cluster: up ($host, $cpus CPUs)"; return 0; }
    sleep 0.2
  done
  echo "cluster: the node did not come up"; timeout 3 sinfo; tail -n 20 "$dir/slurmctld.log" "$dir/slurmd.log"; stop; exit 1
}

case $cmd in
  start) start ;;
  stop) stop ;;
  *) echo "usage: cluster.sh start|stop DIR"; exit 2 ;;
esac
