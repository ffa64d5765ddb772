#!/usr/bin/python3
"""Checks of an [output.h5md] file for tests/cli/h5md_reads.sh (Debian's python3-h5py and
python3-mdanalysis).

  h5md_check.py layout H5 XYZ THERMO   the H5MD 1.1 layout, read with h5py as the spec says,
                                       against the extxyz frames of the same steps (exact
                                       doubles) and thermo.csv (its 10 significant digits)
  h5md_check.py mdanalysis H5...       MDAnalysis's H5MD reader gets the same positions, box,
                                       steps, times and observables
  h5md_check.py same H5 H5             the two files hold the same groups, attributes and
                                       datasets, bit for bit (a resumed run against a straight)
  h5md_check.py frames H5              prints the number of frames (and checks they agree)
"""
import csv
import sys

import h5py
import numpy as np

P = "particles/all"


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def text(v):
    return v.decode() if isinstance(v, bytes) else str(v)


def read_extxyz(path):
    """Frames of mesopart's extxyz: dict of step, time, lattice, origin, pbc and the columns by
    name (rows sorted by id); every number parsed exactly (shortest round-trip doubles)."""
    frames = []
    with open(path) as f:
        lines = f.read().splitlines()
    k = 0
    while k < len(lines):
        n = int(lines[k])
        comment = lines[k + 1]
        fields = {}
        rest = comment
        while rest.strip():
            rest = rest.strip()
            key, rest = rest.split("=", 1)
            if rest.startswith('"'):
                value, rest = rest[1:].split('"', 1)
            else:
                value, _, rest = rest.partition(" ")
            fields[key] = value
        props = fields["Properties"].split(":")
        cols, at = {}, 0
        names = []
        for i in range(0, len(props), 3):
            name, kind, width = props[i], props[i + 1], int(props[i + 2])
            names.append((name, kind, at, width))
            at += width
        rows = [lines[k + 2 + i].split() for i in range(n)]
        for name, kind, start, width in names:
            conv = {"R": float, "I": int, "S": str}[kind]
            cols[name] = [[conv(r[start + j]) for j in range(width)] for r in rows]
        ids = [c[0] for c in cols["id"]]
        order = np.argsort(ids, kind="stable")
        for name in cols:
            cols[name] = [cols[name][i] for i in order]
        frames.append({
            "step": int(fields["Step"]), "time": float(fields["Time"]),
            "lattice": [float(x) for x in fields["Lattice"].split()],
            "origin": [float(x) for x in fields["Origin"].split()],
            "pbc": fields["pbc"].split(), "cols": cols})
        k += n + 2
    return frames


def element(f, name):
    g = f[name]
    if not isinstance(g, h5py.Group) or set(g.keys()) != {"step", "time", "value"}:
        fail(f"{name} is not a time-dependent H5MD element (step, time, value): {list(g)}")
    return g


