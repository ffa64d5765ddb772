#!/usr/bin/env bash
# Bad DEM inputs stop with exit code 1 and one message naming where (file:line:key for what the
# file alone shows, integrator.dt or the wall for the set-up checks) and why, before step 0:
# no output file gets a data row. Usage: dem_errors.sh MESOPART_BINARY SOURCE_DIR.
#
# The writers create their files at their first write, so a run stopped by a set-up check
# leaves no header-only files behind and does not touch an earlier run's files in the same
# directory; either would fail this test (DEM_ERRORS_STRICT=0 reports them as notes instead).
set -uo pipefail
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
fail=0
strict="${DEM_ERRORS_STRICT:-1}"

# 20 grains above a frozen sheet, under gravity, with a lid; Hertz-Mindlin with friction.
# Reduced units: the Rayleigh time is 0.0119596, so dt <= 0.00239 passes the set-up check.
good='[box]
lo = [0.0, 0.0, -0.5]
hi = [5.0, 5.0, 10.0]
periodic = [true, true, false]

[[species]]
name = "grain"
radius = 0.5

[[species]]
name = "base"
radius = 0.5
frozen = true

[[substrate]]
species = "base"
z = 0.0

[particles]
source = "random"
species = "grain"
count = 20
region_lo = [0.0, 0.0, 1.0]
region_hi = [5.0, 5.0, 9.5]

[gravity]
g = [0.0, 0.0, -1.0]

[granular]
normal = "hertz"

[[granular.material]]
species = ["grain", "base"]
young = 1.0e5
restitution = 0.5
mu_s = 0.5
mu_k = 0.4

[[wall]]
name = "lid"
point = [0.0, 0.0, 10.0]
normal = [0.0, 0.0, -1.0]
young = 1.0e5

[[wall]]
name = "floor"
point = [0.0, 0.0, 0.6]
normal = [0.0, 0.0, 1.0]
young = 1.0e5

[integrator]
style = "nve_sphere"
dt = 0.001

[run]
steps = 10

[output.thermo]
every = 5

[output.walls]
every = 5

[analysis.granular]
every = 5'

# Files under DIR with more than a header line (a sample was written), and header-only ones.
check_outputs() {  # check_outputs NAME DIR
  local name="$1" dir="$2" f lines
  [ -d "$dir" ] || return 0
  for f in "$dir"/*; do
    [ -e "$f" ] || continue
    lines=$(wc -l < "$f")
    if [ "$lines" -gt 1 ]; then
      echo "FAIL: $name: $(basename "$f") has $lines lines: a sample was written before the error"
      fail=1
    else
      echo "note: $name: $(basename "$f") exists, header only ($lines line), though the run never started"
      [ "$strict" = 1 ] && fail=1
    fi
  done
}

expect_error() {  # expect_error NAME FILE PATTERN...: exit code 1 and every PATTERN in stderr
  local name="$1" file="$2"; shift 2
  local out="$work/out_$name" err rc p ok=1
  err="$("$bin" run "$file" --output-dir "$out" --quiet 2>&1 >/dev/null)"; rc=$?
  [ $rc -eq 1 ] || ok=0
  for p in "$@"; do grep -qE -- "$p" <<<"$err" || { ok=0; echo "  missing /$p/"; }; done
  if [ $ok = 1 ]; then echo "ok: $name"; else echo "FAIL: $name (rc=$rc):"; echo "$err"; fail=1; fi
  check_outputs "$name" "$out"
}

printf '%s\n' "$good" > good.toml
# The good input itself runs (so the failures below are the edits', not the base input's).
if "$bin" run good.toml --output-dir out_good --quiet 2>good.err >/dev/null &&
   [ "$(wc -l < out_good/thermo.csv)" -eq 4 ] &&
   grep -q "granular: Rayleigh time .* dt = 0.001 is 0.0836 of it (limit 0.2)" good.err; then
  echo "ok: good input runs and logs the contact time"
else
  echo "FAIL: good input:"; cat good.err; fail=1
fi

# dt above 0.2 x the Rayleigh time: a set-up check, with the ratio and a dt to use.
sed 's/^dt = 0.001/dt = 0.005/' good.toml > dt.toml
expect_error "dt above the contact-time limit" dt.toml \
  "error: integrator\.dt: time step dt = 0\.005 is 0\.418 x the shortest contact time: above the safe 0\.2" \
  "Rayleigh time .* of species 'grain'" \
  "hint: use dt <= 0\.00239, e\.g\. dt = 0\.0012"

# mu_k > mu_s: refused while reading, at its file:line:key.
sed 's/^mu_k = 0.4/mu_k = 0.6/' good.toml > mu.toml
line=$(grep -n '^mu_k = 0.6' mu.toml | cut -d: -f1)
expect_error "mu_k above mu_s" mu.toml \
  "error: .*mu\.toml:$line:granular\.material\[0\]\.mu_k: granular\.material\[0\]\.mu_k = 0\.6 exceeds mu_s = 0\.5" \
  "hint: kinetic friction cannot exceed static friction"

# Walls that cross (the floor above the lid): a set-up check naming both walls.
sed 's/^point = \[0.0, 0.0, 0.6\]/point = [0.0, 0.0, 12.0]/' good.toml > walls.toml
expect_error "walls that cross" walls.toml \
  "error: wall\.lid: walls that cross: 'lid' and 'floor' face each other with a gap of -2 \(<= 0\)"

# A failed set-up in the directory of an earlier run must not destroy that run's output.
cp -r out_good out_again
"$bin" run dt.toml --output-dir out_again --quiet >/dev/null 2>&1
kept=$(cat out_again/thermo.csv 2>/dev/null | wc -l)
if [ "$kept" -eq 4 ]; then
  echo "ok: a failed set-up keeps the earlier thermo.csv"
else
  echo "note: a failed set-up left the earlier run's thermo.csv with $kept line(s) of 4"
  [ "$strict" = 1 ] && fail=1
fi
exit $fail
