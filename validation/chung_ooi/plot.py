"""Plots of the Chung & Ooi (2011) sweeps written by chung_ooi_sweep, each against its
analytic reference (Hertz; rigid-body impact with Coulomb friction and restitution), laid
out like the paper's figures.

Usage: plot.py CSV_DIR FIGURE_DIR
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(data, key, **where):
    out = []
    for r in data:
        if all(r[k] == v for k, v in where.items()):
            out.append(float(r[key]))
    return out


def thresholds(data, test, material):
    for r in data:
        if r["test"] == str(test) and r["material"] == material:
            return {k: float(r[k]) for k in ("rigid", "mindlin_estimate", "measured",
                                             "measured_strict")}
    raise KeyError((test, material))


def mark_thresholds(ax, th, scale=1.0, label=True):
    ax.axvline(th["rigid"] * scale, color="0.5", ls=":", lw=1,
               label="rigid-body sliding threshold" if label else None)
    ax.axvline(th["mindlin_estimate"] * scale, color="C2", ls="-.", lw=1,
               label="Mindlin estimate (elastic)" if label else None)
    ax.axvline(th["measured"] * scale, color="C3", ls="--", lw=1,
               label="measured: J_t > 0.999 mu J_n from" if label else None)


def fig_hertz(csv_dir, out):
    summary = rows(os.path.join(csv_dir, "test12_hertz.csv"))
    curve = rows(os.path.join(csv_dir, "test12_force_overlap.csv"))
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, test, title in ((axes[0], "1", "Test 1: two spheres, R = 10 mm, 10 m/s each"),
                            (axes[1], "2", "Test 2: sphere on plane, R = 0.1 m, 0.2 m/s")):
        for k, s in enumerate(r for r in summary if r["test"] == test):
            m = s["material"]
            d = column(curve, "overlap", test=test, material=m)
            f = column(curve, "force", test=test, material=m)
            ax.plot([x * 1e6 for x in d], [y / 1e3 for y in f], ".", ms=2, color=f"C{k}",
                    label=f"{m} (mesopart)")
            dmax, fmax = float(s["max_overlap_hertz"]), float(s["max_force_hertz"])
            xs = [dmax * i / 100 for i in range(101)]
            ax.plot([x * 1e6 for x in xs], [fmax * (x / dmax) ** 1.5 / 1e3 for x in xs], "-",
                    lw=0.8, color=f"C{k}", label=f"{m}: Hertz (4/3) E* R*^1/2 delta^3/2")
        ax.set_xlabel("overlap (um)")
        ax.set_ylabel("normal force (kN)")
        ax.set_title(title, fontsize=9)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "chung_ooi_test12_hertz.png"), dpi=120)


def fig_restitution(csv_dir, out):
    data = rows(os.path.join(csv_dir, "test3_restitution.csv"))
    fig, ax = plt.subplots(figsize=(5, 4))
    for k, m in enumerate(("al_oxide", "cast_iron")):
        ax.plot(column(data, "e_input", material=m), column(data, "e_measured", material=m),
                "o" if k == 0 else "x", color=f"C{k}", label=f"{m}, dry contact (default)")
        ax.plot(column(data, "e_input", material=m),
                column(data, "e_measured_attracting", material=m), "s" if k == 0 else "+",
                mfc="none", color=f"C{k + 2}", label=f"{m}, damping may pull")
    ax.plot([0, 1], [0, 1], "k-", lw=0.8, label="e measured = e input")
    ax.set_xlabel("restitution coefficient asked for")
    ax.set_ylabel("restitution coefficient measured")
    ax.set_title("Test 3: normal impact on a plane, 3.9 m/s", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "chung_ooi_test3_restitution.png"), dpi=120)


def oblique_panels(data, th, xkey, materials, xlabel, title, path, scale=1.0,
                   panels=("e_t", "omega", "rebound_deg", "friction_ratio"), labels=None):
    labels = labels or {"e_t": "tangential restitution v_t'/v_t",
                        "omega": "spin after impact (rad/s)",
                        "rebound_deg": "rebound angle of the contact point (deg)",
                        "friction_ratio": "J_t / (mu J_n)",
                        "v_t_after": "tangential velocity after impact (m/s)"}
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.8))
    for ax, key in zip(axes, panels):
        for k, m in enumerate(materials):
            x = [v * scale for v in column(data, xkey, material=m)]
            ax.plot(x, column(data, key, material=m), "o" if k == 0 else "x", ms=3,
                    color=f"C{k}", label=f"{m} (mesopart)")
            ax.plot(x, column(data, key + "_rigid", material=m), "-", lw=0.8,
                    color=f"C{k}", label="rigid body" if k == 0 else None)
            mark_thresholds(ax, th[m], scale, label=(k == 0 and key == panels[0]))
        ax.set_xlabel(xlabel)
        ax.set_ylabel(labels[key])
        ax.legend(fontsize=6)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main():
    csv_dir, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    th_rows = rows(os.path.join(csv_dir, "thresholds.csv"))
    fig_hertz(csv_dir, out)
    fig_restitution(csv_dir, out)

    d4 = rows(os.path.join(csv_dir, "test4_angles.csv"))
    th4 = {m: {k: math.degrees(math.atan(v)) for k, v in thresholds(th_rows, 4, m).items()}
           for m in ("al_oxide", "al_alloy")}
    oblique_panels(d4, th4, "angle_deg", ("al_oxide", "al_alloy"), "incident angle (deg)",
                   "Test 4: oblique impact on a plane at 3.9 m/s (R = 2.5 mm, e = 0.98, mu = 0.092)",
                   os.path.join(out, "chung_ooi_test4_angles.png"))

    d5 = rows(os.path.join(csv_dir, "test5_tangential.csv"))
    for r in d5:  # normalised slip and spin after impact
        for suffix in ("", "_rigid"):
            r["u_after" + suffix] = str(
                (float(r["v_t_after" + suffix]) - 1e-5 * float(r["omega" + suffix])) / 1.5)
            r["spin" + suffix] = str(1e-5 * float(r["omega" + suffix]) / 1.5)
    th5 = {m: thresholds(th_rows, 5, m) for m in ("steel", "polyethylene")}
    oblique_panels(d5, th5, "psi", ("steel", "polyethylene"), "v_t / (mu v_n)",
                   "Test 5: v_n = 5 m/s, varying v_t (R = 10 um, e = 1, mu = 0.3)",
                   os.path.join(out, "chung_ooi_test5_tangential.png"),
                   panels=("u_after", "spin", "friction_ratio"),
                   labels={"u_after": "contact-point slip after impact u' / (mu v_n)",
                           "spin": "R omega' / (mu v_n)", "friction_ratio": "J_t / (mu J_n)"})

    d6 = rows(os.path.join(csv_dir, "test6_spin.csv"))
    th6 = {m: thresholds(th_rows, 6, m) for m in ("al_alloy", "nylon")}
    oblique_panels(d6, th6, "omega0", ("al_alloy", "nylon"), "initial spin omega_0 (rad/s)",
                   "Test 6: spinning sphere on a plane, v_n = 0.2 m/s (R = 0.1 m, e = 0.5, mu = 0.4)",
                   os.path.join(out, "chung_ooi_test6_spin.png"),
                   panels=("v_t_after", "omega", "friction_ratio"))

    d78 = rows(os.path.join(csv_dir, "test78_spins.csv"))
    fig, axes = plt.subplots(1, 3, figsize=(12.6, 3.8))
    for ax, test, spins, mats in ((axes[0], "7", "parallel", ("al_alloy", "copper")),
                                  (axes[1], "7", "antiparallel", ("al_alloy", "copper")),
                                  (axes[2], "8", "single", ("al_alloy", "nylon"))):
        for k, m in enumerate(mats):
            w = column(d78, "omega0", test=test, material=m, spins=spins)
            for key, style, name in (("v0_y", "o", "v_y' sphere 0 (m/s)"),
                                     ("omega0_after", "s", "omega' sphere 0 / 10 (rad/s)")):
                scale = 0.1 if key == "omega0_after" else 1.0
                ax.plot(w, [y * scale for y in column(d78, key, test=test, material=m, spins=spins)],
                        style, ms=3, mfc="none" if k else None, color=f"C{k}",
                        label=f"{m}: {name}")
                ax.plot(w, [y * scale for y in column(d78, key + "_rigid", test=test, material=m,
                                                      spins=spins)],
                        "-", lw=0.8, color=f"C{k}")
            if spins != "antiparallel":
                th = thresholds(th_rows, int(test), m)
                mark_thresholds(ax, th, label=k == 0)
        ax.set_xlabel("initial spin omega_0 (rad/s)")
        ax.set_title({"parallel": "Test 7: identical spheres, parallel spins",
                      "antiparallel": "Test 7: identical spheres, antiparallel spins",
                      "single": "Test 8: R0 = 0.1 m onto R1 = 0.5 m at rest"}[spins], fontsize=9)
        ax.legend(fontsize=6)
    fig.suptitle("Tests 7 and 8 (v_n = 0.2 m/s, e = 0.5, mu = 0.4); lines: rigid body", fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "chung_ooi_test78_spins.png"), dpi=120)


if __name__ == "__main__":
    main()
