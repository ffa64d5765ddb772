#!/usr/bin/python3
"""Picture of one frame of a mesopart extended-XYZ trajectory (docs/rendering.md).

  render.py FRAME.xyz -o out.png [--frame K|last] [--color species|body|tilt|<column>]
            [--cmap NAME] [--range LO,HI] [--backend povray|matplotlib|auto] [--size WxH]
            [--view iso|x|y|z|<az,el>] [--no-box] [--rods auto|spheres|cylinders]
            [--solvent hide|show|<species,...>] [--radius SPECIES=R ...] [--title T]
            [--no-legend] [--director x|y|z|<ax,ay,az>] [--pov SCENE.pov]
            [--values FILE.csv:COLUMN] [--log]

Spheres are drawn at their radius column, coloured by species (a legend), by rigid body (a
distinct colour per body, free particles grey), by the tilt of each body's long axis from the
director (degrees, a colour bar) or by any numeric per-particle column (a colour bar; a vector
column by its length, or one component as velo.x). Bodies are drawn whole (their members are
put back together across the periodic boundary, the body's centre inside the box); colinear
bodies (rods, fibres) as spherocylinders. When the frame holds rigid bodies, the species that
have no particle in any body (a DPD solvent) are hidden, since they would cover everything.

Backends: povray (a ray-traced scene, perspective camera; Debian package povray) and
matplotlib (shaded discs and rods, orthographic, painter's algorithm); auto takes povray when
it is installed. A bad file, frame or column is one line on stderr and exit status 2.
"""

import argparse
import colorsys
import os
import shutil
import subprocess
import sys
import tempfile

import matplotlib
import matplotlib.colors
import numpy as np

matplotlib.use("Agg")   # pyplot itself is imported only to draw: errors come back fast

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from extxyz_frames import ExtxyzError, read_frame  # noqa: E402

DEFAULT_RADIUS = 0.5          # half a DPD cutoff: a file without a radius column
SPECIES_COLOURS = ["#4C72B0", "#DD8452", "#55A868", "#C44E52", "#8172B3", "#937860",
                   "#DA8BC3", "#8C8C8C", "#CCB974", "#64B5CD"]
FREE_GREY = (0.62, 0.62, 0.62)
VIEWS = {"iso": (30.0, 25.0), "x": (0.0, 0.0), "y": (90.0, 0.0), "z": (0.0, 90.0)}


class UsageError(Exception):
    """A problem with what the user gave: one line on stderr, exit status 2."""


# ---------------------------------------------------------------- scene construction
class Scene:
    """What is drawn: spheres (centre, radius, rgb), rods (two end centres, radius, rgb) and
    the box edges (12 segments, or none), plus the legend or colour bar that explains the
    colours."""

    def __init__(self):
        self.sphere_c = np.zeros((0, 3))
        self.sphere_r = np.zeros(0)
        self.sphere_rgb = np.zeros((0, 3))
        self.rod_a = np.zeros((0, 3))
        self.rod_b = np.zeros((0, 3))
        self.rod_r = np.zeros(0)
        self.rod_rgb = np.zeros((0, 3))
        self.edges = np.zeros((0, 2, 3))
        self.legend = []          # [(label, rgb)]
        self.colorbar = None      # (cmap, vmin, vmax, label)
        self.hidden = 0

    def points(self):
        """Centres and radii whose spheres hold the scene (for the camera's framing)."""
        c = np.concatenate([self.edges.reshape(-1, 3), self.sphere_c, self.rod_a, self.rod_b])
        r = np.concatenate([np.zeros(2 * len(self.edges)), self.sphere_r, self.rod_r,
                            self.rod_r])
        if not len(c):
            raise UsageError("nothing to draw (every particle is hidden)")
        return c, r


def parse_radius_overrides(items):
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        try:
            if not sep or not name:
                raise ValueError
            out[name] = float(value)
            if out[name] <= 0:
                raise ValueError
        except ValueError:
            raise UsageError(f"--radius '{item}': expected SPECIES=R with R > 0")
    return out


