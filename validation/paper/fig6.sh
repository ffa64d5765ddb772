#!/usr/bin/env bash
# The seed paper's Fig. 6: the centre-of-mass radial distribution function of hard polyhedral
# cubes (event-driven, exact) against cubes of N = 3 x 3 x 3 fused soft spheres (r^-25,
# Berendsen kT = 1, tau = 5, dt = 0.001), r in cube edges, at packing fraction 0.30 (the
# paper gives no state point; validation/compare_shapes uses 0.30), plus the hard cubes with
# the N = 3 cube's second virial coefficient (edge 1.052) at the same number density. Runs
# validation/compare_shapes/make_inputs.py's hard, soft_n3 and hard_b2_n3 for several seeds;
# fig6.py averages g(r) over the seeds (band: +- one standard error over the seeds) and writes
# OUT/fig6.png and OUT/fig6.csv (+ OUT/fig6_peaks.csv: first-peak height and position, the
# r where g(r) first reaches 1, per system with errors).
#
# Usage: validation/paper/fig6.sh --quick|--full OUT
#   environment: MESOPART (build/bin/mesopart), WORK (out/paper/fig6), THREADS (1); COUNT,
#   SEEDS, EQUILIBRATE, TIME to run another size; RUNS=no analyses the finished runs only.
#   The full mode's runs are fig7.sh --full's (same inputs, trajectory included): give both
#   the same WORK and they are run once.
# Cost (user CPU seconds on one core of the 2-core build machine, under the load of others):
#   --quick: 64 cubes, 2 seeds, t = 1 + 4: ~15 s of runs and ~2 s of analysis; a toy.
#   --full:  512 cubes (the paper's), 4 seeds of t = 10 + 100: ~1.2 core-hours on its own
#            (hard 0.07 h, N = 3 0.13 h, B2 hard cubes 0.08 h per seed), nothing more after
#            fig7.sh --full in the same WORK.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/cubes_lib.sh"
cubes_args fig6 "$@"
if [[ "$mode" == quick ]]; then
  : "${COUNT:=64}" "${SEEDS:=1,2}" "${EQUILIBRATE:=1}" "${TIME:=4}" "${TRAJECTORY:=0.5}"
  : "${B2_SAMPLES:=50000}"
else
  : "${COUNT:=512}" "${SEEDS:=1,2,3,4}" "${EQUILIBRATE:=10}" "${TIME:=100}" "${TRAJECTORY:=1}"
  : "${B2_SAMPLES:=400000}"
fi
# NS only picks the B2 edge written (N = 3); inputs are the same as fig7.sh's for N = 3.
if [[ "${RUNS:-yes}" != no ]]; then
  cubes_run "$SEEDS" hard,soft_n3,hard_b2_n3 3 "$COUNT" "$EQUILIBRATE" "$TIME" "$TRAJECTORY" \
    "$B2_SAMPLES"
fi
/usr/bin/python3 "$repo/validation/paper/fig6.py" "$work" "$out" --mode "$mode" --seeds "$SEEDS"
