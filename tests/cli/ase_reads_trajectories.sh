#!/usr/bin/env bash
# ASE (Debian's python3-ase, installed by scripts/setup) reads every trajectory mesopart writes
# -- a granular run with spins, a DPD run, a rigid-body run, event-driven spheres and cubes --
# with species names that are not chemical elements: the species column holds element symbols,
# species_name the names. Positions and names are checked against what mesopart wrote, a
# granular frame goes back through mesopart with its spins, and an ASE-written file with
# momenta starts a run at the right temperature. Without ase the test fails (it does not skip).
set -uo pipefail
bin="$1"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3
if ! "$py" -c 'import ase.io' 2>/dev/null; then
  echo "FAIL: $py cannot import ase: run scripts/setup (it installs python3-ase)"; exit 1
fi
fail=0
run() {  # run <name> <input>: runs mesopart, output in $work/<name>
  if ! "$bin" run "$2" --output-dir "$work/$1" -q > "$work/$1.log" 2>&1; then
    echo "FAIL: mesopart run $1"; cat "$work/$1.log"; fail=1; return 1
  fi
}
# check <trajectory> <atoms per frame> <frames> <names, comma-separated> <extra python>:
# ASE reads every frame; count, frames, the species_name values and positions against the
# file's own pos columns (parsed from the text mesopart wrote) are checked.
check() {
  "$py" - "$@" <<'EOF' || fail=1
import sys
import ase.io
import numpy as np
path, n, nframes, names, extra = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), sys.argv[4], sys.argv[5]
frames = ase.io.read(path, index=":")
assert len(frames) == nframes, f"{path}: ASE read {len(frames)} frames, expected {nframes}"
# The positions mesopart wrote, straight from the text.
lines = open(path).read().split("\n")
raw, k = [], 0
while k < len(lines) and lines[k].strip():
    count = int(lines[k]); header = lines[k + 1]
    props = header.split("Properties=")[1].split()[0].split(":")
    cols, at = {}, 0
    for name, _, width in zip(props[0::3], props[1::3], props[2::3]):
        cols[name] = (at, int(width)); at += int(width)
    rows = [l.split() for l in lines[k + 2:k + 2 + count]]
    p0 = cols["pos"][0]
    raw.append((np.array([[float(r[p0 + d]) for d in range(3)] for r in rows]),
                [r[cols["species_name"][0]] for r in rows], [r[cols["species"][0]] for r in rows]))
    k += 2 + count
for atoms, (pos, file_names, file_elements) in zip(frames, raw):
    assert len(atoms) == n, f"{path}: {len(atoms)} atoms, expected {n}"
    assert np.array_equal(atoms.get_positions(), pos), f"{path}: positions differ"
    got = list(atoms.arrays["species_name"])
    assert got == file_names, f"{path}: species_name differs"
    assert set(got) == set(names.split(",")), f"{path}: names {sorted(set(got))}, expected {names}"
    assert atoms.get_chemical_symbols() == file_elements, f"{path}: symbols differ"
exec(extra)
print(f"ok: ASE reads {path.split('/')[-2]}: {nframes} frames of {n}")
EOF
}

# --- granular spheres, one species spinning from the input ---------------------------------
cat > "$work/granular.toml" <<'EOF'
[[species]]
name = "grain"
radius = 0.5
omega = [0.0, 0.0, 2.0]

[[species]]
name = "pebble"
radius = 0.5
element = "Si"

[particles]
source = "lattice"
lattice = "sc"
species = ["grain", "pebble"]
composition = [1.0, 1.0]
count = 8
number_density = 0.01
temperature = 0.5

[granular]
[[granular.material]]
species = ["grain", "pebble"]
young = 1.0e5

[integrator]
style = "nve_sphere"
dt = 0.001

[output.trajectory]
every = 5

[run]
steps = 10
EOF
run granular "$work/granular.toml" && check "$work/granular/trajectory.xyz" 8 3 grain,pebble '
for a in frames:
    w = a.arrays["omega"]; grain = a.arrays["species_name"] == "grain"
    assert np.all(w[grain] == [0, 0, 2]) and np.all(w[~grain] == 0), "omega column"
    assert set(a.get_chemical_symbols()) == {"H", "Si"}, a.get_chemical_symbols()
'
# The last frame back through mesopart (species by species_name, spins from omega), written
# again at step 0 of a new run: ASE finds the same particles, names and spins by id.
cat > "$work/again.toml" <<EOF
[[species]]
name = "grain"
radius = 0.5

[[species]]
name = "pebble"
radius = 0.5
element = "Si"

[particles]
source = "file"
file = "$work/granular/trajectory.xyz"
frame = -1

[granular]
[[granular.material]]
species = ["grain", "pebble"]
young = 1.0e5

[integrator]
style = "nve_sphere"
dt = 0.001

[output.trajectory]
every = 5

[run]
steps = 0
EOF
run again "$work/again.toml" && "$py" - "$work" <<'EOF' || fail=1
import sys, ase.io, numpy as np
w = sys.argv[1]
a = ase.io.read(f"{w}/granular/trajectory.xyz", index=-1)
b = ase.io.read(f"{w}/again/trajectory.xyz", index=0)
ia, ib = np.argsort(a.arrays["id"]), np.argsort(b.arrays["id"])
assert np.array_equal(a.get_positions()[ia], b.get_positions()[ib]), "positions"
assert list(a.arrays["species_name"][ia]) == list(b.arrays["species_name"][ib]), "names"
assert np.array_equal(a.arrays["omega"][ia], b.arrays["omega"][ib]), "spins"
assert np.array_equal(a.arrays["velo"][ia], b.arrays["velo"][ib]), "velocities"
print("ok: a granular frame goes back through mesopart with its names and spins")
EOF

