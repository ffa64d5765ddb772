#!/usr/bin/env bash
# The seed paper's Fig. 7: relative mobility D(N) / D(hard cubes) of cubes of N^3 fused soft
# spheres (N = 2..5; r^-25 repulsion, Berendsen kT = 1, tau = 5, dt = 0.001) against hard
# polyhedral cubes (event-driven, exact), at packing fraction 0.30, for two sizes of the hard
# cubes: the nominal edge a = 1 (the paper's comparison) and the edge with each N's second
# virial coefficient, at the same number density (validation/compare_shapes/README.md).
# Runs validation/compare_shapes/make_inputs.py's systems (hard, hard_b2_nN, soft_nN) for
# several seeds with a saved trajectory; fig7.py takes the centre-of-mass MSD over every time
# origin (cubes_msd.py), D from its slope over a fixed lag window, the error from the scatter
# over seeds checked against blocks within the runs, and writes OUT/fig7.png and OUT/fig7.csv.
#
# Usage: validation/paper/fig7.sh --quick|--full OUT
#   environment: MESOPART (build/bin/mesopart), WORK (out/paper/fig7), THREADS (1); and, to
#   run another size than the mode's, COUNT, SEEDS (comma list), NS, EQUILIBRATE, TIME,
#   TRAJECTORY (time between frames), FIT_START, FIT_END, BLOCKS, B2_SAMPLES, TARGET (the
#   relative error of each ratio that --full requires; the analysis exits 1 above it),
#   CHECK_WINDOW (LO,HI: the ratios also from this lag window, a check of the fit window).
#   Runs already finished in WORK with the same input are reused (fig6.sh shares them);
#   RUNS=no runs nothing and analyses the runs that finished (a full mode cut short).
# Cost (user CPU seconds on one core of the 2-core build machine, under the load of others):
#   --quick: 64 cubes, N = 2 and 3 only, 2 seeds, t = 1 + 4: ~20 s of runs (10 of them) and
#            ~3 s of analysis; ~9 s when fig6.sh --quick ran first in the same WORK. A toy:
#            its error bars are 6-20% and its ratios say nothing about the paper.
#   --full:  512 cubes (the paper's), N = 2..5, 4 seeds of t = 10 + 100, frames every 1;
#            per seed (measured at 216 cubes, t = 50, scaled by cubes x time): 0.77 h for
#            N = 5, 0.34 h N = 4, 0.13 h N = 3, 0.05 h N = 2, 0.07-0.08 h for each of the
#            five hard-cube systems: ~6.8 core-hours in all, sized for 3% on each ratio
#            (docs/paper/fig7.md: how, and what an intermediate size reached).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cubes_lib.sh"
cubes_args fig7 "$@"
if [[ "$mode" == quick ]]; then
  : "${COUNT:=64}" "${SEEDS:=1,2}" "${NS:=2,3}" "${EQUILIBRATE:=1}" "${TIME:=4}"
  : "${TRAJECTORY:=0.5}" "${FIT_START:=0.5}" "${FIT_END:=1.5}" "${BLOCKS:=2}" "${B2_SAMPLES:=50000}"
  : "${TARGET:=1}" "${CHECK_WINDOW:=1,3}"
else
  : "${COUNT:=512}" "${SEEDS:=1,2,3,4}" "${NS:=2,3,4,5}" "${EQUILIBRATE:=10}" "${TIME:=100}"
  : "${TRAJECTORY:=1}" "${FIT_START:=3}" "${FIT_END:=12}" "${BLOCKS:=4}" "${B2_SAMPLES:=400000}"
  : "${TARGET:=0.03}" "${CHECK_WINDOW:=6,24}"
fi
names="hard"
for n in ${NS//,/ }; do names="$names,hard_b2_n$n"; done
for n in ${NS//,/ }; do names="$names,soft_n$n"; done
if [[ "${RUNS:-yes}" != no ]]; then
  cubes_run "$SEEDS" "$names" "$NS" "$COUNT" "$EQUILIBRATE" "$TIME" "$TRAJECTORY" "$B2_SAMPLES"
fi
/usr/bin/python3 "$repo/validation/paper/fig7.py" "$work" "$out" --mode "$mode" \
  --seeds "$SEEDS" --ns "$NS" --t-start "$EQUILIBRATE" --fit-start "$FIT_START" \
  --fit-end "$FIT_END" --blocks "$BLOCKS" --target "$TARGET" --mesopart "$mesopart" \
  --check-window "$CHECK_WINDOW"
