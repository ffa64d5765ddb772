#!/usr/bin/python3
"""Figure and table of validation/fibre_percolation/run.sh.

Usage: plot.py WORK OUTDIR
Reads the reports WORK/aspect_*.log and WORK/order_*_{x,z}.log of `mesopart analyze percolation`
(their lines "eta_c = X +- Y" and "second virial: ... eta_c(SV) = Z"), writes OUTDIR/results.csv
and OUTDIR/eta_c.png: eta_c against L/D (isotropic) and against S2 (L/D = 10, wrapping along
and across the director), each beside the second-virial estimate eta_c(SV) = <v>/<V_ex>, and
the slender-rod rule eta_c(S2) = eta_c(0) / (1 - 5 S2^2 / 8).
"""
import glob
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def report(path):
    text = open(path).read()
    m = re.search(r"^eta_c = ([0-9.eE+-]+) \+- ([0-9.eE+-]+)", text, re.M)
    sv = re.search(r"eta_c\(SV\) = <v>/<V_ex> = ([0-9.eE+-]+)", text)
    s2 = re.search(r"\(S2 = ([0-9.eE+-]+)\)", text)
    if not (m and sv and s2):
        sys.exit(f"plot.py: {path} is not a finished percolation report")
    return float(m.group(1)), float(m.group(2)), float(sv.group(1)), float(s2.group(1))


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    work, out = sys.argv[1], sys.argv[2]
    rows = []
    aspect = []
    for path in glob.glob(os.path.join(work, "aspect_*.log")):
        a = float(re.search(r"aspect_([0-9.]+)\.log", path).group(1))
        eta, err, sv, s2 = report(path)
        aspect.append((a, eta, err, sv))
        rows.append(("aspect", a, s2, "axes", eta, err, sv))
    aspect.sort()
    order = {"z": [], "x": []}
    for path in glob.glob(os.path.join(work, "order_*_*.log")):
        m = re.search(r"order_([0-9.]+)_([xz])\.log", path)
        eta, err, sv, s2 = report(path)
        order[m.group(2)].append((s2, eta, err, sv))
        rows.append(("order", 10.0, s2, m.group(2), eta, err, sv))
    for v in order.values():
        v.sort()
    with open(os.path.join(out, "results.csv"), "w") as f:
        f.write("study,aspect_ratio,s2,criterion,eta_c,eta_c_error,eta_c_second_virial,"
                "rho_c_v_ex\n")
        for study, a, s2, crit, eta, err, sv in sorted(rows):
            f.write(f"{study},{a:g},{s2:.4f},{crit},{eta:.6f},{err:.6f},{sv:.6f},"
                    f"{eta / sv:.4f}\n")
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 4.5))
    a = [r[0] for r in aspect]
    left.errorbar(a, [r[1] for r in aspect], yerr=[r[2] for r in aspect], fmt="o-",
                  capsize=3, label=r"$\eta_c$ (finite-size scaling)")
    left.plot(a, [r[3] for r in aspect], "s--", label=r"second virial $\langle v\rangle/"
              r"\langle V_{ex}\rangle$")
    left.set_xscale("log")
    left.set_yscale("log")
    left.set_xlabel("L/D")
    left.set_ylabel(r"$\eta_c$")
    left.set_title("isotropic soft-core spherocylinders")
    left.legend()
    for crit, style, name in (("z", "o-", "wrapping along the director"),
                              ("x", "^-", "wrapping across it")):
        pts = order[crit]
        right.errorbar([p[0] for p in pts], [p[1] for p in pts], yerr=[p[2] for p in pts],
                       fmt=style, capsize=3, label=name)
    sv = order["z"]
    right.plot([p[0] for p in sv], [p[3] for p in sv], "s--", label="second virial")
    # The slender-rod estimate of REFERENCES.md: alignment raises eta_c by 1 / (1 - 5 S2^2 / 8).
    base = [p for p in order["z"] + order["x"] if p[0] < 0.05]
    if base:
        eta0 = sum(p[1] for p in base) / len(base)
        s2s = [i / 50 for i in range(0, 46)]
        right.plot(s2s, [eta0 / (1 - 5 * s * s / 8) for s in s2s], ":",
                   label=r"$\eta_c(0)/(1 - 5S_2^2/8)$ (slender rods)")
    right.set_xlabel(r"$S_2$ (Maier-Saupe axes)")
    right.set_ylabel(r"$\eta_c$")
    right.set_title("L/D = 10: order against percolation")
    right.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "eta_c.png"), dpi=110)
    print(open(os.path.join(out, "results.csv")).read())


if __name__ == "__main__":
    main()
