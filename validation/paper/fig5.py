#!/usr/bin/python3
"""The paper's Fig. 5 from the compaction runs of fig5.sh, and the test of its trend.

Reads WORK/{s1,s2}_mu<k>_<s>_seed<n>/ (each measured by validation/dem_compaction/analyse.py's
measure(): the contact-number histogram of the slab after settling, GC, and after compaction,
UC, and <Z> and phi at both). Per stage and friction pair it tests the paper's trend "S1
favours more contacts than S2": d = <Z>(S1) - <Z>(S2), the means over the seeds, against its
standard error (Welch: SE^2 = s1^2/n1 + s2^2/n2, the seed-to-seed scatter), with the
two-sided 95% Student t quantile of Welch's degrees of freedom:
  PASS  d > t SE   (S1 has more contacts, resolved)
  FAIL  d < -t SE  (S2 has more, resolved: the paper's trend is contradicted)
  SAME  |d| <= t SE (not resolved at these seeds)
Writes OUT/fig5.png, fig5.csv (that table), fig5_hist.csv (the histograms: mean fraction of
grains with z contacts and its standard error over the seeds) and fig5_runs.csv (every run's
numbers). In full mode it exits 1 if any row is FAIL; in quick mode it only prints.
Usage: fig5.py WORK OUT quick|full PREFIX SEEDS YOUNG "MU_K MU_S" ...  (runs: WORK/PREFIX<run>)
"""
import csv
import math
import os
import sys
import tomllib

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..",
                                "dem_compaction"))
import analyse as compaction  # noqa: E402  (validation/dem_compaction/analyse.py)

STAGES = (("GC", "settled_histogram", "z_settled", "phi_settled", "after settling"),
          ("UC", "compacted_histogram", "z_compacted", "phi_compacted", "after compaction"))
SAMPLES = ("s1", "s2")
# Two-sided 95% quantiles of Student's t, by degrees of freedom (1..30; above: 1.96 limit).
T975 = (12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179,
        2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
        2.060, 2.056, 2.052, 2.048, 2.045, 2.042)


def t_quantile(df):
    """The 95% two-sided t quantile at df (rounded down: conservative), 1.96 for large df."""
    k = int(math.floor(df))
    return T975[max(k, 1) - 1] if k <= len(T975) else 1.96


