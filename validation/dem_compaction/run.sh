#!/usr/bin/env bash
# Settling and constant-strain-rate compaction of 1800 spheres between two substrates, samples
# S1 (examples/compaction.toml: all grains E) and S2 (examples/compaction_s2.toml: half E, half
# 3 E), through the mesopart CLI; then analyse.py writes results.csv and compaction.png
# (stress-strain curves and the contact-number histograms after settling and after
# compaction). Usage: validation/dem_compaction/run.sh  (MESOPART=..., WORK=dir, THREADS=n;
# defaults build/bin/mesopart, out/dem_compaction, 1 thread; the two runs go side by side)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/dem_compaction}"
threads="${THREADS:-1}"
if [[ ! -x "$mesopart" ]]; then
  echo "run.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi
mkdir -p "$work/s1" "$work/s2"
"$mesopart" run "$repo/examples/compaction.toml" --threads "$threads" --output-dir "$work/s1" \
  --quiet &
"$mesopart" run "$repo/examples/compaction_s2.toml" --threads "$threads" --output-dir "$work/s2" \
  --quiet &
wait
/usr/bin/python3 "$here/analyse.py" "$work" "$here"
