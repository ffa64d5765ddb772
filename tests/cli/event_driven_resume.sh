#!/usr/bin/env bash
# Event-driven hard spheres: a run of 2N samples straight and a run of N samples + a resume for
# N more must write the same thermo, trajectory, RDF, MSD and final checkpoint, byte for byte
# (the first half is compressed; the resume continues the compressed state); a checkpoint past
# the end of the run and a step-based input given an event-driven checkpoint are refused.
set -euo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cat > "$work/in.toml" <<'TOML'
[system]
seed = 5
[event_driven]
shape = "sphere"
count = 64
packing_fraction = 0.35
growth_rate = 0.5
equilibrate = 0.5
time = 1.0
sample_every = 0.05
[event_driven.rdf]
every = 2
r_max = 2.0
bins = 40
[event_driven.msd]
every = 1
fit_start = 0.1
fit_end = 0.8
[event_driven.trajectory]
every = 3
file = "traj.xyz"
[event_driven.checkpoint]
file = "state.ckpt"
every = 4
TOML
"$bin" run "$work/in.toml" --output-dir "$work/straight" -q 2> "$work/straight.log"
"$bin" run "$work/in.toml" --output-dir "$work/split" --steps 10 -q 2> "$work/half.log"
cp "$work/split/state.ckpt" "$work/split/state_10.ckpt"
"$bin" run "$work/in.toml" --output-dir "$work/split" --resume "$work/split/state_10.ckpt" -q \
  2> "$work/resume.log"
grep -q "resumed from '$work/split/state_10.ckpt' at t = .* (sample 10)" "$work/resume.log" \
  || { echo "FAIL: no 'resumed from' line"; cat "$work/resume.log"; exit 1; }
if grep -q "compressed" "$work/resume.log"; then echo "FAIL: the resume compressed again"; exit 1; fi
for f in thermo.csv traj.xyz rdf.csv msd.csv msd_fit.csv state.ckpt; do
  cmp "$work/straight/$f" "$work/split/$f" || { echo "FAIL: $f differs after resume"; exit 1; }
done
[ "$(wc -l < "$work/split/thermo.csv")" -eq 21 ] || { echo "FAIL: thermo rows"; exit 1; }

# The checkpoint at sample 20 is past the end of a 10-sample run.
if out="$("$bin" run "$work/in.toml" --output-dir "$work/split" --steps 10 \
          --resume "$work/straight/state.ckpt" -q 2>&1)"; then
  echo "FAIL: a checkpoint past the end was accepted"; exit 1
fi
grep -q "past the end of the run (10 samples)" <<<"$out" || { echo "FAIL: $out"; exit 1; }

# A step-based input refuses an event-driven checkpoint.
cat > "$work/step.toml" <<'TOML'
[system]
seed = 1
[[species]]
name = "A"
[particles]
source = "lattice"
lattice = "fcc"
count = 32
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
steps = 10
TOML
if out="$("$bin" run "$work/step.toml" --output-dir "$work/step" \
          --resume "$work/straight/state.ckpt" -q 2>&1)"; then
  echo "FAIL: a step-based input took an event-driven checkpoint"; exit 1
fi
grep -q "written by an event-driven run" <<<"$out" || { echo "FAIL: $out"; exit 1; }
echo "event-driven resume is bit-for-bit: thermo, trajectory, rdf, msd, fit, checkpoint identical"
