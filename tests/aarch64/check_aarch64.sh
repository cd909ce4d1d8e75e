#!/usr/bin/env bash
# Same bits on ARM64: cross-compile the engine with Debian's g++-aarch64-linux-gnu (its
# own flags, from the core target: tests/aarch64/toolchain.cmake, SHEARCELL_ENGINE_ONLY),
# run it under qemu-user (with the cross toolchain's libraries), and require the state hashes of tests/data/reference_hashes.txt
# for the small Couette scene, the particles scene seeded by its final state, the
# placement and the lattice, the scenes tests/check_same_bits.sh runs through `run`. The
# same driver, built natively in BUILD_DIR, must give them too (it is held to `run` there).
# Also runs the FP-contraction probe (tests/fp_probe.cpp) on ARM64, where FMA is baseline.
#
# usage: check_aarch64.sh SOURCE_DIR BUILD_DIR
# Exit 77 (ctest: skipped, with the reason) when the cross compiler or qemu is missing.
set -euo pipefail
src=$(cd "$1" && pwd)
main_build=$(cd "$2" && pwd)
for tool in aarch64-linux-gnu-g++ qemu-aarch64; do
  command -v "$tool" > /dev/null ||
    { echo "SKIPPED: $tool is not installed (tools/setup.sh installs it)"; exit 77; }
done
cross="$main_build/aarch64"
# The cross toolchain's own libraries (libc, libstdc++, libgomp for ARM64) for qemu-user.
export QEMU_LD_PREFIX=/usr/aarch64-linux-gnu
work=$(mktemp -d /tmp/shearcell-aarch64-XXXXXX)
trap 'rm -rf "$work"' EXIT

t0=$SECONDS
if [ ! -f "$cross/build.ninja" ]; then
  cmake -S "$src" -B "$cross" -G Ninja -DCMAKE_BUILD_TYPE=Release -DSHEARCELL_ENGINE_ONLY=ON \
    -DBUILD_TESTING=OFF -DCMAKE_TOOLCHAIN_FILE="$src/tests/aarch64/toolchain.cmake" \
    > "$work/cmake.log" 2>&1 || { cat "$work/cmake.log"; exit 1; }
fi
cmake --build "$cross" > "$work/build.log" 2>&1 || { tail -40 "$work/build.log"; exit 1; }
machine=$(aarch64-linux-gnu-readelf -h "$cross/scene_hashes" | sed -n 's/^ *Machine: *//p')
[ "$machine" = AArch64 ] || { echo "the cross build is for '$machine', not AArch64"; exit 1; }
echo "built the engine for $machine in $((SECONDS - t0)) s"

qemu-aarch64 "$cross/fp_probe"

awk -v cols=100 -v rows=101 -f "$src/tests/data/lattice.awk" > "$work/lattice.csv"
printf 'scene = "particles"\n[particles]\nfile = "%s"\nuntil = 0.02\n' "$work/lattice.csv" \
  > "$work/lattice.toml"

hash_of() { sed -n 's/^state_hash = //p' "$1"; }
scenes() {  # LABEL RUNNER... -> "label scene hash" lines
  local label=$1 d="$work/$1"
  shift
  mkdir -p "$d"
  "$@" "$src/tests/data/small_cell.toml" --set shear.until=0.35 --set compress.duration=0.2 \
    --threads 2 --final-csv "$d/final_state.csv" > "$d/couette.out"
  printf 'scene = "particles"\n[particles]\nfile = "%s"\nuntil = 0.05\n' "$d/final_state.csv" \
    > "$d/particles.toml"
  "$@" "$d/particles.toml" > "$d/particles.out"
  "$@" "$src/configs/quickstart.toml" --set shear.until=0.001 > "$d/placement.out"
  "$@" "$work/lattice.toml" --threads 2 > "$d/lattice.out"
  for s in couette particles placement lattice; do echo "$label $s $(hash_of "$d/$s.out")"; done
}
t1=$SECONDS
{
  scenes native "$main_build/scene_hashes"
  scenes aarch64 qemu-aarch64 "$cross/scene_hashes"
} > "$work/results"
echo "ran the scenes natively and under qemu-aarch64 in $((SECONDS - t1)) s"
cat "$work/results"

fail=0
n=0
while read -r scene expected; do
  [[ "$scene" == \#* ]] && continue
  for label in native aarch64; do
    got=$(awk -v l="$label" -v s="$scene" '$1 == l && $2 == s {print $3}' "$work/results")
    n=$((n + 1))
    if [ -z "$got" ] || [ "$got" != "$expected" ]; then
      echo "MISMATCH: $label $scene gives '${got}', the reference is $expected"
      fail=1
    fi
  done
done < "$src/tests/data/reference_hashes.txt"
[ "$n" -eq 8 ] || { echo "compared $n hashes, expected 8 (4 scenes x native, aarch64)"; fail=1; }
[ "$fail" -eq 0 ] && echo "aarch64: the 4 scenes give the reference hashes under qemu-aarch64 and natively"
exit "$fail"
