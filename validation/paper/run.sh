#!/usr/bin/env bash
# The seed paper's figures, one command: every figure pipeline validation/paper/<name>.sh, in
# its full mode (the paper's parameters; hours for some, docs/paper.md says how long each takes)
# or its quick mode (the same pipeline at toy size, to prove it works; tests/cli/paper_quick.sh
# runs it in CI).
#
# Usage: validation/paper/run.sh [--quick] [--out DIR] [--jobs J] [fig1 ... fig9]
#   --quick   toy sizes (well under three minutes in all on one core)
#   --out     where the PNGs and CSVs go (default docs/paper for the full mode, out/paper/quick
#             for the quick one, so a quick run never overwrites the committed figures)
#   --jobs    run up to J figure pipelines side by side (default 1)
#   figN      only these figures (default all); fig3 and fig4 come from one pipeline
# Environment: MESOPART (the binary; default build/bin/mesopart, built by scripts/build when
# absent), WORK (scratch, default out/paper/<mode>-work), THREADS (per pipeline, default 1).
# Writes OUT/timings.csv: figure pipeline, mode, wall seconds, exit status, and its log in
# WORK/<name>.log. Exit status 1 when any pipeline failed or left out a figure it owes.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
mode=full
out=""
jobs=1
figures=()
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) mode=quick ;;
    --full) mode=full ;;
    --out) out="${2:?--out needs a directory}"; shift ;;
    --jobs) jobs="${2:?--jobs needs a number}"; shift ;;
    fig[1-9]) figures+=("$1") ;;
    -h|--help) sed -n '2,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "validation/paper/run.sh: unknown argument '$1' (expected --quick, --out DIR, --jobs J or fig1..fig9)" >&2
       exit 2 ;;
  esac
  shift
done
case "$jobs" in ''|*[!0-9]*|0) echo "validation/paper/run.sh: --jobs needs a positive integer, got '$jobs'" >&2; exit 2 ;; esac
[ ${#figures[@]} -gt 0 ] || figures=(fig1 fig2 fig3 fig4 fig5 fig6 fig7 fig8 fig9)

# Which pipeline draws which figure, and the PNGs it owes.
pipeline_of() {
  case "$1" in
    fig3|fig4) echo fig3_4 ;;
    *) echo "$1" ;;
  esac
}
owed_pngs() {
  case "$1" in
    fig3_4) echo "fig3.png fig4.png" ;;
    *) echo "$1.png" ;;
  esac
}
# Figs. 6 and 7 measure the same cube runs (g(r) and the MSD of one trajectory): one scratch
# directory, so the second reuses the first's runs, and fig7 starts after fig6 ends.
work_of() {
  case "$1" in
    fig6|fig7) echo cubes ;;
    *) echo "$1" ;;
  esac
}
pipelines=()
for f in "${figures[@]}"; do
  p="$(pipeline_of "$f")"
  case " ${pipelines[*]} " in *" $p "*) ;; *) pipelines+=("$p") ;; esac
done

if [ -z "$out" ]; then
  if [ $mode = quick ]; then out="$here/out/paper/quick"; else out="$here/docs/paper"; fi
fi
mkdir -p "$out"
out="$(cd "$out" && pwd)"
work="${WORK:-$here/out/paper/$mode-work}"
mkdir -p "$work"
work="$(cd "$work" && pwd)"
if [ -z "${MESOPART:-}" ]; then
  MESOPART="$here/build/bin/mesopart"
  [ -x "$MESOPART" ] || "$here/scripts/build"
fi
MESOPART="$(cd "$(dirname "$MESOPART")" && pwd)/$(basename "$MESOPART")"
[ -x "$MESOPART" ] || { echo "validation/paper/run.sh: no mesopart binary at $MESOPART" >&2; exit 2; }
export MESOPART THREADS="${THREADS:-1}"

# One pipeline: its own scratch directory, its log, its time and its status in a row file.
run_one() {
  local name="$1" script="$here/validation/paper/$1.sh" start end rc
  start=$(date +%s.%N)
  rc=0
  if [ ! -x "$script" ]; then
    echo "no pipeline $script" > "$work/$name.log"
    rc=127
  else
    WORK="$work/$(work_of "$name")" bash "$script" "--$mode" "$out" > "$work/$name.log" 2>&1 || rc=$?
  fi
  end=$(date +%s.%N)
  for png in $(owed_pngs "$name"); do
    if [ $rc -eq 0 ] && [ ! -s "$out/$png" ]; then
      echo "validation/paper/run.sh: $name finished but wrote no $out/$png" >> "$work/$name.log"
      rc=3
    fi
  done
  awk -v n="$name" -v m="$mode" -v s="$start" -v e="$end" -v r="$rc" \
    'BEGIN { printf "%s,%s,%.1f,%d\n", n, m, e - s, r }' > "$work/$name.row"
}

echo "validation/paper/run.sh: $mode mode, ${#pipelines[@]} pipeline(s) (${pipelines[*]}), $jobs at a time; figures -> $out, logs -> $work"
echo "  $(uptime)"
for name in "${pipelines[@]}"; do
  # Stale figures of an earlier run would pass the "wrote its PNG" check.
  for png in $(owed_pngs "$name"); do rm -f "$out/$png"; done
  rm -f "$work/$name.row"
  while [ "$(jobs -rp | wc -l)" -ge "$jobs" ]; do wait -n || true; done
  if [ "$name" = fig7 ] && [ -n "${fig6_pid:-}" ]; then wait "$fig6_pid" || true; fi
  run_one "$name" &
  if [ "$name" = fig6 ]; then fig6_pid=$!; fi
done
wait

status=0
echo "pipeline,mode,wall_s,exit_status" > "$out/timings.csv"
for name in "${pipelines[@]}"; do
  row="$(cat "$work/$name.row")"
  echo "$row" >> "$out/timings.csv"
  IFS=, read -r _ _ wall rc <<< "$row"
  if [ "$rc" = 0 ]; then
    printf '  %-7s ok      %7.1f s\n' "$name" "$wall"
  else
    printf '  %-7s FAILED  %7.1f s (exit %s); the end of %s:\n' "$name" "$wall" "$rc" "$work/$name.log"
    tail -n 20 "$work/$name.log" | sed 's/^/      /'
    status=1
  fi
done
echo "validation/paper/run.sh: timings in $out/timings.csv"
exit $status
