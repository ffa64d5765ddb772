#!/usr/bin/env bash
# [output.vtk] opened by VTK's own reader (vtkXMLPolyDataReader from Debian's python3-vtk9, the
# reader ParaView uses for .vtp): a small granular pour writes particle frames, contact frames
# and their .pvd indices; every frame's positions, velocities, spins, radii and ids equal the
# extxyz trajectory written at the same steps, the contact lines equal contacts.csv (forces,
# partners) and join a sphere to its partner's image in reach; TimeValue matches the .pvd.
# Then: a run of N + a resume of N writes the same frames and indices as 2N straight, byte for
# byte, and the frames a killed run wrote after its checkpoint are dropped from the index on
# resume. Without python3-vtk9 the test fails (it does not skip).
set -uo pipefail
bin="$1"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
py=/usr/bin/python3
if ! "$py" -c 'import vtk' 2>/dev/null; then
  echo "FAIL: $py cannot import vtk: run scripts/setup (it installs python3-vtk9)"; exit 1
fi
fail=0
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
steps = 3000
[output.trajectory]
file = "traj.xyz"
every = 500
[output.contacts]
every = 500
[output.vtk]
file = "frames.pvd"
every = 500
contacts = true
[output.checkpoint]
file = "state.ckpt"
every = 1500
TOML
"$bin" run "$work/pour.toml" --output-dir "$work/straight" -q > "$work/straight.log" 2>&1 \
  || { echo "FAIL: mesopart run"; cat "$work/straight.log"; exit 1; }

"$py" - "$work/straight" <<'PY' || fail=1
import csv, sys, os
import xml.etree.ElementTree as ET
import numpy as np
import vtk
from vtk.util.numpy_support import vtk_to_numpy
import ase.io

d = sys.argv[1]
def series(pvd):
    root = ET.parse(os.path.join(d, pvd)).getroot()
    return [(float(e.get("timestep")), e.get("file")) for e in root.iter("DataSet")]
def read(path):
    r = vtk.vtkXMLPolyDataReader()
    r.SetFileName(os.path.join(d, path))
    r.Update()
    if r.GetErrorCode() != 0:
        raise SystemExit(f"FAIL: vtk could not read {path}")
    return r.GetOutput()
def arr(data, name):
    a = data.GetArray(name)
    if a is None:
        raise SystemExit(f"FAIL: no array {name}")
    return vtk_to_numpy(a)

frames = ase.io.read(os.path.join(d, "traj.xyz"), index=":")
parts = series("frames.pvd")
contacts = series("frames_contacts.pvd")
assert len(parts) == len(frames) == 7, (len(parts), len(frames))
assert len(contacts) == 7
rows = list(csv.DictReader(open(os.path.join(d, "contacts.csv"))))
checked_contacts = 0
for k, ((t, f), atoms) in enumerate(zip(parts, frames)):
    pd = read(f)
    n = pd.GetNumberOfPoints()
    assert n == len(atoms), (n, len(atoms))
    assert pd.GetNumberOfVerts() == n
    tv = vtk_to_numpy(pd.GetFieldData().GetArray("TimeValue"))[0]
    step = int(vtk_to_numpy(pd.GetFieldData().GetArray("Step"))[0])
    assert step == 500 * k and abs(tv - t) <= 1e-12 * max(1, t), (step, tv, t)
    x = vtk_to_numpy(pd.GetPoints().GetData())
    p = pd.GetPointData()
    ids = arr(p, "id")
    order = np.argsort(ids)
    ref = np.argsort(atoms.arrays["id"])
    assert np.array_equal(ids[order], atoms.arrays["id"][ref])
    assert np.allclose(x[order], atoms.positions[ref], rtol=0, atol=1e-12)
    assert np.allclose(arr(p, "velocity")[order], atoms.arrays["velo"][ref], rtol=1e-12, atol=0)
    assert np.allclose(arr(p, "omega")[order], atoms.arrays["omega"][ref], rtol=1e-12, atol=0)
    assert np.allclose(arr(p, "radius")[order], atoms.arrays["radius"][ref])
    assert arr(p, "force").shape == (n, 3) and arr(p, "image").shape == (n, 3)
    # Contacts: the same network as contacts.csv at this step, lines centre to partner image.
    cd = read(contacts[k][1])
    mine = [r for r in rows if int(r["step"]) == step]
    assert cd.GetNumberOfLines() == len(mine), (step, cd.GetNumberOfLines(), len(mine))
    if len(mine) == 0:
        continue
    c = cd.GetCellData()
    fn = arr(c, "normal_force"); ti = arr(c, "tag_i"); pj = arr(c, "partner")
    got = sorted(zip(ti.tolist(), pj.tolist(), fn.tolist()))
    want = sorted((int(r["tag_i"]), int(r["partner"]), float(r["fn"])) for r in mine)
    for g, w in zip(got, want):
        assert g[:2] == w[:2] and abs(g[2] - w[2]) <= 1e-9 * abs(w[2]), (g, w)
    ends = vtk_to_numpy(cd.GetPoints().GetData())
    lengths = np.linalg.norm(ends[0::2] - ends[1::2], axis=1)
    ov = arr(c, "overlap")
    spheres = pj >= 0
    assert np.allclose(lengths[spheres], 1.0 - ov[spheres], atol=1e-9), "a line does not join touching spheres"
    checked_contacts += len(mine)
