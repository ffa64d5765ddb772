#!/usr/bin/python3
"""Plots the CSV files mesopart writes (rdf, msd, thermo, or any two columns) to PNG.

  plot.py rdf RDF.csv --out rdf.png [--title T]
  plot.py msd MSD.csv --out msd.png [--fit D,t0,t1[,intercept]] [--dim 3]
  plot.py thermo THERMO.csv --out thermo.png --columns T,pe,pressure [--x time]
  plot.py xy FILE.csv --x col --y col1,col2 --out f.png [--logx] [--logy]

Needs only numpy and matplotlib (Agg backend, no display). A missing file or column is a clear
message on stderr and exit status 2; the message lists the columns the file has.
"""

import argparse
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# Short names accepted for the thermo writer's columns (what people type vs what is stored).
THERMO_ALIASES = {
    "T": "temperature",
    "temp": "temperature",
    "ke": "kinetic_energy",
    "pe": "potential_energy",
    "etot": "total_energy",
    "e": "total_energy",
    "p": "pressure",
    "press": "pressure",
    "vol": "volume",
}


class UsageError(Exception):
    """A problem with the input the user gave: reported on stderr, exit status 2."""


def read_csv(path):
    """Returns (column names, {name: float array}) of a header-plus-numbers CSV file."""
    try:
        with open(path, newline="") as f:
            rows = [r for r in csv.reader(f) if r and not r[0].lstrip().startswith("#")]
    except OSError as e:
        raise UsageError(f"cannot read '{path}': {e.strerror}")
    if not rows:
        raise UsageError(f"'{path}' is empty: expected a header line and rows of numbers")
    header = [c.strip() for c in rows[0]]
    data = rows[1:]
    values = np.full((len(data), len(header)), np.nan)
    for i, row in enumerate(data):
        if len(row) != len(header):
            raise UsageError(
                f"'{path}' line {i + 2} has {len(row)} fields, the header has {len(header)}"
            )
        for j, text in enumerate(row):
            try:
                values[i, j] = float(text)
            except ValueError:
                raise UsageError(
                    f"'{path}' line {i + 2} column '{header[j]}': '{text}' is not a number"
                )
    return header, {name: values[:, j] for j, name in enumerate(header)}


def column(path, header, table, name, aliases=None):
    """The column `name` (or its alias), or a UsageError listing what the file has."""
    if name in table:
        return table[name]
    if aliases and aliases.get(name) in table:
        return table[aliases[name]]
    raise UsageError(
        f"'{path}' has no column '{name}'; available columns: {', '.join(header)}"
    )


def save(fig, out):
    fig.tight_layout()
    try:
        fig.savefig(out, dpi=120)
    except OSError as e:
        raise UsageError(f"cannot write '{out}': {e.strerror}")
    plt.close(fig)
    print(f"wrote {out}")


def plot_rdf(args):
    header, table = read_csv(args.csv)
    r = column(args.csv, header, table, "r")
    g_columns = [c for c in header if c.startswith("g_")]
    if not g_columns:
        raise UsageError(
            f"'{args.csv}' has no g_* columns; available columns: {', '.join(header)}"
        )
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name in g_columns:
        total = name == "g_total"
        ax.plot(r, table[name], label=name[2:], lw=2.2 if total else 1.2,
                color="black" if total else None, zorder=3 if total else 2)
    ax.axhline(1.0, color="grey", ls="--", lw=0.8)
    ax.set_xlabel("r")
    ax.set_ylabel("g(r)")
    ax.set_xlim(0, r.max() + (r[1] - r[0]) / 2 if len(r) > 1 else None)
    ax.set_ylim(bottom=0)
    if args.title:
        ax.set_title(args.title)
    ax.legend(frameon=False)
    save(fig, args.out)


def parse_fit(text):
    try:
        parts = [float(p) for p in text.split(",")]
    except ValueError:
        parts = []
    if len(parts) not in (3, 4) or not parts[1] < parts[2]:
        raise UsageError(f"--fit '{text}' must be D,t0,t1 or D,t0,t1,intercept with t0 < t1")
    return parts if len(parts) == 4 else parts + [0.0]


