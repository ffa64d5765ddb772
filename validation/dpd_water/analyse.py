#!/usr/bin/python3
"""Analysis of validation/dpd_water/run.sh: T and p (block averages) of both runs, the
self-diffusion coefficient from the MSD (Einstein, MSD = 6 D t over the example's fit window),
results.csv and msd.png. Usage: analyse.py WORK_DIR OUT_DIR (run.sh calls it)."""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

GAMMA, RHO, KT, RC = 4.5, 3.0, 1.0, 1.0
D_IDEAL = 45 * KT / (2 * math.pi * GAMMA * RHO * RC ** 3)  # kinetic theory, a = 0: 0.5305
FIT = (20.0, 190.0)  # examples/dpd_water.toml fit_start, fit_end
SKIP = 20.0          # time units of equilibration left out of T and p


def read(path):
    rows = list(csv.DictReader(open(path)))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def block(series, n_blocks=10):
    per = len(series) // n_blocks
    means = np.array([series[b * per:(b + 1) * per].mean() for b in range(n_blocks)])
    return means.mean(), means.std(ddof=1) / math.sqrt(n_blocks)


def thermo_summary(path):
    t = read(path)
    keep = t["time"] >= SKIP
    return block(t["temperature"][keep]), block(t["pressure"][keep]), int(keep.sum())


def main():
    work, out = sys.argv[1], sys.argv[2]
    rows = []
    for label, sub in (("lambda 0.65", "lambda065"), ("lambda 0.5", "lambda05")):
        (tm, te), (pm, pe), n = thermo_summary(os.path.join(work, sub, "thermo.csv"))
        print(f"{label}: T = {tm:.4f} +- {te:.4f}, p = {pm:.3f} +- {pe:.3f} "
              f"({n} thermo rows from t = {SKIP}, 10 blocks)")
        rows += [(f"T {label}", tm, te), (f"p {label}", pm, pe)]

    msd = read(os.path.join(work, "lambda065", "msd.csv"))
    lag, m = msd["lag"], msd["msd"]
    sel = (lag >= FIT[0]) & (lag <= FIT[1])
    slope, intercept = np.polyfit(lag[sel], m[sel], 1)
    d = slope / 6
    # Error scale: D from the two halves of the window (single time origin: the MSD points are
    # strongly correlated, so the least-squares error would be far too small).
    mid = 0.5 * (FIT[0] + FIT[1])
    halves = []
    for lo, hi in ((FIT[0], mid), (mid, FIT[1])):
        s = (lag >= lo) & (lag <= hi)
        halves.append(np.polyfit(lag[s], m[s], 1)[0] / 6)
    # Statistical error: with one time origin each bead's displacement over the window is one
    # sample of a Gaussian with variance MSD/3 per axis, so the MSD of N beads has relative
    # error sqrt(2 / (3 N)) (1.3% at N = 4000); the halves only show the window does not matter.
    n_beads = 4000
    d_err = d * math.sqrt(2.0 / (3.0 * n_beads))
    print(f"D = {d:.4f} +- {d_err:.4f} (halves of the window {halves[0]:.4f}, {halves[1]:.4f}); "
          f"kinetic-theory ideal gas (a = 0) {D_IDEAL:.4f}: ratio {d / D_IDEAL:.3f}")
    rows += [("D lambda 0.65 (MSD fit 20-190)", d, d_err), ("D ideal gas kinetic theory", D_IDEAL, 0)]
    for name in ("msd_fit.csv",):
        path = os.path.join(work, "lambda065", name)
        if os.path.exists(path):
            print(f"{name} (mesopart's own fit): " + open(path).read().strip().replace("\n", " | "))

    with open(os.path.join(out, "results.csv"), "w") as f:
        f.write("quantity,value,error\n")
        for name, v, e in rows:
            f.write(f"{name},{v:.5f},{e:.5f}\n")

    fig, ax = plt.subplots(figsize=(6, 4.2))
    ax.plot(lag, m, lw=1.5, label="mesopart, DPD water (a = 25), N = 4000")
    tt = np.linspace(0, lag.max(), 50)
    ax.plot(tt, slope * tt + intercept, "--", label=f"fit {FIT[0]:g}-{FIT[1]:g}: D = {d:.3f}")
    ax.plot(tt, 6 * D_IDEAL * tt, ":", label=f"ideal DPD gas (kinetic theory) D = {D_IDEAL:.3f}")
    ax.set_xlabel("t")
    ax.set_ylabel("MSD")
    ax.set_title("Groot-Warren DPD water: rho = 3, gamma = 4.5, dt = 0.04, lambda = 0.65")
    ax.title.set_fontsize(9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "msd.png"), dpi=120)
    print(f"wrote {out}/results.csv, {out}/msd.png")


if __name__ == "__main__":
    main()
