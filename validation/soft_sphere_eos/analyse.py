#!/usr/bin/python3
"""Soft-sphere equation of state from the runs of run.sh: Z = P/(rho kT) with block-average
errors, compared with Carnahan-Starling at the nominal packing fraction and at the
Barker-Henderson one; writes results.csv, eos.png (Z vs eta, deviation vs n) and fluid.png
(MSD and g(r) of the densest states, to show they are fluids, not crystals).

  analyse.py --work DIR --out DIR

Z is taken as 1 + <P - P_kin>/(rho <T>) with P_kin = 2 KE / (3 V): the thermo pressure counts
the kinetic term with all 3N degrees of freedom while T uses 3N - 3, which would bias Z by
-1/N. The truncation at r_c is corrected with the tail g = 1 beyond r_c:
Z_tail = (2 pi / 3) rho n sigma^n r_c^(3-n) / ((n - 3) kT). The NVE runs keep <T> within
0.6% of 1; since a soft sphere's Z depends only on rho (eps/kT)^(3/n), the measured Z is that
of the kT = 1 fluid at eta_eff = eta <T>^(-3/n), and both Carnahan-Starling values are taken
there (CS at eta_eff, and at eta_BH = eta_eff Gamma(1 - 1/n)^3).
"""

import argparse
import csv
import math
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.ticker  # noqa: E402
import numpy as np  # noqa: E402

N_BLOCKS = 20  # blocks of 1.5 time units for 30 time units of sampling


def carnahan_starling(eta):
    return (1 + eta + eta**2 - eta**3) / (1 - eta) ** 3


def bh_diameter(n, kT):
    """Barker-Henderson d = int_0^inf (1 - exp(-U/kT)) dr = sigma (eps/kT)^(1/n) Gamma(1 - 1/n)."""
    return kT ** (-1.0 / n) * math.gamma(1 - 1.0 / n)


def block_average(series, n_blocks=N_BLOCKS):
    per = len(series) // n_blocks
    blocks = np.asarray(series[: per * n_blocks]).reshape(n_blocks, per).mean(axis=1)
    return blocks.mean(), blocks.std(ddof=1) / math.sqrt(n_blocks)


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"analyse.py: {path} has no rows")
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def toml_value(text, key):
    m = re.search(rf"^{key}\s*=\s*([^\s#]+)", text, re.M)
    if not m:
        sys.exit(f"analyse.py: no '{key}' in the input")
    return m.group(1).strip('"')


