#!/usr/bin/python3
"""Fig. 7 of the seed paper from validation/paper/fig7.sh's runs: the relative mobility
D(N) / D(hard cubes) of N^3 fused-sphere cubes, against hard cubes of the nominal edge and
against hard cubes of equal second virial coefficient.

Usage: fig7.py WORK OUT [--mode quick|full] [--seeds 1,2] [--ns 2,3,4,5] [--t-start 10]
                        [--fit-start 3] [--fit-end 12] [--blocks 4] [--target 0.03]
                        [--mesopart BINARY] [--check-window LO,HI]

Per run (WORK/seed<S>/<name>/trajectory.xyz): D = slope / 6 of the all-origin centre-of-mass
MSD over lags [fit-start, fit-end] (cubes_msd.py), for the whole run after t-start and for
`blocks` disjoint stretches of it. Per system: D is the mean over seeds; its standard error is
the largest of (a) the seeds' standard deviation / sqrt(seeds), (b) the blocks' standard
deviation / sqrt(all blocks) -- (a) is the honest one (independent runs), (b) checks it with
more, if shorter, samples -- and (a) and (b) with the relative scatter pooled over all systems
(pool_errors: two seeds alone give one degree of freedom); all four are printed and written. Ratios carry both errors in
quadrature (the hard-cube D of the nominal edge is shared by the four N: their errors are
correlated). Writes OUT/fig7.png, OUT/fig7.csv (ratios), OUT/fig7_diffusion.csv (D per system
and seed), OUT/fig7_msd.png + OUT/fig7_msd.csv (MSD / 6t against lag, the fit window marked).
Every run's trajectory centres are checked against its own one-origin MSD file, and (with
--mesopart) each hard-cube run's all-origin MSD against `mesopart analyze msd --origins all`
(exit 1 on a mismatch, in both modes). In --full it exits 1 when a ratio's relative error is above
--target.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from cubes_msd import (block_diffusion, centres, check_all_origins,  # noqa: E402
                       check_single_origin, msd_all_origins)


def run_diffusion(folder, t_start, lo, hi, blocks, mesopart):
    """D of the whole run, of its blocks, and the all-origin MSD up to 2 hi; cached in the
    run's folder (reading a fused-sphere trajectory takes seconds to a minute). The centres are
    first checked against the run's own one-origin MSD (check_single_origin)."""
    key = {"t_start": t_start, "fit_start": lo, "fit_end": hi, "blocks": blocks}
    cache = os.path.join(folder, "com_diffusion.json")
    traj = os.path.join(folder, "trajectory.xyz")
    if os.path.exists(cache) and os.path.getmtime(cache) >= os.path.getmtime(traj):
        with open(cache) as f:
            saved = json.load(f)
        if saved["key"] == key:
            return saved
    t, com = centres(traj, t_start)
    own = os.path.join(folder, "msd.csv")
    check_single_origin(t, com, own if os.path.exists(own) else os.path.join(folder, "body_msd.csv"))
    if os.path.exists(own) and mesopart:  # hard cubes: one line per cube, the engine's MSD too
        check_all_origins(mesopart, traj, t, com, 2 * hi,
                          os.path.join(folder, "msd_all_origins.csv"))
    lags, msd = msd_all_origins(t, com, 2 * hi)
    window = (lags >= lo - 1e-9) & (lags <= hi + 1e-9)
    if window.sum() < 3:
        raise SystemExit(f"{traj}: the fit window [{lo}, {hi}] holds fewer than 3 lags")
    d = np.polyfit(lags[window], msd[window], 1)[0] / 6.0
    result = {"key": key, "D": float(d), "blocks": block_diffusion(t, com, lo, hi, blocks),
              "lags": lags.tolist(), "msd": msd.tolist(), "bodies": int(com.shape[1]),
              "span": float(t[-1] - t[0])}
    with open(cache, "w") as f:
        json.dump(result, f)
    return result


def system_diffusion(work, name, seeds, a):
    per_seed = {}
    for s in seeds:
        folder = os.path.join(work, f"seed{s}", name)
        if os.path.exists(os.path.join(folder, "done")):
            per_seed[s] = run_diffusion(folder, a.t_start, a.fit_start, a.fit_end, a.blocks,
                                        a.mesopart)
    if not per_seed:
        return None
    ds = np.array([r["D"] for r in per_seed.values()])
    bl = np.array([b for r in per_seed.values() for b in r["blocks"]])
    se_seed = ds.std(ddof=1) / math.sqrt(len(ds)) if len(ds) > 1 else float("nan")
    se_block = bl.std(ddof=1) / math.sqrt(len(bl)) if len(bl) > 1 else float("nan")
    error = np.nanmax([se_seed, se_block])
    msd = np.mean([r["msd"] for r in per_seed.values()], axis=0)
    # cubes_lib.sh's cost.txt: wall, user, system seconds; user is the one-core cost.
    costs = []
    for s in per_seed:
        path = os.path.join(work, f"seed{s}", name, "cost.txt")
        if os.path.exists(path):
            with open(path) as f:
                costs.append(float(f.read().split()[1]))
    return {"name": name, "D": ds.mean(), "error": error, "se_seed": se_seed,
            "se_block": se_block, "seeds": per_seed,
            "cpu": np.mean(costs) if costs else float("nan"), "lags": np.array(
                next(iter(per_seed.values()))["lags"]), "msd": msd}


