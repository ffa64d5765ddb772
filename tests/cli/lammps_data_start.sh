#!/usr/bin/env bash
# [particles] source = "file" from LAMMPS data files written by the real clients: one by ASE
# (Debian's python3-ase, atom_style atomic, no style comment, no Masses) and one by LAMMPS's own
# write_data (tests/cli/data/lammps_sphere.data, atom_style sphere with image flags, velocities
# and angular velocities; tests/cli/data/lammps_sphere.in made it). Positions, ids, types,
# velocities, spins, radii, masses (density x pi d^3 / 6) and image flags are checked against
# the files as Python reads them; bad files get an error naming file:line.
set -uo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
py=/usr/bin/python3
fail=0

# 1. ASE writes an atomic data file of two species; mesopart starts a soft-sphere run from it.
"$py" - <<'PY' || { echo "FAIL: ASE could not write the data file"; exit 1; }
import numpy as np
from ase.build import bulk
from ase.io import write
a = bulk("Cu", "fcc", a=1.6, cubic=True) * (3, 3, 3)
a.symbols[::3] = "Ag"
a.positions += np.random.default_rng(3).normal(0, 0.01, a.positions.shape)
a.wrap()
write("ase.data", a, format="lammps-data", atom_style="atomic", specorder=["Cu", "Ag"])
np.save("ase_positions.npy", a.positions)
np.save("ase_types.npy", np.array([0 if s == "Cu" else 1 for s in a.get_chemical_symbols()]))
PY
cat > ase.toml <<'TOML'
[[species]]
name = "Cu"
[[species]]
name = "Ag"
mass = 2.0
[particles]
source = "file"
file = "ase.data"
[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 1.0
n = 12
cutoff = 1.5
[integrator]
style = "nve"
dt = 0.001
[run]
steps = 0
[output.trajectory]
every = 1
file = "start.xyz"
TOML
if "$bin" run ase.toml --output-dir ase_out -q > ase.log 2>&1; then
  "$py" - <<'PY' || fail=1
import numpy as np, ase.io
f = ase.io.read("ase_out/start.xyz")
order = np.argsort(f.arrays["id"])
x = np.load("ase_positions.npy"); t = np.load("ase_types.npy")
assert len(f) == len(x) == 108, len(f)
assert np.array_equal(f.arrays["id"][order], np.arange(len(x)))
assert np.allclose(f.positions[order], x, rtol=0, atol=1e-12), "positions differ"
names = np.array(["Cu", "Ag"])[t]
assert list(f.arrays["species_name"][order]) == list(names), "types -> species differ"
m = f.arrays["mass"][order]
assert np.allclose(m, np.where(t == 0, 1.0, 2.0)), "without Masses the species' masses hold"
assert np.allclose(f.cell.lengths(), 3 * 1.6)
print("ok: ASE's atomic data file: 108 positions, ids and types")
PY
else
  echo "FAIL: mesopart could not start from ASE's data file"; cat ase.log; fail=1
fi

# 2. LAMMPS's own write_data, atom_style sphere, as a granular start.
cp "$src/tests/cli/data/lammps_sphere.data" data.sphere_start
cat > sphere.toml <<'TOML'
[[species]]
name = "a"
radius = 0.4
[[species]]
name = "b"
radius = 0.3
[particles]
source = "file"
file = "data.sphere_start"
[granular]
normal = "hertz"
tangential = "mindlin"
[[granular.material]]
species = ["a", "b"]
young = 1.0e4
restitution = 0.5
mu_s = 0.5
mu_k = 0.5
[integrator]
style = "nve_sphere"
dt = 0.0001
[run]
steps = 0
[output.trajectory]
every = 1
file = "start.xyz"
TOML
if "$bin" run sphere.toml --output-dir sphere_out -q > sphere.log 2>&1; then
  "$py" - data.sphere_start <<'PY' || fail=1
import sys, math
import numpy as np, ase.io
lines = open(sys.argv[1]).read().splitlines()
atoms = lines[lines.index("Atoms # sphere") + 2:][:6]
vels = lines[lines.index("Velocities") + 2:][:6]
A = {int(l.split()[0]): l.split() for l in atoms}
V = {int(l.split()[0]): l.split() for l in vels}
f = ase.io.read("sphere_out/start.xyz")
for k in range(len(f)):
    i = int(f.arrays["id"][k]) + 1
    a, v = A[i], V[i]
    d, rho = float(a[2]), float(a[3])
    assert f.arrays["species_name"][k] == ["a", "b"][int(a[1]) - 1]
    assert abs(f.arrays["radius"][k] - d / 2) < 1e-15
    assert abs(f.arrays["mass"][k] - rho * math.pi * d**3 / 6) < 1e-12, (f.arrays["mass"][k], rho * math.pi * d**3 / 6)
    assert np.allclose(f.positions[k], [float(s) for s in a[4:7]], rtol=0, atol=1e-15)
    assert list(f.arrays["image"][k]) == [int(s) for s in a[7:10]]
    assert np.allclose(f.arrays["velo"][k], [float(s) for s in v[1:4]], rtol=1e-15)
    assert np.allclose(f.arrays["omega"][k], [float(s) for s in v[4:7]], rtol=1e-15)
assert len(f) == 6
print("ok: LAMMPS write_data (sphere): radii, masses, images, velocities and spins")
PY
else
  echo "FAIL: mesopart could not start from LAMMPS's data file"; cat sphere.log; fail=1
fi

# 3. Bad files: a clear error naming file:line, exit 1.
bad() {  # bad NAME PATTERN < data file content (not through a pipe: fail must stay set)
  cat > "data.$1"
  sed "s/data.sphere_start/data.$1/" sphere.toml > "bad_$1.toml"
  local out rc
  out="$("$bin" run "bad_$1.toml" --output-dir "bad_$1" -q 2>&1)"; rc=$?
  if [ $rc -ne 1 ] || ! grep -qE -- "$2" <<<"$out"; then
    echo "FAIL: $1 (rc=$rc): wanted /$2/ in:"; echo "$out" | head -5; fail=1
  else
    echo "ok: $1"
  fi
}
bad truncated "data.truncated:10: .*Atoms.*ends at the end of the file after 1 of its 6" < <(head -12 data.sphere_start)
bad style "data.style:10: atom style 'ellipsoid'" < <(sed 's/Atoms # sphere/Atoms # ellipsoid/' data.sphere_start)
bad bonds "data.bonds:5: the file has 3 bonds" < <(sed 's/^2 atom types/2 atom types\n3 bonds/' data.sphere_start)
bad tilt "data.tilt:9: a triclinic" < <(sed 's/^0 3 zlo zhi/0 3 zlo zhi\n0.5 0 0 xy xz yz/' data.sphere_start)
bad types "data.types:4: 3 atom types, but the input defines 2" < <(sed 's/^2 atom types/3 atom types/' data.sphere_start)
bad diameter "data.diameter:15: a sphere's diameter" < <(sed 's/^4 1 0.8/4 1 -0.8/' data.sphere_start)
[ $fail -eq 0 ] && echo "LAMMPS data files start runs: ASE's and LAMMPS's own"
exit $fail
