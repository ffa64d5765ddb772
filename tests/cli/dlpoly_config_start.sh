#!/usr/bin/env bash
# [particles] source = "file" from DL_POLY CONFIG files: one written by ASE's dlp4 writer
# (Debian's python3-ase; levcfg 1, positions in 0..L, two atom names) and one in DL_POLY 4's own
# layout (centred cell, imcon 2, levcfg 2 with forces, the atom count on the header line).
# Positions (unwrapped: the image counters carry what the wrap into DL_POLY's centred cell
# moved), names -> species, indices -> tags and velocities are checked against the files as
# Python reads them; bad files get an error naming file:line.
set -uo pipefail
bin="$1"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
py=/usr/bin/python3
fail=0
"$py" - <<'PY' || { echo "FAIL: ASE could not write the CONFIG"; exit 1; }
import numpy as np
from ase.build import bulk
from ase.io import write
a = bulk("Cu", "fcc", a=1.6, cubic=True) * (3, 3, 3)
a.symbols[::4] = "Ag"
rng = np.random.default_rng(5)
a.positions += rng.normal(0, 0.01, a.positions.shape)
a.wrap()
a.set_velocities(rng.normal(0, 1, a.positions.shape))
write("CONFIG", a, format="dlp4", levcfg=1)
PY
cat > ase.toml <<'TOML'
[[species]]
name = "Cu"
[[species]]
name = "Ag"
[particles]
source = "file"
file = "CONFIG"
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
# check FILE TRAJ: every record of the CONFIG against the frame mesopart wrote at step 0.
check() {
  "$py" - "$1" "$2" <<'PY'
import sys
import numpy as np, ase.io
lines = open(sys.argv[1]).read().splitlines()
levcfg, imcon = int(lines[1].split()[0]), int(lines[1].split()[1])
cell = np.array([[float(x) for x in lines[2 + k].split()] for k in range(3)])
L = np.diag(cell)
rec = 1 + levcfg + 1
body = [l for l in lines[5:] if l.strip()]
n = len(body) // rec
names, index, x, v = [], [], [], []
for k in range(n):
    r = body[rec * k: rec * (k + 1)]
    names.append(r[0].split()[0]); index.append(int(r[0].split()[1]))
    x.append([float(s) for s in r[1].split()])
    if levcfg >= 1: v.append([float(s) for s in r[2].split()])
f = ase.io.read(sys.argv[2])
assert len(f) == n, (len(f), n)
by_tag = {int(t): k for k, t in enumerate(f.arrays["id"])}
unwrapped = f.positions + f.arrays["image"] * L
for k in range(n):
    j = by_tag[index[k] - 1]
    assert f.arrays["species_name"][j] == names[k], (names[k], f.arrays["species_name"][j])
    assert np.allclose(unwrapped[j], x[k], rtol=0, atol=1e-9), (unwrapped[j], x[k])
    if v: assert np.allclose(f.arrays["velo"][j], v[k], rtol=1e-12, atol=0)
assert np.allclose(f.cell.lengths(), L)
print(f"ok: {sys.argv[1]}: {n} records (levcfg {levcfg}, imcon {imcon}): names, indices, positions, velocities")
PY
}
if "$bin" run ase.toml --output-dir ase_out -q > ase.log 2>&1; then
  check CONFIG ase_out/start.xyz || fail=1
else
  echo "FAIL: mesopart could not start from ASE's CONFIG"; cat ase.log; fail=1
fi

# DL_POLY 4's layout: centred coordinates, levcfg 2 (forces are read past), count on line 2.
cat > CONFIG.dlp4 <<'CFG'
two spheres and a third, written as DL_POLY 4 writes REVCON
         2         2         3
       10.0000000000        0.0000000000        0.0000000000
        0.0000000000        8.0000000000        0.0000000000
        0.0000000000        0.0000000000       12.0000000000
Cu               3
       -4.5000000000        3.9000000000        0.0000000000
        0.1000000000       -0.2000000000        0.3000000000
        1.0000000000        2.0000000000        3.0000000000
Ag               1
        0.0000000000        0.0000000000        5.9000000000
       -1.5000000000        0.0000000000        2.0000000000
        0.0000000000        0.0000000000        0.0000000000
Cu               2
        2.0000000000       -2.0000000000       -5.0000000000
        0.0000000000        0.0000000000        0.0000000000
        9.0000000000        9.0000000000        9.0000000000
CFG
sed 's/file = "CONFIG"/file = "CONFIG.dlp4"/' ase.toml > dlp4.toml
if "$bin" run dlp4.toml --output-dir dlp4_out -q > dlp4.log 2>&1; then
  check CONFIG.dlp4 dlp4_out/start.xyz || fail=1
else
  echo "FAIL: mesopart could not start from the DL_POLY 4 CONFIG"; cat dlp4.log; fail=1
fi

bad() {  # bad NAME PATTERN < CONFIG content (not through a pipe: fail must stay set)
  cat > "CONFIG.$1"
  sed "s/file = \"CONFIG\"/file = \"CONFIG.$1\"/" ase.toml > "bad_$1.toml"
  local out rc
  out="$("$bin" run "bad_$1.toml" --output-dir "bad_$1" -q 2>&1)"; rc=$?
  if [ $rc -ne 1 ] || ! grep -qE -- "$2" <<<"$out"; then
    echo "FAIL: $1 (rc=$rc): wanted /$2/ in:"; echo "$out" | head -5; fail=1
  else
    echo "ok: $1"
  fi
}
bad levcfg "CONFIG.levcfg:2: levcfg = 3" < <(sed '2s/.*/ 3 2 3/' CONFIG.dlp4)
bad imcon "CONFIG.imcon:2: imcon = 4" < <(sed '2s/.*/ 2 4 3/' CONFIG.dlp4)
bad truncated "CONFIG.truncated:15: the file ends where a velocity" < <(head -15 CONFIG.dlp4)
bad count "the header says 3 atoms, the file holds 2" < <(head -13 CONFIG.dlp4)
bad tilted "CONFIG.tilted:4: the cell is not orthorhombic" < <(sed '4s/.*/ 0.5 8.0 0.0/' CONFIG.dlp4)
bad nocell "imcon = 0 .*no periodic cell.*" < <(printf 'x\n0 0\nCu 1\n0 0 0\n')
bad number "CONFIG.number:7: 'abc' is not a number" < <(sed '7s/.*/ abc 3.9 0.0/' CONFIG.dlp4)
[ $fail -eq 0 ] && echo "DL_POLY CONFIG files start runs: ASE's and DL_POLY 4's layout"
exit $fail
