#!/usr/bin/python3
"""Stress-strain and contact numbers of the compaction samples (validation/dem_compaction/run.sh).

Reads WORK/{s1,s2}/{substrates,granular,coordination_histogram}.csv and writes OUT/results.csv
and OUT/compaction.png. "After settling" is the last sample before the lid touches the bed
(the first substrates.csv row with strain > 0), "after compaction" the last sample of the run.
The stress is the lid's contact force over the box cross-section; the strain counts from the
first sample at which the lid touches the bed. Usage: analyse.py WORK OUT
"""
import csv
import os
import sys

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SAMPLES = (("s1", "S1: all grains E = 30 MPa"), ("s2", "S2: half 30, half 90 MPa"))


def lid_rows(path):
    rows = [r for r in csv.DictReader(open(path)) if r["species"] == "lid"]
    t = np.array([float(r["time"]) for r in rows])
    stress = np.array([float(r["stress_z"]) for r in rows])
    strain = np.array([float(r["strain"]) for r in rows])
    return t, strain, stress


def histograms(path, touch):
    h = np.genfromtxt(path, delimiter=",", names=True)
    times = np.unique(h["time"])
    settled = times[times < touch].max()
    final = times.max()
    def at(t):
        sel = h["time"] == t
        return h["z"][sel].astype(int), h["count"][sel]
    return settled, at(settled), final, at(final)


def measure(run_dir):
    """One compaction run (WORK/<sample>): its stress-strain curve, the contact-number
    histograms after settling and after compaction, and the scalars of results.csv.
    validation/paper/fig5.py calls it for every sample, friction pair and seed."""
    t, strain, stress = lid_rows(os.path.join(run_dir, "substrates.csv"))
    touching = strain > 0
    g = np.genfromtxt(os.path.join(run_dir, "granular.csv"), delimiter=",", names=True)
    touch = t[touching][0]
    t_set, (z_set, n_set), t_fin, (z_fin, n_fin) = histograms(
        os.path.join(run_dir, "coordination_histogram.csv"), touch)
    i_set = np.argmin(abs(g["time"] - t_set))
    return {
        "strain": strain[touching], "stress": stress[touching],
        "settled_histogram": (z_set, n_set), "compacted_histogram": (z_fin, n_fin),
        "row": {
            "t_settled": t_set,
            "t_lid_touches": touch,
            "z_settled": g["mean_coordination"][i_set],
            "z_settled_without_rattlers": g["mean_coordination_without_rattlers"][i_set],
            "phi_settled": g["packing_fraction"][i_set],
            "z_compacted": g["mean_coordination"][-1],
            "z_compacted_without_rattlers": g["mean_coordination_without_rattlers"][-1],
            "phi_compacted": g["packing_fraction"][-1],
            "final_strain": strain[-1],
            "final_stress_pa": stress[-1],
        },
    }


def main():
    work, out = sys.argv[1], sys.argv[2]
    fig, axes = plt.subplots(1, 3, figsize=(14, 4))
    results = []
    for k, (name, label) in enumerate(SAMPLES):
        m = measure(os.path.join(work, name))
        axes[0].plot(100 * m["strain"], m["stress"] / 1e3, label=label)
        (z_set, n_set), (z_fin, n_fin) = m["settled_histogram"], m["compacted_histogram"]
        t_set, final_strain = m["row"]["t_settled"], m["row"]["final_strain"]
        width = 0.4
        axes[1 + k].bar(z_set - width / 2, n_set / n_set.sum(), width,
                        label=f"after settling (t = {1e3 * t_set:.0f} ms)")
        axes[1 + k].bar(z_fin + width / 2, n_fin / n_fin.sum(), width,
                        label=f"after compaction (strain {100 * final_strain:.1f}%)")
        axes[1 + k].set_title(label, fontsize=10)
        axes[1 + k].set_xlabel("contacts per grain")
        axes[1 + k].set_ylabel("fraction of grains")
        axes[1 + k].legend(fontsize=8)
        results.append({"sample": name, **m["row"]})
    axes[0].set_xlabel("strain of the bed (%)")
    axes[0].set_ylabel("stress on the lid (kPa)")
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "compaction.png"), dpi=120)
    with open(os.path.join(out, "results.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(results[0].keys()))
        w.writeheader()
        for r in results:
            w.writerow({k: (f"{v:.5g}" if isinstance(v, float) else v) for k, v in r.items()})
    for r in results:
        print(", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}"
                        for k, v in r.items()))


if __name__ == "__main__":
    main()
