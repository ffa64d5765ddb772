"""Exact event-driven hard spheres from a model dict: the compressibility factor against the
Carnahan-Starling equation of state, at three packing fractions.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/hard_spheres.py [time]
"""
import sys

import mesopart

time = float(sys.argv[1]) if len(sys.argv) > 1 else 20.0
for phi in (0.1, 0.2, 0.3):
    run = mesopart.from_dict({
        "system": {"seed": 7},
        "event_driven": {"shape": "sphere", "count": 1000, "radius": 0.5,
                         "packing_fraction": phi, "temperature": 1.0, "equilibrate": 2.0,
                         "time": time, "sample_every": 1.0},
    }, output_dir="out/python_hard_spheres")
    run.run_until(2.0)
    run.reset_statistics()
    run.run_until(2.0 + time)
    z = run.sample()["compressibility_factor"]
    cs = (1 + phi + phi**2 - phi**3) / (1 - phi) ** 3
    print(f"phi = {phi}: Z = {z:.4f}, Carnahan-Starling {cs:.4f} ({100 * (z / cs - 1):+.2f}%)")
