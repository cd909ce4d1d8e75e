#!/usr/bin/env bash
# In-process A/B of the step: two source trees' core/ (e.g. two git worktrees), each built
# in a namespace of its own into one program that advances both from the same run
# directory's checkpoint, CHUNK steps each in turn, and compares their µs/step and their
# state hashes. Interleaving every CHUNK steps in one process cancels the drifts of a
# shared machine far better than interleaving processes (tools/bench/ab_bench.sh). Each pair is
# run both ways round (tree 1 in slot A, then in slot B), and new/old is the geometric mean
# of the two slots' medians, which cancels the slot's own bias (code and heap placement
# give one slot a few percent over the other even with two identical trees).
#
#   tools/bench/ab_steps/ab_steps.sh OLD_TREE NEW_TREE --run-dir DIR [--rounds R] [--chunk N]
#                              [--threads 1,2] [--repeat K] [--gcc-old]
#
# Needs the project built in build/ (its io and replay libraries read the checkpoint).
# Exit status 1 when the two trees' hashes differ (unless the change is meant to change
# bits: then read the ratios and ignore the status).
set -euo pipefail
root=$(cd "$(dirname "$0")/../../.." && pwd)
old=${1:?OLD_TREE} new=${2:?NEW_TREE}; shift 2
dir= rounds=40 chunk=250 threads=1,2 repeat=2 gcc_old=0
while (($#)); do
  case $1 in
    --run-dir) dir=$2; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --chunk) chunk=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --repeat) repeat=$2; shift 2 ;;
    --gcc-old) gcc_old=1; shift ;;
    *) echo "ab_steps.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
b=$root/build
[ -f "$b/build.ninja" ] || { echo "ab_steps.sh: build the project in $b first" >&2; exit 2; }
[ -n "$dir" ] && [ -d "$dir/checkpoints" ] || { echo "ab_steps.sh: --run-dir must name a run directory" >&2; exit 2; }
work=$(mktemp -d /tmp/ab_steps.XXXXXX)
trap 'rm -rf "$work"' EXIT
fl="-O3 -DNDEBUG -std=c++20 -ffp-contract=off -fno-fast-math -w"
libs=$(grep -A3 "^build shearcell:" "$b/build.ninja" | grep LINK_LIBRARIES | sed 's/.*LINK_LIBRARIES = //; s#tools/libshearcell_cli.a##; s#\([a-z]*/libshearcell_[a-z]*\.a\)#'"$b"'/\1#g')
# Every folder of a tree's core/ (flat before the split into model/, law/, engine/ ...).
core_dirs() { find "$1/core" -type d -printf '-I%p '; }
inc="$(core_dirs "$root") -I$root/io -I$root/replay -I$b/generated -I/usr/include/hdf5/serial"
clang++ $fl -fopenmp=libomp $inc -c "$root/tools/bench/ab_steps/driver.cpp" -o "$work/driver.o"
clang++ $fl -fopenmp=libomp $inc -c "$root/io/fault_point_off.cpp" -o "$work/fault.o"

# build PROGRAM TREE_IN_SLOT_A TREE_IN_SLOT_B
build() {
  local out=$1; shift
  local objs=() slot tree cxx omp
  for slot in a b; do
    tree=$1; shift
    cxx=clang++ omp=-fopenmp=libomp
    if [ "$gcc_old" = 1 ] && [ "$tree" = "$old" ]; then cxx=g++ omp=-fopenmp; fi
    mkdir -p "$work/$out.$slot"
    for f in $(find "$tree/core" -name '*.cpp') "$root/tools/bench/ab_steps/wrap.cpp"; do
      $cxx $fl $omp $(core_dirs "$tree") -I"$b/generated" -Dshearcell=shearcell_$slot -DTAG=$slot \
        -c "$f" -o "$work/$out.$slot/$(basename "$f" .cpp).o" &
    done
    wait
    objs+=("$work/$out.$slot"/*.o)
  done
  clang++ -fopenmp=libomp "$work/driver.o" "$work/fault.o" "${objs[@]}" $libs -lxxhash -o "$work/$out"
}
build on "$old" "$new"
build no "$new" "$old"

status=0
for th in ${threads//,/ }; do
  for ((k = 1; k <= repeat; k++)); do
    x=$("$work/on" "$dir" "$rounds" "$chunk" "$th") || status=1
    y=$("$work/no" "$dir" "$rounds" "$chunk" "$th") || status=1
    echo "old in A, new in B: $x"
    echo "new in A, old in B: $y"
    a=$(echo "$x" | sed 's/.*median of pairs \([0-9.]*\).*/\1/')
    c=$(echo "$y" | sed 's/.*median of pairs \([0-9.]*\).*/\1/')
    /usr/bin/python3 -c "import math; print('threads $th: new/old = %.3f' % math.sqrt($a / $c))"
  done
done
exit $status
