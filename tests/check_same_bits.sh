#!/usr/bin/env bash
# Same bits on every compiler, optimisation level and libm code path (issue 11): build the
# engine twice more (the other compiler of GCC/Clang at -O3, and this compiler at -O0), run a
# short Couette scene (placement, 0.2 s of compression, 0.15 s of shear), a particles scene seeded by its final
# state, the full-size placement and a lattice of 10,100 disks (also through bench with the
# step's one pass and its two passes forced) on each build, with and without glibc's hwcaps
# tunables (which switch its libm between FMA and non-FMA code), and require every state
# hash to equal the reference recorded in tests/data/reference_hashes.txt.
# The tunables' effect is checked too: tests/libm_probe.cpp must give other bits under them
# (glibc's libm took its other path), or the entry says it could not check and counts as
# skipped (exit 77) when everything else passed.
#
# usage: check_same_bits.sh SOURCE_DIR BUILD_DIR
#   (tests/update_reference_hashes.sh SOURCE_DIR BUILD_DIR rewrites the references from the
#   main build, after a change that is meant to change the bits; this test never does)
set -euo pipefail
src=$(cd "$1" && pwd)
main_build=$(cd "$2" && pwd)
ref="$src/tests/data/reference_hashes.txt"
tunables="glibc.cpu.hwcaps=-AVX2,-FMA,-AVX,-FMA4"
work=$(mktemp -d /tmp/shearcell-bits-XXXXXX)
trap 'rm -rf "$work"' EXIT

cached() { sed -n "s/^$1:[A-Z]*=//p" "$main_build/CMakeCache.txt"; }
if [ "$(cached SHEARCELL_COMPILER_ID)" = Clang ]; then
  other_cc=gcc other_cxx=g++ other=gcc this=clang
else
  other_cc=clang other_cxx=clang++ other=clang this=gcc
fi

build() {  # NAME CC CXX BUILD_TYPE EXTRA_FLAGS
  local dir="$main_build/same_bits/$1"
  if [ ! -f "$dir/build.ninja" ]; then
    CC=$2 CXX=$3 cmake -S "$src" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE="$4" \
      -DCMAKE_CXX_FLAGS="$5" -DBUILD_TESTING=OFF > "$work/$1.cmake.log" 2>&1 ||
      { cat "$work/$1.cmake.log"; exit 1; }
  fi
  local t0=$SECONDS
  cmake --build "$dir" --target shearcell > "$work/$1.build.log" 2>&1 ||
    { tail -40 "$work/$1.build.log"; exit 1; }
  echo "built $1 ($2, $4 $5) in $((SECONDS - t0)) s"
}

build "$other-O3" "$other_cc" "$other_cxx" Release ""
build "$this-O0" "$(cached SHEARCELL_C_COMPILER)" "$(cached SHEARCELL_CXX_COMPILER)" None "-O0"

source "$src/tests/same_bits_scenes.sh"

results="$work/results"
: > "$results"
for build_name in main "$other-O3" "$this-O0"; do
  if [ "$build_name" = main ]; then bin="$main_build/shearcell"
  else bin="$main_build/same_bits/$build_name/shearcell"; fi
  scenes "$bin" "$build_name" >> "$results"
  scenes "$bin" "$build_name+tunables" GLIBC_TUNABLES="$tunables" >> "$results"
done
cat "$results"
fail=0
# The other compiler's run replayed by this build: replay warns that another build wrote it,
# and verifies it bit for bit all the same.
other_run="$work/$other-O3/couette"
"$main_build/shearcell" replay "$other_run" --jobs 1 > "$work/cross_replay.out" 2> "$work/cross_replay.err"
cross=$?
if [ "$cross" -eq 0 ] && grep -q "^other_build = yes" "$work/cross_replay.out" &&
   grep -q "^result = bit-identical" "$work/cross_replay.out" &&
   grep -q "warning: written by build" "$work/cross_replay.err"; then
  echo "replay: the $other-O3 run replayed by this build: bit-identical, with the other-build warning"
else
  echo "FAIL: replay of the $other-O3 run by this build (exit $cross):"
  cat "$work/cross_replay.out" "$work/cross_replay.err"
  fail=1
fi

while read -r scene expected; do
  [[ "$scene" == \#* ]] && continue
  while read -r label s got; do
    [ "$s" = "$scene" ] || continue
    if [ "$got" != "$expected" ]; then
      echo "MISMATCH: $label $scene gives $got, the reference is $expected"
      fail=1
    fi
  done < "$results"
done < "$ref"
n=$(grep -vc '^#' "$ref")
runs=$(wc -l < "$results")
[ "$runs" -eq 36 ] || { echo "$runs results, expected 36 (3 builds x 2 libm paths x 6)"; fail=1; }
[ "$n" -eq 4 ] || { echo "reference file has $n scenes, expected 4"; fail=1; }
probe="$main_build/tests/libm_probe"
plain=$("$probe") tuned=$(GLIBC_TUNABLES="$tunables" "$probe")
libm_checked=1
if [ -z "$plain" ] || [ "$plain" = "$tuned" ]; then
  libm_checked=0
  echo "NOT CHECKED: GLIBC_TUNABLES=$tunables changes no bit of glibc's libm here (probe $plain, $tuned): the libm half of this test tested nothing"
else
  echo "libm: the tunables switched glibc's path (probe $plain without, $tuned with)"
fi
[ "$fail" -eq 0 ] && echo "same bits: $(wc -l < "$results") runs (3 builds x 2 libm paths x 6) equal the references (4 scenes, and the lattice through bench with the one pass and the two)"
[ "$fail" -eq 0 ] && [ "$libm_checked" -eq 0 ] && exit 77
exit "$fail"
