#!/usr/bin/env bash
# Fibre networks from the command line: the Fig. 9 example's [analysis.fibre_network] rows equal
# `mesopart analyze fibres` of its trajectory frame by frame (one code path, two uses); a small
# `analyze percolation` sweep writes its tables; bad input gets a clear error naming the key or
# option and the fix.
set -euo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
status=0
fail() { echo "FAIL: $*"; status=1; }

# Online against offline: the example with frames and rows every 20 steps.
sed -E -e 's/^every = [0-9]+/every = 20/' "$src/examples/fibres_dpd.toml" > fibres.toml
"$bin" run fibres.toml --steps 40 --output-dir run -q > run.log 2>&1 || { cat run.log; exit 1; }
"$bin" analyze fibres run/trajectory.xyz --delta 0.5 --axis x --out offline.csv \
  --per-fibre per_fibre.csv 2> analyze.log || { cat analyze.log; exit 1; }
/usr/bin/python3 - run/fibre_network.csv offline.csv per_fibre.csv <<'PY' || status=1
import csv, sys
online = {r["step"]: r for r in csv.DictReader(open(sys.argv[1]))}
offline = list(csv.DictReader(open(sys.argv[2])))
assert [r["step"] for r in offline] == ["0", "20", "40"], [r["step"] for r in offline]
for r in offline:
    o = online[r["step"]]
    for k, v in r.items():
        if k in ("time", "s2", "largest_fraction", "mean_cluster_size", "contacts_per_fibre",
                 "conductance", "backbone_fraction", "kirchhoff_residual"):
            assert abs(float(v or 0) - float(o[k] or 0)) <= 1e-9 * (1 + abs(float(o[k] or 0))), (k, v, o[k])
        else:
            assert v == o[k], (r["step"], k, v, o[k])
start = online["0"]
assert start["fibres"] == "1125" and start["contacts"] == "0" and start["s2"] == "1", start
rows = list(csv.DictReader(open(sys.argv[3])))
assert len(rows) == 3 * 1125, len(rows)
print("ok: analyze fibres = [analysis.fibre_network] at steps 0, 20, 40")
PY

# A small percolation sweep of overlapping spheres.
if "$bin" analyze percolation --aspect-ratio 1 --boxes 4,6 --realisations 20 --out perc \
     > perc.log 2>&1; then
  grep -q '^eta_c = ' perc.log || fail "analyze percolation printed no eta_c"
  [ "$(wc -l < perc.csv)" = 3 ] || fail "perc.csv has not 2 boxes"
  head -1 perc_curves.csv | grep -q '^eta,R_4,R_6$' || fail "perc_curves.csv header: $(head -1 perc_curves.csv)"
else
  cat perc.log; fail "analyze percolation"
fi

# Bad input: each a clear error.
expect_error() {  # expect_error TEXT COMMAND...: the command fails and says TEXT
  local text="$1"; shift
  if "$@" > err.log 2>&1; then fail "no error from: $*"; return; fi
  grep -qF -- "$text" err.log || { fail "'$*' did not say '$text':"; cat err.log; }
}
p=(analyze percolation --boxes 4,6 --realisations 20)
expect_error "is negative" "$bin" "${p[@]}" --delta -0.5
expect_error "--aspect-ratio 0.5 is below 1" "$bin" "${p[@]}" --aspect-ratio 0.5
expect_error "wrapping criterion 'w' is not x, y, z, any or axes" "$bin" "${p[@]}" --criterion w
expect_error "would meet its own periodic image" "$bin" analyze percolation --boxes 0.9,2 \
  --realisations 20
expect_error "--order maier_saupe needs --s2" "$bin" "${p[@]}" --order maier_saupe
printf '1\nLattice="5 0 0 0 5 0 0 0 5" Properties=species:S:1:pos:R:3\nA 1 1 1\n' > free.xyz
expect_error "the trajectory has no body column" "$bin" analyze fibres free.xyz
expect_error "--axis 'w' is not x, y or z" "$bin" analyze fibres run/trajectory.xyz --axis w

# Input keys.
with_key() { sed -e "s/^delta = 0.5 .*/$1/" fibres.toml > bad.toml; }
with_key 'delta = -1.0'
expect_error "fibre_network.delta" "$bin" run bad.toml --steps 0 --output-dir bad -q
with_key 'delta = 0.5\nxi = 2.0'
expect_error "it is the tunnelling length" "$bin" run bad.toml --steps 0 --output-dir bad -q
with_key 'delta = 20.0'
expect_error "it would meet its own periodic image" "$bin" run bad.toml --steps 0 --output-dir bad -q
sed -e 's/^shape = "rod"/shape = "cube"\nspheres_per_edge = 2/' -e '/^spheres = 10/d' -e '/^diameter = 0.5/d' \
  fibres.toml > cubes.toml
expect_error "is not a rod" "$bin" run cubes.toml --steps 0 --output-dir bad -q
# placement = "random": overlap-free rods (no contact at delta = 0), isotropic or of a chosen S2.
sed -e 's/^orientation = "aligned" .*/orientation = "random"\nplacement = "random"/' -e '/^axis = \[0, 0, 1\]/d' \
  -e 's/^delta = 0.5 .*/delta = 0.0/' fibres.toml > random.toml
"$bin" run random.toml --steps 0 --output-dir random -q > random.log 2>&1 || { cat random.log; fail "placement = random"; }
sed -e 's/^orientation = "aligned" .*/orientation = "maier_saupe"\ns2 = 0.6\nplacement = "random"/' \
  fibres.toml > ordered.toml
"$bin" run ordered.toml --steps 0 --output-dir ordered -q > ordered.log 2>&1 || { cat ordered.log; fail "maier_saupe"; }
/usr/bin/python3 - random/fibre_network.csv ordered/fibre_network.csv <<'PY' || status=1
import csv, sys
r = next(csv.DictReader(open(sys.argv[1])))
assert r["fibres"] == "1125" and r["contacts"] == "0", r   # overlap-free: no gap <= 0
assert float(r["s2"]) < 0.1, r["s2"]                        # isotropic: S2 ~ 1/sqrt(N)
o = next(csv.DictReader(open(sys.argv[2])))
assert abs(float(o["s2"]) - 0.6) < 0.05, o["s2"]            # Maier-Saupe of S2 = 0.6
print("ok: placement = random, isotropic and Maier-Saupe S2 = 0.6")
PY
sed -e "s/^packing_fraction = 0.05/packing_fraction = 0.4/" random.toml > jammed.toml
expect_error "random sequential insertion" "$bin" run jammed.toml --steps 0 --output-dir bad -q
sed -e 's/^shape = "rod"/shape = "cube"\nspheres_per_edge = 2/' -e '/^spheres = 10/d' -e '/^diameter = 0.5/d' \
  random.toml > random_cubes.toml
expect_error "places rods" "$bin" run random_cubes.toml --steps 0 --output-dir bad -q
exit $status
