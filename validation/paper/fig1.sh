#!/usr/bin/env bash
# The paper's Fig. 1: the simulation cell with the periodic lattice of 512 cuboids, each a
# rigid body of N^3 = 27 fused spheres (N = 3). Runs examples/cubes_n3.toml for 0 steps (its
# starting configuration: aligned cubes on a simple-cubic lattice at packing fraction 0.40, the
# trajectory's frame 0) and draws it with scripts/render.py, one colour per cube, box outline.
# Writes OUT/fig1.png and OUT/fig1.csv (validation/paper/frame_summary.py: bodies, spheres per
# body, sphere radius, box, the spheres' volume fraction).
#
# Usage: validation/paper/fig1.sh --quick|--full OUT
#   MESOPART (default build/bin/mesopart), WORK (default out/paper/fig1), THREADS (default 1),
#   BACKEND (render.py --backend: auto (default), povray, matplotlib).
# Cost (CPU time, one core): --quick a 360x360 picture, ~8 s; --full 1000x1000 (povray), ~15 s.
# Both modes draw the same frame (a 0-step run): only the picture's size differs.
set -euo pipefail

usage() { echo "usage: $0 --quick|--full OUT" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
case "$1" in --quick) size=360x360 ;; --full) size=1000x1000 ;; *) usage ;; esac
out="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/paper/fig1}"
threads="${THREADS:-1}"
py=/usr/bin/python3
if [[ ! -x "$mesopart" ]]; then
  echo "fig1.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$out" "$work"

"$mesopart" run "$repo/examples/cubes_n3.toml" --steps 0 --threads "$threads" \
  --output-dir "$work/run" --quiet 2> "$work/run.log"
rm -f "$out/fig1.csv"
"$py" "$here/frame_summary.py" "$out/fig1.csv" "cubes_n3 start" "$work/run/trajectory.xyz" \
  --frame 0 --note "examples/cubes_n3.toml --steps 0"
"$py" "$repo/scripts/render.py" "$work/run/trajectory.xyz" -o "$out/fig1.png" --frame 0 \
  --color body --size "$size" --backend "${BACKEND:-auto}"
