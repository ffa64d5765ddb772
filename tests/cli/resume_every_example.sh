#!/usr/bin/env bash
# Every example input, shortened: a run of 2N steps (event-driven: samples) straight on one
# thread must write the same files, byte for byte, as a run of N steps + a resume from its final
# checkpoint for N more, the halves on 2 + 1 threads and on 1 + 2 threads. Only the timing
# column of thermo.csv (particle_steps_per_second) may differ. Every `every` is set to E so the
# outputs and analyses have rows in so short a run, and each input gets a final checkpoint
# (the resume starts from it, so no output row follows the checkpoint it resumes from).
set -euo pipefail
bin="$1"; src="$2"
N="${RESUME_STEPS:-30}"; E="${RESUME_EVERY:-10}"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
status=0

run() {  # run NAME INPUT OUTDIR ARGS...: a run whose log is kept for a failure message
  local name="$1" input="$2" out="$3"; shift 3
  if ! "$bin" run "$input" --output-dir "$out" -q "$@" > "$out.log" 2>&1; then
    echo "FAIL: $name: mesopart run $* failed:"; cat "$out.log"; return 1
  fi
}

# The thermo CSV without its timing column (step-based runs only; event-driven rows have none).
untimed() {
  local header; header="$(head -1 "$1")"
  if [[ "$header" == *particle_steps_per_second* ]]; then
    local col; col="$(tr ',' '\n' <<<"$header" | grep -n '^particle_steps_per_second$' | cut -d: -f1)"
    cut -d, --complement -f"$col" "$1"
  else
    cat "$1"
  fi
}

# Compares every file of two output directories; prints what differs.
same_outputs() {
  local a="$1" b="$2" name="$3" ok=0 f
  if ! diff <(cd "$a" && find . -type f | sort) <(cd "$b" && find . -type f | sort) > "$work/files.diff"; then
    echo "FAIL: $name: the runs wrote different files:"; cat "$work/files.diff"; ok=1
  fi
  while IFS= read -r f; do
    [ -f "$b/$f" ] || continue
    if [ "$(basename "$f")" = thermo.csv ]; then
      cmp -s <(untimed "$a/$f") <(untimed "$b/$f") && continue
    else
      cmp -s "$a/$f" "$b/$f" && continue
    fi
    echo "FAIL: $name: $f differs after resume ($b)"; ok=1
  done < <(cd "$a" && find . -type f | sort)
  return $ok
}

for example in "$src"/examples/*.toml; do
  name="$(basename "$example" .toml)"
  input="$work/$name.toml"
  # Shorter output intervals; then a final checkpoint named state.ckpt.
  sed -E "s/^([[:space:]]*every[[:space:]]*=[[:space:]]*)[0-9]+/\1$E/" "$example" > "$input"
  if grep -q '^\[event_driven\]' "$input"; then
    ckpt_table='[event_driven.checkpoint]'
  else
    ckpt_table='[output.checkpoint]'
  fi
  if grep -qF "$ckpt_table" "$input"; then
    # The example has its own checkpoint table: point it at state.ckpt.
    awk -v t="$ckpt_table" '$0 == t {inside = 1; print; next} /^\[/ {inside = 0}
         inside && /^[[:space:]]*file[[:space:]]*=/ {print "file = \"state.ckpt\""; next} {print}' \
      "$input" > "$input.tmp" && mv "$input.tmp" "$input"
    grep -q '^file = "state.ckpt"$' "$input" || { echo "FAIL: $name: no checkpoint file key"; status=1; continue; }
  else
    printf '\n%s\nfile = "state.ckpt"\nfinal = true\n' "$ckpt_table" >> "$input"
  fi

  failed=0
  straight="$work/$name.straight"
  run "$name" "$input" "$straight" --steps $((2 * N)) --threads 1 || { status=1; continue; }
  [ -s "$straight/state.ckpt" ] || { echo "FAIL: $name wrote no final checkpoint"; status=1; continue; }
  for threads in "2 1" "1 2"; do
    read -r first second <<<"$threads"
    split="$work/$name.split$first$second"
    run "$name" "$input" "$split" --steps "$N" --threads "$first" || { failed=1; continue; }
    cp "$split/state.ckpt" "$work/$name.half.ckpt"
    run "$name" "$input" "$split" --steps $((2 * N)) --threads "$second" \
      --resume "$work/$name.half.ckpt" || { failed=1; continue; }
    if grep -q "resume: .* from the input" "$split.log"; then
      echo "FAIL: $name: the same input was reported as changed on resume:"; cat "$split.log"
      failed=1
    fi
    same_outputs "$straight" "$split" "$name ($first + $second threads)" || failed=1
  done
  [ $failed = 0 ] && echo "ok: $name" || status=1
done
exit $status