def particle_radii(frame, names, overrides):
    if "radius" in frame.columns:
        r = np.asarray(frame.columns["radius"], dtype=float).copy()
    else:
        r = np.full(frame.n, DEFAULT_RADIUS)
    known = set(names.tolist())
    for species, value in overrides.items():
        if species not in known:
            raise UsageError(f"--radius {species}=...: no species '{species}' in the frame "
                             f"(species: {', '.join(sorted(known))})")
        r[names == species] = value
    return r


def hidden_mask(names, body, solvent):
    """The solvent rule: with rigid bodies in the frame, hide every species none of whose
    particles belongs to a body; without bodies hide nothing. 'show' hides nothing, a list
    hides exactly those species."""
    if solvent == "show":
        return np.zeros(len(names), dtype=bool)
    if solvent == "hide":
        if body is None or not np.any(body >= 0):
            return np.zeros(len(names), dtype=bool)
        in_body = set(names[body >= 0].tolist())
        return np.array([s not in in_body for s in names.tolist()])
    wanted = [s for s in solvent.split(",") if s]
    known = set(names.tolist())
    for s in wanted:
        if s not in known:
            raise UsageError(f"--solvent: no species '{s}' in the frame "
                             f"(species: {', '.join(sorted(known))})")
    return np.isin(names, wanted)


def assemble_bodies(pos, body, frame):
    """Members unwrapped about their body's first member (minimum image on periodic axes),
    then each body shifted by whole box lengths so that its centre lies in the box."""
    out = pos.copy()
    if body is None or not np.any(body >= 0):
        return out
    lengths, origin = frame.lengths, frame.origin
    periodic = np.array(frame.pbc, dtype=bool)
    members = np.nonzero(body >= 0)[0]
    ids, first, inverse = np.unique(body[members], return_index=True, return_inverse=True)
    ref = pos[members[first]]
    delta = pos[members] - ref[inverse]
    shift = np.where(periodic, np.round(delta / lengths) * lengths, 0.0)
    unwrapped = ref[inverse] + delta - shift
    counts = np.bincount(inverse)
    com = np.stack([np.bincount(inverse, unwrapped[:, k]) for k in range(3)], axis=1)
    com /= counts[:, None]
    back = np.where(periodic, np.floor((com - origin) / lengths) * lengths, 0.0)
    out[members] = unwrapped - back[inverse]
    return out


def body_axis(points):
    """The members' principal axis, centre, and largest distance of a member from it."""
    centre = points.mean(axis=0)
    d = points - centre
    _, _, vt = np.linalg.svd(d, full_matrices=False)
    axis = vt[0]
    t = d @ axis
    off = np.linalg.norm(d - np.outer(t, axis), axis=1).max()
    return axis, centre, t, off


def rod_of(points, radii, mode):
    """(a, b, r) when the body is drawn as a spherocylinder, else None. 'cylinders': any
    colinear body of two or more equal spheres; 'auto': also three or more members, each
    touching or overlapping the next (the spherocylinder is then a fair hull of the fused
    spheres); 'spheres': never."""
    if mode == "spheres" or len(points) < 2:
        return None
    r = radii.max()
    if radii.min() < r * (1 - 1e-6):
        return None
    axis, centre, t, off = body_axis(points)
    if off > 1e-3 * r:
        return None
    t = np.sort(t)
    if mode == "auto" and (len(points) < 3 or np.max(np.diff(t)) > 2 * r * (1 + 1e-6)):
        return None
    return centre + t[0] * axis, centre + t[-1] * axis, r


def tilt_values(pos, body, director):
    """Per particle: the angle (degrees, 0..90) between its body's long axis and the
    director; nan for free particles and one-sphere bodies."""
    values = np.full(len(pos), np.nan)
    if body is None:
        return values
    for b in np.unique(body[body >= 0]):
        idx = np.nonzero(body == b)[0]
        if len(idx) < 2:
            continue
        axis, _, _, _ = body_axis(pos[idx])
        values[idx] = np.degrees(np.arccos(min(1.0, abs(float(axis @ director)))))
    return values


