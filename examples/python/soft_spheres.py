"""Soft spheres from the TOML example, driven from Python: run, read the thermo row, and take
g(r) of the final configuration with mesopart's own analysis.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/soft_spheres.py [steps]
"""
import os
import sys

import mesopart

here = os.path.dirname(os.path.abspath(__file__))
steps = int(sys.argv[1]) if len(sys.argv) > 1 else 4000
sim = mesopart.Simulation.from_toml(os.path.join(here, "..", "soft_spheres.toml"),
                                    output_dir="out/python_soft_spheres")
sim.run(steps)
t = sim.thermo()
print(f"step {sim.step}: T = {t['temperature']:.4f}, P = {t['pressure']:.4f}")
g = mesopart.analysis.rdf([sim.positions.copy()], sim.box, r_max=3.0, bins=60)
peak = g["r"][g["g"].argmax()]
print(f"first peak of g(r) at r = {peak:.3f} (height {g['g'].max():.2f})")