def plot_msd(args):
    header, table = read_csv(args.csv)
    lag = column(args.csv, header, table, "lag")
    msd = column(args.csv, header, table, "msd")
    fit = parse_fit(args.fit) if args.fit else None
    keep = (lag > 0) & (msd > 0)  # a log axis cannot show the lag-0 row
    if not keep.any():
        raise UsageError(f"'{args.csv}' has no row with lag > 0 and msd > 0 to plot")
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    style = "o-" if keep.sum() <= 100 else "-"  # markers only while they stay apart
    ax.loglog(lag[keep], msd[keep], style, ms=3, lw=1.4, color="black", label="MSD")
    for axis, colour in zip("xyz", ("tab:red", "tab:green", "tab:blue")):
        name = f"msd_{axis}"
        if name in table:
            part = keep & (table[name] > 0)
            ax.loglog(lag[part], table[name][part], lw=0.8, color=colour, alpha=0.6, label=name)
    if fit:
        diffusion, t0, t1, intercept = fit
        t = np.geomspace(t0, t1, 50)
        ax.loglog(t, 2 * args.dim * diffusion * t + intercept, "--", color="tab:orange", lw=2,
                  label=f"fit: D = {diffusion:.4g}")
        ax.axvspan(t0, t1, color="tab:orange", alpha=0.08)
    ax.set_xlabel("lag time")
    ax.set_ylabel("mean-squared displacement")
    if args.title:
        ax.set_title(args.title)
    ax.legend(frameon=False)
    save(fig, args.out)


def plot_thermo(args):
    header, table = read_csv(args.csv)
    x_name = args.x or ("time" if "time" in table else "step")
    x = column(args.csv, header, table, x_name)
    names = [c.strip() for c in args.columns.split(",") if c.strip()]
    ys = [column(args.csv, header, table, n, THERMO_ALIASES) for n in names]
    fig, axes = plt.subplots(len(names), 1, sharex=True, figsize=(7, 2.0 + 1.6 * len(names)),
                             squeeze=False)
    for ax, name, y in zip(axes[:, 0], names, ys):
        ax.plot(x, y, lw=1.0)
        label = THERMO_ALIASES.get(name, name) if name not in table else name
        ax.set_ylabel(label)
    axes[-1, 0].set_xlabel(x_name)
    if args.title:
        axes[0, 0].set_title(args.title)
    save(fig, args.out)


def plot_xy(args):
    header, table = read_csv(args.csv)
    x = column(args.csv, header, table, args.x)
    names = [c.strip() for c in args.y.split(",") if c.strip()]
    ys = [column(args.csv, header, table, n) for n in names]
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for name, y in zip(names, ys):
        ax.plot(x, y, lw=1.2, label=name)
    ax.set_xscale("log" if args.logx else "linear")
    ax.set_yscale("log" if args.logy else "linear")
    ax.set_xlabel(args.x)
    if len(names) == 1:
        ax.set_ylabel(names[0])
    else:
        ax.legend(frameon=False)
    if args.title:
        ax.set_title(args.title)
    save(fig, args.out)


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="kind", required=True)

    p = sub.add_parser("rdf", help="every g_* column against r, with a line at g = 1")
    p.add_argument("csv")
    p.add_argument("--out", required=True)
    p.add_argument("--title")
    p.set_defaults(run=plot_rdf)

    p = sub.add_parser("msd", help="MSD against lag on log-log axes, with an optional fit")
    p.add_argument("csv")
    p.add_argument("--out", required=True)
    p.add_argument("--fit", help="D,t0,t1[,intercept]: draws 2 dim D t + intercept on [t0, t1]")
    p.add_argument("--dim", type=int, default=3, choices=(1, 2, 3))
    p.add_argument("--title")
    p.set_defaults(run=plot_msd)

    p = sub.add_parser("thermo", help="each column against time, in stacked panels")
    p.add_argument("csv")
    p.add_argument("--out", required=True)
    p.add_argument("--columns", required=True,
                   help="comma list; short names T, ke, pe, etot, p are understood")
    p.add_argument("--x", help="x column (default: time, else step)")
    p.add_argument("--title")
    p.set_defaults(run=plot_thermo)

    p = sub.add_parser("xy", help="any columns against any one column")
    p.add_argument("csv")
    p.add_argument("--x", required=True)
    p.add_argument("--y", required=True, help="comma list of columns")
    p.add_argument("--out", required=True)
    p.add_argument("--logx", action="store_true")
    p.add_argument("--logy", action="store_true")
    p.add_argument("--title")
    p.set_defaults(run=plot_xy)

    args = parser.parse_args(argv)
    try:
        args.run(args)
    except UsageError as e:
        print(f"plot.py: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