def column_values(frame, spec):
    name, _, comp = spec.partition(".")
    if name not in frame.columns:
        numeric = [k for k, v in frame.columns.items() if np.issubdtype(v.dtype, np.number)]
        raise UsageError(f"--color {spec}: the frame has no column '{name}' (numeric columns: "
                         f"{', '.join(numeric)}; or species, body, tilt)")
    v = frame.columns[name]
    if not np.issubdtype(v.dtype, np.number):
        raise UsageError(f"--color {spec}: column '{name}' is not numeric")
    v = np.asarray(v, dtype=float)
    if v.ndim == 1:
        if comp:
            raise UsageError(f"--color {spec}: column '{name}' has one component")
        return v, name
    if not comp:
        return np.linalg.norm(v, axis=1), f"|{name}|"
    k = "xyzw".find(comp) if len(comp) == 1 else -1
    if k < 0 and comp.isdigit():
        k = int(comp)
    if not 0 <= k < v.shape[1]:
        raise UsageError(f"--color {spec}: column '{name}' has {v.shape[1]} components "
                         "(.x .y .z .w or .0 .1 ...)")
    return v[:, k], spec


def body_values(spec, frame, body):
    """--values FILE.csv:COLUMN: a value per body from a CSV with a `body` column (the body
    index of the trajectory) or a `fibre` column (the k-th body in increasing body index, as
    `mesopart analyze fibres --per-fibre` numbers them), and optionally a `step` column (then
    only the rows of this frame's Step are used). Per particle, nan where no row names its
    body."""
    import csv
    path, sep, name = spec.rpartition(":")
    if not sep or not path or not name:
        raise UsageError(f"--values '{spec}': expected FILE.csv:COLUMN")
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise UsageError(f"--values: cannot open '{path}': {e.strerror}")
    if not rows or name not in rows[0]:
        have = ", ".join(rows[0].keys()) if rows else "no rows"
        raise UsageError(f"--values: '{path}' has no column '{name}' ({have})")
    key = "body" if "body" in rows[0] else "fibre" if "fibre" in rows[0] else None
    if key is None:
        raise UsageError(f"--values: '{path}' has neither a body nor a fibre column")
    if "step" in rows[0]:
        step = frame.info.get("Step")
        rows = [r for r in rows if r["step"] != "" and int(r["step"]) == step]
        if not rows:
            raise UsageError(f"--values: '{path}' has no row of step {step} (this frame's)")
    if body is None:
        raise UsageError("--values: the frame has no body column")
    ids = np.unique(body[body >= 0])
    by_body = {}
    for r in rows:
        k = int(r[key])
        if key == "fibre":
            if not 0 <= k < len(ids):
                raise UsageError(f"--values: '{path}': fibre {k}, but the frame has "
                                 f"{len(ids)} bodies")
            k = int(ids[k])
        try:
            by_body[k] = float(r[name])
        except ValueError:
            raise UsageError(f"--values: '{path}': column '{name}' holds '{r[name]}'")
    return np.array([by_body.get(int(b), np.nan) for b in body]), name


def body_colours(body):
    """A distinct colour per body: hues a golden-ratio step apart, so that bodies with
    neighbouring indices (neighbours on a lattice) differ; free particles grey."""
    rgb = np.tile(FREE_GREY, (len(body), 1))
    ids = body >= 0
    hue = np.mod(body[ids] * 0.6180339887, 1.0)
    sat = 0.55 + 0.25 * np.mod(body[ids] * 0.37, 1.0)
    rgb[ids] = np.array([colorsys.hsv_to_rgb(h, s, 0.92) for h, s in zip(hue, sat)])
    return rgb


def box_edges(frame):
    o, L = frame.origin, frame.lengths
    corners = np.array([[i, j, k] for i in (0, 1) for j in (0, 1) for k in (0, 1)], float)
    corners = o + corners * L
    edges = []
    for a in range(8):
        for b in range(a + 1, 8):
            if bin(a ^ b).count("1") == 1:
                edges.append((corners[a], corners[b]))
    return np.array(edges)


def parse_vector(text, what):
    axes = {"x": (1, 0, 0), "y": (0, 1, 0), "z": (0, 0, 1)}
    if text in axes:
        return np.array(axes[text], float)
    try:
        v = np.array([float(s) for s in text.split(",")])
    except ValueError:
        v = np.zeros(0)
    if v.shape != (3,) or np.linalg.norm(v) == 0:
        raise UsageError(f"{what} '{text}': expected x, y, z or three numbers ax,ay,az")
    return v / np.linalg.norm(v)


