#!/usr/bin/env bash
# The seed paper's Fig. 9 end to end: examples/fibres_dpd.toml (1125 rods of L/D = 10 at volume
# fraction 0.05 in a DPD solvent, nematic start) through the mesopart CLI, then
#   - `mesopart analyze fibres` on the saved trajectory (the network frame by frame, checked
#     against the run's own [analysis.fibre_network] rows at the same steps),
#   - plot.py: fig9a.png and fig9b.png (the fibres as cylinders at the first and last frame) and
#     relaxation.png (S2, contacts per fibre, largest cluster, wrapping and conductance against
#     time).
# Usage: validation/fibre_network/run.sh   (MESOPART=path/to/mesopart WORK=dir THREADS=n STEPS=n
#   INPUT=file.toml PLOTS=dir; defaults build/bin/mesopart, out/fibre_network, 2 threads, the
#   example's 6000 steps: ~15 min on 2 cores, examples/fibres_dpd.toml, the figures into this
#   folder; validation/paper/fig9.sh gives a smaller INPUT for its quick mode and its own PLOTS)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/fibre_network}"
threads="${THREADS:-2}"
input="${INPUT:-$repo/examples/fibres_dpd.toml}"
plots="${PLOTS:-$here}"
if [[ ! -x "$mesopart" ]]; then
  echo "run.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$work"
steps=()
[[ -n "${STEPS:-}" ]] && steps=(--steps "$STEPS")
"$mesopart" run "$input" --threads "$threads" --output-dir "$work" \
  --quiet "${steps[@]}"
"$mesopart" analyze fibres "$work/trajectory.xyz" --delta 0.5 --axis x \
  --out "$work/fibre_network_offline.csv" --per-fibre "$work/fibres.csv"
mkdir -p "$plots"
/usr/bin/python3 "$here/plot.py" "$work" "$plots"
