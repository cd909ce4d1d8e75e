#!/usr/bin/env bash
# Same bits on every compiler, optimisation level and libm code path (issue 11): build the
# engine twice more (the other compiler of GCC/Clang at -O3, and this compiler at -O0), run a
# short Couette scene (placement, 0.2 s of compression, 0.15 s of shear), a particles scene seeded by its final
# state, the full-size placement and a lattice of 10,100 disks (also through bench with the
# step's one pass and its two passes forced) on each build, with and without glibc's hwcaps
# tunables (which switch its libm between FMA and non-FMA code), and require every state
# hash to equal the reference recorded in tests/data/reference_hashes.txt.
#
# usage: check_same_bits.sh SOURCE_DIR BUILD_DIR
#   REFERENCE_UPDATE=1 writes the reference file from the main build instead (after a change
#   that is meant to change the bits; say why in the commit).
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

# The lattice scene is also run through bench with the one pass and the two passes forced
# (a run takes the one pass from EngineTuning::one_pass_from free disks up: core/engine/step_plan.hpp).
lattice_cols=100 lattice_rows=101
awk -v cols=$lattice_cols -v rows=$lattice_rows -f "$src/tests/data/lattice.awk" > "$work/lattice.csv"
printf 'scene = "particles"\n[particles]\nfile = "%s"\nuntil = 0.02\n' "$work/lattice.csv" \
  > "$work/lattice.toml"

hash_of() { sed -n 's/^state_hash = //p' "$1" | tail -1; }

scenes() {  # BINARY LABEL [ENV...] -> "label scene hash" lines
  local bin=$1 label=$2
  shift 2
  local d="$work/$label"
  mkdir -p "$d"
  env "$@" "$bin" run "$src/tests/data/small_cell.toml" --out "$d/couette" --until 0.35 \
    --set compress.duration=0.2 \
    --threads 2 > "$d/couette.out" 2> "$d/couette.err" || { cat "$d/couette.err"; exit 1; }
  printf 'scene = "particles"\n[particles]\nfile = "%s"\nuntil = 0.05\n' \
    "$d/couette/final_state.csv" > "$d/particles.toml"
  env "$@" "$bin" run "$d/particles.toml" --out "$d/particles" --threads 1 \
    > "$d/particles.out" 2> "$d/particles.err" || { cat "$d/particles.err"; exit 1; }
  env "$@" "$bin" run "$src/configs/quickstart.toml" --out "$d/placement" --until 0.001 \
    --threads 1 > "$d/placement.out" 2> "$d/placement.err" || { cat "$d/placement.err"; exit 1; }
  env "$@" "$bin" run "$work/lattice.toml" --out "$d/lattice" --threads 2 \
    > "$d/lattice.out" 2> "$d/lattice.err" || { cat "$d/lattice.err"; exit 1; }
  local steps
  steps=$(sed -n 's/^steps = //p' "$d/lattice.out")
  env "$@" "$bin" bench "$work/lattice.toml" --warmup 0 --steps "$steps" --threads 2 \
    --passes one,two > "$d/passes.out" 2> "$d/passes.err" || { cat "$d/passes.err"; exit 1; }
  for s in couette particles placement lattice; do
    echo "$label $s $(hash_of "$d/$s.out")"
  done
  # bench's rows: "# <kernels> kernels, one pass" then a row ending in its state hash
  awk -v label="$label" '/^# .* kernels, / {pass = $4} /^ +2 / {print label "," pass "-pass lattice", $NF}' \
    "$d/passes.out"
}

results="$work/results"
: > "$results"
for build_name in main "$other-O3" "$this-O0"; do
  if [ "$build_name" = main ]; then bin="$main_build/shearcell"
  else bin="$main_build/same_bits/$build_name/shearcell"; fi
  scenes "$bin" "$build_name" >> "$results"
  scenes "$bin" "$build_name+tunables" GLIBC_TUNABLES="$tunables" >> "$results"
done
cat "$results"

if [ "${REFERENCE_UPDATE:-0}" = 1 ]; then
  {
    echo "# State hashes every build must give (tests/check_same_bits.sh): scene hash"
    awk '$1 == "main" {print $2, $3}' "$results"
  } > "$ref"
  echo "wrote $ref"
  exit 0
fi
fail=0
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
[ "$fail" -eq 0 ] && echo "same bits: $(wc -l < "$results") runs (3 builds x 2 libm paths x 6) equal the references (4 scenes, and the lattice through bench with the one pass and the two)"
exit "$fail"
