#!/usr/bin/env bash
# DPD from the command line: the end-of-run temperature check prints its warning (a thermostat
# too weak to bring a hot start to kT), a run at kT prints none, velocity rescaling in a DPD
# run is refused with file:line:key, and the demixing example really demixes (its order
# parameter, computed here without Python, rises from 0 to well above 0.5).
set -uo pipefail
bin="$1"; src="$2"
work="$(mktemp -d)"; trap 'rm -rf "$work"' EXIT
cd "$work"
fail=0
dpd='[system]
seed = 5
[[species]]
name = "W"
[particles]
source = "lattice"
lattice = "fcc"
count = 864
number_density = 3.0
temperature = TEMPERATURE
[[pair]]
style = "dpd"
a = 25.0
gamma = GAMMA
kT = 1.0
[neighbor]
skin = 0.5
[integrator]
style = "dpd_vv"
dt = 0.04
[run]
steps = 400
'
sed -e 's/TEMPERATURE/2.0/' -e 's/GAMMA/0.05/' <<<"$dpd" > hot.toml
sed -e 's/TEMPERATURE/1.0/' -e 's/GAMMA/4.5/' <<<"$dpd" > good.toml
sed -e 's/TEMPERATURE/1.0/' -e 's/GAMMA/4.5/' -e 's/style = "dpd_vv"/style = "berendsen"\ntemperature = 1.0\ntau = 0.5/' <<<"$dpd" > berendsen.toml

out="$("$bin" run hot.toml --output-dir hot -q --threads 1 2>&1)"; rc=$?
if [ $rc -ne 0 ] || ! grep -qE "warning: DPD temperature check: the mean temperature 1\.[0-9]+ .* off the DPD kT = 1 \(more than 5%\)" <<<"$out"; then
  echo "FAIL: hot start with weak gamma (rc=$rc) should warn:"; echo "$out"; fail=1
else echo "ok: temperature warning"; fi

out="$("$bin" run good.toml --output-dir good -q --threads 1 2>&1)"; rc=$?
if [ $rc -ne 0 ] || grep -q "warning" <<<"$out"; then
  echo "FAIL: DPD water at kT (rc=$rc) should run without a warning:"; echo "$out"; fail=1
else echo "ok: no warning at kT"; fi

out="$("$bin" run berendsen.toml --output-dir b -q --threads 1 2>&1)"; rc=$?
if [ $rc -ne 1 ] || ! grep -qE "berendsen.toml:[0-9]+:integrator.style: .*DPD is the thermostat" <<<"$out"; then
  echo "FAIL: Berendsen in a DPD run (rc=$rc) should be refused:"; echo "$out"; fail=1
else echo "ok: Berendsen refused"; fi

# The demixing example, shortened to 2000 steps: the last frame's A/B slab order parameter along x.
if ! "$bin" run "$src/examples/dpd_binary_demix.toml" --output-dir demix --steps 2000 -q --threads 1 > demix.log 2>&1; then
  echo "FAIL: dpd_binary_demix"; cat demix.log; fail=1
else
  order="$(awk '
    NF == 1 && $1 ~ /^[0-9]+$/ { n = $1; getline; split($0, l, "\""); split(l[2], c, " ");
      lx = c[1]; delete a; delete b; for (k = 0; k < n; ++k) { getline;
        s = int(48 * ($3 - lx * int($3 / lx)) / lx); if ($2 == "A") a[s]++; else b[s]++ }
      sum = 0; for (s = 0; s < 48; ++s) { t = a[s] + b[s]; if (t > 0) sum += (a[s] > b[s] ? a[s] - b[s] : b[s] - a[s]) / t }
      last = sum / 48 }
    END { printf "%.3f", last }' demix/trajectory.xyz)"
  if awk -v o="$order" 'BEGIN { exit !(o > 0.5) }'; then echo "ok: demixed (order parameter $order)"
  else echo "FAIL: dpd_binary_demix did not demix in 2000 steps (order parameter $order)"; fail=1; fi
fi
exit $fail
