#!/usr/bin/python3
"""Number-density profile of each species along one box axis, from one frame of an
extended-XYZ trajectory that mesopart wrote (examples/dpd_binary_demix.toml), as a PNG.

  density_profile.py TRAJ.xyz --out profile.png [--axis x] [--bins 48] [--frame -1]
                     [--csv profile.csv] [--title T]

The profile is the count of each species in slabs across the axis divided by the slab volume
(positions wrapped into the box). It also prints the demixing order parameter
<|n_A - n_B| / (n_A + n_B)> over the slabs for the first two species: near 0 when mixed,
near 1 when the species sit in separate slabs. Needs only numpy and matplotlib (Agg backend);
reads the frame with scripts/extxyz_frames.py (species by their input names, species_name).
A missing file or a bad frame is a message on stderr and exit status 2.
"""

import argparse
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from extxyz_frames import ExtxyzError, read_frame  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("trajectory")
    ap.add_argument("--out", required=True, help="PNG file to write")
    ap.add_argument("--axis", default="x", choices=["x", "y", "z"])
    ap.add_argument("--bins", type=int, default=48)
    ap.add_argument("--frame", type=int, default=-1, help="0 = first, -1 = last (default)")
    ap.add_argument("--csv", help="also write the profile as CSV")
    ap.add_argument("--title")
    args = ap.parse_args(argv)
    try:
        frame = read_frame(args.trajectory, args.frame)
    except ExtxyzError as e:
        print(f"density_profile.py: {e}", file=sys.stderr)
        return 2
    cell, origin, pos = frame.cell, frame.origin, frame.columns["pos"]
    species = list(frame.species_names())
    d = "xyz".index(args.axis)
    lengths = np.diag(cell)
    coord = np.mod(pos[:, d] - origin[d], lengths[d])
    edges = np.linspace(0.0, lengths[d], args.bins + 1)
    centres = 0.5 * (edges[1:] + edges[:-1])
    slab_volume = np.prod(lengths) / args.bins
    names = sorted(set(species), key=species.index)
    species = np.array(species)
    profiles = {s: np.histogram(coord[species == s], bins=edges)[0] / slab_volume for s in names}

    if len(names) >= 2:
        a, b = profiles[names[0]], profiles[names[1]]
        total = a + b
        order = np.mean(np.abs(a - b)[total > 0] / total[total > 0])
        print(f"demixing order parameter <|n_{names[0]} - n_{names[1]}| / (n_{names[0]} + "
              f"n_{names[1]})> = {order:.3f} over {args.bins} slabs along {args.axis}")

    fig, ax = plt.subplots(figsize=(7, 3.5))
    for s in names:
        ax.step(centres, profiles[s], where="mid", label=s)
    ax.set_xlabel(f"{args.axis}")
    ax.set_ylabel("number density")
    ax.set_xlim(0, lengths[d])
    ax.legend()
    ax.set_title(args.title or f"density profile along {args.axis} ({args.trajectory})")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    if args.csv:
        with open(args.csv, "w") as out:
            out.write(",".join([args.axis] + names) + "\n")
            for k, c in enumerate(centres):
                out.write(",".join([f"{c:.6g}"] + [f"{profiles[s][k]:.6g}" for s in names]) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
