# Shared by validation/paper/fig6.sh and fig7.sh (sourced, not run): the common interface's
# arguments and environment, and the runs of hard and fused-sphere cubes they both analyse.
# The inputs come from validation/compare_shapes/make_inputs.py (one folder per seed); a run
# whose folder holds a `done` file equal to its input (written when it finished) is not run
# again, so fig6.sh
# and fig7.sh given the same WORK share their hard, soft_n3 and hard_b2_n3 runs, and a full
# mode stopped part-way goes on where it stopped.

# cubes_args NAME "$@": sets mode (quick|full), out, repo, mesopart, work, threads.
cubes_args() {
  local name="$1"
  shift
  if [[ $# -ne 2 || ( "$1" != "--quick" && "$1" != "--full" ) ]]; then
    echo "usage: validation/paper/$name.sh --quick|--full OUT" >&2
    exit 2
  fi
  mode="${1#--}"
  out="$2"
  repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
  mesopart="${MESOPART:-$repo/build/bin/mesopart}"
  work="${WORK:-$repo/out/paper/$name}"
  threads="${THREADS:-1}"
  if [[ ! -x "$mesopart" ]]; then
    echo "$name.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
    exit 2
  fi
  mkdir -p "$out" "$work"
  out="$(cd "$out" && pwd)"
  work="$(cd "$work" && pwd)"
}

# cubes_run SEEDS NAMES NS COUNT EQUILIBRATE TIME TRAJECTORY B2_SAMPLES
#   SEEDS, NAMES (input names of make_inputs.py) and NS (the N of the soft cubes and of the
#   B2 edges) are comma lists; runs every NAME for every seed into $work/seed<S>/<NAME>.
#   The seed loop is the outer one, so a full mode cut short has whole seeds.
cubes_run() {
  local seeds="$1" names="$2" ns="$3" count="$4" eq="$5" time="$6" traj="$7" samples="$8"
  local edges_file="$work/b2_edges.txt"
  # The B2 edges do not depend on the seed: computed once (a second or so per N).
  if [[ ! -f "$edges_file" || "$(sed -n 1p "$edges_file")" != "$ns $samples" ]]; then
    /usr/bin/python3 - "$repo" "$mesopart" "$ns" "$samples" > "$edges_file.tmp" <<'EOF'
import sys
sys.path.insert(0, sys.argv[1] + "/validation/compare_shapes")
from make_inputs import b2_edge
ns = [int(n) for n in sys.argv[3].split(",")]
print(sys.argv[3], sys.argv[4])
print(",".join(f"{b2_edge(sys.argv[2], n, int(sys.argv[4])):.9g}" for n in ns))
EOF
    mv "$edges_file.tmp" "$edges_file"
  fi
  local edges
  edges="$(sed -n 2p "$edges_file")"
  echo "cubes: B2-equivalent hard-cube edges for N = $ns: $edges"
  local seed name dir input
  local TIMEFORMAT="%R %U %S"
  for seed in ${seeds//,/ }; do
    /usr/bin/python3 "$repo/validation/compare_shapes/make_inputs.py" "$work/seed$seed/inputs" \
      --count "$count" --seed "$seed" --ns "$ns" --only "$names" --equilibrate "$eq" \
      --time "$time" --trajectory "$traj" --b2-edges "$edges"
    for name in ${names//,/ }; do
      dir="$work/seed$seed/$name"
      input="$work/seed$seed/inputs/$name.toml"
      if [[ -f "$dir/done" ]] && cmp -s "$input" "$dir/done"; then
        echo "cubes: seed $seed $name: done before, same input"
        continue
      fi
      rm -rf "$dir"
      mkdir -p "$dir"
      # cost.txt: wall, user and system seconds of the run (user = its cost on one core).
      { time "$mesopart" run "$input" --threads "$threads" --output-dir "$dir" --quiet 2>&3 ; } \
        3>&2 2> "$dir/cost.txt"
      cp "$input" "$dir/done"
      echo "cubes: seed $seed $name: $(cat "$dir/cost.txt") (wall, user, system s)"
    done
  done
}
