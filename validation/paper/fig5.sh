#!/usr/bin/env bash
# The paper's Fig. 5 (section 3.1): the distribution of contacts per grain after settling
# under gravity (GC) and after uniaxial compaction by the upper substrate (UC), for sample S1
# (1800 grains, all E) and S2 (900 at E, 900 at 3 E), at two (mu_kinetic, mu_static) pairs,
# (0.3, 0.5) and (0.5, 0.7), each from SEEDS seeds (default 3) so that every bar and every <Z>
# has an error bar. Each run is examples/compaction.toml (S1) or compaction_s2.toml (S2), with
# the friction of every material, the seed (and the moduli, dt and steps with
# FIG5_MODULI=paper; --quick also the bed's size) changed by toml_override.py; fig5.py measures
# them with validation/dem_compaction/analyse.py's measure() and TESTS the paper's trend "S1
# favours more contacts than S2, after GC and after UC, at each friction pair": per stage and
# pair, <Z>(S1) - <Z>(S2) against its standard error (PASS: S1 above by more than 2 SE; FAIL:
# below by more than 2 SE; SAME: within 2 SE). Writes fig5.png, fig5.csv (the verdict table)
# and fig5_hist.csv (the histograms, mean and standard error over the seeds).
#
# Usage: validation/paper/fig5.sh --quick|--full OUT
#   MESOPART (default build/bin/mesopart), WORK (default out/paper/fig5), THREADS (default 1),
#   SEEDS (default 3, at least 2), FIG5_MODULI = soft (default: 30 / 90 MPa, the examples') or
#   paper (3 / 9 GPa, dt 10x smaller), FIG5_GRAINS (default 1800, the paper's; fewer: an
#   intermediate size, the cross-section shrunk to keep the bed's height, runs in
#   WORK/n<grains>_...). A run whose input matches a finished one in WORK is reused.
#   --full exits 1 when a difference is resolved the other way (a FAIL). The runs go to
#   WORK/<sample>_mu<k>_<s>_seed<n> (--full), WORK/quick_... (--quick), and with the paper's
#   moduli WORK/gpa_...
# Moduli: at the same stress / E the packing geometry is the same, and 30 MPa grains run 10x
#   fewer steps (dt ~ E^-1/2), so the default is the examples' soft grains; the paper's
#   3 / 9 GPa (FIG5_MODULI=paper) take 3 million steps a run instead of 300,000.
# Cost (one core of the 2-core build machine): --quick (60 grains in a 0.6 x 0.6 mm cell,
#   12 runs of 60,000 steps) 28 s wall, 28 s CPU (load 2.5-4); --full soft: 12 runs of
#   300,000 steps with ~2100 particles, ~2.5 min each on a free core, ~30 min (measured with
#   FIG5_GRAINS=600: 160 s of CPU a run at load 7); --full FIG5_MODULI=paper: ~25 min a run,
#   ~5 h. docs/paper/fig5.md: what was run.
set -euo pipefail

usage() { echo "usage: $0 --quick|--full OUT" >&2; exit 2; }
[[ $# -eq 2 ]] || usage
case "$1" in --quick) mode=quick ;; --full) mode=full ;; *) usage ;; esac
out="$2"

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/paper/fig5}"
threads="${THREADS:-1}"
seeds="${SEEDS:-3}"
moduli="${FIG5_MODULI:-soft}"
py=/usr/bin/python3
if [[ ! -x "$mesopart" ]]; then
  echo "fig5.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
if (( seeds < 2 )); then echo "fig5.sh: SEEDS must be at least 2 (error bars)" >&2; exit 2; fi
mkdir -p "$out" "$work"

pairs=("0.3 0.5" "0.5 0.7")     # (mu_k, mu_s), the paper's legend order: kinetic, static
case "$moduli" in
  soft) young=3.0e7; dt=1.5e-7; steps=300000; scale=1 ;;
  paper) young=3.0e9; dt=1.5e-8; steps=3000000; scale=10 ;;
  *) echo "fig5.sh: FIG5_MODULI is soft or paper, not '$moduli'" >&2; exit 2 ;;
esac
stiff_young=$("$py" -c "print(3 * $young)")
every=(output.thermo.every=$((2000 * scale)) output.substrates.every=$((200 * scale))
       analysis.granular.every=$((2000 * scale)) output.trajectory.every=$((30000 * scale)))
