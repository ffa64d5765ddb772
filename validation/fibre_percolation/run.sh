#!/usr/bin/env bash
# Order against percolation: the threshold eta_c of soft-core (interpenetrable) spherocylinders
# by finite-size scaling (`mesopart analyze percolation`), against aspect ratio (L/D = 1, 5, 10,
# 20, isotropic) and against nematic order (L/D = 10, Maier-Saupe axes of S2 = 0 ... 0.9 about z,
# wrapping along the director z and across it x). plot.py draws eta_c.png with the second-virial
# estimate <v>/<V_ex> beside the measurements, and writes results.csv.
# Usage: validation/fibre_percolation/run.sh   (MESOPART=path/to/mesopart WORK=dir THREADS=n
#   REALISATIONS=n; defaults build/bin/mesopart, out/fibre_percolation, 2 threads, 400: ~5 min
#   on 2 cores)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/fibre_percolation}"
threads="${THREADS:-2}"
n="${REALISATIONS:-400}"
if [[ ! -x "$mesopart" ]]; then
  echo "run.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$work"
sweep() {  # sweep NAME ARGS...: one threshold, its tables in WORK/NAME*.csv, its report NAME.log
  local name="$1"; shift
  "$mesopart" analyze percolation --realisations "$n" --threads "$threads" --seed 7 \
    --out "$work/$name" "$@" > "$work/$name.log"
  grep '^eta_c = ' "$work/$name.log" | sed "s/^/$name: /"
}
sweep aspect_1 --aspect-ratio 1 --boxes 6,9,13,19
for a in 5 10 20; do
  sweep "aspect_$a" --aspect-ratio "$a" --boxes 2,3,4,6
done
for s2 in 0.2 0.4 0.6 0.8 0.9; do
  for axis in z x; do
    sweep "order_${s2}_$axis" --aspect-ratio 10 --boxes 2,3,4,6 --order maier_saupe --s2 "$s2" \
      --criterion "$axis"
  done
done
for axis in z x; do
  sweep "order_0_$axis" --aspect-ratio 10 --boxes 2,3,4,6 --criterion "$axis"
done
/usr/bin/python3 "$here/plot.py" "$work" "$here"
