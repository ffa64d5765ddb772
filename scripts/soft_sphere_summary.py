#!/usr/bin/python3
"""Compressibility factor Z = P/(rho kT) of a soft-sphere run next to Carnahan-Starling.

Reads OUT/thermo.csv, drops the first --skip-time of simulated time (melting, equilibration),
and reports Z with a block-average standard error. For U = eps (sigma/r)^n at kT = eps the
Barker-Henderson diameter is d = sigma Gamma(1 - 1/n), so the hard-sphere comparison is made
at the nominal packing fraction and at eta_BH = eta (d/sigma)^3 (see shared REFERENCES.md).
"""
import argparse
import math
import sys

import numpy as np


def carnahan_starling(eta):
    return (1 + eta + eta**2 - eta**3) / (1 - eta) ** 3


def block_error(x, n_blocks=10):
    blocks = np.array_split(np.asarray(x), n_blocks)
    means = np.array([b.mean() for b in blocks if len(b)])
    return means.std(ddof=1) / math.sqrt(len(means))


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("out", help="output directory holding thermo.csv")
    ap.add_argument("--n", type=float, required=True, help="exponent of the soft repulsion")
    ap.add_argument("--packing-fraction", type=float, required=True, help="nominal eta")
    ap.add_argument("--skip-time", type=float, default=0.0, help="time to drop at the start")
    a = ap.parse_args()
    data = np.genfromtxt(f"{a.out}/thermo.csv", delimiter=",", names=True)
    keep = data["time"] >= a.skip_time
    if keep.sum() < 20:
        sys.exit(f"only {keep.sum()} thermo rows after t = {a.skip_time}: run longer")
    d = data[keep]
    kT = d["temperature"].mean()
    z_series = d["pressure"] / (d["density"] * d["temperature"])
    z = z_series.mean()
    z_err = block_error(z_series)
    eta = a.packing_fraction
    bh = math.gamma(1 - 1 / a.n)
    eta_bh = eta * bh**3
    print(f"soft spheres n = {a.n:g}, eta = {eta:g}: <kT> = {kT:.4f}, {len(d)} samples")
    print(f"  measured            Z = {z:.3f} +- {z_err:.3f}")
    print(f"  Carnahan-Starling   Z = {carnahan_starling(eta):.3f} at the nominal eta = {eta:.4f}")
    print(f"  Carnahan-Starling   Z = {carnahan_starling(eta_bh):.3f} at the Barker-Henderson "
          f"eta = {eta_bh:.4f} (d/sigma = {bh:.4f})")


if __name__ == "__main__":
    main()
