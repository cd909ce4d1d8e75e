#!/usr/bin/env bash
# shearcell and LAMMPS side by side on one state of the paper's cell (issue 11): prepares
# CONFIG to --warmup T with shearcell, converts its final state for LAMMPS
# (tools/lammps/to_lammps.py), then times N steps of each on 1 and 2 cores, interleaved,
# and prints us/step and the ratio LAMMPS / shearcell. Both without bottom friction (LAMMPS
# has no such term; `--set bottom.mu=0` for shearcell).
#   usage: tools/bench/bench_vs_lammps.sh [CONFIG] [--steps N] [--warmup T] [--rounds R]
# Needs Debian's lammps and openmpi-bin (apt-get install lammps openmpi-bin).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
config=$root/configs/paper/nu0804.toml
steps=20000 warmup=2.5 rounds=2
while [ $# -gt 0 ]; do
  case $1 in
    --steps) steps=$2; shift 2 ;;
    --warmup) warmup=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    *) config=$1; shift ;;
  esac
done
bin=$root/build/shearcell
for tool in lmp mpirun; do
  command -v "$tool" > /dev/null || { echo "bench_vs_lammps: $tool not found (apt-get install lammps openmpi-bin)"; exit 2; }
done
work=$(mktemp -d /tmp/shearcell-vs-lammps-XXXXXX)
trap 'rm -rf "$work"' EXIT

"$bin" run "$config" --out "$work/state" --until "$warmup" --set bottom.mu=0 > "$work/run.log" 2>&1 ||
  { cat "$work/run.log"; exit 1; }
/usr/bin/python3 "$root/tools/lammps/to_lammps.py" "$work/state" "$work/lammps" --steps "$steps"

mpi=(mpirun -np)
[ "$(id -u)" -eq 0 ] && mpi=(mpirun --allow-run-as-root --oversubscribe -np)
lammps_us() {  # CORES -> us/step
  (cd "$work/lammps" && "${mpi[@]}" "$1" lmp -in in.shearcell -log log.lammps > /dev/null 2>&1)
  awk -v n="$steps" '/^Loop time of/ {printf "%.2f", $4 / n * 1e6}' "$work/lammps/log.lammps"
}
shearcell_us() {  # THREADS -> us/step
  "$bin" bench "$config" --threads "$1" --steps "$steps" --warmup "$warmup" --set bottom.mu=0 |
    awk '$1 ~ /^[0-9]+$/ {v = $2} END {print v}'
}
echo "# $(basename "$config") at t = $warmup s, $steps steps, dt as the config, bottom friction off"
printf '%-6s %-6s %14s %14s %16s\n' cores round shearcell_us lammps_us lammps/shearcell
for ((r = 1; r <= rounds; r++)); do
  for cores in 1 2; do
    s=$(shearcell_us "$cores")
    l=$(lammps_us "$cores")
    printf '%-6s %-6s %14s %14s %16s\n' "$cores" "$r" "$s" "$l" "$(awk -v a="$l" -v b="$s" 'BEGIN {printf "%.2f", a / b}')"
  done
done
