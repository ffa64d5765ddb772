"""Cubes of 27 fused spheres (the seed paper's N = 3 blackberry cubes) from the TOML example:
the translational and rotational temperatures of the rigid bodies as the lattice melts.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/rigid_cubes.py [steps]
"""
import os
import sys

import mesopart

here = os.path.dirname(os.path.abspath(__file__))
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 3000
sim = mesopart.Simulation.from_toml(os.path.join(here, "..", "cubes_n3.toml"),
                                    output_dir="out/python_cubes")
rows = []
sim.add_callback(lambda s: rows.append(s.thermo()), max(1, steps // 10))
sim.run(steps)
for r in rows:
    print(f"step {r['step']:5d}: T_trans = {r['temperature_translational']:.3f}, "
          f"T_rot = {r['temperature_rotational']:.3f}, P = {r['pressure']:.3f}")