def _unit(values, vmin, vmax, log):
    """Values onto [0, 1] of the colour map, linearly or logarithmically."""
    with np.errstate(invalid="ignore", divide="ignore"):
        if log:
            return (np.log(values) - np.log(vmin)) / (np.log(vmax) - np.log(vmin))
        return (values - vmin) / (vmax - vmin)


def ordered_species(frame, names):
    """The species in the order of their smallest particle id (ids follow the particles, so
    every frame of a run colours a species alike), else of first appearance."""
    first = list(dict.fromkeys(names.tolist()))
    if "id" not in frame.columns:
        return first
    ids = np.asarray(frame.columns["id"])
    return sorted(first, key=lambda s: ids[names == s].min())


def build_scene(frame, args):
    names = np.asarray(frame.species_names()).astype(str)
    pos = np.asarray(frame.columns["pos"], float) if "pos" in frame.columns else None
    if pos is None:
        raise UsageError(f"{args.trajectory}: the frame has no pos column")
    body = np.asarray(frame.columns["body"], int) if "body" in frame.columns else None
    radii = particle_radii(frame, names, parse_radius_overrides(args.radius))
    hide = hidden_mask(names, body, args.solvent)
    pos = assemble_bodies(pos, body, frame)

    scene = Scene()
    scene.hidden = int(hide.sum())
    species_order = ordered_species(frame, names)
    values = None
    if args.values:
        args.color = "values"
    if args.color == "species":
        colour_of = {s: matplotlib.colors.to_rgb(SPECIES_COLOURS[k % len(SPECIES_COLOURS)])
                     for k, s in enumerate(species_order)}
        rgb = np.array([colour_of[s] for s in names.tolist()])
        for s in species_order:
            shown = int(np.sum((names == s) & ~hide))
            if shown:
                scene.legend.append((f"{s} ({shown})", colour_of[s]))
    elif args.color == "body":
        rgb = body_colours(body if body is not None else np.full(frame.n, -1))
    else:
        if args.values:
            values, label = body_values(args.values, frame, body)
        elif args.color == "tilt":
            values = tilt_values(pos, body, parse_vector(args.director, "--director"))
            label = "tilt from director (degrees)"
        else:
            values, label = column_values(frame, args.color)
        shown = values[~hide & np.isfinite(values)]
        if args.range:
            try:
                vmin, vmax = (float(s) for s in args.range.split(","))
            except ValueError:
                raise UsageError(f"--range '{args.range}': expected LO,HI")
        elif args.color == "tilt":
            vmin, vmax = 0.0, 90.0
        elif len(shown):
            vmin, vmax = float(shown.min()), float(shown.max())
        else:
            vmin, vmax = 0.0, 1.0
        if vmax <= vmin:
            vmax = vmin + 1.0
        if args.log and vmin <= 0:
            raise UsageError(f"--log: the colour range {vmin:g}..{vmax:g} is not positive")
        try:
            cmap = matplotlib.colormaps[args.cmap]
        except KeyError:
            raise UsageError(f"--cmap '{args.cmap}': not a matplotlib colour map")
        scene.colorbar = (cmap, vmin, vmax, label, args.log)
        unit = _unit(values, vmin, vmax, args.log)
        rgb = np.array(cmap(np.clip(unit, 0, 1)))[:, :3]
        rgb[~np.isfinite(values)] = FREE_GREY

    spheres, rods = [], []
    show = ~hide
    free = show if body is None else show & (body < 0)
    spheres.append(np.nonzero(free)[0])
    if body is not None:
        members = np.nonzero(show & (body >= 0))[0]
        order = members[np.argsort(body[members], kind="stable")]
        splits = np.nonzero(np.diff(body[order]))[0] + 1
        for idx in np.split(order, splits) if len(order) else []:
            rod = rod_of(pos[idx], radii[idx], args.rods)
            if rod is None:
                spheres.append(idx)
            else:
                a, b, r = rod
                colour = rgb[idx].mean(axis=0)
                if values is not None and np.all(np.isfinite(values[idx])):
                    v = _unit(values[idx].mean(), vmin, vmax, args.log)
                    colour = np.array(cmap(np.clip(v, 0, 1)))[:3]
                rods.append((a, b, r, colour))
    s = np.concatenate(spheres).astype(int)
    scene.sphere_c, scene.sphere_r, scene.sphere_rgb = pos[s], radii[s], rgb[s]
    if rods:
        scene.rod_a = np.array([r[0] for r in rods])
        scene.rod_b = np.array([r[1] for r in rods])
        scene.rod_r = np.array([r[2] for r in rods])
        scene.rod_rgb = np.array([r[3] for r in rods])
    if not args.no_box and any(frame.pbc):
        scene.edges = box_edges(frame)
    return scene


