#!/usr/bin/env bash
# `mesopart analyze rdf|msd` on a saved trajectory gives the same numbers as the on-the-fly
# analyses of the run that wrote it (same frames, same bins): one code path, two uses.
set -euo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
cat > in.toml <<'TOML'
[system]
seed = 3
[[species]]
name = "A"
[[species]]
name = "B"
[particles]
source = "lattice"
lattice = "fcc"
count = 864
species = ["A", "B"]
composition = [0.5, 0.5]
packing_fraction = 0.3
temperature = 1.0
[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 1.0
n = 25
cutoff = 1.6
[integrator]
style = "nve"
dt = 0.002
[run]
steps = 200
[output.trajectory]
format = "extxyz"
file = "traj.xyz"
every = 20
[analysis.rdf]
every = 20
r_max = 3.0
bins = 60
file = "rdf.csv"
[analysis.msd]
every = 20
file = "msd.csv"
TOML
"$bin" run in.toml --output-dir out -q
"$bin" analyze rdf out/traj.xyz --r-max 3.0 --bins 60 --out rdf_offline.csv
"$bin" analyze msd out/traj.xyz --origins single --out msd_offline.csv
head -1 rdf_offline.csv | grep -q "g_A_B" || { echo "FAIL: no species-resolved column"; exit 1; }
cmp out/rdf.csv rdf_offline.csv || { echo "FAIL: offline RDF differs from on-the-fly"; diff out/rdf.csv rdf_offline.csv | head; exit 1; }
/usr/bin/python3 - <<'PY'
import numpy as np
a = np.genfromtxt("out/msd.csv", delimiter=",", names=True)
b = np.genfromtxt("msd_offline.csv", delimiter=",", names=True)
assert len(a) == len(b) == 11, (len(a), len(b))
assert np.allclose(a["msd"], b["msd"], rtol=1e-9, atol=1e-12), (a["msd"], b["msd"])
assert b["msd"][-1] > 0.01
print("offline analyses match the on-the-fly ones")
PY
