#!/usr/bin/env bash
# Shardlow S1 at dt = 0.05 for Groot-Warren water (a = 25), and where its temperature error
# comes from: (1) four runs (seeds 1-4, N = 1372, skin 0.8, 50 time units) of
# examples/dpd_water.toml switched to style = "shardlow", dt = 0.05, printing <kT> after t = 5
# per run and their mean +- standard error; (2) plain NVE with the conservative force alone
# (dpd_conservative, no thermostat) at dt = 0.05 and 0.025, printing E/N at t = 10, 50 and 100:
# a drift at 0.05 and none at 0.025 says the residual is the conservative force's
# discretisation. Usage: validation/dpd_shardlow/run.sh (MESOPART=..., WORK=dir; ~1 min).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/dpd_shardlow}"
mkdir -p "$work"
example="$repo/examples/dpd_water.toml"
base() {  # $1 seed, $2 integrator, $3 dt, $4 steps
  sed -e "s/^seed = 2026/seed = $1/" -e 's/^count = 4000 .*/count = 1372/' \
      -e "s/^style = \"dpd_vv\"/style = \"$2\"/" -e "s/^dt = 0.04/dt = $3/" -e '/^lambda/d' \
      -e "s/^steps = 5000.*/steps = $4/" -e 's/^every = 50/every = 2/' -e 's/^skin = 0.5 /skin = 0.8 /' \
      -e '/analysis.msd/,$d' "$example"
}
for seed in 1 2 3 4; do
  base "$seed" shardlow 0.05 1000 > "$work/shardlow_$seed.toml"
  "$mesopart" run "$work/shardlow_$seed.toml" --threads 1 --output-dir "$work/shardlow_$seed" -q
done
for dt in 0.05 0.025; do
  steps=$(/usr/bin/python3 -c "print(round(100 / $dt))")
  base 1 nve "$dt" "$steps" | sed -e 's/^style = "dpd"/style = "dpd_conservative"/' \
      -e '/^gamma/d' -e '/^kT = /d' > "$work/nve_$dt.toml"
  "$mesopart" run "$work/nve_$dt.toml" --threads 1 --output-dir "$work/nve_$dt" -q
done
/usr/bin/python3 - "$work" <<'PY'
import sys, numpy as np
work = sys.argv[1]
means = []
for seed in (1, 2, 3, 4):
    a = np.genfromtxt(f"{work}/shardlow_{seed}/thermo.csv", delimiter=",", names=True)
    means.append(a["temperature"][a["time"] > 5].mean())
m = np.array(means)
print("Shardlow dt 0.05, a = 25: <kT> per seed", np.round(m, 4),
      f"mean {m.mean():.4f} +- {m.std(ddof=1) / 2:.4f}")
for dt in ("0.05", "0.025"):
    a = np.genfromtxt(f"{work}/nve_{dt}/thermo.csv", delimiter=",", names=True)
    e = a["total_energy"] / 1372
    print(f"NVE dt {dt}: E/N at t = 0, 10, 50, 100:",
          [round(float(e[np.argmin(abs(a['time'] - t))]), 5) for t in (0, 10, 50, 100)])
PY
