#!/usr/bin/env bash
# LAMMPS data files written by a run ([output.lammps_data], what write_data writes): atom_style
# atomic read by ASE (lammps-data) and MDAnalysis (DATA), atom_style sphere by MDAnalysis and
# mesopart, each checked value by value against the same run's last extxyz frame; a data file
# MDAnalysis wrote (atom_style molecular, no style comment) read by mesopart with
# [particles] atom_style; the file of a resumed run equal to an uninterrupted run's; bad keys
# refused naming the key.
set -uo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
py=/usr/bin/python3
export PYTHONWARNINGS=ignore
fail=0
species=$'[[species]]\nname = "Cu"\nmass = 2.0\nradius = 0.6\n[[species]]\nname = "Ag"'
pair=$'[[pair]]\nstyle = "inverse_power"\nepsilon = 1.0\nsigma = 1.0\nn = 12\ncutoff = 1.5'
# run_input OUTPUT_TABLES: 108 soft spheres of two species, 10 steps.
run_input() {
  cat <<TOML
[system]
seed = 11
$species
[particles]
source = "lattice"
lattice = "fcc"
count = 108
packing_fraction = 0.3
species = ["Cu", "Ag"]
composition = [1, 2]
temperature = 1.0
$pair
[integrator]
style = "nve"
dt = 0.002
[run]
steps = 10
[output.thermo]
every = 5
[output.trajectory]
every = 10
file = "frames.xyz"
$1
TOML
}
run_input '[output.lammps_data]' > atomic.toml
run_input $'[output.lammps_data]\natom_style = "sphere"\nfile = "sphere.data"' > sphere.toml
"$bin" run atomic.toml --output-dir atomic -q > /dev/null || { echo "FAIL: the atomic run"; exit 1; }
"$bin" run sphere.toml --output-dir sphere -q > /dev/null || { echo "FAIL: the sphere run"; exit 1; }

"$py" - <<'PY' || fail=1
import numpy as np, ase.io
import MDAnalysis as mda
last = ase.io.read("atomic/frames.xyz", index=-1)
o = np.argsort(last.arrays["id"])
x, v, L = last.positions[o], last.arrays["velo"][o], last.cell.lengths()
types = np.array([1 if s == "Cu" else 2 for s in last.arrays["species_name"][o]])
# ASE (its lammps-data reader; units="metal" converts velocities, so read them as they are
# with units that leave lengths alone and compare positions, types, masses, the cell).
a = ase.io.read("atomic/final.data", format="lammps-data", style="atomic", sort_by_id=True,
                Z_of_type={1: 29, 2: 47}, units="metal")
assert len(a) == len(x) and np.array_equal(a.positions, x), abs(a.positions - x).max()
assert np.array_equal(a.numbers, np.where(types == 1, 29, 47))
assert np.allclose(a.get_masses(), last.arrays["mass"][o], rtol=1e-14)
assert np.allclose(a.cell.lengths(), L, rtol=1e-15)
print(f"ok: ASE reads the atomic data file: {len(a)} atoms, positions exact, types, masses, cell")
# MDAnalysis (float32), with the atomic layout named as its docs ask.
u = mda.Universe("atomic/final.data", atom_style="id type x y z", format="DATA")
assert np.allclose(u.atoms.positions, x, atol=1e-5)
assert np.array_equal(u.atoms.types.astype(int), types)
assert np.allclose(u.atoms.masses, last.arrays["mass"][o])
# MDAnalysis scales a data file's velocities by its unit convention (1/1000, float32).
assert np.allclose(u.atoms.velocities * 1000, v, rtol=1e-5, atol=1e-6)
print("ok: MDAnalysis reads the atomic data file: positions, types, masses, velocities")
# Sphere: diameters and densities; MDAnalysis names the columns.
s = ase.io.read("sphere/frames.xyz", index=-1)
so = np.argsort(s.arrays["id"])
us = mda.Universe("sphere/sphere.data", atom_style="id type diameter density x y z", format="DATA")
assert np.allclose(us.atoms.positions, s.positions[so], atol=1e-5)
rows = [l.split() for l in open("sphere/sphere.data").read().split("Atoms # sphere")[1].split("Velocities")[0].strip().splitlines()]
d = np.array([float(r[2]) for r in rows]); rho = np.array([float(r[3]) for r in rows])
assert np.allclose(d / 2, s.arrays["radius"][so], rtol=1e-15)
assert np.allclose(rho * np.pi * d**3 / 6, s.arrays["mass"][so], rtol=1e-14)
print("ok: MDAnalysis reads the sphere data file; diameters and densities give the radii and masses")
# MDAnalysis writes a data file of its own (molecular style: no comment, 6 columns).
u.atoms.write("mda.data")
PY

