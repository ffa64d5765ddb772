#!/usr/bin/env bash
# Regenerates the LAMMPS reference numbers of the cross-check (test_lammps_crosscheck.cpp):
# the configuration (make_config.py), then for each case one `lmp` run 0 writing
#   lammps_<case>_summary.txt   pair energy, volume, virial pressure tensor (%.17g)
#   lammps_<case>_forces.txt    every atom's force, sorted by id (%.17g)
# then checks LAMMPS against an independent numpy evaluation of the formulas
# (check_reference.py), per pair and for the whole system.
# Needs `lmp` (Debian package lammps, 29 Sep 2021 was used) and /usr/bin/python3 with numpy.
# CI has no LAMMPS: the outputs are committed and the C++ test only reads them.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
lmp="${LMP:-lmp}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

/usr/bin/python3 "$here/make_config.py" "$here"
version="$("$lmp" -h | sed -n 's/^Large-scale Atomic.*Simulator - //p' | head -1)"
for case in ipl50 ipl12 lj; do
  (cd "$work" && "$lmp" -in "$here/in.crosscheck.lmp" -var case "$case" \
      -var data "$here/soft_spheres_1000.data" -var out "$work/$case" \
      -log "$work/$case.log" -screen none)
  {
    echo "# LAMMPS $version: run 0 of soft_spheres_1000.data, case $case"
    echo "# made by make_lammps_reference.sh: lmp -in in.crosscheck.lmp -var case $case ..."
    echo "# pressures are LAMMPS 'compute pressure NULL virial' in lj units: p_ab = W_ab / V"
    sed -n 's/^REF //p' "$work/$case.log"
  } > "$here/lammps_${case}_summary.txt"
  cp "$work/${case}_forces.txt" "$here/lammps_${case}_forces.txt"
  for shift in no yes; do
    (cd "$work" && "$lmp" -in "$here/in.pair_check.lmp" -var case "$case" -var shift "$shift" \
        -log "$work/pair_${case}_${shift}.log" -screen none)
    sed -n 's/^PAIR //p' "$work/pair_${case}_${shift}.log" > "$work/pair_${case}_${shift}.txt"
  done
done
/usr/bin/python3 "$here/check_reference.py" "$here" "$work"