# ---------------------------------------------------------------- camera
class Camera:
    """View direction d (from the scene towards the camera), screen axes right and up."""

    def __init__(self, view, centre):
        if view in VIEWS:
            az, el = VIEWS[view]
        else:
            try:
                az, el = (float(s) for s in view.split(","))
            except ValueError:
                raise UsageError(f"--view '{view}': expected iso, x, y, z or AZ,EL in degrees")
        a, e = np.radians(az), np.radians(el)
        self.d = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])
        world_up = np.array([0.0, 0.0, 1.0]) if abs(self.d[2]) < 0.999 else \
            np.array([-np.cos(a), -np.sin(a), 0.0]) * np.sign(self.d[2])
        if abs(self.d[2]) >= 0.999 and view == "z":
            world_up = np.array([0.0, 1.0, 0.0])
        self.right = np.cross(-self.d, world_up)
        self.right /= np.linalg.norm(self.right)
        self.up = np.cross(self.right, -self.d)
        self.centre = centre

    def project(self, p):
        q = p - self.centre
        return q @ self.right, q @ self.up, q @ self.d


def frame_scene(scene, view, width, height, margin=0.04):
    pts = scene.points()
    c, r = pts
    centre = 0.5 * ((c - r[:, None]).min(axis=0) + (c + r[:, None]).max(axis=0))
    cam = Camera(view, centre)
    x, y, _ = cam.project(c)
    half_w = max(abs((x - r).min()), abs((x + r).max()))
    half_h = max(abs((y - r).min()), abs((y + r).max()))
    aspect = width / height
    half_w = max(half_w, half_h * aspect) * (1 + margin)
    return cam, half_w, half_w / aspect, pts


# ---------------------------------------------------------------- matplotlib backend
def _shade(rgb, depth_frac):
    """Depth cue: far objects a little darker and paler."""
    f = (0.72 + 0.28 * depth_frac)[:, None]
    return np.clip(rgb * f + (1 - f) * 0.25, 0, 1)


def _circle(cx, cy, r, k=24):
    t = np.linspace(0, 2 * np.pi, k, endpoint=False)
    return np.stack([cx[:, None] + r[:, None] * np.cos(t), cy[:, None] + r[:, None] * np.sin(t)],
                    axis=-1)


def _stadium(ax_, ay_, bx, by, r, k=24):
    """A 2-D spherocylinder outline: half circles round both ends (k vertices in all)."""
    ang = np.arctan2(by - ay_, bx - ax_)
    half = k // 2
    t = np.linspace(-np.pi / 2, np.pi / 2, half)
    tb = ang[:, None] + t[None, :]
    ta = ang[:, None] + np.pi + t[None, :]
    pb = np.stack([bx[:, None] + r[:, None] * np.cos(tb), by[:, None] + r[:, None] * np.sin(tb)], -1)
    pa = np.stack([ax_[:, None] + r[:, None] * np.cos(ta), ay_[:, None] + r[:, None] * np.sin(ta)], -1)
    return np.concatenate([pb, pa], axis=1)


