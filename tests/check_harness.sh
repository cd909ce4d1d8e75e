#!/usr/bin/env bash
# Guards of the test harness itself (run by ctest):
#  1. an entry whose tag matches nothing must fail, not pass silently;
#  2. every test case is selected by at least one ctest entry's tag.
# Usage: check_harness.sh TEST_BINARY GROUP [GROUP ...]   (the tags ctest registers, no brackets)
set -u
bin=$1; shift
if "$bin" "[no-such-tag-$$]" -w NoTests > /dev/null 2>&1; then
  echo "FAIL: an empty tag selection exits 0; ctest entries could pass by running nothing"
  exit 1
fi
filter=$(printf '[%s],' "$@"); filter=${filter%,}
all=$("$bin" --list-test-names-only | grep -c .)
selected=$("$bin" "$filter" --list-test-names-only | grep -c .)
echo "test cases: $all; selected by the ctest entries' tags ($filter): $selected"
if [ "$all" -ne "$selected" ] || [ "$all" -eq 0 ]; then
  echo "FAIL: these test cases are run by no ctest entry:"
  comm -23 <("$bin" --list-test-names-only | sort) <("$bin" "$filter" --list-test-names-only | sort)
  exit 1
fi
echo "harness: 2 passed, 0 failed"
