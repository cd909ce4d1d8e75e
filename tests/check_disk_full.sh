#!/usr/bin/env bash
# Disk full and unwritable places (issue 10): a run whose output fills a 3 MB tmpfs stops
# with one clear message and exit status 2, its checkpoints intact; once space is freed it
# resumes to the uninterrupted run's final state (and replays bit for bit); a read-only run
# directory gives one clear message. The test mounts and removes its own tmpfs: as root, or
# as a plain user in a user and mount namespace of its own (unshare -Urm), where it is
# root; where the machine allows no such namespace it says so and counts as skipped (77).
#   usage: check_disk_full.sh SHEARCELL CONFIG
set -u
if [ "$(id -u)" -ne 0 ]; then
  unshare -Urm true 2> /dev/null ||
    { echo "SKIPPED: not root, and unprivileged user namespaces are off (unshare -Urm)"; exit 77; }
  SHEARCELL_OWN_NAMESPACE=1 exec unshare -Urm bash "$0" "$@"
fi
# In its own namespace the test is uid 0, so OpenMP's runtime (libomp) names its file in
# /dev/shm as root's processes do (__KMP_REGISTERED_LIB_<pid>_0); a file left there by a
# killed process of the real root under the same pid, which it may not open, aborts it. A
# /dev/shm of its own holds no such file.
if [ -n "${SHEARCELL_OWN_NAMESPACE:-}" ]; then
  mount -t tmpfs -o size=4m tmpfs /dev/shm || { echo "FAIL: cannot mount a /dev/shm of its own"; exit 1; }
fi
bin=$1
config=$2
mnt=$(mktemp -d /tmp/shearcell-full-XXXXXX)
ref=$(mktemp -d /tmp/shearcell-ref-XXXXXX)
cleanup() { umount "$mnt" 2>/dev/null; rmdir "$mnt"; rm -rf "$ref"; }
trap cleanup EXIT
passed=0
failed=0
check() {
  local what=$1
  shift
  if "$@"; then passed=$((passed + 1)); else failed=$((failed + 1)); echo "FAIL: $what"; fi
}
mount -t tmpfs -o size=3m tmpfs "$mnt" || { echo "FAIL: cannot mount a tmpfs"; exit 1; }
args=(--until 2.0 --threads 2 --set output.frame_every=0.01)
"$bin" run "$config" --out "$mnt/run" "${args[@]}" > "$ref/full.out" 2> "$ref/full.err"
status=$?
check "a full disk stops the run with exit status 2 (got $status)" test "$status" -eq 2
check "with one message naming the file and the cause" \
  grep -q "shearcell: error: .*disk full or not writable" "$ref/full.err"
check "without a crash (no core, no abort)" test "$status" -lt 128
n=$(ls "$mnt/run/checkpoints"/*.h5 2>/dev/null | wc -l)
check "checkpoints were written before the disk filled ($n)" test "$n" -ge 2
mount -o remount,size=200m tmpfs "$mnt"
"$bin" resume "$mnt/run" --threads 2 > "$ref/resume.out" 2>&1
check "once space is freed, resume finishes" test $? -eq 0
"$bin" run "$config" --out "$ref/whole" "${args[@]}" > "$ref/whole.out" 2>/dev/null
resumed_hash=$(sed -n 's/^state_hash = //p' "$ref/resume.out")
whole_hash=$(sed -n 's/^state_hash = //p' "$ref/whole.out")
check "at the uninterrupted run's final state ('$resumed_hash', '$whole_hash')" \
  test -n "$resumed_hash" -a "$resumed_hash" = "$whole_hash"
"$bin" replay "$mnt/run" > "$ref/replay.out" 2>&1
check "and every recorded state replays bit for bit" grep -q "result = bit-identical" "$ref/replay.out"
before=$(cat "$mnt/run/events.jsonl" | wc -l)
mount -o remount,ro tmpfs "$mnt"
"$bin" resume "$mnt/run" --until 2.2 > "$ref/ro.out" 2>&1
status=$?
check "a read-only run directory: exit status 2 (got $status)" test "$status" -eq 2
check "with one clear message" grep -q "must be writable" "$ref/ro.out"
check "and nothing changed" test "$(cat "$mnt/run/events.jsonl" | wc -l)" -eq "$before"
echo "disk_full: $passed passed, $failed failed"
[ "$failed" -eq 0 ]
