#!/usr/bin/python3
"""Checks the LAMMPS reference against the formulas, evaluated independently with numpy.
 1. Per pair (in.pair_check.lmp output): U(r) and F(r) with and without pair_modify shift.
    This is what shows that `mie/cut` with gamma_A = 0 is the plain inverse power:
    C = 1 and U = eps (sigma/r)^n - eps unshifted, eps (sigma/r)^n - eps (sigma/r_c)^n shifted.
 2. The whole configuration: total energy, virial pressure tensor and every force.
Usage: check_reference.py REGRESSION_DIR PAIR_CHECK_DIR  (the second holds pair_<case>_<shift>.txt)
Exits non-zero when a difference exceeds its tolerance."""
import sys

import numpy as np

EPS, SIGMA = 1.0, 1.0
CASES = {  # name: (energy(r), force(r) = -dU/dr, cut-off)
    "ipl50": (lambda r: EPS * (SIGMA / r) ** 50, lambda r: 50 * EPS * (SIGMA / r) ** 50 / r, 1.5),
    "ipl12": (lambda r: EPS * (SIGMA / r) ** 12, lambda r: 12 * EPS * (SIGMA / r) ** 12 / r, 1.5),
    "lj": (lambda r: 4 * EPS * ((SIGMA / r) ** 12 - (SIGMA / r) ** 6),
           lambda r: 24 * EPS * (2 * (SIGMA / r) ** 12 - (SIGMA / r) ** 6) / r, 2.5),
}
# mie/cut with gamma_A = 0 adds the constant -C eps (sigma/r)^0 = -eps to the unshifted energy.
UNSHIFTED_CONSTANT = {"ipl50": -EPS, "ipl12": -EPS, "lj": 0.0}

failures = []


def check(label, got, want, tol):
    got, want = np.asarray(got, float), np.asarray(want, float)
    # "rel": relative to each value; "abs": absolute; "mixed": relative to max(|value|, 1).
    floor = {"rel": 1e-300, "abs": np.inf, "mixed": 1.0}[tol[0]]
    scale = np.minimum(np.maximum(np.abs(want), floor), 1.0 if tol[0] == "abs" else np.inf)
    err = np.max(np.abs(got - want) / scale)
    ok = err <= tol[1]
    print(f"  {label:38s} max {tol[0]} diff {err:.3e}  (tol {tol[1]:.0e}) {'ok' if ok else 'FAIL'}")
    if not ok:
        failures.append(label)


def read_summary(path):
    values = {}
    for line in open(path):
        if line.startswith("#"):
            continue
        key, value = line.split()
        values[key] = value
    return values


def read_xyz(path):
    lines = open(path).read().splitlines()
    n = int(lines[0])
    lattice = [float(v) for v in lines[1].split('Lattice="')[1].split('"')[0].split()]
    x = np.array([[float(v) for v in line.split()[2:5]] for line in lines[2:2 + n]])
    return np.array([lattice[0], lattice[4], lattice[8]]), x


def main():
    reg_dir, pair_dir = sys.argv[1], sys.argv[2]
    lengths, x = read_xyz(f"{reg_dir}/soft_spheres_1000.xyz")
    volume = np.prod(lengths)
    d = x[:, None, :] - x[None, :, :]  # d[i, j] = x_i - x_j
    d -= np.rint(d / lengths) * lengths  # minimum image is exact here: every L > 2 r_c
    r = np.sqrt((d * d).sum(axis=2))
    np.fill_diagonal(r, np.inf)
    for case, (energy, force, rc) in CASES.items():
        print(f"{case}:")
        for shift in ("no", "yes"):
            table = np.loadtxt(f"{pair_dir}/pair_{case}_{shift}.txt")
            rs = table[:, 0]
            inside = rs < rc
            offset = energy(rc) if shift == "yes" else -UNSHIFTED_CONSTANT[case]
            want_u = np.where(inside, energy(rs) - offset, 0.0)
            want_f = np.where(inside, force(rs), 0.0)
            check(f"pair U(r), shift {shift}", table[:, 1], want_u, ("mixed", 1e-13))
            check(f"pair F(r), shift {shift}", table[:, 2], want_f, ("rel", 1e-13))
        mask = r < rc
        rm = np.where(mask, r, 1.0)
        u = np.where(mask, energy(rm) - energy(rc), 0.0)
        fr = np.where(mask, force(rm) / rm, 0.0)  # |F| / r, so f_ij = fr * d_ij
        total_energy = 0.5 * u.sum()
        forces = (fr[:, :, None] * d).sum(axis=1)
        virial = 0.5 * np.einsum("ij,ija,ijb->ab", fr, d, d)  # W = sum_pairs r_ij (x) f_ij
        summary = read_summary(f"{reg_dir}/lammps_{case}_summary.txt")
        dump = np.loadtxt(f"{reg_dir}/lammps_{case}_forces.txt", skiprows=9)
        assert np.all(dump[:, 0] == np.arange(1, len(x) + 1))
        assert np.allclose(dump[:, 1:4], x, rtol=0, atol=0), "dump positions differ from the xyz"
        check("total energy", float(summary["energy"]), total_energy, ("rel", 1e-12))
        p = [float(summary[k]) for k in ("pxx", "pyy", "pzz", "pxy", "pxz", "pyz")]
        w = [virial[0, 0], virial[1, 1], virial[2, 2], virial[0, 1], virial[0, 2], virial[1, 2]]
        scale = np.abs(np.trace(virial)) / 3
        check("virial W_ab / (|tr W|/3)", np.array(p) * volume / scale, np.array(w) / scale,
              ("abs", 1e-12))
        check("scalar pressure = tr W / 3V", float(summary["pressure"]),
              np.trace(virial) / (3 * volume), ("rel", 1e-12))
        check("forces (absolute)", dump[:, 4:7], forces, ("abs", 1e-12))
        print(f"  (largest |force component| {np.abs(forces).max():.3g})")
    if failures:
        sys.exit(f"FAILED: {failures}")
    print("LAMMPS reference agrees with the formulas.")


if __name__ == "__main__":
    main()
