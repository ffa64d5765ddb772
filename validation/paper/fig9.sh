#!/usr/bin/env bash
# The paper's Fig. 9: a network of 1125 fibres (L/D = 10, volume fraction 0.05, each a rigid rod
# of 10 fused spheres), (a) the initial nematic array and (b) the isotropic array after
# relaxation in a DPD solvent. validation/fibre_network/run.sh does the run
# (examples/fibres_dpd.toml) and the network analysis (`mesopart analyze fibres`, plot.py);
# this script draws its first and last trajectory frames with scripts/render.py, the fibres as
# spherocylinders, coloured by the tilt of each fibre from the nematic director (z), and again
# coloured by the size of the fibre's cluster (contacts within delta = 0.5, from
# `analyze fibres --per-fibre`). Writes OUT/fig9.png ((a) and (b) by tilt), OUT/fig9_clusters.png
# ((a) and (b) by cluster size), OUT/fig9_relaxation.png (plot.py: S2, contacts, percolation,
# conductance against time), OUT/fig9.csv (plot.py's results: S2 at the start and the end,
# contacts per fibre, largest cluster, conductance) and OUT/fig9_frames.csv (frame_summary.py of
# the two frames drawn). The paper's claim, "the equilibrated network has isotropic
# orientational order", is checked on fig9.csv: S2 >= 0.99 at the start and <= 0.15 at the end
# (1125 random axes give ~0.03); --full exits 1 when it fails, --quick only prints the verdict.
#
# Usage: validation/paper/fig9.sh --quick|--full OUT
#   MESOPART (default build/bin/mesopart), WORK (default out/paper/fig9), THREADS (default 1),
#   BACKEND (render.py --backend: auto (default), povray, matplotlib), REUSE=1 (draw again
#   from the run already in WORK, made by this mode, instead of running it again).
# Cost: --quick: 125 fibres in 4650 solvent beads (the example with count = 125 and the solvent
#   scaled to rho = 3; frames every 20 steps), 40 steps, 300x300 pictures: ~15 s on one core.
#   --full: the example as it is, 6000 steps (t = 120) of 53,250 beads: 559 s wall on 2 threads
#   at load 2-4 (docs/fibres.md), 2040 s (14.7 min of CPU) at load 7-8; 700x700 pictures,
#   ~1 min of CPU.
set -euo pipefail

usage() { echo "usage: $0 --quick|--full OUT" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
case "$1" in --quick) mode=quick; size=300x300 ;; --full) mode=full; size=700x700 ;; *) usage ;; esac
out="$2"
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/paper/fig9}"
threads="${THREADS:-1}"
py=/usr/bin/python3
if [[ ! -x "$mesopart" ]]; then
  echo "fig9.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$out" "$work"
example="$repo/examples/fibres_dpd.toml"

if [[ $mode == quick ]]; then
  # the example at a ninth of its fibres (same volume fraction: packing_fraction sets the box)
  # with the solvent at the same density, and every writer sampling often enough for 40 steps
  sed -E -e 's/^count = 1125( |$)/count = 125\1/' -e 's/^count = 42000( |$)/count = 4650\1/' \
      -e 's/^every = (2000|200|100)( |$)/every = 20\2/' "$example" > "$work/input.toml"
  grep -Eq '^count = 125( |$)' "$work/input.toml" && grep -Eq '^count = 4650( |$)' "$work/input.toml" ||
    { echo "fig9.sh: examples/fibres_dpd.toml no longer has the counts this script scales" >&2; exit 1; }
  input="$work/input.toml"; steps=40
else
  input="$example"; steps=""
fi
if [[ "${REUSE:-}" == 1 && -s "$work/plots/results.csv" && -s "$work/run/fibres.csv" &&
      "$(cat "$work/mode" 2> /dev/null)" == "$mode" ]]; then
  echo "fig9.sh: REUSE=1: drawing the $mode run already in $work/run"
else
  rm -rf "$work/run" "$work/plots" "$work/mode"
  INPUT="$input" STEPS="$steps" WORK="$work/run" PLOTS="$work/plots" THREADS="$threads" \
    MESOPART="$mesopart" "$repo/validation/fibre_network/run.sh"
  echo "$mode" > "$work/mode"
fi

traj="$work/run/trajectory.xyz"
cp "$work/plots/results.csv" "$out/fig9.csv"
cp "$work/plots/relaxation.png" "$out/fig9_relaxation.png"
rm -f "$out/fig9_frames.csv"
tilt=() clusters=()
for frame in 0 last; do
  letter=$([[ $frame == 0 ]] && echo a || echo b)
  "$py" "$here/frame_summary.py" "$out/fig9_frames.csv" "($letter)" "$traj" --frame "$frame" \
    --note "$([[ $mode == quick ]] && echo "quick: 125 fibres, $steps steps" || echo "examples/fibres_dpd.toml")"
  s2="$(tail -1 "$out/fig9_frames.csv" | "$py" -c 'import csv,sys; r=next(csv.reader(sys.stdin)); print(r[13])')"
  step="$(tail -1 "$out/fig9_frames.csv" | cut -d, -f3)"
  t="$(printf '%.3g' "$(tail -1 "$out/fig9_frames.csv" | cut -d, -f4)")"
  "$py" "$repo/scripts/render.py" "$traj" --frame "$frame" -o "$work/tilt_$letter.png" \
    --color tilt --size "$size" --backend "${BACKEND:-auto}"
  fibres="$(tail -1 "$out/fig9_frames.csv" | cut -d, -f6)"
  "$py" "$repo/scripts/render.py" "$traj" --frame "$frame" -o "$work/clusters_$letter.png" \
    --values "$work/run/fibres.csv:cluster_size" --log --range "1,$fibres" --cmap plasma \
    --size "$size" \
    --backend "${BACKEND:-auto}"
  what=$([[ $frame == 0 ]] && echo "initial nematic array" || echo "after DPD relaxation")
  tilt+=("$work/tilt_$letter.png" "($letter) $what: step $step (t = $t), S2 = $s2")
  clusters+=("$work/clusters_$letter.png" "($letter) step $step (t = $t): coloured by cluster size")
done
"$py" "$here/picture_row.py" "$out/fig9.png" "${tilt[@]}"
"$py" "$here/picture_row.py" "$out/fig9_clusters.png" "${clusters[@]}"

# The claim: nematic at the start, isotropic at the end.
"$py" - "$out/fig9.csv" "$mode" <<'PY'
import csv, sys
values = {r["quantity"]: r["value"] for r in csv.DictReader(open(sys.argv[1]))}
start, end = float(values["s2_start"]), float(values["s2_end"])
ok = start >= 0.99 and end <= 0.15
print(f"fig9: S2 {start:.3f} at the start, {end:.3f} at the end: "
      f"{'nematic -> isotropic, as the paper says' if ok else 'NOT nematic -> isotropic'}"
      f"{' (quick mode: toy run, not checked)' if sys.argv[2] == 'quick' else ''}")
sys.exit(0 if ok or sys.argv[2] == "quick" else 1)
PY