# --- DPD ------------------------------------------------------------------------------------
cat > "$work/dpd.toml" <<'EOF'
[[species]]
name = "water"
[[species]]
name = "oil"

[particles]
source = "lattice"
lattice = "fcc"
count = 108
number_density = 3.0
species = ["water", "oil"]
composition = [1, 1]
temperature = 1.0

[[pair]]
style = "dpd"
a = 25.0
gamma = 4.5
kT = 1.0

[neighbor]
skin = 0.8

[integrator]
style = "dpd_vv"
dt = 0.02

[output.trajectory]
every = 10

[run]
steps = 20
EOF
run dpd "$work/dpd.toml" && check "$work/dpd/trajectory.xyz" 108 3 water,oil '
assert "omega" not in frames[0].arrays, "DPD beads do not turn: no omega column"
'

# --- rigid bodies ---------------------------------------------------------------------------
cat > "$work/bodies.toml" <<'EOF'
[system]
seed = 3

[[species]]
name = "cube_sphere"
radius = 0.25

[[body]]
shape = "cube"
spheres_per_edge = 2
edge = 1.0
mass = 1.0
species = "cube_sphere"
count = 8
packing_fraction = 0.2
temperature = 1.0

[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 0.5
n = 25
cutoff = 0.75

[integrator]
style = "rigid_nve"
dt = 0.001

[output.trajectory]
every = 5

[run]
steps = 10
EOF
run bodies "$work/bodies.toml" && check "$work/bodies/trajectory.xyz" 64 3 cube_sphere '
for a in frames:
    q = a.arrays["orientation"]
    assert q.shape == (64, 4) and np.allclose(np.linalg.norm(q, axis=1), 1.0), "unit quaternions"
    body = a.arrays["body"]
    for b in range(8):  # every member carries its body orientation and spin
        assert np.all(q[body == b] == q[body == b][0]) and np.all(a.arrays["omega"][body == b] == a.arrays["omega"][body == b][0])
'

# --- event-driven hard spheres and cubes ----------------------------------------------------
cat > "$work/hs.toml" <<'EOF'
[event_driven]
shape = "sphere"
count = 64
packing_fraction = 0.2
time = 1.0
sample_every = 0.1

[event_driven.trajectory]
every = 5
EOF
run hs "$work/hs.toml" && check "$work/hs/trajectory.xyz" 64 3 sphere '
assert set(frames[0].get_chemical_symbols()) == {"H"}
'
cat > "$work/hc.toml" <<'EOF'
[event_driven]
shape = "cube"
count = 27
packing_fraction = 0.2
time = 0.5
sample_every = 0.1

[event_driven.trajectory]
every = 5
EOF
run hc "$work/hc.toml" && check "$work/hc/trajectory.xyz" 27 2 cube '
q = frames[-1].arrays["orientation"]
assert np.allclose(np.linalg.norm(q, axis=1), 1.0) and "omega" in frames[-1].arrays
'

# --- `mesopart shape --out` -----------------------------------------------------------------
mkdir -p "$work/shape"
if "$bin" shape cube --n 2 --out "$work/shape/cube.xyz" > "$work/shape.log" 2>&1; then
  check "$work/shape/cube.xyz" 8 1 S ''
else
  echo "FAIL: mesopart shape"; cat "$work/shape.log"; fail=1
fi

# --- an ASE-written file with momenta (and masses) starts at its temperature -----------------
"$py" - "$work" <<'EOF' || fail=1
import sys, ase, ase.io, numpy as np
rng = np.random.default_rng(7)
n = 64
a = ase.Atoms("Ar%d" % n, positions=rng.uniform(0, 20, (n, 3)), cell=[20, 20, 20], pbc=True)
a.set_masses([2.0] * n)
a.set_velocities(rng.normal(0, 1, (n, 3)))
ase.io.write(sys.argv[1] + "/ase_start.xyz", a, format="extxyz")
b = ase.io.read(sys.argv[1] + "/ase_start.xyz")  # as written (8 decimals)
v = b.get_momenta() / 2.0
print(repr(float((2.0 * v * v).sum() / (3 * n - 3))), file=open(sys.argv[1] + "/ase_T", "w"))
EOF
cat > "$work/momenta.toml" <<EOF
[[species]]
name = "grain"
element = "Ar"
mass = 2.0

[particles]
source = "file"
file = "$work/ase_start.xyz"

[[pair]]
style = "lj"
epsilon = 1.0
sigma = 0.1

[integrator]
style = "nve"
dt = 0.001

[output.thermo]
every = 1

[run]
steps = 1
EOF
run momenta "$work/momenta.toml" && "$py" - "$work" <<'EOF' || fail=1
import sys, csv
w = sys.argv[1]
expected = float(open(w + "/ase_T").read())
row = next(csv.DictReader(open(w + "/momenta/thermo.csv")))
got = float(row["temperature"])
assert row["step"] == "0" and abs(got - expected) <= 1e-9 * expected, (got, expected)
print(f"ok: an ASE file with momenta starts at T = {got} (ASE: {expected:.10g})")
EOF

[ $fail -eq 0 ] && echo "ok: ASE reads every trajectory"
exit $fail