def draw_matplotlib(scene, cam, half_w, half_h, ax):
    """Painter's algorithm: every sphere and rod is three polygons (a dark rim, the body
    colour shifted away from the light, a highlight), drawn far to near."""
    from matplotlib.collections import LineCollection, PolyCollection
    light = np.array([-0.35, 0.35])           # the highlight's offset, in radii, up-left
    sx, sy, sd = cam.project(scene.sphere_c)
    ra, rb = cam.project(scene.rod_a), cam.project(scene.rod_b)
    depth = np.concatenate([sd, 0.5 * (ra[2] + rb[2])])
    lo, hi = (depth.min(), depth.max()) if len(depth) else (0, 1)
    frac = (depth - lo) / (hi - lo) if hi > lo else np.ones_like(depth)
    ns = len(sd)
    base = _shade(np.concatenate([scene.sphere_rgb, scene.rod_rgb]).reshape(-1, 3), frac)
    layers = [(1.0, 0.0, 0.55), (0.82, 0.10, 1.0), (0.25, 0.45, None)]
    polys, colours = [], []
    for scale, shift, dim in layers:
        col = np.clip(base * dim, 0, 1) if dim is not None else 0.6 * base + 0.4
        r = scene.sphere_r * scale
        ox, oy = light[0] * shift * scene.sphere_r, light[1] * shift * scene.sphere_r
        sp = _circle(sx + ox, sy + oy, r) if ns else np.zeros((0, 24, 2))
        rr = scene.rod_r * scale
        # a rod's highlight runs along it, offset across it towards the light
        if len(rr):
            dx, dy = rb[0] - ra[0], rb[1] - ra[1]
            n = np.hypot(dx, dy)
            n[n == 0] = 1
            px, py = -dy / n, dx / n
            side = np.sign(px * light[0] + py * light[1])
            side[side == 0] = 1
            off = shift * scene.rod_r * np.hypot(*light) * side
            rp = _stadium(ra[0] + off * px, ra[1] + off * py, rb[0] + off * px, rb[1] + off * py, rr)
        else:
            rp = np.zeros((0, 24, 2))
        polys.append(np.concatenate([sp, rp]))
        colours.append(col)
    order = np.argsort(depth, kind="stable")
    n_obj = len(depth)
    verts = np.stack(polys, axis=1)[order].reshape(3 * n_obj, 24, 2)
    faces = np.stack(colours, axis=1)[order].reshape(3 * n_obj, 3)

    if len(scene.edges):
        ex, ey, ed = cam.project(scene.edges.reshape(-1, 3))
        segs = np.stack([ex, ey], axis=-1).reshape(-1, 2, 2)
        behind = ed.reshape(-1, 2).mean(axis=1) < 0
        ax.add_collection(LineCollection(segs[behind], colors="0.35", linewidths=0.8, zorder=1))
        ax.add_collection(LineCollection(segs[~behind], colors="0.2", linewidths=1.0, zorder=3))
    ax.add_collection(PolyCollection(verts, facecolors=faces, edgecolors="none", zorder=2,
                                     antialiased=True))
    ax.set_xlim(-half_w, half_w)
    ax.set_ylim(-half_h, half_h)


# ---------------------------------------------------------------- povray backend
def _lin(rgb):
    """sRGB -> linear, since povray 3.7 with assumed_gamma 1 writes sRGB PNGs."""
    rgb = np.asarray(rgb, float)
    return np.where(rgb <= 0.04045, rgb / 12.92, ((rgb + 0.055) / 1.055) ** 2.4)


def _vec(p):
    return f"<{p[0]:.6g},{p[1]:.6g},{p[2]:.6g}>"