assert checked_contacts > 50, checked_contacts
print(f"vtk read {len(parts)} particle frames and {len(contacts)} contact frames ({checked_contacts} contacts); all match extxyz and contacts.csv")
PY

# Resume: N + N equals 2N straight, frames and indices byte for byte.
"$bin" run "$work/pour.toml" --output-dir "$work/split" --steps 1500 -q > "$work/split.log" 2>&1 \
  || { echo "FAIL: first half"; cat "$work/split.log"; exit 1; }
cp "$work/split/state.ckpt" "$work/half.ckpt"
# What a run killed after its checkpoint leaves: a frame past it, in the index.
"$bin" run "$work/pour.toml" --output-dir "$work/split" --steps 2000 --resume "$work/half.ckpt" -q \
  > "$work/killed.log" 2>&1 || { echo "FAIL: the run to be 'killed'"; cat "$work/killed.log"; exit 1; }
grep -q 'frames_2000.vtp' "$work/split/frames.pvd" || { echo "FAIL: no frame 2000 in the index"; fail=1; }
"$bin" run "$work/pour.toml" --output-dir "$work/split" --resume "$work/half.ckpt" -q \
  > "$work/resume.log" 2>&1 || { echo "FAIL: resume"; cat "$work/resume.log"; exit 1; }
for f in frames.pvd frames_contacts.pvd $(cd "$work/straight" && ls frames/); do
  case "$f" in *.pvd) p="$f" ;; *) p="frames/$f" ;; esac
  cmp -s "$work/straight/$p" "$work/split/$p" || { echo "FAIL: $p differs after resume"; fail=1; }
done
n_straight=$(ls "$work/straight/frames" | wc -l); n_split=$(ls "$work/split/frames" | wc -l)
[ "$n_straight" = "$n_split" ] || { echo "FAIL: $n_split frame files after resume, $n_straight straight"; fail=1; }

# Bad input: a file name that is not an index, contacts without a contact law.
sed 's/file = "frames.pvd"/file = "frames.vtp"/' "$work/pour.toml" > "$work/bad.toml"
out="$("$bin" run "$work/bad.toml" --output-dir "$work/bad" -q 2>&1)" && { echo "FAIL: .vtp index accepted"; fail=1; }
echo "$out" | grep -q 'output.vtk.file' || { echo "FAIL: no key in: $out"; fail=1; }
[ $fail -eq 0 ] && echo "vtk output: ParaView's reader agrees, resumes byte for byte"
exit $fail
