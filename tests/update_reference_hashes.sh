#!/usr/bin/env bash
# Rewrites tests/data/reference_hashes.txt from the main build's runs of the scenes
# tests/check_same_bits.sh checks: only after a change meant to change the bits (say why in
# the commit that carries the new file). The test itself never writes the references.
#   usage: update_reference_hashes.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$(cd "$1" && pwd)
main_build=$(cd "$2" && pwd)
work=$(mktemp -d /tmp/shearcell-refs-XXXXXX)
trap 'rm -rf "$work"' EXIT
source "$src/tests/same_bits_scenes.sh"
scenes "$main_build/shearcell" main > "$work/results"
{
  echo "# State hashes every build must give (tests/check_same_bits.sh): scene hash"
  awk '$1 == "main" && $2 !~ /,/ {print $2, $3}' "$work/results"
} > "$src/tests/data/reference_hashes.txt"
cat "$src/tests/data/reference_hashes.txt"
