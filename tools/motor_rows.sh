#!/usr/bin/env bash
# Table II's rows with a torque-limited motor (README "Mechanics"): each finished member
# of a sweep directory branched at AT s to a wheel held by a motor of at most LIMIT N m
# (moment of inertia INERTIA kg m^2), run to UNTIL s and analyzed over its last half;
# OUT/motor.csv: member, nu, the rate drive's wheel torque (the sweep's summary), the
# motor's mean wheel rate and stalled fraction.
#   usage: tools/motor_rows.sh SWEEP_DIR OUT LIMIT [INERTIA] [AT] [UNTIL] [JOBS]
#   e.g.   tools/motor_rows.sh runs/table2 runs/motor 4.4e-5 1e-4 180 240 2
# MEMBERS="nu0804 nu0805" limits it to those members.
set -eu
sweep=${1:?usage: motor_rows.sh SWEEP_DIR OUT LIMIT [INERTIA] [AT] [UNTIL] [JOBS]}
out=${2:?}
limit=${3:?}
inertia=${4:-5e-3}
at=${5:-180}
until=${6:-240}
jobs=${7:-2}
root=$(cd "$(dirname "$0")/.." && pwd)
bin="$root/build/shearcell"
export HDF5_PLUGIN_PATH="$root/build/plugins"
mkdir -p "$out"
members=${MEMBERS:-$(for d in "$sweep"/nu*/; do [ -f "$d/final_state.csv" ] && basename "$d"; done)}
[ -n "$members" ] || { echo "motor_rows: no finished member in $sweep"; exit 2; }
one() {  # MEMBER
  local m=$1 dir="$out/$1"
  if [ ! -f "$dir/final_state.csv" ]; then
    rm -rf "$dir"
    "$bin" branch "$sweep/$m" --at "$at" --out "$dir" --until "$until" --threads 1 \
      --set 'shear.drive="torque_limited"' --set "shear.max_torque=$limit" \
      --set "shear.wheel_inertia=$inertia" > "$out/$m.log" 2>&1
  fi
  "$bin" analyze "$dir" --window "$(( (at + until) / 2 )):$until" --threads 1 --no-plots > "$out/$m.analyze" 2>&1
}
export -f one
export bin out sweep at until limit inertia
printf '%s\n' $members | xargs -P "$jobs" -I{} bash -c 'one {}'
value() { awk -F' = ' -v k="$2" '$1 == k {print $2}' "$1"; }
{
  echo "member,nu,max_torque_Nm,wheel_inertia_kg_m2,rate_wheel_torque_Nm,motor_wheel_torque_Nm,wheel_omega_mean_rad_s,wheel_stalled_fraction,motor_regime"
  for m in $members; do
    a="$out/$m.analyze"
    rate=$(awk -F, -v m="$m" 'NR == 1 {for (i = 1; i <= NF; i++) c[$i] = i} $1 == m {print $c["wheel_torque_Nm"]}' "$sweep/summary.csv" 2>/dev/null || true)
    echo "$m,$(value "$a" nu_check),$limit,$inertia,$rate,$(value "$a" wheel_torque_Nm),$(value "$a" wheel_omega_mean_rad_s),$(value "$a" wheel_stalled_fraction),$(value "$a" regime)"
  done
} > "$out/motor.csv"
echo "motor_rows: $out/motor.csv"