def povray_scene(scene, cam, half_w, half_h, pts):
    """A .pov scene: a perspective camera on the view direction, framed to hold every point,
    a key and a fill light, one declared texture per colour."""
    c, r = pts
    radius = (np.linalg.norm(c - cam.centre, axis=1) + r).max()
    dist = 3.5 * radius                       # a field of view of about 2 x 16 degrees
    x, y, d = cam.project(c)
    # a sphere's outline, seen from the camera, reaches r / cos beyond its centre's direction
    x = np.concatenate([x - r, x + r])
    y = np.concatenate([y - r, y + r])
    d = np.concatenate([d, d]) + np.concatenate([r, r])
    aspect = half_w / half_h
    # the tangents of the points' directions from the camera; an off-axis (shifted) frame
    # centres their extent in the image
    tx, ty = x / (dist - d), y / (dist - d)
    mid_x, mid_y = 0.5 * (tx.max() + tx.min()), 0.5 * (ty.max() + ty.min())
    span_w = max(tx.max() - tx.min(), (ty.max() - ty.min()) * aspect) * 1.04
    span_v = span_w / aspect
    loc = cam.centre + cam.d * dist
    out = ["#version 3.7;", "global_settings { assumed_gamma 1.0 }",
           "background { rgb 1 }",
           f"camera {{ perspective location {_vec(loc)} "
           f"direction {_vec(-cam.d + mid_x * cam.right + mid_y * cam.up)} "
           f"right {_vec(cam.right * span_w)} up {_vec(cam.up * span_v)} }}",
           f"light_source {{ {_vec(loc + (cam.up * 0.8 - cam.right * 0.6) * dist)} rgb 0.85 }}",
           f"light_source {{ {_vec(loc + (cam.right * 0.9 - cam.up * 0.2) * dist)} rgb 0.35 "
           "shadowless }",
           "#declare F = finish { ambient 0.18 diffuse 0.75 specular 0.35 roughness 0.03 }"]
    textures = {}

    def texture(rgb):
        key = tuple(np.round(_lin(rgb), 3))
        if key not in textures:
            textures[key] = f"T{len(textures)}"
            out.append(f"#declare {textures[key]} = texture {{ pigment {{ rgb "
                       f"<{key[0]},{key[1]},{key[2]}> }} finish {{ F }} }}")
        return textures[key]

    for c, r, rgb in zip(scene.sphere_c, scene.sphere_r, scene.sphere_rgb):
        out.append(f"sphere {{ {_vec(c)}, {r:.6g} texture {{ {texture(rgb)} }} }}")
    for a, b, r, rgb in zip(scene.rod_a, scene.rod_b, scene.rod_r, scene.rod_rgb):
        t = texture(rgb)
        out.append(f"union {{ cylinder {{ {_vec(a)}, {_vec(b)}, {r:.6g} }} sphere {{ {_vec(a)}, "
                   f"{r:.6g} }} sphere {{ {_vec(b)}, {r:.6g} }} texture {{ {t} }} }}")
    width = 0.0025 * 2 * half_w
    for a, b in scene.edges:
        out.append(f"cylinder {{ {_vec(a)}, {_vec(b)}, {width:.4g} pigment {{ rgb 0.05 }} "
                   "finish { ambient 1 diffuse 0 } }")
        out.append(f"sphere {{ {_vec(a)}, {width:.4g} pigment {{ rgb 0.05 }} "
                   "finish { ambient 1 diffuse 0 } }")
    return "\n".join(out) + "\n"


def render_povray(scene, cam, half_w, half_h, pts, width, height, pov_path):
    text = povray_scene(scene, cam, half_w, half_h, pts)
    with tempfile.TemporaryDirectory(prefix="render_") as tmp:
        # povray's I/O restrictions let it write in its working directory: run it there
        with open(os.path.join(tmp, "scene.pov"), "w") as f:
            f.write(text)
        if pov_path:
            shutil.copyfile(os.path.join(tmp, "scene.pov"), pov_path)
        cmd = ["povray", "+Iscene.pov", "+Oimage.png", "+FN", f"+W{width}", f"+H{height}",
               "+A0.2", "+AM2", "+R3", "-D", "-V", "+WL0"]
        try:
            res = subprocess.run(cmd, cwd=tmp, capture_output=True, text=True)
        except OSError as e:
            raise UsageError(f"cannot run povray: {e.strerror}")
        image = os.path.join(tmp, "image.png")
        if res.returncode != 0 or not os.path.exists(image) or os.path.getsize(image) == 0:
            tail = " | ".join(res.stderr.strip().splitlines()[-3:])
            raise UsageError(f"povray failed (exit status {res.returncode}): {tail}")
        import matplotlib.image
        return matplotlib.image.imread(image)


# ---------------------------------------------------------------- output
def add_key(fig, scene):
    from matplotlib.patches import Patch
    if scene.colorbar is not None:
        cmap, vmin, vmax, label, log = scene.colorbar
        cax = fig.add_axes([0.81, 0.25, 0.025, 0.5])
        norm = (matplotlib.colors.LogNorm if log else matplotlib.colors.Normalize)(vmin, vmax)
        sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=cmap)
        bar = fig.colorbar(sm, cax=cax)
        bar.set_label(label, fontsize=9)
        bar.ax.tick_params(labelsize=8)
    elif scene.legend:
        handles = [Patch(color=c, label=lab) for lab, c in scene.legend]
        fig.legend(handles=handles, loc="upper right", fontsize=9, frameon=True, framealpha=0.85)