def pool_errors(systems, blocks):
    """A system's own error rests on few samples (two seeds: one degree of freedom), and an
    error that came out small by chance would pass for a precise D. The relative scatter of
    one run's D about its system's mean is about the same in every system (same number of
    cubes and run length, similar dynamics), so it is pooled over all systems (their degrees
    of freedom add up), for seeds and for blocks alike, and each system's error is the
    largest of its own two and the two pooled ones scaled to its number of seeds / blocks."""
    def pooled(groups):
        num = sum(float(np.sum((np.asarray(g) / np.mean(g) - 1) ** 2)) for g in groups if len(g) > 1)
        dof = sum(len(g) - 1 for g in groups if len(g) > 1)
        return (math.sqrt(num / dof), dof) if dof else (float("nan"), 0)
    run_rel, run_dof = pooled([[r["D"] for r in s["seeds"].values()] for s in systems.values()])
    block_rel, block_dof = pooled([[b for r in s["seeds"].values() for b in r["blocks"]]
                                   for s in systems.values()])
    for s in systems.values():
        n = len(s["seeds"])
        s["pooled_seed"] = run_rel * s["D"] / math.sqrt(n)
        s["pooled_block"] = block_rel * s["D"] / math.sqrt(n * blocks)
        s["error"] = float(np.nanmax([s["se_seed"], s["se_block"], s["pooled_seed"],
                                      s["pooled_block"]]))
    print(f"pooled relative scatter of one run's D: {100 * run_rel:.1f}% ({run_dof} degrees of "
          f"freedom); of one block's: {100 * block_rel:.1f}% ({block_dof})")
    return run_rel, run_dof, block_rel, block_dof


def window_diffusion(system, lo, hi):
    """Seed mean of D fitted over another lag window [lo, hi] (within 2 fit-end): a check of
    how much D depends on the window."""
    ds = []
    for r in system["seeds"].values():
        lags, msd = np.array(r["lags"]), np.array(r["msd"])
        w = (lags >= lo - 1e-9) & (lags <= hi + 1e-9)
        if w.sum() < 3:
            return float("nan")
        ds.append(np.polyfit(lags[w], msd[w], 1)[0] / 6.0)
    return float(np.mean(ds))


def ratio(num, den):
    r = num["D"] / den["D"]
    return r, r * math.hypot(num["error"] / num["D"], den["error"] / den["D"])


