#!/usr/bin/env bash
# [output.h5md] read by the tools that read H5MD (Debian's python3-h5py and python3-mdanalysis;
# the checks are in h5md_check.py beside this script):
# 1. a two-species DPD run (spatially sorted every 3 list builds) writes extxyz, thermo.csv and
#    H5MD at the same steps: read per the H5MD 1.1 layout with h5py, every position, velocity,
#    image, id, species, mass, radius, step, time and box equals the extxyz frame's (exact
#    doubles) and the observables equal thermo.csv; MDAnalysis's H5MD reader gets the same.
# 2. N steps + a resume of N (on another thread count) give the same datasets, bit for bit, as
#    2N straight; so does a resume over the file of a run that went on past the checkpoint, and
#    one after a kill -9 (which leaves a readable file of whole frames).
# 3. rigid cubes in a DPD solvent under a barostat (omega, orientation, body, a box that
#    changes) and a granular pour (a bounded axis: boundary "none") read the same way.
# 4. bad input: every = -1, a file that cannot be written, [output.h5md] in an event-driven
#    input, a resume whose H5MD file is missing, not HDF5 or of other settings.
# Without python3-h5py or python3-mdanalysis the test fails (it does not skip).
set -uo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do { kill -9 "$p" && wait "$p"; } 2> /dev/null || true; done
  rm -rf "$work"
}
trap cleanup EXIT
py=/usr/bin/python3
check="$src/tests/cli/h5md_check.py"
fail() { echo "FAIL: $*"; exit 1; }
for m in h5py MDAnalysis; do
  "$py" -c "import importlib.util, sys; sys.exit(importlib.util.find_spec('$m') is None)" \
    || fail "$py cannot import $m: run scripts/setup (python3-h5py, python3-mdanalysis)"
done
run() { "$bin" run "$@" -q 2>> "$work/log" || { cat "$work/log"; fail "mesopart run $*"; }; }
same() { "$py" "$check" same "$1" "$2" > /dev/null || fail "$2 differs from $1"; }

# ---------------------------------------------------------------------------------------------
# 1. DPD, two species
cat > "$work/dpd.toml" <<'TOML'
[system]
seed = 11
[[species]]
name = "W"
[[species]]
name = "O"
mass = 2.0
radius = 0.3
[particles]
source = "lattice"
lattice = "fcc"
count = 500
number_density = 3.0
temperature = 1.0
species = ["W", "O"]
composition = [4, 1]
[[pair]]
style = "dpd"
a = 25.0
gamma = 4.5
kT = 1.0
cutoff = 1.0
[neighbor]
skin = 0.5
sort_every = 3
[integrator]
style = "dpd_vv"
dt = 0.04
lambda = 0.65
[run]
steps = 400
[output.thermo]
every = 50
[output.trajectory]
file = "traj.xyz"
every = 50
[output.h5md]
file = "traj.h5"
every = 50
force = true
author = "A. Tester"
[output.checkpoint]
file = "state_{step}.ckpt"
every = 100
TOML
mkdir -p "$work/straight"
run "$work/dpd.toml" --output-dir "$work/straight"
s="$work/straight"
"$py" "$check" layout "$s/traj.h5" "$s/traj.xyz" "$s/thermo.csv" || fail "H5MD layout (DPD)"
"$py" - "$s/traj.h5" <<'PY' || fail "DPD: species and author"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
enum = h5py.check_enum_dtype(f["particles/all/species"].dtype)
assert enum == {"W": 0, "O": 1}, enum
assert set(f["particles/all/species"][:]) == {0, 1}
assert f["h5md/author"].attrs["name"] == b"A. Tester"
assert "email" not in f["h5md/author"].attrs
PY

