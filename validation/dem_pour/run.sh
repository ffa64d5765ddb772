#!/usr/bin/env bash
# Pouring 1000 spheres onto a substrate, with friction (examples/pour.toml, mu = 0.5) and
# without (examples/pour_frictionless.toml), through the mesopart CLI; then analyse.py writes
# results.csv and pour.png (packing fraction and <Z> against time, both runs on one figure).
# Usage: validation/dem_pour/run.sh   (MESOPART=path/to/mesopart WORK=dir THREADS=n to change;
#   defaults build/bin/mesopart, out/dem_pour, 1 thread; the two runs go side by side, ~5 min
#   each on one core)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/dem_pour}"
threads="${THREADS:-1}"
if [[ ! -x "$mesopart" ]]; then
  echo "run.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$work/frictional" "$work/frictionless"
"$mesopart" run "$repo/examples/pour.toml" --threads "$threads" --output-dir "$work/frictional" \
  --quiet &
"$mesopart" run "$repo/examples/pour_frictionless.toml" --threads "$threads" \
  --output-dir "$work/frictionless" --quiet &
wait
/usr/bin/python3 "$here/analyse.py" "$work" "$here"
