#!/usr/bin/env bash
# A run of 2N steps straight and a run of N steps + a resume for N more must write the same
# trajectory, the same dump and the same final checkpoint, byte for byte.
set -euo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cat > "$work/in.toml" <<'TOML'
[system]
seed = 7
[[species]]
name = "A"
[particles]
source = "lattice"
lattice = "fcc"
count = 2916
packing_fraction = 0.35
temperature = 1.0
[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 1.0
n = 25
cutoff = 1.6
[integrator]
style = "berendsen"
dt = 0.002
temperature = 1.2
tau = 0.2
[run]
steps = 400
[output.thermo]
every = 50
[output.trajectory]
format = "extxyz"
file = "traj.xyz"
every = 40
[output.checkpoint]
file = "state.ckpt"
every = 200
[analysis.rdf]
every = 20
r_max = 2.5
bins = 50
[analysis.msd]
every = 20
TOML
"$bin" run "$work/in.toml" --output-dir "$work/straight" --threads 2 -q
"$bin" run "$work/in.toml" --output-dir "$work/split" --steps 200 -q
cp "$work/split/state.ckpt" "$work/split/state_200.ckpt"
# the resumed half runs on one thread: results must not depend on the thread count either
"$bin" run "$work/in.toml" --output-dir "$work/split" --resume "$work/split/state_200.ckpt" --threads 1 -q
for f in traj.xyz state.ckpt rdf.csv msd.csv; do
  cmp "$work/straight/$f" "$work/split/$f" || { echo "FAIL: $f differs after resume"; exit 1; }
done
# thermo rows are the same except the timing column
cut -d, -f1-11 "$work/straight/thermo.csv" > "$work/a"; cut -d, -f1-11 "$work/split/thermo.csv" > "$work/b"
cmp "$work/a" "$work/b" || { echo "FAIL: thermo differs after resume"; diff "$work/a" "$work/b" | head; exit 1; }
echo "resume is bit-for-bit: traj.xyz, state.ckpt, rdf.csv, msd.csv, thermo.csv identical"

# A checkpoint of another input is refused, naming what differs; run control (dt, steps) may
# change and the run says which value it took.
sed 's/^count = 2916/count = 2048/' "$work/in.toml" > "$work/other.toml"
if out="$("$bin" run "$work/other.toml" --output-dir "$work/other" --resume "$work/split/state_200.ckpt" -q 2>&1)"; then
  echo "FAIL: a checkpoint of 2916 particles ran under an input of 2048"; exit 1
fi
grep -q "particles: 2916 in the checkpoint, 2048 in the input" <<<"$out" || { echo "FAIL: $out"; exit 1; }
sed -e 's/^dt = 0.002/dt = 0.001/' -e 's/^steps = 400/steps = 210/' "$work/in.toml" > "$work/dt.toml"
# (a resume continues the checkpointing run's files: a copy of its directory)
cp -r "$work/split" "$work/dt"
"$bin" run "$work/dt.toml" --output-dir "$work/dt" --resume "$work/split/state_200.ckpt" -q 2> "$work/dt.log"
grep -q "resume: dt = 0.001 from the input (checkpoint had 0.002)" "$work/dt.log" \
  || { echo "FAIL: no dt line"; cat "$work/dt.log"; exit 1; }
grep -q "resume: run.steps = 210 from the input (checkpoint had 400)" "$work/dt.log" \
  || { echo "FAIL: no steps line"; cat "$work/dt.log"; exit 1; }
echo "another input's checkpoint is refused; dt and steps may change on resume"
