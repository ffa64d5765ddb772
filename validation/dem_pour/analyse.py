#!/usr/bin/python3
"""Packing fraction and coordination of the two pours (validation/dem_pour/run.sh).

Reads WORK/{frictional,frictionless}/granular.csv (the [analysis.granular] output of
examples/pour*.toml: a slab z = 0.2-0.45 mm inside the final bed), writes OUT/results.csv and
OUT/pour.png. The settled values are the mean (and standard deviation) over the end
of the run (the last 10%). Usage: analyse.py WORK OUT

validation/paper/fig3_4.py imports read(), settled() and plot_run() for the paper's Figs. 3-4
(the same pours at 3 GPa and at 30 MPa), so both measure the same way.
"""
import csv
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# Published values (see ../shared/REFERENCES.md "Packings").
REFERENCES = {
    "frictionless": "phi 0.636-0.640 (random close packing), <Z> -> 6 without rattlers",
    "frictional": "mu = 0.5: phi ~ 0.59, <Z> ~ 4.6 (Silbert et al., PRE 65, 031304 (2002))",
}


def read(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return data


def settled(d, name, late_fraction=0.1):
    """The settled values of one pour: means and standard deviations over the last
    late_fraction of its samples' time span."""
    t = d["time"]
    late = t >= (1.0 - late_fraction) * t[-1]
    phi, z, zr = d["packing_fraction"], d["mean_coordination"], d[
        "mean_coordination_without_rattlers"]
    return {
        "run": name,
        "phi": phi[late].mean(), "phi_std": phi[late].std(),
        "z": z[late].mean(), "z_std": z[late].std(),
        "z_without_rattlers": zr[late].mean(), "z_without_rattlers_std": zr[late].std(),
        "rattler_fraction": (d["rattlers"][late] / np.maximum(d["counted"][late], 1)).mean(),
        "kinetic_energy_end": d["kinetic_energy"][-1],
    }


def plot_run(ax_phi, ax_z, d, label, rattlers=True, **style):
    """phi(t) on ax_phi and <Z>(t) (all grains; and without rattlers, paler) on ax_z, t in ms."""
    t = d["time"] * 1e3
    ax_phi.plot(t, d["packing_fraction"], label=label, **style)
    ax_z.plot(t, d["mean_coordination"], label=f"{label}, all grains", **style)
    if rattlers:
        ax_z.plot(t, d["mean_coordination_without_rattlers"], alpha=0.5,
                  label=f"{label}, rattlers removed", **style)


def write_rows(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.5g}" if isinstance(v, float) else v) for k, v in r.items()})


def main():
    work, out = sys.argv[1], sys.argv[2]
    rows = []
    fig, (ax_phi, ax_z) = plt.subplots(1, 2, figsize=(10, 4))
    for name, style in (("frictionless", "-"), ("frictional", "--")):
        d = read(os.path.join(work, name, "granular.csv"))
        rows.append(dict(settled(d, name), reference=REFERENCES[name]))
        plot_run(ax_phi, ax_z, d, name, linestyle=style)
    ax_phi.axhspan(0.636, 0.640, color="0.85", label="random close packing")
    ax_phi.set_xlabel("t (ms)")
    ax_phi.set_ylabel("packing fraction (slab z = 0.2-0.45 mm)")
    ax_phi.legend(fontsize=8)
    ax_z.axhline(6.0, color="0.6", lw=0.8)
    ax_z.set_xlabel("t (ms)")
    ax_z.set_ylabel("<Z>")
    ax_z.legend(fontsize=8)
    fig.suptitle("1000 spheres poured onto a substrate (Hertz-Mindlin, e = 0.5)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "pour.png"), dpi=120)
    write_rows(os.path.join(out, "results.csv"), rows)
    for r in rows:
        print(f"{r['run']:>12}: phi = {r['phi']:.4f} +- {r['phi_std']:.4f}, <Z> = {r['z']:.3f}, "
              f"without rattlers {r['z_without_rattlers']:.3f} (rattlers "
              f"{100 * r['rattler_fraction']:.1f}%), KE at the end {r['kinetic_energy_end']:.3g} J"
              f"   [{r['reference']}]")


if __name__ == "__main__":
    main()
