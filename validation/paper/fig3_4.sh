#!/usr/bin/env bash
# The paper's Figs. 3 and 4 (section 3.1): 1000 monodisperse spheres (r = 50 um, 1500 kg/m^3,
# nu = 0.3, e = 0.5) settling from phi ~ 0.03 onto a frozen hexagonal sheet of touching
# spheres, with friction (mu_s = mu_k = 0.5) and without: packing fraction phi(t) (fig3.png)
# and <Z>(t) (fig4.png) in the slab z = 0.2-0.45 mm, each at two materials:
#   3 GPa  (the paper's kind: glass-like grains), dt = 2e-8 s = 0.103 of the Rayleigh time;
#   30 MPa (examples/pour*.toml, validation/dem_pour), dt = 2e-7 s = the same 0.103.
# Four runs, all generated from examples/pour.toml and examples/pour_frictionless.toml by
# toml_override.py (E of the grains and of the lid wall, dt, steps, sample intervals; --quick
# also the bed's size): the examples stay the one source of truth. fig3_4.py measures them
# with validation/dem_pour/analyse.py's read()/settled()/plot_run() and writes fig3.png,
# fig4.png, fig3.csv, fig4.csv (the curves) and fig3_4_settled.csv (the end of each run).
#
# Usage: validation/paper/fig3_4.sh --quick|--full OUT
#   MESOPART (default build/bin/mesopart), WORK (default out/paper/fig3_4), THREADS (default 1).
#   STIFF_STEPS=n (--full only): stop the 3 GPa pours at step n (default: all 12.5 million,
#   t = 0.25 s); they write a checkpoint every 500,000 steps, and a later call resumes each
#   unfinished run from its checkpoint (same input), so the full figure can be made in pieces.
#   SOFT_STEPS=n the same for the 30 MPa pours (default all 1.25 million, t = 0.25 s).
#   A run whose input matches a finished one in WORK (to STIFF_STEPS or beyond) is reused,
#   not re-run. RUNS="stiff_frictional ..." runs only those of the four (no figures).
#   The runs go to WORK/<run> (--full) and WORK/quick_<run> (--quick).
# Cost (one core of the 2-core build machine, mesopart Release):
#   --quick: 50 grains in a 0.6 x 0.6 mm column, 6 ms of fall: 28 s wall, 21 s CPU
#            (measured at load 2.5-4).
#   --full:  30 MPa pours 1.25 M steps each, 4-12 min each; 3 GPa pours 12.5 M steps each
#            (10x the steps: dt ~ E^-1/2 at the same physical time), 5100 steps/s on a free
#            core (41 min each) to 2160 steps/s at load 7 (1.6 h each): 1.5-3.5 h for the
#            four, one after the other. docs/paper/fig3_4.md: what was run.
set -euo pipefail

usage() { echo "usage: $0 --quick|--full OUT" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
case "$1" in --quick) mode=quick ;; --full) mode=full ;; *) usage ;; esac
out="$2"

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/paper/fig3_4}"
threads="${THREADS:-1}"
py=/usr/bin/python3
if [[ ! -x "$mesopart" ]]; then
  echo "fig3_4.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$out" "$work"

# The size of the bed: --full is the examples' (1000 grains, 1.2 x 1.2 mm, filled to 12.4 mm:
# phi = 0.03); --quick a toy (50 grains, 0.6 x 0.6 mm, centres at z = 0.105-0.27 mm: phi = 0.28,
# a bed of ~1.2 layers once all land, after ~6 ms), slab z = 0.05-0.2 mm, 6 ms.
if [[ $mode == quick ]]; then
  size=(box.hi='[6.0e-4, 6.0e-4, 1.25e-2]' particles.count=50
        particles.region_lo='[0.0, 0.0, 5.5e-5]' particles.region_hi='[6.0e-4, 6.0e-4, 3.2e-4]'
        analysis.granular.region_lo='[0.0, 0.0, 5.0e-5]'
        analysis.granular.region_hi='[6.0e-4, 6.0e-4, 2.0e-4]')
  soft_steps=30000; soft_every=1000; soft_stop=$soft_steps
  stiff_steps=300000; stiff_every=10000; stiff_stop=$stiff_steps
