"""The Python API's arrays and errors: particles in from NumPy and back out of the views, in tag
order; what is writeable and what is not; bad arrays, bad keys and a raising callback as clear
exceptions; the checkpoint a failed callback leaves resumes; the analyses on arrays."""
import os

import numpy as np
import pytest

import mesopart

LENGTH = 6.0


def model(steps=50, output=None):
    m = {
        "system": {"seed": 21},
        "species": [{"name": "A", "mass": 1.0, "radius": 0.5},
                    {"name": "B", "mass": 2.0, "radius": 0.5}],
        "box": {"lengths": [LENGTH] * 3},
        "particles": {},
        "pair": [{"style": "inverse_power", "epsilon": 1.0, "sigma": 1.0, "n": 12,
                  "cutoff": 1.5}],
        "integrator": {"style": "nve", "dt": 0.002},
        "run": {"steps": steps},
    }
    if output:
        m["output"] = output
    return m


def arrays(n_side=4):
    g = (np.arange(n_side) + 0.5) * LENGTH / n_side
    x = np.array([[a, b, c] for a in g for b in g for c in g])
    n = len(x)
    rng = np.random.default_rng(0)
    return {
        "positions": x,
        "velocities": rng.normal(0, 1, (n, 3)),
        "species": ["A" if k % 3 else "B" for k in range(n)],
        "tags": np.arange(n)[::-1] + 100,
        "radii": np.full(n, 0.45),
    }


def by_tag(sim, name):
    order = np.argsort(sim.tags)
    return getattr(sim, name)[order]


def test_arrays_in_come_back_out_in_tag_order(tmp_path):
    a = arrays()
    sim = mesopart.Simulation.from_dict(model(), particles=a, output_dir=str(tmp_path))
    assert sim.n == 64 and sim.species_names == ["A", "B"]
    order = np.argsort(a["tags"])
    assert np.array_equal(np.sort(sim.tags), a["tags"][order])
    assert np.array_equal(by_tag(sim, "positions"), a["positions"][order])
    assert np.array_equal(by_tag(sim, "velocities"), a["velocities"][order])
    assert np.array_equal(by_tag(sim, "radii"), a["radii"][order])
    names = np.array(sim.species_names)[by_tag(sim, "species")]
    assert list(names) == list(np.array(a["species"])[order])
    assert np.array_equal(by_tag(sim, "masses"), np.where(names == "B", 2.0, 1.0))


def test_views_are_the_engines_memory(tmp_path):
    sim = mesopart.Simulation.from_dict(model(), particles=arrays(), output_dir=str(tmp_path))
    x = sim.positions
    assert not x.flags.writeable and not x.flags.owndata
    with pytest.raises(ValueError):
        x[0, 0] = 1.0
    # Velocities are writeable: zero them and the kinetic energy is gone.
    sim.velocities[:] = 0.0
    assert sim.thermo()["kinetic_energy"] == 0.0
    # set_positions copies in (wrapped into the box); the forces follow.
    new = sim.positions.copy()
    new[0] += [LENGTH, 0.0, 0.0]
    sim.set_positions(new)
    assert np.allclose(sim.positions[0], new[0] - [LENGTH, 0, 0])
    assert sim.images[0, 0] == 1
    sim.run(10)
    assert sim.step == 10


def test_bad_arrays_and_keys_are_clear_errors(tmp_path):
    a = arrays()
    with pytest.raises(ValueError, match=r"positions: an array of shape \(n, 3\)"):
        mesopart.Simulation.from_dict(model(), particles=dict(a, positions=a["positions"][:, :2]))
    with pytest.raises(ValueError, match=r"velocities: an array of shape \(64, 3\)"):
        mesopart.Simulation.from_dict(model(), particles=dict(a, velocities=a["velocities"][:5]))
    with pytest.raises(ValueError, match="unknown array 'charges'"):
        mesopart.Simulation.from_dict(model(), particles=dict(a, charges=np.zeros(64)))
    with pytest.raises(mesopart.Error, match="holds species 'C'") as e:
        mesopart.Simulation.from_dict(model(), particles=dict(a, species="C"))
    bad = model()
    bad["integrator"]["dt"] = -0.1
    with pytest.raises(mesopart.Error) as e:
        mesopart.Simulation.from_dict(bad, particles=a)
    assert e.value.where.endswith("integrator.dt") and "must be > 0" in str(e.value)
    sim = mesopart.Simulation.from_dict(model(), particles=a, output_dir=str(tmp_path))
    with pytest.raises(ValueError, match=r"positions: an array of shape \(64, 3\)"):
        sim.set_positions(np.zeros((3, 3)))
    with pytest.raises(mesopart.Error, match="source = \"arrays\""):
        mesopart.Simulation.from_dict(dict(model(), particles={"source": "arrays"}))