def check_layout(h5, xyz, thermo):
    f = h5py.File(h5, "r")
    # /h5md metadata
    v = f["h5md"].attrs["version"]
    if list(v) != [1, 1] or v.dtype.kind != "i":
        fail(f"h5md/version = {v!r}")
    for group, attr in (("h5md/author", "name"), ("h5md/creator", "name"),
                        ("h5md/creator", "version")):
        a = f[group].attrs.get_id(attr)
        if a.get_type().get_class() != h5py.h5t.STRING or a.get_type().is_variable_str() \
                or a.shape != ():
            fail(f"{group}/{attr} is not a scalar fixed-length string")
    if text(f["h5md/creator"].attrs["name"]) != "mesopart":
        fail("creator name")
    # box
    box = f[P + "/box"]
    if int(box.attrs["dimension"]) != 3:
        fail("box dimension")
    boundary = [text(b) for b in box.attrs["boundary"]]
    edges = element(f, P + "/box/edges")
    pos = element(f, P + "/position")
    clock = pos["step"].id
    # step and time shared by hard links: box, image and the other elements, the observables
    shared = [P + "/box/edges", P + "/box/offset", P + "/image"] + \
        [P + "/" + n for n in ("velocity", "force", "omega", "orientation") if n in f[P]] + \
        ["observables/" + n for n in f["observables"]]
    for name in shared:
        g = element(f, name)
        if g["step"].id != clock or g["time"].id != pos["time"].id:
            fail(f"{name}/step and time are not hard links to position's")
        if g["value"].shape[0] != pos["value"].shape[0]:
            fail(f"{name} has {g['value'].shape[0]} samples, position {pos['value'].shape[0]}")
    for name in ("position", "velocity", "image"):
        if P + "/" + name not in f:
            continue
        ds = f[P + "/" + name + "/value"]
        if ds.maxshape[0] is not None or ds.chunks is None:
            fail(f"{name}/value is not chunked and extendable along time")
    species = f[P + "/species"]
    enum = h5py.check_enum_dtype(species.dtype)
    if enum is None:
        fail("species is not an Enumeration")
    names = {v: k for k, v in enum.items()}

    frames = read_extxyz(xyz)
    steps = pos["step"][:]
    if list(steps) != [fr["step"] for fr in frames]:
        fail(f"steps {list(steps)} != the extxyz frames' {[fr['step'] for fr in frames]}")
    times = pos["time"][:]
    ids = f[P + "/id"][:]
    first = frames[0]["cols"]
    if list(ids) != [c[0] for c in first["id"]]:
        fail("id differs from the extxyz ids")
    if [names[int(s)] for s in species[:]] != [c[0] for c in first["species_name"]]:
        fail("species names differ")
    if not np.array_equal(f[P + "/mass"][:], [c[0] for c in first["mass"]]):
        fail("mass differs")
    if not np.array_equal(f[P + "/radius"][:], [c[0] for c in first["radius"]]):
        fail("radius differs")
    has_body = "body" in first
    if has_body != (P + "/body" in f):
        fail("body dataset present/absent unlike the extxyz body column")
    for i, fr in enumerate(frames):
        c = fr["cols"]
        if times[i] != fr["time"]:
            fail(f"frame {i}: time {times[i]!r} != {fr['time']!r}")
        for name, col in (("position", "pos"), ("velocity", "velo"), ("image", "image"),
                          ("omega", "omega"), ("orientation", "orientation")):
            if col not in c:
                if P + "/" + name in f:
                    fail(f"{name} written but the extxyz has no {col}")
                continue
            if P + "/" + name not in f:
                if name in ("position", "image", "omega", "orientation"):
                    fail(f"{name} missing (the extxyz has {col})")
                continue  # velocity = false
            got = f[P + "/" + name + "/value"][i]
            if not np.array_equal(got, np.array(c[col])):
                fail(f"frame {i}: {name} differs from the extxyz {col}")
        lat = fr["lattice"]
        if list(edges["value"][i].flat) != lat:
            fail(f"frame {i}: box edges {edges['value'][i]} != Lattice {lat}")
        if list(f[P + "/box/offset/value"][i]) != fr["origin"]:
            fail(f"frame {i}: box offset != Origin")
        if [b == "periodic" for b in boundary] != [p == "T" for p in fr["pbc"]]:
            fail(f"boundary {boundary} != pbc {fr['pbc']}")
    if P + "/force" in f:
        fv = f[P + "/force/value"]
        if fv.shape != pos["value"].shape or not np.isfinite(fv[:]).all() or not fv[-1].any():
            fail("force is not a finite, non-zero [frames][N][3] array")

    # observables against thermo.csv (printed with 10 significant digits)
    with open(thermo) as t:
        rows = {int(r["step"]): r for r in csv.DictReader(t)}
    obs = f["observables"]
    columns = ["temperature", "kinetic_energy", "potential_energy", "total_energy", "pressure"]
    for i, s in enumerate(steps):
        r = rows.get(int(s))
        if r is None:
            fail(f"thermo.csv has no row of step {s}")
        for name in columns + ["temperature_translational", "temperature_rotational"]:
            if name not in r or r[name] is None:
                if name in obs:
                    fail(f"observable {name} written without a thermo column")
                continue
            got, want = obs[name]["value"][i], float(r[name])
            if not np.isclose(got, want, rtol=2e-9, atol=1e-12):
                fail(f"step {s}: {name} {got!r} != thermo.csv {want!r}")
        pt = obs["pressure_tensor/value"][i]
        for k, col in enumerate(("pxx", "pyy", "pzz")):
            if not np.isclose(pt[k, k], float(r[col]), rtol=2e-9, atol=1e-12):
                fail(f"step {s}: pressure_tensor[{k}][{k}] != thermo.csv {col}")
        if not np.isclose(obs["number_density/value"][i], float(r["density"]), rtol=2e-9):
            fail(f"step {s}: number_density != thermo.csv density")
    for name in columns:
        if name not in obs:
            fail(f"observable {name} missing")
    print(f"layout: {len(frames)} frames of {len(ids)} particles match the extxyz and "
          f"thermo.csv ({', '.join(sorted(obs))})")