def analyse_point(d):
    sample = (d / "sample.toml").read_text()
    n = float(toml_value(sample, "n"))
    cutoff = float(toml_value(sample, "cutoff"))
    melt = (d / "melt.toml").read_text()
    eta = float(toml_value(melt, "packing_fraction"))
    count = int(toml_value(melt, "count"))
    th = read_csv(d / "thermo.csv")
    rho = th["density"][0]
    volume = count / rho
    t_mean = th["temperature"].mean()
    p_config = th["pressure"] - 2.0 * th["kinetic_energy"] / (3.0 * volume)
    pc_mean, pc_err = block_average(p_config)
    _, pc_err_half = block_average(p_config, N_BLOCKS // 2)
    z_tail = (2 * math.pi / 3) * rho * n * cutoff ** (3 - n) / ((n - 3) * t_mean)
    z = 1 + pc_mean / (rho * t_mean) + z_tail
    z_err = pc_err / (rho * t_mean)
    # For U ~ r^-n only rho (eps/kT)^(3/n) matters: the state run at <T> is the kT = 1 state at
    # eta_eff, within 0.15% of eta (NVE keeps <T> within 0.6% of 1).
    eta_eff = eta * t_mean ** (-3.0 / n)
    eta_bh = eta_eff * bh_diameter(n, 1.0) ** 3  # = eta (d(<T>)/sigma)^3
    z_cs, z_cs_bh = carnahan_starling(eta_eff), carnahan_starling(eta_bh)
    e = th["total_energy"]
    msd = read_csv(d / "msd.csv")
    # Diffusion from the second half of the MSD (MSD = 6 D t + c there if it is a fluid).
    half = msd["lag"] >= 0.5 * msd["lag"][-1]
    slope = np.polyfit(msd["lag"][half], msd["msd"][half], 1)[0]
    return {
        "n": int(n),
        "eta": eta,
        "Z": z,
        "err": z_err,
        "Z_CS_eta": z_cs,
        "Z_CS_eta_BH": z_cs_bh,
        "dev_CS_eta_pct": 100 * (z / z_cs - 1),
        "dev_CS_eta_BH_pct": 100 * (z / z_cs_bh - 1),
        "err_pct": 100 * z_err / z,
        "eta_BH": eta_bh,
        "T_mean": t_mean,
        "eta_eff": eta_eff,
        "Z_tail": z_tail,
        "err_10_blocks": pc_err_half / (rho * t_mean),
        "energy_drift_per_particle": (e[-1] - e[0]) / count,
        "msd_end": msd["msd"][-1],
        "D": slope / 6.0,
        "sample_time": th["time"][-1] - th["time"][0],
    }


def write_results(results, path):
    keys = list(results[0])
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for r in results:
            w.writerow([r[k] if isinstance(r[k], int) else f"{r[k]:.6g}" for k in keys])


def plot_eos(results, path):
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.4))
    colours = {12: "tab:blue", 25: "tab:orange", 50: "tab:green"}
    etas = np.linspace(0.18, 0.47, 200)
    ax.plot(etas, carnahan_starling(etas), "k-", lw=1.2, label="CS($\\eta$)")
    for n in sorted({r["n"] for r in results}):
        rs = [r for r in results if r["n"] == n]
        c = colours.get(n, None)
        ax.errorbar([r["eta"] for r in rs], [r["Z"] for r in rs], yerr=[r["err"] for r in rs],
                    fmt="o", color=c, ms=5, capsize=2, label=f"MD n = {n}")
        d3 = bh_diameter(n, 1.0) ** 3
        ax.plot(etas, carnahan_starling(etas * d3), "--", color=c, lw=1,
                label=f"CS($\\eta_{{BH}}$), n = {n}")
    ax.set_xlabel("$\\eta = \\pi \\rho \\sigma^3 / 6$")
    ax.set_ylabel("$Z = P / \\rho k T$")
    ax.set_title("Soft spheres $U = \\epsilon(\\sigma/r)^n$, $kT = \\epsilon$")
    ax.legend(fontsize=7.5)
    ax.grid(alpha=0.3)

    markers = {0.2: "o", 0.3: "s", 0.4: "^", 0.45: "D"}
    for eta in sorted({r["eta"] for r in results}):
        rs = sorted([r for r in results if r["eta"] == eta], key=lambda r: r["n"])
        ns = [r["n"] for r in rs]
        m = markers.get(eta, "o")
        bx.errorbar(ns, [r["dev_CS_eta_BH_pct"] for r in rs], yerr=[r["err_pct"] for r in rs],
                    fmt=m + "-", ms=5, capsize=2, label=f"vs CS($\\eta_{{BH}}$), $\\eta$ = {eta}")
        bx.plot(ns, [r["dev_CS_eta_pct"] for r in rs], m + ":", ms=4, mfc="none", color="grey")
    bx.plot([], [], "o:", color="grey", mfc="none", label="vs CS($\\eta$) (grey)")
    bx.axhline(0, color="k", lw=0.8)
    bx.set_xscale("log")
    bx.set_xticks([12, 25, 50])
    bx.set_xticklabels(["12", "25", "50"])
    bx.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    bx.set_xlabel("n")
    bx.set_ylabel("100 (Z / Z$_{CS}$ - 1)  [%]")
    bx.set_title("Deviation from Carnahan-Starling")
    bx.legend(fontsize=7.5)
    bx.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def plot_fluid(work, results, path):
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.0))
    for r in results:
        if r["eta"] != max(x["eta"] for x in results):
            continue
        d = work / f"n{r['n']}_eta{r['eta']:.2f}"
        msd = read_csv(d / "msd.csv")
        ax.plot(msd["lag"], msd["msd"], label=f"n = {r['n']}, D = {r['D']:.3g}")
        rdf = read_csv(d / "rdf.csv")
        bx.plot(rdf["r"], rdf["g_total"], lw=1, label=f"n = {r['n']}")
    eta = max(x["eta"] for x in results)
    ax.set_xlabel("t")
    ax.set_ylabel("MSD [$\\sigma^2$]")
    ax.set_title(f"MSD during sampling, $\\eta$ = {eta} (linear: a fluid)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    bx.set_xlabel("r / $\\sigma$")
    bx.set_ylabel("g(r)")
    bx.set_title(f"g(r), $\\eta$ = {eta} (no crystal peaks)")
    bx.legend(fontsize=8)
    bx.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def markdown_table(results):
    lines = [
        "| n | η | ⟨kT⟩ | Z | ± | η_eff | Z_CS(η_eff) | dev % | η_BH | Z_CS(η_BH) | dev % | MSD(t=30) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| {r['n']} | {r['eta']:.2f} | {r['T_mean']:.4f} | {r['Z']:.4f} | {r['err']:.4f} | "
            f"{r['eta_eff']:.4f} | {r['Z_CS_eta']:.4f} | {r['dev_CS_eta_pct']:+.2f} | "
            f"{r['eta_BH']:.4f} | {r['Z_CS_eta_BH']:.4f} | {r['dev_CS_eta_BH_pct']:+.2f} | "
            f"{r['msd_end']:.1f} |")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--work", required=True, type=pathlib.Path, help="run.sh's WORK directory")
    ap.add_argument("--out", required=True, type=pathlib.Path, help="where results go")
    args = ap.parse_args()
    dirs = sorted(args.work.glob("n*_eta*"), key=lambda p: (int(p.name[1:].split("_")[0]), p.name))
    if not dirs:
        sys.exit(f"analyse.py: no n*_eta* run directories in {args.work}")
    results = [analyse_point(d) for d in dirs if (d / "thermo.csv").exists()]
    write_results(results, args.out / "results.csv")
    plot_eos(results, args.out / "eos.png")
    plot_fluid(args.work, results, args.out / "fluid.png")
    print(markdown_table(results))
    not_fluid = [r for r in results if r["msd_end"] < 1.0]
    for r in not_fluid:
        print(f"WARNING: n = {r['n']}, eta = {r['eta']}: MSD after the run is only "
              f"{r['msd_end']:.3f} sigma^2 — not a fluid?", file=sys.stderr)
    for r in results:
        ratio = r["err_10_blocks"] / r["err"] if r["err"] > 0 else float("nan")
        if not 0.6 < ratio < 1.6:
            print(f"note: n = {r['n']}, eta = {r['eta']}: block error changes by {ratio:.2f} "
                  "between 20 and 10 blocks", file=sys.stderr)
    return 1 if not_fluid else 0


if __name__ == "__main__":
    sys.exit(main())
