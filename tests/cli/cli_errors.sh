#!/usr/bin/env bash
# Bad input gets one clear message naming file, line and key, and exit code 1.
set -uo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
fail=0
expect_error() {  # expect_error NAME PATTERN ARGS...
  local name="$1" pattern="$2"; shift 2
  local out rc
  out="$("$bin" "$@" 2>&1)"; rc=$?
  if [ $rc -ne 1 ] || ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL: $name (rc=$rc): wanted /$pattern/ in:"; echo "$out"; fail=1
  else
    echo "ok: $name"
  fi
}
good='[system]
seed = 1
[[species]]
name = "A"
[particles]
source = "lattice"
lattice = "fcc"
count = 256
packing_fraction = 0.3
temperature = 1.0
[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 1.0
n = 50
cutoff = 1.5
[integrator]
style = "nve"
dt = 0.001
[run]
steps = 10'
expect_error "missing file" "cannot open input file.*nope.toml" run "$work/nope.toml"
printf '%s\n' "$good" | sed 's/^steps = 10/steps = = 10/' > "$work/syntax.toml"
expect_error "malformed TOML" "syntax.toml:[0-9]+" run "$work/syntax.toml"
printf '%s\n' "$good" | sed 's/^dt = 0.001/dtt = 0.001/' > "$work/unknown.toml"
expect_error "unknown key" "unknown.toml:[0-9]+:integrator.dtt.*did you mean 'dt'" run "$work/unknown.toml"
printf '%s\n' "$good" | sed 's/^dt = 0.001/dt = -0.001/' > "$work/negdt.toml"
expect_error "negative dt" "negdt.toml:[0-9]+:integrator.dt.*must be > 0" run "$work/negdt.toml"
printf '%s\n' "$good" | sed 's/^count = 256/count = 32/; s/packing_fraction = 0.3/packing_fraction = 0.7/' > "$work/small.toml"
expect_error "box shorter than twice the cut-off" "twice the cut-off" run "$work/small.toml"
printf '%s\n' "$good" | sed 's/^temperature = 1.0/temperature = 1.0\n/' > "$work/ok.toml"
expect_error "resume from a missing checkpoint" "cannot open checkpoint" run "$work/ok.toml" --resume "$work/none.ckpt"
printf 'garbage' > "$work/bad.ckpt"
expect_error "resume from a corrupt checkpoint" "not a mesopart checkpoint|truncated" run "$work/ok.toml" --resume "$work/bad.ckpt"
exit $fail
