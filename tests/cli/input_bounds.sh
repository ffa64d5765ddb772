#!/usr/bin/env bash
# Inputs too large for the machine, or whose work cannot finish, are refused before the work
# starts, with exit code 1 and a message naming file:line:key and the estimate (never
# "internal error", never a run that looks dead); long event-driven phases print progress;
# [output.progress] every = 0 is silent; an analysis that would record nothing warns; DPD with
# a too-large dt is told so. Every case is bounded by `timeout`, so a regression (an endless
# lattice search, a compression that never finishes) fails instead of hanging.
# Usage: input_bounds.sh MESOPART_BINARY SOURCE_DIR.
set -uo pipefail
bin="$(cd "$(dirname "$1")" && pwd)/$(basename "$1")"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
fail=0
limit_s="${INPUT_BOUNDS_TIMEOUT:-60}"  # per case; a case that hangs fails after it
# run_case NAME WANT_RC PATTERN [ULIMIT_KB] -- ARGS...: runs with a time limit (and an
# address-space limit when given), wants exit code WANT_RC and PATTERN in stdout+stderr.
# AddressSanitizer reserves ~16 TB of shadow address space at start-up, which no ulimit -v
# that makes the memory estimate bite allows: under ASan (scripts/test --sanitize) the
# address-space cases are skipped, and said so; the normal build runs them.
asan=0
if nm "$bin" 2>/dev/null | grep ' __asan_init$' > /dev/null; then asan=1; fi  # no -q: pipefail
run_case() {
  local name="$1" want="$2" pattern="$3" limit="$4"; shift 5
  local out rc
  if [ -n "$limit" ] && [ $asan -eq 1 ]; then
    echo "skipped under AddressSanitizer (no address-space limit possible): $name"
    return
  fi
  if [ -n "$limit" ]; then
    out="$( (ulimit -v "$limit"; timeout "$limit_s" "$bin" "$@") 2>&1)"; rc=$?
  else
    out="$(timeout "$limit_s" "$bin" "$@" 2>&1)"; rc=$?
  fi
  if [ $rc -ne "$want" ] || ! grep -qE -- "$pattern" <<<"$out"; then
    echo "FAIL: $name (rc=$rc, wanted $want): wanted /$pattern/ in:"; echo "$out" | head -20
    fail=1
  else
    echo "ok: $name"
  fi
}
# refuses NAME PATTERN FILE [ULIMIT_KB]
refuses() { run_case "$1" 1 "$2" "${4:-}" -- run "$3" -q --output-dir "out_$1"; }

soft='[system]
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

# ---- memory: refused at the key, before any allocation of that size ----
sed 's/^count = 256/count = 100000000/' <<<"$soft" > huge.toml
refuses "1e8 lattice particles under a 4 GB address space" \
  "huge.toml:[0-9]+:particles.count.*needs at least [0-9.]+ GB .*can allocate only" huge.toml 4000000
sed 's/^count = 256/count = 1000000000000/' <<<"$soft" > huge12.toml
refuses "1e12 lattice particles" "huge12.toml:[0-9]+:particles.count.*32 bits" huge12.toml
sed -e 's/^count = 256/count = 100000000/' -e 's/lattice = "fcc"//' \
    -e 's/source = "lattice"/source = "random"/' <<<"$soft" > huge_random.toml
refuses "1e8 random spheres under a 4 GB address space" \
  "huge_random.toml:[0-9]+:particles.count.*needs at least" huge_random.toml 4000000

bodies='[system]
seed = 2
[[species]]
name = "s"
[box]
lo = [0.0, 0.0, 0.0]
hi = [10.0, 10.0, 10.0]
[[body]]
shape = "sphere"
radius = 0.5
species = "s"
count = COUNT
[integrator]
style = "rigid_nve"
dt = 0.001
[run]
steps = 10'
sed 's/COUNT/1000000000000/' <<<"$bodies" > bodies12.toml
refuses "1e12 bodies (the lattice search used to run for ever)" \
  "bodies12.toml:[0-9]+:body\[0\]\.count" bodies12.toml
sed 's/COUNT/200000/' <<<"$bodies" > bodies_many.toml
refuses "more bodies than the lattice holds: the maximum is given" \
  "bodies_many.toml:[0-9]+:body\[0\]\.count.*do not fit.*at most 10 x 10 x 10 = 1000" \
  bodies_many.toml

hard='[system]
seed = 3
[event_driven]
shape = "sphere"
count = 500
packing_fraction = 0.40
start_packing_fraction = 0.2
growth_rate = 0.1
temperature = 1.0
equilibrate = 1.0
time = 1.0
sample_every = 0.1'
sed 's/^count = 500/count = 100000000/' <<<"$hard" > hard_huge.toml
refuses "1e8 hard spheres under a 4 GB address space" \
  "hard_huge.toml:[0-9]+:event_driven.count.*needs at least" hard_huge.toml 4000000

# ---- event-driven work: refused with the estimate, or bounded ----
sed 's/^growth_rate = 0.1/growth_rate = 1e12/' <<<"$hard" > grow_fast.toml
refuses "growth_rate = 1e12 (the compression never finished)" \
  "grow_fast.toml:[0-9]+:event_driven.growth_rate.*times the thermal speed" grow_fast.toml
sed 's/^growth_rate = 0.1/growth_rate = 1e-12/' <<<"$hard" > grow_slow.toml
refuses "growth_rate = 1e-12" \
  "grow_slow.toml:[0-9]+:event_driven.growth_rate.*cannot finish.*collisions" grow_slow.toml
