#!/usr/bin/python3
"""Fig. 6 of the seed paper from validation/paper/fig6.sh's runs: centre-of-mass g(r) of hard
cubes (solid), N = 3 fused-sphere cubes (dotted) and hard cubes of the N = 3 cube's second
virial coefficient (grey), r in units of the nominal edge a, each the mean over seeds with a
band of +- one standard error over the seeds.

Usage: fig6.py WORK OUT [--mode quick|full] [--seeds 1,2]
Writes OUT/fig6.png, OUT/fig6.csv (r, then g and its error per system) and OUT/fig6_peaks.csv
(per system: first-peak height and position, and the r where g first reaches 1 -- the rising
edge, where the paper sees the fused-sphere curve "shifted to the left"). The paper's claim
that the first peak is higher for the N = 3 cubes than for hard cubes is asserted in --full
(exit 1 unless higher by more than two standard errors); the shift is reported, not asserted.
"""
import argparse
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "compare_shapes"))
from analyse import edge_of, read  # noqa: E402

SYSTEMS = (("hard", "hard cubes, edge a", dict(color="k", lw=1.8)),
           ("soft_n3", "N = 3 fused-sphere cubes", dict(color="C0", lw=1.8, ls=":")),
           ("hard_b2_n3", "hard cubes of N = 3's B2 (edge 1.052 a)",
            dict(color="0.5", lw=1.2, ls="--")))


def features(r, g):
    """First-peak height and position, and the r where g first reaches 1 (linear between
    bins)."""
    peak = int(np.argmax(g))
    k = int(np.argmax(g >= 1.0))
    edge = r[k - 1] + (1.0 - g[k - 1]) * (r[k] - r[k - 1]) / (g[k] - g[k - 1]) if k > 0 else r[0]
    return g[peak], r[peak], edge


def mean_se(values):
    v = np.asarray(values, dtype=float)
    se = v.std(ddof=1, axis=0) / math.sqrt(len(v)) if len(v) > 1 else np.full(v.shape[1:], np.nan)
    return v.mean(axis=0), se


def main():
    p = argparse.ArgumentParser()
    p.add_argument("work")
    p.add_argument("out")
    p.add_argument("--mode", default="full", choices=("quick", "full"))
    p.add_argument("--seeds", default="1,2,3,4")
    a = p.parse_args()
    os.makedirs(a.out, exist_ok=True)
    seeds = [int(s) for s in a.seeds.split(",")]
    curves, table, count = {}, {}, None
    for name, _, _ in SYSTEMS:
        gs, feats = [], []
        r = None
        for s in seeds:
            seed_dir = os.path.join(a.work, f"seed{s}")
            folder = os.path.join(seed_dir, name)
            if not os.path.exists(os.path.join(folder, "done")):
                continue
            rdf = read(os.path.join(folder, "body_rdf.csv" if name == "soft_n3" else "rdf.csv"))
            # A hard cube's r is in units of its own edge: back to the nominal edge a = 1.
            r = rdf["r_over_length"] * (edge_of(seed_dir, name) if name.startswith("hard") else 1)
            gs.append(rdf["g"])
            feats.append(features(r, rdf["g"]))
            with open(os.path.join(seed_dir, "inputs", f"{name}.toml")) as f:
                count = next(int(x.split("=")[1]) for x in f if x.startswith("count ="))
        if gs:
            curves[name] = (r, *mean_se(gs), len(gs))
            table[name] = (mean_se(feats), len(gs))
    if "hard" not in curves or "soft_n3" not in curves:
        raise SystemExit(f"fig6.py: no finished hard and soft_n3 runs in {a.work}")

    r0 = curves["hard"][0]
    with open(os.path.join(a.out, "fig6.csv"), "w") as f:
        names = list(curves)
        f.write("r_over_a," + ",".join(f"g_{n},se_{n}" for n in names) + "\n")
        for i, r in enumerate(r0):
            f.write(f"{r:.5g}," + ",".join(
                f"{curves[n][1][i]:.5g},{curves[n][2][i]:.3g}" for n in names) + "\n")
    with open(os.path.join(a.out, "fig6_peaks.csv"), "w") as f:
        f.write("system,seeds,first_peak_height,se,first_peak_r_over_a,se,"
                "r_where_g_reaches_1,se\n")
        for name, ((m, se), n) in table.items():
            f.write(f"{name},{n}," + ",".join(f"{x:.4g},{e:.2g}" for x, e in zip(m, se)) + "\n")
            print(f"{name:11s} ({n} seeds): first peak {m[0]:.3f} +- {se[0]:.3f} at r/a = "
                  f"{m[1]:.3f} +- {se[1]:.3f}; g = 1 first at r/a = {m[2]:.4f} +- {se[2]:.4f}")

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, label, style in SYSTEMS:
        if name not in curves:
            continue
        r, g, se, n = curves[name]
        ax.plot(r, g, label=f"{label} ({n} seeds)", **style)
        if n > 1:
            ax.fill_between(r, g - se, g + se, color=style["color"], alpha=0.25, lw=0)
    ax.axhline(1.0, color="k", lw=0.5)
    ax.set_xlabel("r / a (centres of mass, a = the nominal cube edge)")
    ax.set_ylabel("g(r)")
    ax.set_title(f"{count} cubes at packing fraction 0.30; bands: +- 1 standard error over seeds"
                 + (" (quick toy)" if a.mode == "quick" else ""), fontsize=9)
    ax.set_xlim(0.8, 2.5)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig6.png"), dpi=120)

    (hm, hse), _ = table["hard"]
    (sm, sse), _ = table["soft_n3"]
    diff, err = sm[0] - hm[0], math.hypot(hse[0], sse[0])
    higher = diff > 2 * err
    print(f"claim 'first peak higher for N = 3': {sm[0]:.3f} vs {hm[0]:.3f}, difference "
          f"{diff:+.3f} +- {err:.3f}: {'AGREES' if higher else 'NOT SHOWN'}")
    shift, serr = sm[2] - hm[2], math.hypot(hse[2], sse[2])
    print(f"claim 'N = 3 curve shifted to the left': rising edge of N = 3 minus hard = "
          f"{shift:+.4f} +- {serr:.4f} a: "
          f"{'agrees (left)' if shift < -2 * serr else 'differs (right)' if shift > 2 * serr else 'no shift resolved'}")
    if not higher:
        if a.mode == "full":
            print("fig6.py: FAIL: the first peak of the N = 3 cubes is not higher than the hard "
                  "cubes' by two standard errors")
            sys.exit(1)
        print("fig6.py: (quick) the claim is not resolved by the toy run")


if __name__ == "__main__":
    main()
