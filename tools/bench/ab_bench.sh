#!/usr/bin/env bash
# A/B timing of two shearcell binaries, interleaved so that a drifting machine speed hits
# both alike (this VM's speed varies by tens of percent over minutes).
# Usage: tools/bench/ab_bench.sh OLD_BINARY NEW_BINARY [rounds] [threads] [config]
set -euo pipefail
old=$1 new=$2 rounds=${3:-3} threads=${4:-1} config=${5:-configs/paper/nu0804.toml}
for ((k = 0; k < rounds; k++)); do
  for b in "$old" "$new"; do
    printf '%s ' "$b"
    "$b" bench "$config" --threads "$threads" --steps 20000 --warmup 2.5 | tail -1 | awk '{print $2}'
  done
done | awk '{t[$1] = t[$1] " " $2} END {for (b in t) print b ":" t[b]}'