# The toy bed of --quick: 60 grains (centres at z = 0.105-0.31 mm, phi = 0.29) in a
# 0.6 x 0.6 mm cell under a lid at 0.42 mm that starts down at 3 ms at 0.03 m/s, meets the
# ~0.15 mm bed at ~7 ms and compacts it by ~20% to 9 ms (soft moduli, dt as --full): the same
# pipeline, toy statistics.
size=()
prefix=""      # the toy runs live beside the full ones (WORK/quick_<run>), never in their place
grains="${FIG5_GRAINS:-1800}"
if [[ $mode == full && $grains != 1800 ]]; then
  # A smaller cross-section with the same bed height: L = 1.2 mm sqrt(grains / 1800).
  if [[ ! $grains =~ ^[1-9][0-9]*$ ]] || (( grains < 200 || grains % 2 )); then
    echo "fig5.sh: FIG5_GRAINS is an even number of grains, at least 200" >&2; exit 2
  fi
  side=$("$py" -c "print(f'{1.2e-3 * ($grains / 1800) ** 0.5:.6g}')")
  size=(box.hi="[$side, $side, 2.4e-3]" particles.count="$grains"
        particles.region_hi="[$side, $side, 2.2e-3]"
        analysis.granular.region_hi="[$side, $side, 8.0e-4]")
  prefix="n${grains}_"
fi
if [[ $mode == quick ]]; then
  prefix=quick_
  steps=$((60000 * scale))
  size=(box.hi='[6.0e-4, 6.0e-4, 5.0e-4]' particles.count=60
        particles.region_lo='[0.0, 0.0, 5.5e-5]' particles.region_hi='[6.0e-4, 6.0e-4, 3.6e-4]'
        'substrate[1].z=4.2e-4'
        analysis.granular.region_lo='[0.0, 0.0, 5.0e-5]'
        analysis.granular.region_hi='[6.0e-4, 6.0e-4, 2.5e-4]'
        "output.trajectory.every=$steps")
fi
[[ $moduli == paper ]] && prefix="gpa_$prefix"   # never in the place of the soft runs

# compaction SAMPLE EXAMPLE NMATERIALS LID MU_K MU_S SEED: LID is the index of the lid's
# [[species]] table in EXAMPLE (its start and speed change in --quick).
compaction() {
  local sample=$1 example=$2 nmat=$3 lid=$4 mu_k=$5 mu_s=$6 seed=$7
  local dir="$work/$prefix${sample}_mu${mu_k}_${mu_s}_seed${seed}"
  local materials=() i
  [[ $mode == quick ]] && materials+=("species[$lid].move_start=0.003"
                                      "species[$lid].move_velocity=[0.0, 0.0, -0.03]")
  for ((i = 0; i < nmat; i++)); do
    materials+=("granular.material[$i].mu_k=$mu_k" "granular.material[$i].mu_s=$mu_s")
  done
  materials+=("granular.material[0].young=$young")
  (( nmat > 1 )) && materials+=("granular.material[1].young=$stiff_young")
  mkdir -p "$dir"
  "$py" "$here/toml_override.py" "$repo/examples/$example" "$dir/input.new" \
    "system.seed=$seed" "integrator.dt=$dt" "run.steps=$steps" "${materials[@]}" \
    "${every[@]}" "${size[@]}"
  if [[ -f "$dir/done" ]] && cmp -s "$dir/input.new" "$dir/input.toml"; then
    echo "fig5.sh: $(basename "$dir"): reusing the finished run"
    rm "$dir/input.new"; return
  fi
  rm -f "$dir/done"
  mv "$dir/input.new" "$dir/input.toml"
  echo "fig5.sh: $(basename "$dir"): E = $young Pa, mu_k = $mu_k, mu_s = $mu_s, seed $seed"
  "$mesopart" run "$dir/input.toml" --threads "$threads" --output-dir "$dir" --quiet \
    > "$dir/log.txt" 2>&1 \
    || { cat "$dir/log.txt" >&2; echo "fig5.sh: $(basename "$dir") failed" >&2; exit 1; }
  touch "$dir/done"
}

for pair in "${pairs[@]}"; do
  read -r mu_k mu_s <<< "$pair"
  for ((s = 1; s <= seeds; s++)); do
    compaction s1 compaction.toml 1 2 "$mu_k" "$mu_s" $((50 + s))
    compaction s2 compaction_s2.toml 2 3 "$mu_k" "$mu_s" $((50 + s))
  done
done

"$py" "$here/fig5.py" "$work" "$out" "$mode" "$prefix" "$seeds" "$young" "${pairs[@]}"
