#!/usr/bin/python3
"""The paper's Figs. 3 and 4 from the four pours of fig3_4.sh.

Reads WORK/{soft,stiff}_{frictional,frictionless}/granular.csv and input.toml; writes to OUT
fig3.png (packing fraction against time), fig4.png (<Z> against time), fig3.csv and fig4.csv
(the curves, one row per run and sample) and fig3_4_settled.csv (per run: E, mu, the time
reached, the end values of validation/dem_pour/analyse.py's settled(): the last 10% of the
run, and phi and <Z> at the last time all four runs reached). It also prints, per material,
how often during the settling the frictionless curve lies below the frictional one: the
paper's sentence "both rho and <Z> were indeed consistently lower throughout the simulation
for the frictionless particles".
Usage: fig3_4.py WORK OUT quick|full [PREFIX]   (the runs are WORK/PREFIX<run>)
"""
import os
import sys
import tomllib

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "dem_pour"))
import analyse as pour  # noqa: E402  (validation/dem_pour/analyse.py)

RUNS = (("stiff_frictional", "3 GPa, mu = 0.5", "C3", "-"),
        ("stiff_frictionless", "3 GPa, mu = 0", "C0", "-"),
        ("soft_frictional", "30 MPa, mu = 0.5", "C3", "--"),
        ("soft_frictionless", "30 MPa, mu = 0", "C0", "--"))


def lower_fraction(a, b, key):
    """Share of the common samples with grains in the slab at which run a lies below run b."""
    n = min(len(a), len(b))
    both = (a["counted"][:n] > 0) & (b["counted"][:n] > 0)
    if not both.any():
        return float("nan")
    return float(np.mean(a[key][:n][both] < b[key][:n][both]))


def main():
    work, out, mode = sys.argv[1], sys.argv[2], sys.argv[3]
    prefix = sys.argv[4] if len(sys.argv) > 4 else ""
    fig3, ax3 = plt.subplots(figsize=(6.4, 4.4))
    fig4, ax4 = plt.subplots(figsize=(6.4, 4.4))
    data, settled_rows, curves3, curves4 = {}, [], [], []
    for name, label, color, style in RUNS:
        d = pour.read(os.path.join(work, prefix + name, "granular.csv"))
        cfg = tomllib.load(open(os.path.join(work, prefix + name, "input.toml"), "rb"))
        mat = cfg["granular"]["material"][0]
        data[name] = d
        pour.plot_run(ax3, ax4, d, label, rattlers=False, color=color, linestyle=style)
        row = pour.settled(d, name)
        settled_rows.append({"run": name, "young_pa": mat["young"], "mu_s": mat["mu_s"],
                             "mu_k": mat["mu_k"], "dt_s": cfg["integrator"]["dt"],
                             "t_end_s": d["time"][-1], **{k: v for k, v in row.items()
                                                         if k != "run"}})
        for i in range(len(d)):
            curves3.append({"run": name, "time_s": d["time"][i],
                            "packing_fraction": d["packing_fraction"][i],
                            "counted": int(d["counted"][i])})
            curves4.append({"run": name, "time_s": d["time"][i],
                            "mean_coordination": d["mean_coordination"][i],
                            "mean_coordination_without_rattlers":
                                d["mean_coordination_without_rattlers"][i]})
    # The runs may end at different times (the 3 GPa pours cost 10x more steps): compare them
    # also at the last sample all four have.
    t_common = min(d["time"][-1] for d in data.values())
    for r in settled_rows:
        d = data[r["run"]]
        i = int(np.argmin(abs(d["time"] - t_common)))
        r.update({"t_common_s": d["time"][i], "phi_at_t_common": d["packing_fraction"][i],
                  "z_at_t_common": d["mean_coordination"][i]})
    slab = "slab z = 0.05-0.2 mm" if mode == "quick" else "slab z = 0.2-0.45 mm"
    size = "TOY (--quick): 50 grains, 6 ms" if mode == "quick" else "1000 grains"
    if mode == "full":
        ax3.axhspan(0.636, 0.640, color="0.85", label="random close packing")
        ax4.axhline(6.0, color="0.6", lw=0.8)
    ax3.set_ylabel(f"packing fraction ({slab})")
    ax4.set_ylabel(f"<Z>, grain-grain contacts ({slab})")
    for ax, fig, n in ((ax3, fig3, 3), (ax4, fig4, 4)):
        ax.set_xlabel("t (ms)")
        ax.legend(fontsize=8)
        ax.set_title(f"Fig. {n}: {size} settling onto a substrate", fontsize=10)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"fig{n}.png"), dpi=120)
    pour.write_rows(os.path.join(out, "fig3.csv"), curves3)
    pour.write_rows(os.path.join(out, "fig4.csv"), curves4)
    pour.write_rows(os.path.join(out, "fig3_4_settled.csv"), settled_rows)
    for r in settled_rows:
        print(f"{r['run']:>19} (E = {r['young_pa']:.0e} Pa, mu = {r['mu_s']}, to t = "
              f"{1e3 * r['t_end_s']:.0f} ms): phi = {r['phi']:.4f} +- {r['phi_std']:.4f}, "
              f"<Z> = {r['z']:.3f} +- {r['z_std']:.3f}, without rattlers "
              f"{r['z_without_rattlers']:.3f}, KE at the end {r['kinetic_energy_end']:.3g} J; "
              f"at t = {1e3 * r['t_common_s']:.0f} ms: phi = {r['phi_at_t_common']:.4f}, "
              f"<Z> = {r['z_at_t_common']:.3f}")
    for material in ("stiff", "soft"):
        a, b = data[f"{material}_frictionless"], data[f"{material}_frictional"]
        print(f"{material}: frictionless below frictional in "
              f"{100 * lower_fraction(a, b, 'packing_fraction'):.0f}% of the samples (phi), "
              f"{100 * lower_fraction(a, b, 'mean_coordination'):.0f}% (<Z>)"
              "   [paper: 'consistently lower throughout' for the frictionless particles]")


if __name__ == "__main__":
    main()
