#!/usr/bin/env bash
# The paper's Fig. 8: particles suspended in a DPD solvent, from left to right a binary sphere
# mixture, fibres, and cuboids. Runs three examples --- binary_spheres_dpd.toml (8 spheres of
# radius 1 and 64 of radius 0.5), rods_dpd.toml (64 rods of 8 fused beads, nematic start) and
# cube_sphere_mixture_dpd.toml (32 cubes of 27 fused beads with 32 spheres; the repository has
# no suspension of cubes alone) --- each in ~5000 solvent beads, and draws the last trajectory
# frame of each with scripts/render.py (the solvent hidden, colours by species), side by side.
# Writes OUT/fig8.png (the three pictures, each also WORK/fig8a.png, fig8b.png, fig8c.png), OUT/fig8.csv
# (validation/paper/frame_summary.py per panel: step, bodies, species, box, the colloids'
# volume fraction, S2 of the rods).
#
# Usage: validation/paper/fig8.sh --quick|--full OUT
#   MESOPART (default build/bin/mesopart), WORK (default out/paper/fig8), THREADS (default 1),
#   BACKEND (render.py --backend: auto (default), povray, matplotlib), REUSE=1 (draw again
#   from the runs already in WORK, made by this mode, instead of running them again).
# Cost (CPU time, one core): --quick 20 steps of each run and 300x300 pictures: ~12 s. --full the
#   examples' 3000 steps each (the last frame, step 3000, is drawn) and 700x700 pictures:
#   measured 385 + 161 + 330 s wall with THREADS=2 on the shared 2-core machine (load ~7),
#   ~16 s of CPU for the pictures.
set -euo pipefail

usage() { echo "usage: $0 --quick|--full OUT" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
case "$1" in
  --quick) steps=(--steps 20); size=300x300 ;;
  --full) steps=(); size=700x700 ;;
  *) usage ;;
esac
out="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/paper/fig8}"
threads="${THREADS:-1}"
py=/usr/bin/python3
if [[ ! -x "$mesopart" ]]; then
  echo "fig8.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$out" "$work"

rm -f "$out/fig8.csv"
row=()
for panel in a:binary_spheres_dpd:"binary sphere mixture" b:rods_dpd:fibres \
             c:cube_sphere_mixture_dpd:"cuboids (with spheres)"; do
  IFS=: read -r letter example caption <<< "$panel"
  if [[ "${REUSE:-}" == 1 && -s "$work/$example/trajectory.xyz" &&
        "$(cat "$work/$example.mode" 2> /dev/null)" == "$1" ]]; then
    echo "fig8.sh: REUSE=1: drawing the run already in $work/$example"
  else
    rm -rf "$work/$example" "$work/$example.mode"
    "$mesopart" run "$repo/examples/$example.toml" "${steps[@]}" --threads "$threads" \
      --output-dir "$work/$example" --quiet 2> "$work/$example.log"
    echo "$1" > "$work/$example.mode"
  fi
  "$py" "$here/frame_summary.py" "$out/fig8.csv" "$caption" "$work/$example/trajectory.xyz" \
    --note "examples/$example.toml ${steps[*]}"
  "$py" "$repo/scripts/render.py" "$work/$example/trajectory.xyz" -o "$work/fig8$letter.png" \
    --size "$size" --backend "${BACKEND:-auto}"
  step="$(sed -n 's/^[^,]*,[^,]*,\([0-9]*\),.*/\1/p' "$out/fig8.csv" | tail -1)"
  row+=("$work/fig8$letter.png" "($letter) $caption, step $step")
done
"$py" "$here/picture_row.py" "$out/fig8.png" "${row[@]}"