def render(args):
    try:
        width, height = (int(s) for s in args.size.lower().split("x"))
        if width < 16 or height < 16 or width > 8000 or height > 8000:
            raise ValueError
    except ValueError:
        raise UsageError(f"--size '{args.size}': expected WxH, 16..8000 pixels each")
    if args.frame != "last":
        try:
            int(args.frame)
        except ValueError:
            raise UsageError(f"--frame '{args.frame}': expected an index (0, 1, -1, ...) or last")
    backend = args.backend
    if backend == "auto":
        backend = "povray" if shutil.which("povray") else "matplotlib"
    elif backend == "povray" and not shutil.which("povray"):
        raise UsageError("--backend povray: povray is not installed (scripts/setup installs "
                         "it; or --backend matplotlib)")
    frame = read_frame(args.trajectory, args.frame)
    scene = build_scene(frame, args)
    # a colour bar takes a strip on the right: the scene is framed in what is left
    bar = scene.colorbar is not None and not args.no_legend
    scene_w = int(round(width * (0.80 if bar else 1.0)))
    cam, half_w, half_h, pts = frame_scene(scene, args.view, scene_w, height)

    import matplotlib.pyplot as plt
    dpi = 100
    fig = plt.figure(figsize=(width / dpi, height / dpi), dpi=dpi)
    ax = fig.add_axes([0, 0, scene_w / width, 1])
    ax.set_axis_off()
    if backend == "povray":
        image = render_povray(scene, cam, half_w, half_h, pts, scene_w, height, args.pov)
        ax.imshow(image, interpolation="nearest", aspect="auto")
    else:
        ax.set_aspect("equal")
        draw_matplotlib(scene, cam, half_w, half_h, ax)
    if not args.no_legend:
        add_key(fig, scene)
    if args.title:
        fig.text(0.02, 0.98, args.title, ha="left", va="top", fontsize=10)
    fig.savefig(args.output, dpi=dpi, facecolor="white")
    plt.close(fig)
    step = frame.info.get("Step", "?")
    print(f"render.py: wrote {args.output} ({backend}, {width}x{height}, step {step}: "
          f"{len(scene.sphere_r)} spheres, {len(scene.rod_r)} rods, {scene.hidden} hidden)")


def main(argv=None):
    ap = argparse.ArgumentParser(prog="render.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("trajectory", help="extended-XYZ file written by mesopart")
    ap.add_argument("-o", "--output", required=True, help="PNG to write")
    ap.add_argument("--frame", default="last", help="frame index (0 first, -1 last) or last")
    ap.add_argument("--color", "--colour", dest="color", default="species",
                    help="species (default), body, tilt, or a numeric column (radius, velo, "
                         "velo.z, omega, mass, id, ...)")
    ap.add_argument("--cmap", default="viridis", help="matplotlib colour map for values")
    ap.add_argument("--range", help="LO,HI of the colour bar (default: the values' range)")
    ap.add_argument("--log", action="store_true", help="a logarithmic colour bar")
    ap.add_argument("--values", metavar="FILE.csv:COLUMN",
                    help="colour bodies by a per-body value from a CSV (a body or fibre "
                         "column, optionally step), e.g. analyze fibres --per-fibre's cluster_size")
    ap.add_argument("--backend", default="auto", choices=["auto", "povray", "matplotlib"])
    ap.add_argument("--size", default="800x800", help="WxH in pixels (default 800x800)")
    ap.add_argument("--view", default="iso", help="iso, x, y, z or AZ,EL in degrees")
    ap.add_argument("--no-box", action="store_true", help="no box outline")
    ap.add_argument("--rods", default="auto", choices=["auto", "spheres", "cylinders"])
    ap.add_argument("--solvent", default="hide",
                    help="hide (default: the species outside every body, when there are "
                         "bodies), show, or a comma list of species to hide")
    ap.add_argument("--radius", action="append", metavar="SPECIES=R",
                    help="draw this species at radius R (repeatable)")
    ap.add_argument("--director", default="z", help="axis of --color tilt (x, y, z, ax,ay,az)")
    ap.add_argument("--title", help="text written at the top left")
    ap.add_argument("--no-legend", action="store_true", help="no legend or colour bar")
    ap.add_argument("--pov", help="povray backend: also keep the scene file here")
    args = ap.parse_args(argv)
    try:
        render(args)
    except (UsageError, ExtxyzError) as e:
        print(f"render.py: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