# ---------------------------------------------------------------------------------------------
# 2. resumes
d="$work/split"
run "$work/dpd.toml" --output-dir "$d" --steps 200
[ "$("$py" "$check" frames "$d/traj.h5")" = 5 ] || fail "200 steps did not write 5 frames"
run "$work/dpd.toml" --output-dir "$d" --resume "$d/state_200.ckpt" --threads 1
same "$s/traj.h5" "$d/traj.h5"
cmp "$s/state_400.ckpt" "$d/state_400.ckpt" || fail "the final checkpoints differ after a resume"
# Resumed again from step 200 over the whole file: the frames after the checkpoint go first.
run "$work/dpd.toml" --output-dir "$d" --resume "$d/state_200.ckpt"
same "$s/traj.h5" "$d/traj.h5"
echo "resume: the H5MD datasets equal the straight run's, bit for bit"

# kill -9 right after the checkpoint of step 100 appeared
k="$work/kill"; mkdir -p "$k"
"$bin" run "$work/dpd.toml" --output-dir "$k" -q 2>> "$work/log" &
pid=$!; pids+=("$pid")
for ((i = 0; i < 6000; ++i)); do
  [ -e "$k/state_100.ckpt" ] && break
  kill -0 "$pid" 2> /dev/null || break
  sleep 0.005
done
kill -9 "$pid" 2> /dev/null
rc=0; wait "$pid" 2> /dev/null || rc=$?
[ "$rc" -eq 137 ] || fail "the run to kill ended with status $rc, not 137 (too short a run?)"
n=$("$py" "$check" frames "$k/traj.h5") || fail "the killed run's H5MD file does not read: $n"
[ "$n" -ge 3 ] || fail "the killed run's file holds $n frames, fewer than the 3 of step 100"
newest="$k/$(cd "$k" && ls state_*.ckpt | sort -t_ -k2 -n | tail -1)"
run "$work/dpd.toml" --output-dir "$k" --resume "$newest"
same "$s/traj.h5" "$k/traj.h5"
echo "kill -9: $n whole frames readable; the resume from $(basename "$newest") equals the straight run"

# ---------------------------------------------------------------------------------------------
# 3. rigid bodies under a barostat; a granular pour
cat > "$work/bodies.toml" <<'TOML'
[system]
seed = 11
[[species]]
name = "solvent"
radius = 0.1
[[species]]
name = "bead"
radius = 0.3
[box]
lengths = [8.0, 8.0, 8.0]
[[body]]
shape = "cube"
spheres_per_edge = 2
edge = 1.2
density = 3.0
species = "bead"
count = 8
orientation = "random"
temperature = 1.0
[particles]
source = "random"
count = 1200
species = ["solvent"]
[[pair]]
style = "dpd"
a = 25.0
gamma = 4.5
kT = 1.0
[[pair.coeff]]
species = ["bead", "bead"]
a = 60.0
[neighbor]
skin = 0.4
sort_every = 3
[integrator]
style = "rigid_nve"
dt = 0.01
[barostat]
pressure = 23.0
tau = 2.0
compressibility = 0.001
[run]
steps = 100
[output.thermo]
every = 25
[output.trajectory]
file = "traj.xyz"
every = 25
[output.h5md]
file = "traj.h5"
every = 25
TOML
b="$work/bodies"
run "$work/bodies.toml" --output-dir "$b"
"$py" "$check" layout "$b/traj.h5" "$b/traj.xyz" "$b/thermo.csv" || fail "H5MD layout (bodies)"
"$py" "$check" mdanalysis "$s/traj.h5" "$b/traj.h5" 2> /dev/null || fail "MDAnalysis (DPD, bodies)"
"$py" - "$b/traj.h5" <<'PY' || fail "bodies: omega, orientation, body, a changing box"
import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
p = f["particles/all"]
n = p["position/value"].shape[1]
assert p["orientation/value"].shape[1:] == (n, 4) and p["omega/value"].shape[1:] == (n, 3)
assert sorted(set(p["body"][:])) == list(range(-1, 8))
e = p["box/edges/value"][:]
assert (e[0] != e[-1]).any(), "the barostat did not change the box"
assert "temperature_rotational" in f["observables"]
PY

