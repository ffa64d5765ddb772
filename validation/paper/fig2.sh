#!/usr/bin/env bash
# The paper's Fig. 2: one cuboid approximated by N^3 fused spheres, N = 2 (8 spheres) to N = 5
# (125), side by side. For each N, `mesopart shape cube --n N` builds the body (edge 1, the
# paper's excluded-volume rule, eqs. 1-3) and writes its spheres; scripts/render.py draws each
# (no box: a shape has none), picture_row.py puts them in a row. Writes OUT/fig2.png and
# OUT/fig2.csv: N, spheres, the sphere radius r_c over the edge, A_c of eq. 2, and r_c over
# the radius of the equal-volume sphere (the paper's eq. 3: 0.483 at N = 2), as mesopart shape
# prints them.
#
# Usage: validation/paper/fig2.sh --quick|--full OUT
#   MESOPART (default build/bin/mesopart), WORK (default out/paper/fig2), THREADS (unused:
#   nothing is run), BACKEND (render.py --backend: auto (default), povray, matplotlib).
# Cost (CPU time, one core): --quick 240x240 per cube, ~9 s; --full 500x500 per cube (povray), ~12 s.
# Both modes draw the same bodies: only the pictures' size differs.
set -euo pipefail

usage() { echo "usage: $0 --quick|--full OUT" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
case "$1" in --quick) size=240x240 ;; --full) size=500x500 ;; *) usage ;; esac
out="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/paper/fig2}"
py=/usr/bin/python3
if [[ ! -x "$mesopart" ]]; then
  echo "fig2.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$out" "$work"

echo "N,spheres,r_c_over_edge,A_c,r_c_over_equal_volume_sphere" > "$out/fig2.csv"
row=()
for n in 2 3 4 5; do
  "$mesopart" shape cube --n "$n" --out "$work/cube_n$n.xyz" > "$work/cube_n$n.log"
  # "shape cube_n2: 8 spheres of radius 0.299236 (rule excluded_volume); A_c = 37.3215,
  #  r_c / r_equal-volume-sphere = 0.48237"
  sed -nE 's/^shape cube_n[0-9]+: ([0-9]+) spheres of radius ([0-9.eE+-]+) .*A_c = ([0-9.eE+-]+), r_c \/ r_equal-volume-sphere = ([0-9.eE+-]+)$/\1,\2,\3,\4/p' \
    "$work/cube_n$n.log" | sed "s/^/$n,/" >> "$out/fig2.csv"
  "$py" "$repo/scripts/render.py" "$work/cube_n$n.xyz" -o "$work/cube_n$n.png" --size "$size" \
    --view 35,25 --no-legend --backend "${BACKEND:-auto}"
  row+=("$work/cube_n$n.png" "N = $n ($((n * n * n)) spheres)")
done
[[ $(wc -l < "$out/fig2.csv") -eq 5 ]] || { echo "fig2.sh: could not read mesopart shape's output" >&2; exit 1; }
"$py" "$here/picture_row.py" "$out/fig2.png" "${row[@]}"
cat "$out/fig2.csv"
