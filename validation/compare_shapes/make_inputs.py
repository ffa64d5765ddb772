#!/usr/bin/python3
"""Writes the inputs of the soft-vs-hard cube comparison into a folder: hard cubes
(event-driven) and cubes of N^3 fused spheres for N = 2..5, all 216 cubes of edge 1 and mass 1
at the same packing fraction and kT, aligned simple-cubic start (the seed paper's Figs. 6-7).
With --b2-edges E2,E3,E4,E5 it also writes hard_b2_nN.toml: hard cubes of edge E_N, the edge of
the hard cube with the second virial coefficient of the N^3 soft cube (run.sh gets them from
`mesopart shape cube --n N --second-virial`), at the same NUMBER density as the others;
--b2-from MESOPART [--b2-samples 400000] runs that command itself for each N.
--count (a cube number, default 216), --seed (216), --ns (which N, default 2,3,4,5) and
--only (a comma list of the input names to write, default all) size and select the runs;
--trajectory DT adds a trajectory written every DT time units (extxyz: the hard cubes' centres,
the soft cubes' member spheres, whose mean is the centre of mass), for MSDs of many time
origins in validation/paper/cubes_msd.py.
Usage: make_inputs.py OUTDIR [--phi 0.30] [--time 40] [--equilibrate 10] [--b2-edges ...]
                              [--count 216] [--seed 216] [--ns 2,3,4,5] [--only NAMES]
                              [--trajectory DT] [--b2-from MESOPART]"""
import argparse
import math
import os
import re
import subprocess

# r_c of an N^3 cube of unit edge (the paper's eqs. 1-3): (1 / A_c)^(1/3),
# A_c = [2(N-1)]^3 + (4 pi / 3)(3N^2 - 3N + 1); `mesopart shape cube --n N` prints the same.
def sphere_radius(n):
    a_c = (2 * (n - 1)) ** 3 + 4 * math.pi / 3 * (3 * n * n - 3 * n + 1)
    return a_c ** (-1.0 / 3.0)


def b2_edge(mesopart, n, samples=400000):
    """The edge of the hard cube with the second virial coefficient of two soft N^3 cubes
    (the pair written below: sigma = 2 r_c, cut at 1.5 sigma, kT = eps), as mesopart's Monte
    Carlo integral prints it."""
    out = subprocess.run([mesopart, "shape", "cube", "--n", str(n), "--second-virial",
                          "--samples", str(samples), "--cutoff", f"{3 * sphere_radius(n):.9g}"],
                         check=True, capture_output=True, text=True).stdout
    found = re.search(r"hard cube of edge ([0-9.]+)", out)
    if not found:
        raise SystemExit(f"make_inputs.py: no B2 edge in the output of mesopart shape:\n{out}")
    return float(found.group(1))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("outdir")
    p.add_argument("--phi", type=float, default=0.30)
    p.add_argument("--time", type=float, default=40.0)
    p.add_argument("--equilibrate", type=float, default=10.0)
    p.add_argument("--b2-edges", default="")
    p.add_argument("--count", type=int, default=216)
    p.add_argument("--seed", type=int, default=216)
    p.add_argument("--ns", default="2,3,4,5")
    p.add_argument("--only", default="")
    p.add_argument("--trajectory", type=float, default=0.0)
    p.add_argument("--b2-from", default="")
    p.add_argument("--b2-samples", type=int, default=400000)
    a = p.parse_args()
    os.makedirs(a.outdir, exist_ok=True)
    ns = [int(n) for n in a.ns.split(",")]
    if a.b2_from:
        a.b2_edges = ",".join(f"{b2_edge(a.b2_from, n, a.b2_samples):.9g}" for n in ns)
        print(f"make_inputs.py: B2-equivalent hard-cube edges for N = {a.ns}: {a.b2_edges}")
    only = set(a.only.split(",")) if a.only else None
    wanted = lambda name: only is None or name in only  # noqa: E731
    sample = 0.1
    # Hard cubes: the trajectory is counted in samples (of `sample` time units).
    hard_traj = (f"""
[event_driven.trajectory]
every = {int(round(a.trajectory / sample))}
""" if a.trajectory > 0 else "")
    if wanted("hard"):
        with open(os.path.join(a.outdir, "hard.toml"), "w") as f:
            f.write(f"""[system]
seed = {a.seed}

[event_driven]
shape = "cube"
count = {a.count}
packing_fraction = {a.phi}
temperature = 1.0
equilibrate = {a.equilibrate}
time = {a.time}
sample_every = {sample}

[event_driven.rdf]
every = 5
r_max = 2.5
bins = 125

[event_driven.msd]
every = 1
{hard_traj}""")
    # Hard cubes of another edge at the same number density: the N = 3 soft cube's outer
    # extent, 2 N r_c (the face-to-face distance of two touching blackberry cubes), and the
    # edges with the soft cubes' second virial coefficients.
    larger = {"hard_extent_n3": 6 * sphere_radius(3)}
    if a.b2_edges:
        for n, e in zip(ns, a.b2_edges.split(",")):
            larger[f"hard_b2_n{n}"] = float(e)
    for name, edge in larger.items():
        if not wanted(name):
            continue
        with open(os.path.join(a.outdir, f"{name}.toml"), "w") as f:
            f.write(f"""[system]
seed = {a.seed}

[event_driven]
shape = "cube"
count = {a.count}
edge = {edge:.9g}
packing_fraction = {a.phi * edge ** 3:.9g}
temperature = 1.0
equilibrate = {a.equilibrate}
time = {a.time}
sample_every = {sample}

[event_driven.rdf]
every = 5
r_max = {2.5 / edge:.9g}
bins = 125

[event_driven.msd]
every = 1
{hard_traj}""")
    dt = 0.001
    steps_eq = int(round(a.equilibrate / dt))
    steps = int(round((a.equilibrate + a.time) / dt))
    every = int(round(sample / dt))
    soft_traj = (f"""
[output.trajectory]
every = {int(round(a.trajectory / dt))}
""" if a.trajectory > 0 else "")
    for n in ns:
        if not wanted(f"soft_n{n}"):
            continue
        r = sphere_radius(n)
        sigma = 2 * r
        with open(os.path.join(a.outdir, f"soft_n{n}.toml"), "w") as f:
            f.write(f"""[system]
seed = {a.seed}

[[species]]
name = "s"
radius = {r:.9g}

[[body]]
name = "cube"
shape = "cube"
spheres_per_edge = {n}
edge = 1.0
mass = 1.0
species = "s"
count = {a.count}
packing_fraction = {a.phi}
temperature = 1.0

[[pair]]
style = "inverse_power"
epsilon = 1.0
sigma = {sigma:.9g}
n = 25
cutoff = {1.5 * sigma:.9g}

[neighbor]
skin = {0.2 * sigma:.6g}

[integrator]
style = "rigid_berendsen"
dt = {dt}
temperature = 1.0
tau = 5.0

[run]
steps = {steps}

[output.thermo]
every = {every}

[analysis.body_rdf]
every = {5 * every}
start = {steps_eq}
r_max = 2.5
bins = 125

[analysis.body_msd]
every = {every}
start = {steps_eq}

[analysis.order]
every = {every}
{soft_traj}""")


if __name__ == "__main__":
    main()
