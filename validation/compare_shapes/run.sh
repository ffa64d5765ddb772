#!/usr/bin/env bash
# The soft-vs-hard comparison of the seed paper's Figs. 6 and 7: 216 hard polyhedral cubes
# (event-driven, exact) and 216 cubes of N^3 fused soft spheres (N = 2..5, r^-25 repulsion,
# Berendsen kT = 1, tau = 5, dt = 0.001) at the same packing fraction and temperature, from the
# same aligned lattice start, and hard cubes with the soft cubes' second virial coefficients at
# the same number density; analyse.py writes results.csv, rdf.png (centre-of-mass g(r) against
# r/a) and mobility.png (D(N) / D(hard cubes) against N, at equal edge and at equal B2).
# Usage: validation/compare_shapes/run.sh   (MESOPART, WORK, PHI, TIME, EQUILIBRATE to change;
#   defaults build/bin/mesopart, out/compare_shapes, 0.30, 40, 10: ~6 min on one core, two runs
#   at a time)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/compare_shapes}"
if [[ ! -x "$mesopart" ]]; then
  echo "run.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
# make_inputs.py asks `mesopart shape cube --n N --second-virial` for the hard-cube edge with
# each soft cube's second virial coefficient (the soft pair: sigma = 2 r_c, cut-off 1.5 sigma).
/usr/bin/python3 "$here/make_inputs.py" "$work/inputs" --phi "${PHI:-0.30}" \
  --time "${TIME:-40}" --equilibrate "${EQUILIBRATE:-10}" --b2-from "$mesopart"
run() { "$mesopart" run "$work/inputs/$1.toml" --threads 1 --output-dir "$work/$1" --quiet; }
run soft_n5 & run hard & wait
run soft_n4 & run soft_n3 & wait
run soft_n2 & run hard_extent_n3 & wait
run hard_b2_n2 & run hard_b2_n3 & wait
run hard_b2_n4 & run hard_b2_n5 & wait
/usr/bin/python3 "$here/analyse.py" "$work" "$here"
