"""A DPD fluid built in code: the model as a dict (the TOML keys), the beads from NumPy arrays,
a Python callback sampling the pressure. Groot-Warren water, rho = 3, a = 25: p = 23.64.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/dpd_from_arrays.py [steps]
"""
import sys

import numpy as np

import mesopart

steps = int(sys.argv[1]) if len(sys.argv) > 1 else 5000
length, rho = 6.0, 3.0
n = int(rho * length**3)
x = np.random.default_rng(1).uniform(0, length, (n, 3))
model = {
    "system": {"seed": 1},
    "species": [{"name": "water"}],
    "box": {"lengths": [length] * 3},
    "particles": {"temperature": 1.0},
    "pair": [{"style": "dpd", "a": 25.0, "gamma": 4.5, "cutoff": 1.0, "kT": 1.0}],
    "integrator": {"style": "dpd_vv", "dt": 0.02},
    "output": {"directory": "out/python_dpd"},
    "run": {"steps": steps},
}
sim = mesopart.Simulation.from_dict(model, particles={"positions": x, "species": "water"})
sim.run(min(500, steps // 5))  # relax the random start
samples = []
sim.add_callback(lambda s: samples.append(s.thermo()["pressure"]), 20)
sim.run(steps - sim.step)
p = np.array(samples)
print(f"{n} beads, {len(p)} samples: p = {p.mean():.3f} +- {p.std() / np.sqrt(len(p) / 10):.3f}"
      " (Groot-Warren water: 23.64)")