def check_mdanalysis(h5):
    import warnings
    warnings.simplefilter("ignore")
    import MDAnalysis as mda
    f = h5py.File(h5, "r")
    n = f[P + "/position/value"].shape[1]
    u = mda.Universe.empty(n, trajectory=True)
    u.load_new(h5, format="H5MD", convert_units=False)
    if u.trajectory.n_frames != f[P + "/position/value"].shape[0]:
        fail("MDAnalysis counts another number of frames")
    for ts in u.trajectory:
        i = ts.frame
        # MDAnalysis keeps coordinates in float32
        if not np.allclose(ts.positions, f[P + "/position/value"][i], rtol=1e-6, atol=1e-5):
            fail(f"MDAnalysis frame {i}: positions differ")
        if ts.dimensions is None or not np.allclose(
                ts.dimensions[:3], np.diag(f[P + "/box/edges/value"][i]), rtol=1e-6) \
                or not np.allclose(ts.dimensions[3:], 90.0):
            fail(f"MDAnalysis frame {i}: box {ts.dimensions}")
        if ts.has_velocities and not np.allclose(ts.velocities, f[P + "/velocity/value"][i],
                                                 rtol=1e-6, atol=1e-5):
            fail(f"MDAnalysis frame {i}: velocities differ")
        if ts.time != f[P + "/position/time"][i] or ts.data["step"] != f[P + "/position/step"][i]:
            fail(f"MDAnalysis frame {i}: time/step")
        if ts.data["temperature"] != f["observables/temperature/value"][i]:
            fail(f"MDAnalysis frame {i}: observables")
    print(f"MDAnalysis {mda.__version__}: {u.trajectory.n_frames} frames of {n} atoms, same "
          f"positions, velocities, box, steps, times and observables")


def check_same(a, b):
    fa, fb = h5py.File(a, "r"), h5py.File(b, "r")
    items = {}

    def collect(f):
        out = {}

        def add(name):  # (visit stops at the first callback that returns something)
            out[name] = f[name]
        f.visit(add)
        return out

    ia, ib = collect(fa), collect(fb)
    if set(ia) != set(ib):
        fail(f"{b} holds other objects than {a}: {sorted(set(ia) ^ set(ib))}")
    for name, x in ia.items():
        y = ib[name]
        if dict(x.attrs).keys() != dict(y.attrs).keys() or any(
                not np.array_equal(x.attrs[k], y.attrs[k]) for k in x.attrs):
            fail(f"{name}: attributes differ")
        if isinstance(x, h5py.Dataset):
            if x.shape != y.shape or x.dtype != y.dtype:
                fail(f"{name}: shape/type {x.shape} {x.dtype} vs {y.shape} {y.dtype}")
            if x[()].tobytes() != y[()].tobytes():
                fail(f"{name}: values differ")
        items[name] = x
    print(f"same: {len(items)} objects equal bit for bit")


def frames(h5):
    f = h5py.File(h5, "r")
    counts = set()
    def add(name):
        if name.endswith(("value", "step", "time")) and isinstance(f[name], h5py.Dataset):
            counts.add(f[name].shape[0])
    f.visit(add)
    if len(counts) != 1:
        fail(f"{h5}: elements hold different numbers of samples {sorted(counts)}")
    print(counts.pop())


if __name__ == "__main__":
    mode = sys.argv[1]
    if mode == "layout":
        check_layout(*sys.argv[2:5])
    elif mode == "mdanalysis":
        for path in sys.argv[2:]:
            check_mdanalysis(path)
    elif mode == "same":
        check_same(sys.argv[2], sys.argv[3])
    elif mode == "frames":
        frames(sys.argv[2])
    else:
        fail(f"unknown mode {mode}")
