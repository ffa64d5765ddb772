"""The granular pour example (SI units, Hertz-Mindlin contacts with friction onto a fused-sphere
substrate), run from Python in pieces, with the coordination number of the grains taken by
mesopart's analysis on the arrays of the run.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/granular_pour.py [steps]
"""
import os
import sys

import numpy as np

import mesopart

here = os.path.dirname(os.path.abspath(__file__))
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 200000
sim = mesopart.Simulation.from_toml(os.path.join(here, "..", "pour.toml"),
                                    output_dir="out/python_pour")
grain = sim.species_names.index("grain")
for chunk in range(4):
    sim.run(steps // 4)
    mine = sim.species == grain
    z = sim.positions[mine, 2]
    c = mesopart.analysis.coordination(sim.positions.copy(), sim.radii.copy(), sim.box,
                                       tolerance=1e-9)
    zc = np.array(c["z"])[mine]
    print(f"t = {sim.time:.4f} s: grains' mean height {z.mean() * 1e3:.2f} mm, "
          f"<Z> = {zc[zc >= 0].mean():.2f}")