def test_a_raising_callback_leaves_a_resumable_checkpoint(tmp_path):
    out = str(tmp_path)
    m = model(steps=100, output={"checkpoint": {"every": 20, "file": "ck_{step}.bin"}})
    a = arrays()
    straight = mesopart.Simulation.from_dict(m, particles=a, output_dir=out + "/straight")
    straight.run()

    sim = mesopart.Simulation.from_dict(m, particles=a, output_dir=out + "/failed")

    def callback(s):
        if s.step == 50:
            raise RuntimeError("analysis failed at step 50")

    sim.add_callback(callback, 10)
    with pytest.raises(RuntimeError, match="analysis failed at step 50"):
        sim.run()
    files = os.listdir(out + "/failed")
    assert "failed.ckpt" in files and "ck_40.bin" in files, files
    # Resumed from the last periodic checkpoint, the run ends where the straight one did.
    resumed = mesopart.Simulation.from_dict(m, particles=a, output_dir=out + "/failed",
                                            resume=out + "/failed/ck_40.bin")
    assert resumed.step == 40
    resumed.run()
    assert resumed.step == 100
    assert np.array_equal(by_tag(resumed, "positions"), by_tag(straight, "positions"))
    assert np.array_equal(by_tag(resumed, "velocities"), by_tag(straight, "velocities"))


def test_analyses_on_arrays():
    rng = np.random.default_rng(3)
    # An ideal gas: g(r) = 1 within its noise.
    frames = [rng.uniform(0, 10, (2000, 3)) for _ in range(5)]
    r = mesopart.analysis.rdf(frames, [10, 10, 10], r_max=4.0, bins=20)
    assert np.allclose(r["g"][5:], 1.0, atol=0.05)
    # Ballistic motion: MSD = v^2 t^2.
    v = rng.normal(0, 1, (500, 3))
    x0 = rng.uniform(0, 10, (500, 3))
    times = np.arange(6) * 0.5
    m = mesopart.analysis.msd(list(times), [x0 + v * t for t in times], remove_drift=False)
    assert np.allclose(m["msd"], np.mean(np.sum(v**2, axis=1)) * times**2)
    # Touching spheres on a simple cubic lattice have 6 contacts each.
    g = np.arange(5) + 0.5
    x = np.array([[a, b, c] for a in g for b in g for c in g])
    c = mesopart.analysis.coordination(x, np.full(len(x), 0.5), [5, 5, 5], tolerance=1e-9)
    assert c["mean"] == 6 and c["histogram"][6] == len(x)
    # Aligned rods: S = 1 along their axis.
    o = mesopart.analysis.nematic_order(np.tile([0.0, 0.0, 2.0], (10, 1)))
    assert abs(o["S"] - 1) < 1e-12 and abs(abs(o["director"][2]) - 1) < 1e-12
    assert abs(mesopart.analysis.cubatic_order(np.tile([1.0, 0, 0, 0], (8, 1))) - 1) < 1e-12


def test_run_releases_the_gil(tmp_path):
    import threading
    import time
    sim = mesopart.Simulation.from_dict(model(steps=4000), particles=arrays(6),
                                        output_dir=str(tmp_path))
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.perf_counter()
    sim.run()
    end = time.perf_counter()
    done.set()
    t.join()
    during = [x for x in ticks if start < x < end]
    # A held GIL would let the other thread tick at most at the run's start and end.
    assert end - start > 0.05 and len(during) > 10, (end - start, len(during))


def test_fibre_network_of_a_chain_wraps_and_conducts():
    # Ten touching rods along x in a periodic box of 10: one cluster that wraps x and not y,
    # each contact a resistor R0 = 1 in series: G = 1/10 along x; cut one rod out and no path
    # wraps.
    n = 10
    centres = np.array([[k + 0.5, 1.0, 1.0] for k in range(n)])
    axes = np.tile([1.0, 0.0, 0.0], (n, 1))
    net = mesopart.analysis.fibre_network(centres, axes, 1.0 + 1e-9, 0.2, [10, 4, 4],
                                          delta=1e-6, conductance_axis=0)
    assert net["clusters"] == 1 and net["contacts"] == n
    assert net["wraps"] == [True, False, False]
    assert abs(net["conductance"] - 1 / n) < 1e-9, net["conductance"]
    cut = mesopart.analysis.fibre_network(centres[1:], axes[1:], 1.0 + 1e-9, 0.2, [10, 4, 4],
                                          delta=1e-6, conductance_axis=0)
    assert cut["wraps"] == [False, False, False] and cut["conductance"] == 0.0


