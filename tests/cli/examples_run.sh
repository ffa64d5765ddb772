#!/usr/bin/env bash
# Every example input runs (shortened to a few hundred steps) and writes its outputs.
set -euo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
status=0
for input in "$src"/examples/*.toml; do
  name="$(basename "$input" .toml)"
  # An example may ask for fewer steps (a "# test-steps: N" line) when 300 would take long.
  steps="$(sed -nE "s/^# test-steps: ([0-9]+)$/\1/p" "$input")"
  if ! "$bin" run "$input" --output-dir "$work/$name" --steps "${steps:-300}" -q > "$work/$name.log" 2>&1; then
    echo "FAIL: example $name"; cat "$work/$name.log"; status=1; continue
  fi
  [ -s "$work/$name/thermo.csv" ] || { echo "FAIL: $name wrote no thermo.csv"; status=1; }
  echo "ok: example $name"
done
exit $status
