# The scenes whose hashes tests/data/reference_hashes.txt records, for check_same_bits.sh
# and update_reference_hashes.sh (sourced: needs $src and $work).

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