def test_styles_come_from_the_engines_tables(tmp_path):
    s = mesopart.styles()
    names = [r["name"] for r in s["integrator"]]
    assert names[:3] == ["nve", "nve_sphere", "berendsen"] and "rigid_berendsen" in names
    berendsen = next(r for r in s["integrator"] if r["name"] == "berendsen")
    keys = {k["name"]: k for k in berendsen["keys"]}
    assert keys["tau"]["default"] is None and keys["tau"]["range"] == "must be > 0"
    dpd_vv = next(r for r in s["integrator"] if r["name"] == "dpd_vv")
    assert dpd_vv["keys"][0]["name"] == "lambda" and dpd_vv["keys"][0]["default"] == 0.65
    dpd = next(r for r in s["pair"] if r["name"] == "dpd")
    keys = {k["name"]: k for k in dpd["keys"]}
    assert set(keys) == {"a", "gamma", "cutoff", "kT", "exponent"}
    assert keys["kT"]["default"] == 1.0 and not keys["kT"]["per_pair"]
    assert keys["a"]["range"] == "must be >= 0" and keys["a"]["per_pair"]
    lj = {k["name"]: k for k in next(r for r in s["pair"] if r["name"] == "lj")["keys"]}
    assert lj["shift"]["type"] == "bool" and lj["shift"]["default"] is True and "n" not in lj
    hooke = next(r for r in s["granular.normal"] if r["name"] == "hooke")
    assert hooke["keys"][0]["name"] == "kn" and hooke["default_tangential"] == "linear"
    assert [r["name"] for r in s["granular.tangential"]] == ["none", "linear", "mindlin"]
    # Every listed style builds from a dict with its required keys.
    for row in s["integrator"]:
        if row["rigid"] or row["name"] in ("shardlow", "nve_sphere"):
            continue
        integrator = {"style": row["name"], "dt": 0.001}
        integrator.update({k["name"]: 1.0 for k in row["keys"] if k["default"] is None})
        m = dict(model(steps=2), integrator=integrator)
        sim = mesopart.Simulation.from_dict(m, particles=arrays(), output_dir=str(tmp_path))
        assert sim.run() == 2, row["name"]


def test_observer_tables_come_from_the_engines_rows(tmp_path):
    s = mesopart.styles()
    outputs = {r["name"]: r for r in s["output"]}
    # The order the reader adds them in (files and checkpoints depend on it).
    assert [r["name"] for r in s["output"]][:4] == ["thermo", "trajectory", "vtk", "h5md"]
    assert [r["name"] for r in s["analysis"]] == [
        "rdf", "msd", "granular", "body_rdf", "body_msd", "order", "fibre_network"]
    assert outputs["walls"]["table"] == "output.walls" and outputs["walls"]["family"] == "granular"
    thermo = {k["name"]: k for k in outputs["thermo"]["keys"]}
    assert thermo["file"]["type"] == "string" and thermo["file"]["default"] == "thermo.csv"
    assert thermo["every"]["type"] == "integer" and thermo["every"]["default"] == 100
    h5md = {k["name"]: k for k in outputs["h5md"]["keys"]}
    assert h5md["compression"]["range"] == "must be in [0, 9]"
    assert h5md["velocity"]["type"] == "bool" and h5md["velocity"]["default"] is True
    progress = outputs["progress"]["keys"][0]
    assert progress["name"] == "every" and progress["default"] == "max(1, steps/100)"
    for row in s["analysis"]:
        every = next(k for k in row["keys"] if k["name"] == "every")
        assert every["default"] == 100 and every["range"] == "must be > 0", row["name"]
    # Every table of plain particles builds and runs with its listed numeric and bool defaults
    # written out (but the keys of trajectory format "dlpoly_history" only).
    for family, rows in (("output", s["output"]), ("analysis", s["analysis"])):
        for row in rows:
            if row["family"] != "particles":
                continue
            table = {k["name"]: k["default"] for k in row["keys"]
                     if k["type"] in ("integer", "float", "bool")
                     and isinstance(k["default"], (bool, int, float))
                     and not k["meaning"].startswith("dlpoly_history only")}
            m = model(steps=2)
            m[family] = {row["name"]: table}
            out = tmp_path / row["name"]
            sim = mesopart.Simulation.from_dict(m, particles=arrays(), output_dir=str(out))
            assert sim.run() == 2, row["table"]
