#!/usr/bin/python3
"""Reads validation/compare_shapes/run.sh's outputs and writes results.csv, rdf.png and
mobility.png (next to this script, or into the folder given second).

Usage: analyse.py WORK [OUT]
D: the slope of the centre-of-mass MSD (one time origin, after equilibration) over lags from
25% to 100% of the run, /6; its error is the standard error of the slopes over the three
quarters [25,50], [50,75], [75,100]% (a rough error bar: lags of one origin are correlated).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def diffusion(msd):
    lag, m = msd["lag"], msd["msd"]
    t = lag[-1]
    window = lag >= 0.25 * t
    d = np.polyfit(lag[window], m[window], 1)[0] / 6.0
    parts = []
    for lo, hi in ((0.25, 0.5), (0.5, 0.75), (0.75, 1.0)):
        w = (lag >= lo * t) & (lag <= hi * t)
        parts.append(np.polyfit(lag[w], m[w], 1)[0] / 6.0)
    return d, np.std(parts, ddof=1) / math.sqrt(len(parts))


def edge_of(work, name):
    """The cube edge written in the run's input (make_inputs.py)."""
    with open(os.path.join(work, "inputs", f"{name}.toml")) as f:
        for line in f:
            if line.startswith("edge ="):
                return float(line.split("=")[1])
    return 1.0


def main():
    work = sys.argv[1]
    out = sys.argv[2] if len(sys.argv) > 2 else os.path.dirname(os.path.abspath(__file__))
    runs = ([("hard", "hard cubes, edge a (event-driven)"),
             ("hard_extent_n3", "hard cubes, edge 2 N r_c of N = 3"),
             ("hard_b2_n3", "hard cubes, B2 of N = 3")] +
            [(f"soft_n{n}", f"N = {n}") for n in (2, 3, 4, 5)] +
            [(f"hard_b2_n{n}", None) for n in (2, 4, 5)])
    results = []
    d = {}
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, label in runs:
        folder = os.path.join(work, name)
        if not os.path.isdir(folder):
            continue
        hard = name.startswith("hard")
        rdf = read(os.path.join(folder, "rdf.csv" if hard else "body_rdf.csv"))
        if name != "hard" and hard:  # its r is in units of its own edge: back to a = 1
            rdf["r_over_length"] = rdf["r_over_length"] * edge_of(work, name)
        msd = read(os.path.join(folder, "msd.csv" if hard else "body_msd.csv"))
        thermo = read(os.path.join(folder, "thermo.csv"))
        late = thermo["time"] >= thermo["time"][-1] * 0.25 + thermo["time"][0] * 0.75
        d[name] = diffusion(msd)
        style = (dict(color="k", lw=2) if name == "hard" else
                 dict(color="k", lw=1.5, ls="--") if name == "hard_extent_n3" else
                 dict(color="0.45", lw=1.5, ls=":") if hard else dict(lw=1))
        if label:
            ax.plot(rdf["r_over_length"], rdf["g"], label=label, **style)
        peak = int(np.argmax(rdf["g"]))
        results.append((name, "D", *d[name]))
        results.append((name, "g(r) first peak height", rdf["g"][peak], float("nan")))
        results.append((name, "g(r) first peak r/a", rdf["r_over_length"][peak], float("nan")))
        for col in ("temperature_translational", "temperature_rotational"):
            if col in thermo:
                results.append((name, col, thermo[col][late].mean(), float("nan")))
        z = thermo.get("compressibility_factor")
        if z is not None:
            results.append((name, "Z (collision virial)", z[late].mean(),
                            z[late].std(ddof=1) / math.sqrt(late.sum())))
        else:
            rho = thermo["density"][late].mean()
            results.append((name, "Z = P / (rho kT)",
                            (thermo["pressure"][late] / (rho * thermo["temperature"][late])).mean(),
                            float("nan")))
    ax.set_xlabel("r / a (centres of mass)")
    ax.set_ylabel("g(r)")
    ax.set_title("216 cubes: hard polyhedra and N^3 fused soft spheres")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "rdf.png"), dpi=110)

    if "hard" in d:
        dh, eh = d["hard"]
        ns, ratio, err = [], [], []
        for n in (2, 3, 4, 5):
            key = f"soft_n{n}"
            if key not in d:
                continue
            dn, en = d[key]
            ns.append(n)
            ratio.append(dn / dh)
            err.append(dn / dh * math.hypot(en / dn, eh / dh))
            results.append((key, "relative mobility D(N) / D(hard)", ratio[-1], err[-1]))
        if "hard_extent_n3" in d and "soft_n3" in d:
            de, ee = d["hard_extent_n3"]
            dn, en = d["soft_n3"]
            results.append(("soft_n3", "D(N = 3) / D(hard cubes of edge 2 N r_c)", dn / de,
                            dn / de * math.hypot(en / dn, ee / de)))
        # At equal effective size: each N against hard cubes with its second virial coefficient.
        nb, ratio_b, err_b = [], [], []
        for n in (2, 3, 4, 5):
            key, ref = f"soft_n{n}", f"hard_b2_n{n}"
            if key not in d or ref not in d:
                continue
            (dn, en), (db, eb) = d[key], d[ref]
            nb.append(n)
            ratio_b.append(dn / db)
            err_b.append(dn / db * math.hypot(en / dn, eb / db))
            results.append((key, "D(N) / D(hard cubes of equal B2)", ratio_b[-1], err_b[-1]))
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.errorbar(ns, ratio, yerr=err, marker="o", capsize=4, label="hard cubes of edge a")
        if nb:
            ax.errorbar([n + 0.05 for n in nb], ratio_b, yerr=err_b, marker="s", capsize=4,
                        label="hard cubes of equal B2")
            ax.legend()
        ax.axhline(1.0, color="k", lw=0.8, ls="--")
        ax.set_xlabel("spheres per cube edge N")
        ax.set_ylabel("D(N) / D(hard cubes)")
        ax.set_title("relative mobility")
        ax.set_xticks(ns)
        fig.tight_layout()
        fig.savefig(os.path.join(out, "mobility.png"), dpi=110)

    with open(os.path.join(out, "results.csv"), "w") as f:
        f.write("run,quantity,value,standard_error\n")
        for run, q, v, e in results:
            f.write(f"{run},{q},{v:.6g},{e:.2g}\n")
    for run, q, v, e in results:
        print(f"{run:8s} {q:40s} {v:.5g} +- {e:.2g}")


if __name__ == "__main__":
    main()