# mesopart starts from its own sphere file and from MDAnalysis's file.
start_input() {  # FILE EXTRA
  printf '%s\n[particles]\nsource = "file"\nfile = "%s"\n%s\n%s\n' "$species" "$1" "$2" "$pair"
  printf '[integrator]\nstyle = "nve"\ndt = 0.002\n[run]\nsteps = 0\n[output.trajectory]\nevery = 1\nfile = "start.xyz"\n'
}
start_input sphere/sphere.data "" > back.toml
start_input mda.data 'atom_style = "molecular"' > mda.toml
start_input mda.data "" > mda_nostyle.toml
if "$bin" run back.toml --output-dir back -q > back.log 2>&1 && "$bin" run mda.toml --output-dir mda -q > mda.log 2>&1; then
  "$py" - <<'PY' || fail=1
import numpy as np, ase.io
a = ase.io.read("sphere/frames.xyz", index=-1)
b = ase.io.read("back/start.xyz")
oa, ob = np.argsort(a.arrays["id"]), np.argsort(b.arrays["id"])
for k in ("id", "image", "velo", "omega") if "omega" in a.arrays else ("id", "image", "velo"):
    assert np.array_equal(a.arrays[k][oa], b.arrays[k][ob]), k
assert np.array_equal(a.positions[oa], b.positions[ob])
assert list(a.arrays["species_name"][oa]) == list(b.arrays["species_name"][ob])
assert np.array_equal(a.arrays["radius"][oa], b.arrays["radius"][ob])
assert np.allclose(a.arrays["mass"][oa], b.arrays["mass"][ob], rtol=1e-14)
print("ok: mesopart starts from its sphere data file: ids, species, positions, images, velocities, radii, masses")
m = ase.io.read("mda/start.xyz")
om = np.argsort(m.arrays["id"])
assert list(m.arrays["species_name"][om]) == list(a.arrays["species_name"][oa])
# MDAnalysis writes %f: 6 decimals.
assert np.allclose(m.positions[om], a.positions[oa], atol=2e-6)
assert np.allclose(m.arrays["velo"][om], a.arrays["velo"][oa], atol=2e-6)
print("ok: mesopart starts from MDAnalysis's data file (atom_style = \"molecular\")")
PY
else
  echo "FAIL: mesopart could not start from a data file"; cat back.log mda.log; fail=1
fi
if "$bin" run mda_nostyle.toml --output-dir nostyle -q > nostyle.log 2>&1; then
  echo "FAIL: a 6-column Atoms section without a style was accepted"; fail=1
elif grep -q 'atom_style' nostyle.log; then echo "ok: without a style, 6 columns are refused: $(grep -m1 columns nostyle.log)"
else echo "FAIL: the ambiguous-style error does not name atom_style"; cat nostyle.log; fail=1; fi

# Resume: the data file written at the end of a resumed run equals the uninterrupted one's.
run_input $'[output.lammps_data]\nevery = 3\n[output.checkpoint]\nevery = 4\nfile = "ck.bin"' > ck.toml
"$bin" run ck.toml --output-dir whole -q > /dev/null && "$bin" run ck.toml --output-dir part -q --steps 4 > /dev/null \
  && "$bin" run ck.toml --output-dir part -q --resume part/ck.bin > /dev/null || { echo "FAIL: the resume runs"; fail=1; }
if cmp -s whole/final.data part/final.data; then echo "ok: the resumed run's data file equals the uninterrupted one's"
else echo "FAIL: the resumed run's data file differs"; fail=1; fi

# Bad input.
expect_error() {  # NAME TABLES PATTERN
  run_input "$2" > bad.toml
  if "$bin" run bad.toml --output-dir bad -q > bad.log 2>&1; then echo "FAIL: $1 was accepted"; fail=1
  elif grep -q -- "$3" bad.log; then echo "ok: $1 refused: $(grep -m1 -- "$3" bad.log)"
  else echo "FAIL: $1: the error does not name '$3'"; cat bad.log; fail=1; fi
}
expect_error "atom_style full" $'[output.lammps_data]\natom_style = "full"' "atom_style"
sed 's/^\[run\]/[output.lammps_data]\n[run]/' "$src/examples/cubes_n3.toml" > bodies.toml
if "$bin" run bodies.toml --output-dir bodies -q --steps 1 > bodies.log 2>&1; then
  echo "FAIL: a data file of rigid bodies was accepted"; fail=1
elif grep -q 'rigid bodies' bodies.log; then echo "ok: rigid bodies refused: $(grep -m1 'rigid bodies' bodies.log)"
else echo "FAIL: the rigid-body error is unclear"; cat bodies.log; fail=1; fi
exit $fail
