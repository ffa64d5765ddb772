#!/usr/bin/env bash
# validation/paper/run.sh --quick: every figure pipeline of the paper (docs/paper.md) runs end to
# end at toy size and draws its PNGs and CSVs; and it stays quick (three minutes on one core is
# the promise; the bound here is twice that, for a CI machine running other tests beside it).
set -euo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
status=0
MESOPART="$bin" WORK="$work/scratch" THREADS=1 \
  bash "$src/validation/paper/run.sh" --quick --out "$work/out" || status=1
for f in fig1 fig2 fig3 fig4 fig5 fig6 fig7 fig8 fig9; do
  [ -s "$work/out/$f.png" ] || { echo "FAIL: no $f.png"; status=1; }
done
# The curves' numbers (the pictures of configurations, Figs. 1, 2 and 8, have none).
for f in fig3 fig5 fig6 fig7 fig9; do
  ls "$work/out/$f"*.csv > /dev/null 2>&1 || { echo "FAIL: no $f*.csv beside $f.png"; status=1; }
done
total=$(awk -F, 'NR > 1 { s += $3 } END { printf "%.0f", s }' "$work/out/timings.csv")
echo "quick mode: ${total} s in all"
[ "$total" -le 360 ] || { echo "FAIL: the quick mode took ${total} s (promised: under 180 s on one core)"; status=1; }
exit $status