sed -e 's/^temperature = 1.0/temperature = 1e12/' -e 's/^time = 1.0/time = 1000.0/' \
    -e 's/^sample_every = 0.1/sample_every = 10.0/' <<<"$hard" > hot.toml
refuses "temperature = 1e12" "hot.toml:[0-9]+:event_driven.time.*cannot finish.*collisions" hot.toml

cubes='[system]
seed = 4
[event_driven]
shape = "cube"
count = 216
edge = 1.0
packing_fraction = 0.30
time = 1.0
sample_every = 0.1'
sed 's/^edge = 1.0/edge = 1e-12/' <<<"$cubes" > tiny_cubes.toml
refuses "cube edge = 1e-12" "tiny_cubes.toml:[0-9]+:event_driven.time.*cannot finish" tiny_cubes.toml
sed 's/^packing_fraction = 0.30/packing_fraction = 0.995/' <<<"$cubes" > dense_cubes.toml
refuses "hard cubes above the documented packing fraction 0.99" \
  "dense_cubes.toml:[0-9]+:event_driven.packing_fraction.*above 0.99" dense_cubes.toml

# ---- progress of the event-driven phases (a log: stderr is not a terminal) ----
printf '%s\n' "$hard" > phases.toml
run_case "compression and equilibration print progress with ETA" 0 \
  "compressing to packing fraction 0.4 \(100.0%\).*ETA" "" -- run phases.toml \
  --output-dir out_progress
out="$(timeout "$limit_s" "$bin" run phases.toml --output-dir out_progress2 2>&1)"
if grep -qE "equilibrating for t = 1 \( *[0-9.]+%\).*ETA" <<<"$out" \
  && [ "$(grep -c "equilibrating for t = 1 (" <<<"$out")" -le 101 ]; then
  echo "ok: equilibration progress lines (at most one per percent)"
else
  echo "FAIL: equilibration progress lines missing or too many:"; echo "$out" | head -20; fail=1
fi
out="$(timeout "$limit_s" "$bin" run phases.toml -q --output-dir out_quiet 2>&1)"
if grep -q "compressing to\|equilibrating for" <<<"$out"; then
  echo "FAIL: --quiet printed phase progress:"; echo "$out"; fail=1
else
  echo "ok: --quiet silences the phase progress"
fi

# ---- [output.progress] every = 0 prints no progress line ----
printf '%s\n[output.progress]\nevery = 0\n' "$soft" > silent.toml
out="$(timeout "$limit_s" "$bin" run silent.toml --output-dir out_silent 2>&1)"; rc=$?
if [ $rc -ne 0 ] || grep -qE "^step [0-9]+ " <<<"$out"; then
  echo "FAIL: every = 0 printed progress lines (rc=$rc):"; echo "$out"; fail=1
else
  echo "ok: [output.progress] every = 0 prints none"
fi
printf '%s\n[output.progress]\nevery = 5\n' "$soft" > every5.toml
out="$(timeout "$limit_s" "$bin" run every5.toml --output-dir out_every5 2>&1)"
if [ "$(grep -cE "^step (5|10) " <<<"$out")" -ne 2 ]; then
  echo "FAIL: every = 5 should print steps 5 and 10:"; echo "$out"; fail=1
else
  echo "ok: [output.progress] every = 5 prints two lines"
fi

# ---- an analysis that would record nothing warns at start-up ----
printf '%s\n[analysis.rdf]\nstart = 2000\nevery = 100\n' "$soft" > late_rdf.toml
run_case "[analysis.rdf] start past the last step warns" 0 \
  "warning: late_rdf.toml:[0-9]+:analysis.rdf.start: \[analysis.rdf\] records nothing.*start = 2000 and every = 100.*step 2000, past the last step 10" \
  "" -- run late_rdf.toml -q --output-dir out_late
printf '%s\n[analysis.msd]\nevery = 20\n' "$soft" > msd_ok.toml
out="$(timeout "$limit_s" "$bin" run msd_ok.toml -q --output-dir out_msd 2>&1)"
if grep -q "records nothing" <<<"$out"; then
  echo "FAIL: an MSD sampled at step 0 warned:"; echo "$out"; fail=1
else
  echo "ok: an analysis that records step 0 does not warn"
fi

# ---- DPD with a time step ten times too large: the advice is about dt, not overlaps ----
dpd='[system]
seed = 5
[[species]]
name = "W"
[particles]
source = "lattice"
lattice = "fcc"
count = 864
number_density = 3.0
temperature = 1.0
[[pair]]
style = "dpd"
a = 25.0
gamma = 4.5
kT = 1.0
[neighbor]
skin = 0.5
[integrator]
style = "dpd_vv"
dt = 0.4
[run]
steps = 10'
printf '%s\n' "$dpd" > dpd_dt.toml
out="$(timeout "$limit_s" "$bin" run dpd_dt.toml -q --output-dir out_dpd 2>&1)"; rc=$?
if [ $rc -ne 1 ] || ! grep -qE "dt = 0.4 is too large for DPD" <<<"$out" \
  || ! grep -qE "hint: use dt <= 0.04 .*Groot" <<<"$out" || grep -q "remove overlaps" <<<"$out"; then
  echo "FAIL: DPD dt x10 (rc=$rc):"; echo "$out"; fail=1
else
  echo "ok: DPD dt x10 names the time step and a safe dt"
fi
exit $fail
