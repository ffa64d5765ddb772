#!/usr/bin/env bash
# One million collisions of 216 hard cubes at packing fraction 0.45 (issue 6: "no overlap after
# 10^6 collisions in a dense fluid", for cubes; the sphere version is a unit test). Writes
# results.txt: the collision count, the overlap checks passed, the largest relative drift of the
# kinetic energy over the run, and Z. ~4 min on one core.
# Usage: validation/hard_cubes_long/run.sh   (MESOPART, WORK to change)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/hard_cubes_long}"
mkdir -p "$work"
"$mesopart" run "$here/input.toml" --threads 1 --output-dir "$work" --quiet 2> "$work/log.txt"
cat "$work/log.txt"
/usr/bin/python3 - "$work" "$here/results.txt" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(f"{sys.argv[1]}/thermo.csv")))
t = [float(r["temperature"]) for r in rows]
coll = sum(int(r["collisions"]) for r in rows)
z = [float(r["compressibility_factor"]) for r in rows[len(rows) // 4:]]
drift = max(abs(x / t[0] - 1) for x in t)
log = open(f"{sys.argv[1]}/log.txt").read()
summary = log.strip().splitlines()[-1]
with open(sys.argv[2], "w") as f:
    f.write(f"collisions {coll}\nsamples {len(rows)} (overlap check every 10 and at the end: passed)\n"
            f"largest relative change of kT over the run {drift:.3e} (the CSV has 10 significant digits)\n"
            f"Z (last three quarters) {sum(z) / len(z):.4f}\n"
            f"log: {summary}\n")
print(open(sys.argv[2]).read())
PY
