#!/bin/bash
# The fuzzer (tests/fuzz.py) against a build with AddressSanitizer and UBSan: every case
# whose commands print a sanitizer's report or exit with its status (99, 98) fails. Not a
# ctest entry (the sanitized build and its slower runs do not fit CI's time); its last
# results are in tests/README.md, "Damage and crashes".
#   bash tests/fuzz_sanitized.sh [CASES [SEED]]      (default 1000 cases, seed 1)
set -euo pipefail
cd "$(dirname "$0")/.."
cases=${1:-1000}
seed=${2:-1}
build=build-asan
cmake -S . -B "$build" -G Ninja -DSHEARCELL_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  > "$build.log" 2>&1 || { cat "$build.log"; exit 1; }
cmake --build "$build" --target shearcell >> "$build.log" 2>&1 || { tail -40 "$build.log"; exit 1; }
start=$(date +%s)
status=0
/usr/bin/python3 tests/fuzz.py "$build/shearcell" . --cases "$cases" --seed "$seed" --timeout 240 \
  || status=$?
echo "fuzz_sanitized: $cases cases, seed $seed, $(( $(date +%s) - start )) s, exit $status"
exit $status
