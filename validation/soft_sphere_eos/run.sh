#!/usr/bin/env bash
# Soft-sphere equation of state, U = eps (sigma/r)^n at kT = eps, through the mesopart CLI:
# for n = 12, 25, 50 and eta = pi rho sigma^3 / 6 = 0.20, 0.30, 0.40, 0.45 it melts an fcc
# crystal, equilibrates at kT = 1 and samples NVE, then analyse.py turns the thermo CSVs into
# results.csv and the plots. Usage (from anywhere):
#   validation/soft_sphere_eos/run.sh            # all 12 state points, then the analysis
#   MESOPART=path/to/mesopart WORK=dir THREADS=2 validation/soft_sphere_eos/run.sh
#   (defaults: build/bin/mesopart, out/soft_sphere_eos, 1 thread)
#   validation/soft_sphere_eos/run.sh 50 0.45    # one state point (no analysis)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
mesopart="${MESOPART:-$repo/build/bin/mesopart}"
work="${WORK:-$repo/out/soft_sphere_eos}"
threads="${THREADS:-1}"  # results are bit-identical for any count; 2 helps only on idle cores
count=2048  # 4 * 8^3: a perfect fcc crystal in the cube

if [[ ! -x "$mesopart" ]]; then
  echo "run.sh: no mesopart binary at $mesopart (build it, or set MESOPART=...)" >&2
  exit 2
fi

# Per exponent: time step at kT = 1, cut-off (U(rc) <= 1e-4 kT; analyse.py adds the tail), and
# the melting temperature. For a soft sphere only rho (eps/kT)^(3/n) matters, so heating
# to kT_melt is the same as diluting: kT_melt makes the Barker-Henderson packing of the densest
# state 0.45 Gamma(1-1/n)^3 kT_melt^(-3/n) <= 0.35, far below hard-sphere freezing (0.494),
# where the crystal falls apart in a few collision times. The melt's time step is scaled by
# kT_melt^-(1/2 + 1/n), the IPL time scale, so it has the same accuracy as at kT = 1.
params() {  # n -> "dt cutoff kT_melt dt_melt"
  local dt cutoff
  case "$1" in
    12) dt=0.004; cutoff=2.2 ;;
    25) dt=0.002; cutoff=1.6 ;;
    50) dt=0.001; cutoff=1.3 ;;
    *) echo "run.sh: no parameters for n = $1" >&2; exit 2 ;;
  esac
  /usr/bin/python3 -c "
from math import gamma
n, dt = $1, $dt
kT = max(1.0, (0.45 * gamma(1 - 1 / n) ** 3 / 0.35) ** (n / 3))
print(dt, $cutoff, f'{kT:.4g}', f'{dt * kT ** -(0.5 + 1 / n):.4g}')"
}

# Stage lengths in time units at kT = 1 (the melt: 3 time units of its own, scaled, clock).
t_melt=3
t_equilibrate=5
t_sample=30

steps_for() { /usr/bin/python3 -c "print(round($1 / $2))"; }

common() {  # n cutoff dt -> the tables every stage shares
  cat <<TOML
[system]
seed = 2026

[[species]]
name = "A"
mass = 1.0
radius = 0.5           # sigma = 1, so packing_fraction is eta = pi rho sigma^3 / 6

[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = 1.0
n = $1
cutoff = $2

[neighbor]
skin = 0.3
TOML
}

run_point() {  # n eta
  local n="$1" eta="$2"
  read -r dt cutoff kT_melt dt_melt < <(params "$n")
  local dir="$work/n${n}_eta${eta}"
  mkdir -p "$dir"
  local melt_steps equil_steps sample_steps
  melt_steps=$(steps_for "$t_melt" "$dt")   # same number of steps as t_melt at kT = 1
  equil_steps=$(steps_for "$t_equilibrate" "$dt")
  sample_steps=$(steps_for "$t_sample" "$dt")

  # 1. Melt: fcc at the target density, Berendsen at kT_melt.
  { common "$n" "$cutoff"; cat <<TOML

[particles]
source = "lattice"
lattice = "fcc"
count = $count
packing_fraction = $eta
temperature = $kT_melt

[integrator]
style = "berendsen"
dt = $dt_melt
temperature = $kT_melt
tau = $(/usr/bin/python3 -c "print(50 * $dt_melt)")

[run]
steps = $melt_steps
threads = $threads

[output.thermo]
file = "melt_thermo.csv"
every = 50

[output.trajectory]
format = "extxyz"
file = "melt.xyz"
every = $melt_steps
TOML
  } > "$dir/melt.toml"

  # 2. Equilibrate: fresh velocities at kT = 1, Berendsen kT = 1 (tau = 0.1) takes out the heat
  # the hot structure releases while it relaxes.
  { common "$n" "$cutoff"; cat <<TOML

[particles]
source = "file"
file = "melt.xyz"
frame = -1
temperature = 1.0

[integrator]
style = "berendsen"
dt = $dt
temperature = 1.0
tau = 0.1

[run]
steps = $equil_steps
threads = $threads

[output.thermo]
file = "equilibrate_thermo.csv"
every = 50

[output.trajectory]
format = "extxyz"
file = "equilibrated.xyz"
every = $equil_steps
TOML
  } > "$dir/equilibrate.toml"

  # 3. Sample: NVE from the equilibrated positions and velocities; pressure every 10 steps,
  # g(r) and the MSD to show the state is a fluid.
  { common "$n" "$cutoff"; cat <<TOML

[particles]
source = "file"
file = "equilibrated.xyz"
frame = -1

[integrator]
style = "nve"
dt = $dt

[run]
steps = $sample_steps
threads = $threads

[output.thermo]
file = "thermo.csv"
every = 10

[analysis.rdf]
every = 500
r_max = 4.0
bins = 200
file = "rdf.csv"

[analysis.msd]
every = 100
file = "msd.csv"
TOML
  } > "$dir/sample.toml"

  for stage in melt equilibrate sample; do
    (cd "$dir" && "$mesopart" run "$stage.toml" --quiet > "$stage.log" 2>&1) || {
      echo "run.sh: n = $n, eta = $eta, stage $stage failed; see $dir/$stage.log" >&2
      tail -5 "$dir/$stage.log" >&2
      exit 1
    }
  done
  echo "n = $n eta = $eta done ($dir)"
}

if [[ $# -eq 2 ]]; then
  run_point "$1" "$2"
  exit 0
fi

start=$(date +%s)
for n in 12 25 50; do
  for eta in 0.20 0.30 0.40 0.45; do
    run_point "$n" "$eta"
  done
done
echo "all state points: $(( $(date +%s) - start )) s"
/usr/bin/python3 "$here/analyse.py" --work "$work" --out "$here"
