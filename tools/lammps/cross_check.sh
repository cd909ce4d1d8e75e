#!/usr/bin/env bash
# shearcell and LAMMPS side by side on the same physics (tools/lammps/README.md): the
# nu = 0.804 cell compressed by shearcell with the model closest to LAMMPS's (verlet_half,
# clamp_attraction, no bottom friction), then sheared for SHEAR seconds by both codes from
# that one state; tools/lammps/compare.py compares v_theta(x), nu(x), spin(x) and the
# wheel's torque over the second half of the shear, bin by bin.
#   usage: tools/lammps/cross_check.sh OUT_DIR [SHEAR_S]      (default 60 s; about 15 min here)
# Needs Debian's lammps (apt-get install lammps).
set -eu
out=${1:?usage: cross_check.sh OUT_DIR [SHEAR_S]}
shear=${2:-60}
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/shearcell"
py=/usr/bin/python3
command -v lmp > /dev/null || { echo "cross_check: lmp not found (apt-get install lammps)"; exit 2; }
[ -x "$bin" ] || { echo "cross_check: build shearcell first ($bin)"; exit 2; }
[ -e "$out" ] && { echo "cross_check: $out exists; give a new directory"; exit 2; }
mkdir -p "$out"
model=(--set 'time.integrator="verlet_half"' --set contact.clamp_attraction=true --set bottom.mu=0)
config="$root/configs/paper/nu0804.toml"
compress=2.0  # nu0804.toml's compress.duration (the default), checked below
until=$("$py" -c "print($compress + $shear)")
"$bin" run "$config" --out "$out/start" "${model[@]}" --set "shear.until=$compress" --threads 1 > /dev/null
grep -A3 '^\[compress\]' "$out/start/config.toml" | grep -q "^duration = $compress\$" ||
  { echo "cross_check: compress.duration is not $compress s in $out/start/config.toml"; exit 2; }
"$bin" run "$config" --out "$out/shearcell" "${model[@]}" --set "shear.until=$until" --threads 1 > /dev/null
dt=$(awk -F' = ' '$1 == "dt" {print $2; exit}' "$out/start/config.toml")
every=$("$py" -c "print(round(0.5 / $dt))")   # shearcell's frame steps (output.frame_every = 0.5 s)
steps=$("$py" -c "print(round($shear / 0.5) * $every)")
"$py" "$root/tools/lammps/to_lammps.py" "$out/start" "$out/lammps" --granular --dump-every "$every" --steps "$steps"
(cd "$out/lammps" && lmp -in in.shearcell -log log.lammps > lammps.out 2>&1)
half=$("$py" -c "print($compress + 0.5 * $shear)")
HDF5_PLUGIN_PATH="$root/build/plugins" "$py" "$root/tools/lammps/compare.py" "$out/shearcell" "$out/lammps" \
  "$out/start/final_state.csv" "$out" --window "$half:$until"
echo "cross_check: $out/cross_check.png, $out/cross_check.csv, $out/cross_check.txt"
