#!/usr/bin/env bash
# Regenerates the golden CSVs of tests/golden/*.yaml with the current build. Run it only after a change
# that is meant to alter the outputs, and say why in the commit.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bin="${SCARASIM:-$root/build/scarasim}"
for task in "$root"/tests/golden/*.yaml; do
  name="$(basename "$task" .yaml)"
  out="$root/tests/golden/$name"
  "$bin" run "$task" -o "$out" --no-plots -q
  rm -f "$out/summary.json"
  echo "updated $out"
done
