#!/usr/bin/env bash
# DPD water (Groot-Warren: rho = 3, a = 25, gamma = 4.5, kT = 1, r_c = 1, dt = 0.04), through the
# mesopart CLI: (1) examples/dpd_water.toml as it is (lambda = 0.65, N = 4000, t = 200) with its
# on-the-fly MSD, for the self-diffusion coefficient; (2) the same with lambda = 0.5 (plain
# velocity Verlet), the LAMMPS cross-check (pair dpd + fix nve: T = 1.028, p = 23.85 at
# dt = 0.04). Then analyse.py writes results.csv and msd.png.
# Usage: validation/dpd_water/run.sh   (MESOPART=path/to/mesopart WORK=dir THREADS=n to change;
#   defaults build/bin/mesopart, out/dpd_water, 1 thread; ~2 x 40 s on one free core)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/dpd_water}"
threads="${THREADS:-1}"
if [[ ! -x "$mesopart" ]]; then
  echo "run.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$work/lambda065" "$work/lambda05"
example="$repo/examples/dpd_water.toml"
grep -q '^lambda = 0.65' "$example" || { echo "run.sh: $example lacks 'lambda = 0.65'" >&2; exit 2; }
sed 's/^lambda = 0.65/lambda = 0.5/' "$example" > "$work/dpd_water_lambda05.toml"

"$mesopart" run "$example" --threads "$threads" --output-dir "$work/lambda065" --quiet
"$mesopart" run "$work/dpd_water_lambda05.toml" --threads "$threads" --output-dir "$work/lambda05" \
  --quiet
/usr/bin/python3 "$here/analyse.py" "$work" "$here"
