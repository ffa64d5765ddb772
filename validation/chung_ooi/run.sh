#!/usr/bin/env bash
# The Chung & Ooi (2011) single-contact benchmark suite as sweeps: chung_ooi_sweep (built with
# the project, from chung_ooi_sweep.cpp) runs each test's parameter over the paper's range
# through the whole engine and writes CSVs with the analytic reference at every point;
# plot.py draws them against the references into validation/chung_ooi/*.png.
# Usage: validation/chung_ooi/run.sh   (SWEEP=path/to/chung_ooi_sweep WORK=dir to change;
#   defaults build/bin/chung_ooi_sweep and out/chung_ooi; about a minute on one core)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
sweep="${SWEEP:-$repo/build/bin/chung_ooi_sweep}"
work="${WORK:-$repo/out/chung_ooi}"
if [[ ! -x "$sweep" ]]; then
  echo "run.sh: no chung_ooi_sweep at $sweep (build it: cmake --build build --target chung_ooi_sweep)" >&2
  exit 2
fi
mkdir -p "$work"
OMP_NUM_THREADS=1 "$sweep" "$work"
cp "$work/thresholds.csv" "$here/thresholds.csv"
/usr/bin/python3 "$here/plot.py" "$work" "$here"