def welch(a, b):
    """Mean difference a - b, its standard error, t, Welch's degrees of freedom."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    se = math.sqrt(va + vb)
    d = a.mean() - b.mean()
    if se == 0.0:
        return d, 0.0, math.copysign(math.inf, d) if d else 0.0, math.inf
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1)) if va * vb else \
        (len(a) - 1 if va else len(b) - 1)
    return d, se, d / se, df


def verdict(t, df):
    crit = t_quantile(df)
    return ("PASS" if t > crit else "FAIL" if t < -crit else "SAME"), crit


def fractions(hist, zmax):
    z, n = hist
    f = np.zeros(zmax + 1)
    f[z.astype(int)] = n / n.sum()
    return f


def main():
    work, out, mode, prefix, seeds, young = sys.argv[1:7]
    pairs = [tuple(p.split()) for p in sys.argv[7:]]
    seeds, young = int(seeds), float(young)
    runs = {}
    run_rows = []
    for mu_k, mu_s in pairs:
        for sample in SAMPLES:
            for s in range(1, seeds + 1):
                name = f"{prefix}{sample}_mu{mu_k}_{mu_s}_seed{50 + s}"
                m = compaction.measure(os.path.join(work, name))
                runs.setdefault((sample, mu_k, mu_s), []).append(m)
                run_rows.append({"sample": sample, "mu_k": mu_k, "mu_s": mu_s,
                                 "seed": 50 + s, **m["row"]})
    zmax = max(int(h[0].max()) for ms in runs.values() for m in ms
               for h in (m["settled_histogram"], m["compacted_histogram"]))
    zs = np.arange(zmax + 1)
    fig, axes = plt.subplots(2, len(pairs), figsize=(5.2 * len(pairs), 7.5), squeeze=False)
    table, hist_rows = [], []
    for j, (mu_k, mu_s) in enumerate(pairs):
        for i, (stage, hkey, zkey, phikey, words) in enumerate(STAGES):
            ax = axes[i][j]
            zbar = {}
            for k, sample in enumerate(SAMPLES):
                ms = runs[(sample, mu_k, mu_s)]
                f = np.array([fractions(m[hkey], zmax) for m in ms])
                mean, se = f.mean(axis=0), f.std(axis=0, ddof=1) / math.sqrt(len(ms))
                zvals = [m["row"][zkey] for m in ms]
                zbar[sample] = zvals
                for z in zs:
                    hist_rows.append({"stage": stage, "sample": sample.upper(), "mu_k": mu_k,
                                      "mu_s": mu_s, "z": int(z), "fraction": mean[z],
                                      "fraction_se": se[z], "seeds": len(ms)})
                zm, zse = np.mean(zvals), np.std(zvals, ddof=1) / math.sqrt(len(zvals))
                label = "S1: all E" if sample == "s1" else "S2: half E, half 3E"
                ax.bar(zs + (k - 0.5) * 0.4, mean, 0.4, yerr=se, capsize=2,
                       label=f"{label} ({mu_k}, {mu_s}): <Z> = {zm:.2f} ± {zse:.2f}")
            d, se, t, df = welch(zbar["s1"], zbar["s2"])
            v, crit = verdict(t, df)
            table.append({
                "stage": stage, "mu_k": mu_k, "mu_s": mu_s, "seeds": seeds,
                "z_s1": np.mean(zbar["s1"]),
                "se_s1": np.std(zbar["s1"], ddof=1) / math.sqrt(len(zbar["s1"])),
                "z_s2": np.mean(zbar["s2"]),
                "se_s2": np.std(zbar["s2"], ddof=1) / math.sqrt(len(zbar["s2"])),
                "diff_s1_minus_s2": d, "se_diff": se, "t": t, "welch_df": df, "t_crit": crit,
                "verdict": v,
                "phi_s1": np.mean([m["row"][phikey] for m in runs[("s1", mu_k, mu_s)]]),
                "phi_s2": np.mean([m["row"][phikey] for m in runs[("s2", mu_k, mu_s)]]),
            })
            ax.set_title(f"{stage} ({words}), (mu_k, mu_s) = ({mu_k}, {mu_s}): {v}",
                         fontsize=9)
            ax.set_xlabel("contacts per grain")
            ax.set_ylabel(f"fraction of grains (mean of {seeds} seeds ± SE)")
            ax.legend(fontsize=7)
    moduli = f"E = {young / 1e6:.0f} MPa and {3 * young / 1e6:.0f} MPa"
    first = os.path.join(work, f"{prefix}s1_mu{pairs[0][0]}_{pairs[0][1]}_seed51", "input.toml")
    grains = tomllib.load(open(first, "rb"))["particles"]["count"]
    head = f"TOY (--quick): {grains} grains" if mode == "quick" else f"{grains} grains"
    fig.suptitle(f"Fig. 5: contacts per grain, S1 against S2, {head}, {moduli}", fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "fig5.png"), dpi=120)
    for path, rows in (("fig5.csv", table), ("fig5_hist.csv", hist_rows),
                       ("fig5_runs.csv", run_rows)):
        write_rows(os.path.join(out, path), rows)
    print(f"{'stage':5} {'(mu_k, mu_s)':13} {'<Z> S1':>14} {'<Z> S2':>14} {'S1 - S2':>16} "
          f"{'t':>6} {'t_crit':>6}  verdict")
    for r in table:
        print(f"{r['stage']:5} ({r['mu_k']}, {r['mu_s']})    {r['z_s1']:7.3f} ± {r['se_s1']:.3f}"
              f" {r['z_s2']:7.3f} ± {r['se_s2']:.3f} {r['diff_s1_minus_s2']:+8.3f} ± "
              f"{r['se_diff']:.3f} {r['t']:6.2f} {r['t_crit']:6.2f}  {r['verdict']}")
    fails = [r for r in table if r["verdict"] == "FAIL"]
    if fails and mode == "full":
        print(f"fig5.py: FAIL: S2 has resolved more contacts than S1 in {len(fails)} of "
              f"{len(table)} cases", file=sys.stderr)
        sys.exit(1)
    if mode == "quick":
        print("fig5.py: --quick: toy statistics, the verdicts are not asserted")


def write_rows(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.5g}" if isinstance(v, float) else v) for k, v in r.items()})


if __name__ == "__main__":
    main()
