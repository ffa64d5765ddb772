#!/usr/bin/python3
"""Writes the cross-check configuration: 1000 particles of a soft-sphere fluid at packing
fraction 0.40 (sigma = 1, number density 6*0.40/pi), fcc sites (5 x 5 x 10 cells, so the box is
not a cube) plus Gaussian displacements of standard deviation 0.05 sigma per axis, wrapped into
the periodic box [0, L). Deterministic (numpy PCG64, seed 20240601): rerunning it rewrites
byte-identical files. Output, every number with 17 significant digits:
  soft_spheres_1000.data  LAMMPS data file (atom_style atomic, one type, mass 1)
  soft_spheres_1000.xyz   the same numbers as extended XYZ (id species pos)
Usage: /usr/bin/python3 make_config.py [output folder]   (default: this script's folder)
"""
import math
import os
import sys

import numpy as np

SEED = 20240601
CELLS = (5, 5, 10)
PACKING_FRACTION = 0.40
DISPLACEMENT_SD = 0.05
# Pair distances this close (relative) to a cut-off are refused: LAMMPS and we could then
# disagree on whether the pair is inside, which would make the reference fragile.
CUTOFFS = (1.5, 2.5)
CUTOFF_MARGIN = 1e-9


def main():
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    density = 6.0 * PACKING_FRACTION / math.pi
    a = (4.0 / density) ** (1.0 / 3.0)
    lengths = np.array([c * a for c in CELLS])
    basis = np.array([[0, 0, 0], [0.5, 0.5, 0], [0.5, 0, 0.5], [0, 0.5, 0.5]]) + 0.25
    sites = []
    for k in range(CELLS[2]):
        for j in range(CELLS[1]):
            for i in range(CELLS[0]):
                for b in basis:
                    sites.append((np.array([i, j, k]) + b) * a)
    x = np.array(sites)
    rng = np.random.Generator(np.random.PCG64(SEED))
    x = x + rng.normal(0.0, DISPLACEMENT_SD, size=x.shape)
    x = x - np.floor(x / lengths) * lengths  # wrap into [0, L)
    assert np.all(x >= 0) and np.all(x < lengths)

    # Closest pair and distance to the cut-offs (minimum image; L > 2 * 2.5 on every axis).
    d = x[:, None, :] - x[None, :, :]
    d -= np.rint(d / lengths) * lengths
    r = np.sqrt((d * d).sum(axis=2))
    iu = np.triu_indices(len(x), 1)
    r = r[iu]
    for rc in CUTOFFS:
        closest = np.min(np.abs(r - rc)) / rc
        if closest < CUTOFF_MARGIN:
            sys.exit(f"a pair sits {closest:.3g} (relative) from cut-off {rc}: change SEED")
    n = len(x)
    print(f"N = {n}, L = {lengths.tolist()}, density = {n / np.prod(lengths):.17g}, "
          f"closest pair r = {r.min():.6f}, pairs < 1.5: {(r < 1.5).sum()}, "
          f"< 2.5: {(r < 2.5).sum()}")

    fmt = "{:.17g}".format
    with open(os.path.join(out_dir, "soft_spheres_1000.data"), "w") as f:
        f.write(f"soft spheres, packing fraction 0.40, fcc + N(0, {DISPLACEMENT_SD}^2), "
                f"seed {SEED} (make_config.py)\n\n")
        f.write(f"{n} atoms\n1 atom types\n\n")
        for axis, length in zip("xyz", lengths):
            f.write(f"0 {fmt(length)} {axis}lo {axis}hi\n")
        f.write("\nMasses\n\n1 1\n\nAtoms # atomic\n\n")
        for k, p in enumerate(x):
            f.write(f"{k + 1} 1 {fmt(p[0])} {fmt(p[1])} {fmt(p[2])}\n")
    with open(os.path.join(out_dir, "soft_spheres_1000.xyz"), "w") as f:
        f.write(f"{n}\n")
        lat = " ".join(fmt(v) for v in (lengths[0], 0, 0, 0, lengths[1], 0, 0, 0, lengths[2]))
        f.write(f'Lattice="{lat}" Origin="0 0 0" pbc="T T T" '
                f'Properties=id:I:1:species:S:1:pos:R:3\n')
        for k, p in enumerate(x):
            f.write(f"{k + 1} A {fmt(p[0])} {fmt(p[1])} {fmt(p[2])}\n")


if __name__ == "__main__":
    main()
