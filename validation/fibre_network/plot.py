#!/usr/bin/python3
"""Figures of validation/fibre_network/run.sh: the seed paper's Fig. 9 (a) and (b) and the
relaxation curves of the fibre network.

Usage: plot.py WORK OUTDIR
  WORK holds the run's order.csv and fibre_network.csv ([analysis.fibre_network] during the run),
  and fibre_network_offline.csv and fibres.csv (`mesopart analyze fibres` of its trajectory).
Writes OUTDIR/fig9a.png, fig9b.png (the fibres of the first and last frame drawn as thick
segments, the clusters that wrap the box along the conductance axis in red, other clusters of
two or more in blue, isolated fibres in grey), relaxation.png and results.csv, and checks that
the offline analysis agrees with the run's rows at the trajectory's steps.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Line3DCollection  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"plot.py: {path} has no rows")
    return rows


def column(rows, name, kind=float):
    return np.array([kind(r[name]) if r[name] != "" else np.nan for r in rows])


def draw_frame(fibres, step, box, path, title):
    rows = [r for r in fibres if int(r["step"]) == step]
    c = np.array([[float(r[k]) for k in ("x", "y", "z")] for r in rows])
    u = np.array([[float(r[k]) for k in ("ux", "uy", "uz")] for r in rows])
    half = np.array([0.5 * (float(r["length"]) - float(r["diameter"])) for r in rows])
    size = np.array([int(r["cluster_size"]) for r in rows])
    perc = np.array([int(r["percolating"]) for r in rows])
    ends = np.stack([c - half[:, None] * u, c + half[:, None] * u], axis=1)
    colours = np.where(perc[:, None] == 1, [[0.85, 0.1, 0.1, 1.0]],
                       np.where(size[:, None] > 1, [[0.15, 0.35, 0.8, 0.9]],
                                [[0.55, 0.55, 0.55, 0.6]]))
    fig = plt.figure(figsize=(6.4, 6.4))
    ax = fig.add_subplot(projection="3d")
    ax.add_collection3d(Line3DCollection(ends, colors=colours, linewidths=2.2))
    for lo, hi, set_lim in ((0, box[0], ax.set_xlim), (0, box[1], ax.set_ylim),
                            (0, box[2], ax.set_zlim)):
        set_lim(lo, hi)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    n_perc = int(perc.sum())
    ax.set_title(f"{title}\n{len(rows)} fibres; {n_perc} in clusters wrapping x (red), "
                 f"{int(((size > 1) & (perc == 0)).sum())} in other clusters (blue)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    work, out = sys.argv[1], sys.argv[2]
    order = read(os.path.join(work, "order.csv"))
    net = read(os.path.join(work, "fibre_network.csv"))
    offline = read(os.path.join(work, "fibre_network_offline.csv"))
    fibres = read(os.path.join(work, "fibres.csv"))

    # The offline analysis of the trajectory must give the run's rows at the same steps.
    online = {r["step"]: r for r in net}
    worst = 0.0
    for r in offline:
        if r["step"] not in online:
            continue
        o = online[r["step"]]
        for key in ("contacts", "clusters", "wraps_x", "wraps_y", "wraps_z", "percolates"):
            if r[key] != o[key]:
                sys.exit(f"plot.py: step {r['step']}: {key} offline {r[key]} != run {o[key]}")
        for key in ("largest_fraction", "s2", "conductance"):
            worst = max(worst, abs(float(r[key]) - float(o[key])))
    print(f"offline analysis = the run's rows at {len(offline)} trajectory frames "
          f"(largest difference of a real column {worst:.2g})")

    t = column(net, "time")
    fig, axes = plt.subplots(2, 2, figsize=(10, 7), sharex=True)
    axes[0, 0].plot(column(order, "time"), column(order, "s2"), label="$S_2$")
    axes[0, 0].plot(column(order, "time"), column(order, "acf_p2"),
                    label=r"$\langle P_2(u(0)\cdot u(t))\rangle$")
    axes[0, 0].axhline(0, color="grey", lw=0.5)
    axes[0, 0].set_ylabel("orientational order")
    axes[0, 0].legend()
    axes[0, 1].plot(t, column(net, "contacts_per_fibre"))
    axes[0, 1].set_ylabel("contacts per fibre")
    axes[1, 0].plot(t, column(net, "largest_fraction"), label="largest cluster / N")
    axes[1, 0].plot(t, column(net, "wraps_x"), drawstyle="steps-post", label="wraps x")
    axes[1, 0].plot(t, column(net, "wraps_z"), drawstyle="steps-post", ls="--", label="wraps z")
    axes[1, 0].set_ylabel("percolation")
    axes[1, 0].legend()
    axes[1, 1].plot(t, column(net, "conductance"), label="G along x (units 1/R0)")
    axes[1, 1].plot(t, column(net, "backbone_fraction"), label="backbone fraction")
    axes[1, 1].legend()
    for a in axes[1]:
        a.set_xlabel("time (DPD units)")
    fig.suptitle("1125 fibres, L/D = 10, volume fraction 0.05, DPD solvent: nematic start")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "relaxation.png"), dpi=110)
    plt.close(fig)

    steps = sorted({int(r["step"]) for r in fibres})
    with open(os.path.join(work, "trajectory.xyz")) as f:
        f.readline()
        lattice = f.readline().split('Lattice="')[1].split('"')[0].split()
    box = [float(lattice[0]), float(lattice[4]), float(lattice[8])]
    s2_at = {int(r["step"]): float(r["s2"]) for r in net}
    draw_frame(fibres, steps[0], box, os.path.join(out, "fig9a.png"),
               f"(a) step {steps[0]}: nematic start, S2 = {s2_at.get(steps[0], float('nan')):.3f}")
    draw_frame(fibres, steps[-1], box, os.path.join(out, "fig9b.png"),
               f"(b) step {steps[-1]}: after DPD, S2 = {s2_at.get(steps[-1], float('nan')):.3f}")

    last = net[-1]
    first_wrap = next((r["time"] for r in net if r["wraps_x"] == "1"), "never")
    with open(os.path.join(out, "results.csv"), "w") as f:
        f.write("quantity,value\n")
        f.write(f"s2_start,{net[0]['s2']}\ns2_end,{last['s2']}\n")
        f.write(f"contacts_per_fibre_end,{last['contacts_per_fibre']}\n")
        f.write(f"largest_fraction_end,{last['largest_fraction']}\n")
        f.write(f"first_time_wrapping_x,{first_wrap}\n")
        f.write(f"conductance_x_end,{last['conductance']}\n")
        f.write(f"backbone_fraction_end,{last['backbone_fraction']}\n")
    print(open(os.path.join(out, "results.csv")).read())


if __name__ == "__main__":
    main()