else
  size=()
  soft_steps=1250000; soft_every=5000; soft_stop="${SOFT_STEPS:-$soft_steps}"
  stiff_steps=12500000; stiff_every=50000; stiff_stop="${STIFF_STEPS:-$stiff_steps}"
fi
if [[ ! $stiff_stop =~ ^[1-9][0-9]*$ || ! $soft_stop =~ ^[1-9][0-9]*$ ]]; then
  echo "fig3_4.sh: STIFF_STEPS and SOFT_STEPS are numbers of steps" >&2; exit 2
fi
# The toy runs live beside the full ones (WORK/quick_<run>), never in their place.
prefix=""
[[ $mode == quick ]] && prefix=quick_

# pour NAME EXAMPLE YOUNG DT STEPS EVERY STOP: generate WORK/NAME/input.toml, run it to STOP.
pour() {
  local name=$1 example=$2 young=$3 dt=$4 steps=$5 every=$6 stop=$7
  local dir="$work/$prefix$name"
  mkdir -p "$dir"
  "$py" "$here/toml_override.py" "$repo/examples/$example" "$dir/input.new" \
    "granular.material[0].young=$young" "wall[0].young=$young" "integrator.dt=$dt" \
    "run.steps=$steps" "output.thermo.every=$every" "analysis.granular.every=$every" \
    "output.trajectory.every=$((steps / 10))" "${size[@]}" \
    --append $'[output.checkpoint]\nevery = '"$((steps / 25))"$'\nfile = "checkpoint.bin"'
  local resume=()
  if [[ -f "$dir/input.toml" ]] && cmp -s "$dir/input.new" "$dir/input.toml"; then
    if [[ -f "$dir/done" ]] && (( $(cat "$dir/done") >= stop )); then
      echo "fig3_4.sh: $name: reusing the finished run in $dir (step $(cat "$dir/done"))"
      rm "$dir/input.new"; return
    fi
    [[ -f "$dir/checkpoint.bin" ]] && resume=(--resume "$dir/checkpoint.bin")
  else
    rm -f "$dir/checkpoint.bin" "$dir/done"
  fi
  mv "$dir/input.new" "$dir/input.toml"
  echo "fig3_4.sh: $name: E = $young Pa, dt = $dt s, to step $stop ${resume[*]:+(resumed)}"
  "$mesopart" run "$dir/input.toml" --threads "$threads" --output-dir "$dir" --quiet \
    --steps "$stop" "${resume[@]}" > "$dir/log.txt" 2>&1 \
    || { cat "$dir/log.txt" >&2; echo "fig3_4.sh: $name failed" >&2; exit 1; }
  echo "$stop" > "$dir/done"
}

runs="${RUNS:-stiff_frictional stiff_frictionless soft_frictional soft_frictionless}"
for run in $runs; do
  case $run in
    stiff_frictional) pour "$run" pour.toml 3.0e9 2.0e-8 $stiff_steps $stiff_every "$stiff_stop" ;;
    stiff_frictionless)
      pour "$run" pour_frictionless.toml 3.0e9 2.0e-8 $stiff_steps $stiff_every "$stiff_stop" ;;
    soft_frictional) pour "$run" pour.toml 3.0e7 2.0e-7 $soft_steps $soft_every "$soft_stop" ;;
    soft_frictionless)
      pour "$run" pour_frictionless.toml 3.0e7 2.0e-7 $soft_steps $soft_every "$soft_stop" ;;
    *) echo "fig3_4.sh: RUNS: no run '$run'" >&2; exit 2 ;;
  esac
done
if [[ -n "${RUNS:-}" ]]; then
  echo "fig3_4.sh: RUNS given: ran $runs only; call again without RUNS for the figures"
  exit 0
fi
"$py" "$here/fig3_4.py" "$work" "$out" "$mode" "$prefix"