cat > "$work/pour.toml" <<'TOML'
[system]
seed = 5
[box]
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
count = 60
region_lo = [0.0, 0.0, 1.0]
region_hi = [5.0, 5.0, 6.0]
[gravity]
g = [0.0, 0.0, -10.0]
[granular]
normal = "hertz"
tangential = "mindlin"
[[granular.material]]
species = ["grain", "base"]
young = 1.0e5
restitution = 0.5
mu_s = 0.5
mu_k = 0.4
[integrator]
style = "nve_sphere"
dt = 0.001
[run]
steps = 1000
[output.thermo]
every = 250
[output.trajectory]
file = "traj.xyz"
every = 250
[output.h5md]
file = "traj.h5"
every = 250
velocity = false
compression = 4
TOML
g="$work/pour"
run "$work/pour.toml" --output-dir "$g"
"$py" "$check" layout "$g/traj.h5" "$g/traj.xyz" "$g/thermo.csv" || fail "H5MD layout (pour)"
"$py" - "$g/traj.h5" <<'PY' || fail "pour: boundary, offset, no velocity, compression"
import sys, h5py
f = h5py.File(sys.argv[1], "r")
p = f["particles/all"]
assert [b.decode() for b in p["box"].attrs["boundary"]] == ["periodic", "periodic", "none"]
assert list(p["box/offset/value"][0]) == [0.0, 0.0, -0.5]
assert "velocity" not in p and "omega" in p
assert p["position/value"].compression == "gzip" and p["position/value"].compression_opts == 4
PY
echo "bodies and pour: omega, orientation, body, a changing box, a bounded axis"

# ---------------------------------------------------------------------------------------------
# 4. bad input
# expect_error INPUT PATTERN [ARGS...]: the run fails and says PATTERN.
expect_error() {
  local input="$1" pattern="$2"; shift 2
  local out rc=0
  out="$("$bin" run "$input" -q "$@" 2>&1)" || rc=$?
  [ "$rc" -ne 0 ] || fail "$(basename "$input") $*: ran without an error"
  grep -qF -- "$pattern" <<< "$out" || fail "$(basename "$input") $*: no '$pattern' in: $out"
}
sed '/^\[output.h5md\]/,/^\[/ s/^every = .*/every = -1/' "$work/dpd.toml" > "$work/bad_every.toml"
expect_error "$work/bad_every.toml" "output.h5md.every = -1 is out of range" --output-dir "$work/e"
touch "$work/notadir"
sed 's|^file = "traj.h5"|file = "'"$work"'/notadir/traj.h5"|' "$work/dpd.toml" > "$work/bad_file.toml"
expect_error "$work/bad_file.toml" "output.h5md.file: cannot open '$work/notadir/traj.h5' for writing" \
  --output-dir "$work/e"
(cat "$src/examples/hard_spheres.toml"; printf '\n[output.h5md]\nevery = 10\n') > "$work/ed.toml"
expect_error "$work/ed.toml" "'output.h5md' is not allowed here: event-driven runs" --output-dir "$work/e"
r="$work/resume"; cp -r "$work/split" "$r"
rm "$r/traj.h5"
expect_error "$work/dpd.toml" "$r/traj.h5: does not exist" --output-dir "$r" --resume "$r/state_200.ckpt"
echo "not HDF5" > "$r/traj.h5"
expect_error "$work/dpd.toml" "$r/traj.h5: is not an HDF5 file" --output-dir "$r" --resume "$r/state_200.ckpt"
cp "$s/traj.h5" "$r/traj.h5"
sed 's/^force = true$/force = false/' "$work/dpd.toml" > "$work/noforce.toml"
expect_error "$work/noforce.toml" "holds the element 'particles/all/force', which this run does not write" \
  --output-dir "$r" --resume "$r/state_200.ckpt"
cp "$b/traj.h5" "$r/traj.h5"
expect_error "$work/dpd.toml" "$r/traj.h5: holds '" --output-dir "$r" --resume "$r/state_200.ckpt"
echo "bad input: clear errors"
