"""One physical number per engine, through the Python API: energy conservation of soft spheres
(NVE), the DPD equation of state, a granular collision's restitution, rigid cubes'
equipartition, and the hard-sphere pressure of the event-driven engine."""
import math
import tomllib

import numpy as np
import pytest

import mesopart


def lattice(n, length):
    g = (np.arange(n) + 0.5) * length / n
    return np.array([[a, b, c] for a in g for b in g for c in g])


def test_soft_spheres_nve_conserve_energy(tmp_path):
    model = {
        "system": {"seed": 4},
        "species": [{"name": "A"}],
        "particles": {"source": "lattice", "lattice": "fcc", "count": 256,
                      "packing_fraction": 0.35, "temperature": 1.0},
        "pair": [{"style": "inverse_power", "epsilon": 1.0, "sigma": 1.0, "n": 12,
                  "cutoff": 1.8, "shift": True}],
        "integrator": {"style": "nve", "dt": 0.002},
        "run": {"steps": 1000},
    }
    sim = mesopart.Simulation.from_dict(model, output_dir=str(tmp_path))
    energies = []
    sim.add_callback(lambda s: energies.append(s.thermo()["total_energy"]), 50)
    sim.run()
    energies = np.array(energies)
    assert len(energies) == 21
    # Velocity Verlet at dt = 0.002: the total energy wanders by ~1e-5 of itself, not more.
    assert np.ptp(energies) < 2e-4 * abs(energies.mean()), np.ptp(energies)


def test_dpd_pressure_is_groot_warren(tmp_path):
    # rho = 3, a = 25, kT = 1: p = 23.64 (Allen & Tildesley's DPD tables, Shardlow 23.635(2) at
    # dt = 0.02; ../shared/REFERENCES.md); 375 particles, t = 30 after t = 5: +-0.1 or so.
    length = 5.0
    x = lattice(5, length) + np.random.default_rng(2).uniform(-0.1, 0.1, (125, 3))
    x = np.concatenate([x, (x + 1.7) % length, (x + 3.3) % length])
    model = {
        "system": {"seed": 8},
        "species": [{"name": "W"}],
        "box": {"lengths": [length] * 3},
        "particles": {"temperature": 1.0},
        "pair": [{"style": "dpd", "a": 25.0, "gamma": 4.5, "cutoff": 1.0, "kT": 1.0}],
        "integrator": {"style": "dpd_vv", "dt": 0.02},
        "run": {"steps": 1750},
    }
    sim = mesopart.Simulation.from_dict(model, particles={"positions": x, "species": "W"},
                                        output_dir=str(tmp_path))
    sim.run(250)
    rows = []
    sim.add_callback(lambda s: rows.append(s.thermo()), 10)
    sim.run(1500)
    p = np.mean([r["pressure"] for r in rows])
    t = np.mean([r["temperature"] for r in rows])
    assert abs(t - 1.0) < 0.03, t
    assert abs(p - 23.64) < 0.3, p


def test_granular_collision_restitution(tmp_path):
    # Two grains head on at 1 m/s each, Hertz with restitution 0.5, no gravity: they part at
    # half their approach speed.
    model = {
        "species": [{"name": "grain", "mass": 1e-3, "radius": 1e-3}],
        "box": {"lengths": [0.02, 0.02, 0.02]},
        "granular": {"normal": "hertz", "tangential": "mindlin",
                     "material": [{"species": ["grain"], "young": 1e8, "poisson": 0.3,
                                   "restitution": 0.5, "mu_s": 0.0, "mu_k": 0.0}]},
        "neighbor": {"skin": 2e-4},
        "integrator": {"style": "nve_sphere", "dt": 1e-7},
        "run": {"steps": 40000},
    }
    x = np.array([[0.008, 0.01, 0.01], [0.0105, 0.01, 0.01]])
    v = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    sim = mesopart.Simulation.from_dict(
        model, particles={"positions": x, "velocities": v, "species": "grain", "tags": [0, 1]},
        output_dir=str(tmp_path))
    sim.run()
    order = np.argsort(sim.tags)
    vx = sim.velocities[order, 0]
    assert vx[0] < 0 < vx[1], vx
    assert abs((vx[1] - vx[0]) / 2.0 - 0.5) < 0.005, vx


def test_rigid_cubes_conserve_energy(tmp_path, example):
    # The example's cubes of 27 fused spheres, 64 of them, in NVE: the rigid-body integrator
    # keeps the total energy (translation + rotation + the soft repulsion) to ~1e-4.
    with open(example("cubes_n3.toml"), "rb") as f:
        model = tomllib.load(f)
    model["body"][0].update(count=64, packing_fraction=0.2, orientation="random")
    model["integrator"] = {"style": "rigid_nve", "dt": 0.001}
    model["run"] = {"steps": 1000}
    model["output"] = {}
    model.pop("analysis")
    sim = mesopart.Simulation.from_dict(model, output_dir=str(tmp_path))
    rows = []
    sim.add_callback(lambda s: rows.append(s.thermo()), 100)
    sim.run()
    e = np.array([r["total_energy"] for r in rows])
    assert "temperature_rotational" in rows[0] and sim.n == 64 * 27
    assert np.ptp(e) < 1e-3 * abs(e.mean()), (np.ptp(e), e.mean())


def test_hard_spheres_pressure_is_carnahan_starling(tmp_path):
    phi = 0.30
    model = {
        "system": {"seed": 12},
        "event_driven": {"shape": "sphere", "count": 500, "radius": 0.5, "packing_fraction": phi,
                         "temperature": 1.0, "equilibrate": 2.0, "time": 10.0,
                         "sample_every": 0.5},
    }
    e = mesopart.from_dict(model, output_dir=str(tmp_path))
    assert isinstance(e, mesopart.EventDriven) and e.n == 500
    e.run_until(2.0)
    e.reset_statistics()
    e.run_until(12.0)
    z = e.sample()["compressibility_factor"]
    cs = (1 + phi + phi**2 - phi**3) / (1 - phi) ** 3
    assert abs(z / cs - 1) < 0.02, (z, cs)
