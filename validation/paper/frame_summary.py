#!/usr/bin/python3
"""The numbers behind a picture of a frame (validation/paper/fig1.sh, fig2.sh, fig8.sh, fig9.sh):
one CSV row per frame, appended to CSV (the header written when the file is new).

Usage: frame_summary.py CSV LABEL FRAME.xyz [--frame K|last] [--note TEXT]

Columns: label, file, step, time, particles, bodies (rigid bodies in the frame), members_min
and members_max (spheres per body), species (name=count@radius, ';' between species), box_x,
box_y, box_z, body_volume_fraction (the bodies' member spheres, overlaps not removed, over the
box: for touching/overlapping members an upper bound), s2 (nematic order of the long axes of
the bodies of two or more colinear members: the largest eigenvalue of Q = <3/2 u u - 1/2 I>;
empty without such bodies), note. Reads with scripts/extxyz_frames.py and puts bodies back
together with scripts/render.py's assemble_bodies, so the numbers describe what is drawn.
"""
import argparse
import csv
import os
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                                "scripts"))
from extxyz_frames import ExtxyzError, read_frame  # noqa: E402
from render import assemble_bodies, body_axis  # noqa: E402

FIELDS = ["label", "file", "step", "time", "particles", "bodies", "members_min", "members_max",
          "species", "box_x", "box_y", "box_z", "body_volume_fraction", "s2", "note"]


def summarise(path, index):
    f = read_frame(path, index)
    names = np.asarray(f.species_names()).astype(str)
    radius = np.asarray(f.columns.get("radius", np.full(f.n, np.nan)), float)
    body = np.asarray(f.columns["body"], int) if "body" in f.columns else np.full(f.n, -1)
    species = []
    for s in dict.fromkeys(names.tolist()):
        sel = names == s
        species.append(f"{s}={int(sel.sum())}@{radius[sel][0]:.6g}")
    ids, counts = np.unique(body[body >= 0], return_counts=True)
    pos = assemble_bodies(np.asarray(f.columns["pos"], float), body, f)
    axes = []
    for b in ids:
        idx = np.nonzero(body == b)[0]
        if len(idx) >= 2:
            axis, _, _, off = body_axis(pos[idx])
            if off <= 1e-3 * radius[idx].max():
                axes.append(axis)
    s2 = ""
    if axes:
        u = np.array(axes)
        q = 1.5 * (u.T @ u) / len(u) - 0.5 * np.eye(3)
        s2 = f"{np.linalg.eigvalsh(q).max():.4f}"
    volume = np.prod(f.lengths)
    members = body >= 0
    fraction = float(np.sum(4.0 / 3.0 * np.pi * radius[members] ** 3) / volume)
    return {"file": os.path.basename(path), "step": f.info.get("Step", ""),
            "time": f.info.get("Time", ""), "particles": f.n, "bodies": len(ids),
            "members_min": int(counts.min()) if len(ids) else 0,
            "members_max": int(counts.max()) if len(ids) else 0,
            "species": ";".join(species), "box_x": f"{f.lengths[0]:.6g}",
            "box_y": f"{f.lengths[1]:.6g}", "box_z": f"{f.lengths[2]:.6g}",
            "body_volume_fraction": f"{fraction:.4f}", "s2": s2}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv")
    ap.add_argument("label")
    ap.add_argument("frame_file")
    ap.add_argument("--frame", default="last")
    ap.add_argument("--note", default="")
    args = ap.parse_args()
    try:
        row = summarise(args.frame_file, args.frame)
    except ExtxyzError as e:
        sys.exit(f"frame_summary.py: {e}")
    row.update(label=args.label, note=args.note)
    new = not os.path.exists(args.csv) or os.path.getsize(args.csv) == 0
    with open(args.csv, "a", newline="") as out:
        w = csv.DictWriter(out, fieldnames=FIELDS)
        if new:
            w.writeheader()
        w.writerow(row)
    print(", ".join(f"{k}={row[k]}" for k in FIELDS if row[k] != ""))


if __name__ == "__main__":
    main()