def main():
    p = argparse.ArgumentParser()
    p.add_argument("work")
    p.add_argument("out")
    p.add_argument("--mode", default="full", choices=("quick", "full"))
    p.add_argument("--seeds", default="1,2,3,4")
    p.add_argument("--ns", default="2,3,4,5")
    p.add_argument("--t-start", type=float, default=10.0)
    p.add_argument("--fit-start", type=float, default=3.0)
    p.add_argument("--fit-end", type=float, default=12.0)
    p.add_argument("--blocks", type=int, default=4)
    p.add_argument("--target", type=float, default=0.03)
    p.add_argument("--mesopart", default="", help="binary for the all-origin MSD cross-check")
    p.add_argument("--check-window", default="", help="LO,HI: ratios also from this lag window")
    a = p.parse_args()
    seeds = [int(s) for s in a.seeds.split(",")]
    ns = [int(n) for n in a.ns.split(",")]
    os.makedirs(a.out, exist_ok=True)

    names = ["hard"] + [f"hard_b2_n{n}" for n in ns] + [f"soft_n{n}" for n in ns]
    systems = {}
    for name in names:
        s = system_diffusion(a.work, name, seeds, a)
        if s is not None:
            systems[name] = s
    if "hard" not in systems:
        raise SystemExit(f"fig7.py: no finished hard-cube run in {a.work}")
    pool_errors(systems, a.blocks)

    with open(os.path.join(a.out, "fig7_diffusion.csv"), "w") as f:
        f.write("system,D,standard_error,se_over_seeds,se_over_blocks,se_pooled_seeds,"
                "se_pooled_blocks,seeds,blocks_per_seed,bodies,recorded_time,cpu_s_per_run,"
                "D_per_seed\n")
        for name, s in systems.items():
            first = next(iter(s["seeds"].values()))
            f.write(f"{name},{s['D']:.6g},{s['error']:.3g},{s['se_seed']:.3g},"
                    f"{s['se_block']:.3g},{s['pooled_seed']:.3g},{s['pooled_block']:.3g},"
                    f"{len(s['seeds'])},{a.blocks},{first['bodies']},"
                    f"{first['span']:.6g},{s['cpu']:.4g},"
                    + " ".join(f"{r['D']:.5g}" for r in s["seeds"].values()) + "\n")
            print(f"{name:12s} D = {s['D']:.5f} +- {s['error']:.5f} ({100 * s['error'] / s['D']:.1f}%;"
                  f" seeds {s['se_seed']:.5f}, blocks {s['se_block']:.5f}, pooled "
                  f"{s['pooled_seed']:.5f} / {s['pooled_block']:.5f}; "
                  f"{len(s['seeds'])} seeds: "
                  + ", ".join(f"{r['D']:.4f}" for r in s["seeds"].values()) + ")")

    alt = [float(x) for x in a.check_window.split(",")] if a.check_window else None
    rows = []  # (n, mapping, ratio, error)
    for n in ns:
        soft = systems.get(f"soft_n{n}")
        if soft is None:
            continue
        rows.append((n, "nominal edge", *ratio(soft, systems["hard"])))
        if f"hard_b2_n{n}" in systems:
            rows.append((n, "equal B2", *ratio(soft, systems[f"hard_b2_n{n}"])))
    with open(os.path.join(a.out, "fig7.csv"), "w") as f:
        f.write("N,hard_cubes,relative_mobility,standard_error,relative_error,seeds_soft,"
                "seeds_hard,relative_mobility_check_window\n")
        for n, mapping, r, e in rows:
            ref = "hard" if mapping == "nominal edge" else f"hard_b2_n{n}"
            other = (window_diffusion(systems[f"soft_n{n}"], *alt)
                     / window_diffusion(systems[ref], *alt) if alt else float("nan"))
            f.write(f"{n},{mapping},{r:.5g},{e:.3g},{e / r:.3g},"
                    f"{len(systems[f'soft_n{n}']['seeds'])},{len(systems[ref]['seeds'])},"
                    f"{other:.5g}\n")
            if alt:
                print(f"N = {n}, {mapping}: ratio {r:.4f} over lags [{a.fit_start:g}, "
                      f"{a.fit_end:g}], {other:.4f} over [{alt[0]:g}, {alt[1]:g}]")

    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for mapping, marker, shift in (("nominal edge", "o", -0.04), ("equal B2", "s", 0.04)):
        sel = [r for r in rows if r[1] == mapping]
        if sel:
            label = ("hard cubes of the nominal edge a" if mapping == "nominal edge"
                     else "hard cubes of equal B2 (edge 1.04-1.05 a)")
            ax.errorbar([r[0] + shift for r in sel], [r[2] for r in sel],
                        yerr=[r[3] for r in sel], marker=marker, capsize=4, label=label)
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    first = next(iter(systems["hard"]["seeds"].values()))
    ax.set_xlabel("spheres per cube edge N")
    ax.set_ylabel("D(N) / D(hard cubes)")
    ax.set_title(f"relative mobility, {first['bodies']} cubes, phi = 0.30, t = {first['span']:g};"
                 " bars: 1 standard error" + (" (quick toy)" if a.mode == "quick" else ""),
                 fontsize=9)
    ax.set_xticks(ns)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig7.png"), dpi=120)

    # MSD / 6t against the lag: flat where the motion is diffusive, its level D; the fit window
    # must lie there.
    fig, ax = plt.subplots(figsize=(6, 4.2))
    with open(os.path.join(a.out, "fig7_msd.csv"), "w") as f:
        f.write("system,lag,msd,msd_over_6t\n")
        for name, s in systems.items():
            lag, msd = s["lags"][1:], s["msd"][1:]
            for x, m in zip(lag, msd):
                f.write(f"{name},{x:.6g},{m:.6g},{m / (6 * x):.6g}\n")
            style = dict(color="k", lw=2) if name == "hard" else (
                dict(ls=":", lw=1) if name.startswith("hard") else dict(lw=1.2))
            ax.plot(lag, msd / (6 * lag), label=name, **style)
    ax.axvspan(a.fit_start, a.fit_end, color="0.9")
    ax.set_xlabel("lag t")
    ax.set_ylabel("MSD / 6t (all origins, seed mean)")
    ax.set_title("centre-of-mass MSD; grey: the fit window", fontsize=10)
    ax.legend(fontsize=7, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "fig7_msd.png"), dpi=110)

    failed = False
    for n, mapping, r, e in rows:
        over = e / r > a.target
        failed |= over
        print(f"N = {n} against hard cubes of {mapping:12s}: D(N)/D(hard) = {r:.4f} +- {e:.4f}"
              f" ({100 * e / r:.1f}%{', above the target ' + str(100 * a.target) + '%' if over else ''});"
              f" {abs(r - 1) / e:.1f} sigma from 1")
    for mapping in ("nominal edge", "equal B2"):
        by_n = {r[0]: r for r in rows if r[1] == mapping}
        for n in ns[:-1]:
            if n in by_n and n + 1 in by_n:
                d = by_n[n + 1][2] - by_n[n][2]
                e = math.hypot(by_n[n + 1][3], by_n[n][3])
                print(f"{mapping}: ratio(N = {n + 1}) - ratio(N = {n}) = {d:+.4f} +- {e:.4f}"
                      f" ({abs(d) / e:.1f} sigma)")
    if failed:
        if a.mode == "full":
            print(f"fig7.py: FAIL: a relative error is above the target {a.target}")
            sys.exit(1)
        print("fig7.py: (quick) error bars above the target: expected for a toy run")


if __name__ == "__main__":
    main()
