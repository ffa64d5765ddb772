#!/usr/bin/env bash
# DL_POLY files written by a run: [output.dlpoly_config] (REVCON) and [output.trajectory]
# format = "dlpoly_history" (HISTORY), each read by the independent readers of Debian's
# python3-ase (dlp4, iread_dlp_history) and python3-mdanalysis (CONFIG, HISTORY), and checked
# value by value against the same run's extxyz frames (positions are DL_POLY's, centred on the
# cell: x - box centre); REVCON read back by mesopart itself as a start; HISTORY and REVCON of a
# run resumed from its checkpoint equal to an uninterrupted run's byte for byte; bad keys refused
# naming the key.
set -uo pipefail
bin="$1"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
py=/usr/bin/python3
export PYTHONWARNINGS=ignore  # MDAnalysis imports deprecated modules of Python 3.11
fail=0
# input OUTPUT_TABLES: a 2-species soft-sphere fluid (Cu and a species named "water_bead", element
# derived), 10 steps with a frame every 5.
input() {
  cat <<TOML
[system]
seed = 7
[[species]]
name = "Cu"
mass = 2.0
[[species]]
name = "water_bead"
[particles]
source = "lattice"
lattice = "fcc"
count = 108
packing_fraction = 0.3
species = ["Cu", "water_bead"]
composition = [1, 3]
temperature = 1.0
[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 1.0
n = 12
cutoff = 1.5
[integrator]
style = "nve"
dt = 0.002
[run]
steps = 10
[output.thermo]
every = 5
$1
TOML
}
input $'[output.trajectory]\nevery = 5\nfile = "frames.xyz"' > xyz.toml
input $'[output.trajectory]\nformat = "dlpoly_history"\nlevcfg = 2\nevery = 5\n[output.dlpoly_config]\nlevcfg = 1' > dl.toml
"$bin" run xyz.toml --output-dir xyz -q || { echo "FAIL: the extxyz run"; exit 1; }
"$bin" run dl.toml --output-dir dl -q || { echo "FAIL: the DL_POLY run"; exit 1; }
[[ -f dl/HISTORY && -f dl/REVCON ]] || { echo "FAIL: no HISTORY or REVCON in dl/"; ls dl; exit 1; }

"$py" - <<'PY' || fail=1
import io, warnings
import numpy as np, ase.io
from ase.io.dlp4 import iread_dlp_history, dlp_v_ase
warnings.simplefilter("ignore")
import MDAnalysis as mda

frames = ase.io.read("xyz/frames.xyz", index=":")
assert len(frames) == 3, len(frames)
def centred(f):
    """The extxyz frame in tag order, positions as DL_POLY's (x - box centre)."""
    order = np.argsort(f.arrays["id"])
    L = f.cell.lengths()
    lo = np.asarray(f.info["Origin"], float)
    return order, f.positions[order] - 0.5 * (lo + (lo + L)), L

# HISTORY by ASE: every frame, positions, velocities (ASE converts DL_POLY's A/ps), masses,
# element symbols, the cell.
with open("dl/HISTORY") as fh:
    hist = list(iread_dlp_history(fh))
assert len(hist) == 3, len(hist)
for f, h in zip(frames, hist):
    order, x, L = centred(f)
    assert np.allclose(h.positions, x, rtol=0, atol=1e-13), abs(h.positions - x).max()
    assert np.allclose(h.get_velocities() / dlp_v_ase, f.arrays["velo"][order], rtol=1e-14, atol=0)
    assert np.array_equal(h.get_masses(), f.arrays["mass"][order])
    assert list(h.get_chemical_symbols()) == list(np.array(f.get_chemical_symbols())[order])
    assert np.allclose(h.cell.lengths(), L, rtol=1e-15) and h.pbc.all()
print(f"ok: ASE reads HISTORY: {len(hist)} frames, positions, velocities, masses, symbols, cell")

# REVCON by ASE: the last frame (levcfg 1).
r = ase.io.read("dl/REVCON", format="dlp4")
order, x, L = centred(frames[-1])
assert np.allclose(r.positions, x, rtol=0, atol=1e-13)
assert np.allclose(r.get_velocities() / dlp_v_ase, frames[-1].arrays["velo"][order], rtol=1e-14, atol=0)
print("ok: ASE reads REVCON: the last frame's positions and velocities")

# MDAnalysis (float32): CONFIG and HISTORY, with their own topology parsers.
u = mda.Universe("dl/REVCON", format="CONFIG", topology_format="CONFIG")
assert np.allclose(u.atoms.positions, x, atol=1e-5), abs(u.atoms.positions - x).max()
assert np.allclose(u.dimensions[:3], L)
names = np.array(frames[-1].get_chemical_symbols())[order]
assert list(u.atoms.names) == list(names)
uh = mda.Universe("dl/HISTORY", format="HISTORY", topology_format="HISTORY")
assert uh.trajectory.n_frames == 3, uh.trajectory.n_frames
for f, ts in zip(frames, uh.trajectory):
    order, x, L = centred(f)
    assert np.allclose(ts.positions, x, atol=1e-5)
    assert np.allclose(ts.velocities, f.arrays["velo"][order], rtol=1e-6, atol=1e-6)
    assert ts.has_forces and abs(ts.forces.sum(axis=0)).max() < 1e-3  # pair forces: Newton 3
    assert np.allclose(ts.dimensions[:3], L)
print("ok: MDAnalysis reads REVCON (CONFIG) and HISTORY (3 frames, with forces)")
PY

# REVCON as a start: mesopart reads it back (names -> species by element, indices -> tags).
cat > restart.toml <<'TOML'
[[species]]
name = "Cu"
mass = 2.0
[[species]]
name = "water_bead"
[particles]
source = "file"
file = "dl/REVCON"
[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 1.0
n = 12
cutoff = 1.5
[integrator]
style = "nve"
dt = 0.002
[run]
steps = 0
[output.trajectory]
every = 1
file = "start.xyz"
TOML
if "$bin" run restart.toml --output-dir restart -q > restart.log 2>&1; then
  "$py" - <<'PY' || fail=1
import numpy as np, ase.io
a = ase.io.read("xyz/frames.xyz", index=-1)
b = ase.io.read("restart/start.xyz")
oa, ob = np.argsort(a.arrays["id"]), np.argsort(b.arrays["id"])
La = a.cell.lengths()
# The same particles, species, velocities; positions equal up to the periodic shift by L/2.
assert np.array_equal(a.arrays["id"][oa], b.arrays["id"][ob])
assert list(a.arrays["species_name"][oa]) == list(b.arrays["species_name"][ob])
assert np.array_equal(a.arrays["velo"][oa], b.arrays["velo"][ob])
d = (b.positions[ob] + La / 2 - a.positions[oa]) / La
assert np.allclose(d - np.round(d), 0, atol=1e-12), abs(d - np.round(d)).max()
print("ok: mesopart starts from its REVCON: ids, species, velocities, positions")
PY
else
  echo "FAIL: mesopart could not start from its REVCON"; cat restart.log; fail=1
fi

# Resume: 4 steps, then resumed to 10, writes the HISTORY and REVCON of the uninterrupted run.
input $'[output.trajectory]\nformat = "dlpoly_history"\nlevcfg = 2\nevery = 2\n[output.dlpoly_config]\nevery = 3\n[output.checkpoint]\nevery = 4\nfile = "ck.bin"' > ck.toml
"$bin" run ck.toml --output-dir whole -q && "$bin" run ck.toml --output-dir part -q --steps 4 \
  && cp part/ck.bin part/ck4.bin && "$bin" run ck.toml --output-dir part -q --resume part/ck4.bin \
  || { echo "FAIL: the resume runs"; fail=1; }
for f in HISTORY REVCON; do
  if cmp -s "whole/$f" "part/$f"; then echo "ok: resumed $f equals the uninterrupted one"
  else echo "FAIL: resumed $f differs"; fail=1; fi
done

# Bad input: each refused naming its key.
expect_error() {  # NAME TABLES PATTERN
  input "$2" > bad.toml
  if "$bin" run bad.toml --output-dir bad -q > bad.log 2>&1; then
    echo "FAIL: $1 was accepted"; fail=1
  elif grep -q -- "$3" bad.log; then echo "ok: $1 refused: $(grep -m1 -- "$3" bad.log)"
  else echo "FAIL: $1: the error does not name '$3'"; cat bad.log; fail=1; fi
}
expect_error "levcfg = 3" $'[output.dlpoly_config]\nlevcfg = 3' "levcfg"
expect_error "a 9-character atom name" $'[output.dlpoly_config]\nnames = "species"' "names"
expect_error "levcfg on an extxyz trajectory" $'[output.trajectory]\nlevcfg = 1' "levcfg"
expect_error "an unknown key" $'[output.dlpoly_config]\nfiles = "X"' "files"
exit $fail
