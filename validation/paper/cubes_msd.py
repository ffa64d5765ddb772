#!/usr/bin/python3
"""Centre-of-mass MSDs of many time origins, and D from them, for the cube runs of
validation/paper/fig7.sh (inputs from validation/compare_shapes/make_inputs.py --trajectory).

The on-the-fly MSD of a run ([analysis.body_msd], [event_driven.msd]) has one time origin; a
diffusion coefficient from it scatters by ~10% between seeds at 216 cubes and t = 40. Here the
saved extended-XYZ trajectory gives every body's unwrapped centre of mass at each frame (a
hard cube is one line; a fused-sphere cube is the mean of its member spheres, which are of
equal mass), every frame is a time origin, and D is the slope / 6 of that MSD over a fixed lag
window in the diffusive regime. Lags that share origins are correlated, so no error bar comes
from one MSD: the errors come from independent seeds, and from blocks (disjoint stretches of
one run, each with its own all-origin MSD), the two compared in fig7.py.

Usage as a script: cubes_msd.py TRAJECTORY T_START FIT_START FIT_END [BLOCKS]
  prints D of the whole run after T_START and of each block.
"""
import sys

import numpy as np


def _columns(header):
    """Column index of pos, image and body in an extxyz Properties string."""
    props = header.split("Properties=")[1].split()[0].split(":")
    index, col = {}, 0
    for k in range(0, len(props), 3):
        name, width = props[k], int(props[k + 2])
        index[name] = col
        col += width
    return index


def _lattice(header):
    values = header.split('Lattice="')[1].split('"')[0].split()
    return np.array([float(values[0]), float(values[4]), float(values[8])])


def _time(header):
    return float(header.split("Time=")[1].split()[0])


def centres(path, t_start=0.0):
    """(times, com): the frames at time >= t_start of an extxyz trajectory, com[frame, body]
    the unwrapped centre of mass (pos + image * L; members of a body averaged)."""
    times, frames = [], []
    with open(path) as f:
        while True:
            count_line = f.readline()
            if not count_line.strip():
                break
            n = int(count_line)
            header = f.readline()
            lines = [f.readline() for _ in range(n)]
            t = _time(header)
            if t < t_start - 1e-9:
                continue
            col = _columns(header)
            use = [col["pos"], col["pos"] + 1, col["pos"] + 2,
                   col["image"], col["image"] + 1, col["image"] + 2]
            if "body" in col:
                use.append(col["body"])
            data = np.loadtxt(lines, usecols=use, ndmin=2)
            unwrapped = data[:, 0:3] + data[:, 3:6] * _lattice(header)
            if "body" in col:
                body = data[:, 6].astype(np.int64)
                if body.min() < 0:
                    raise SystemExit(f"{path}: free particles in a run of bodies")
                members = np.bincount(body)
                com = np.stack([np.bincount(body, unwrapped[:, k]) / members
                                for k in range(3)], axis=1)
            else:
                com = unwrapped
            times.append(t)
            frames.append(com)
    if len(frames) < 2:
        raise SystemExit(f"{path}: fewer than two frames after t = {t_start}")
    times = np.array(times)
    spacing = np.diff(times)
    if np.max(np.abs(spacing - spacing.mean())) > 1e-6 * spacing.mean():
        raise SystemExit(f"{path}: frames are not evenly spaced in time")
    return times, np.array(frames)


def msd_all_origins(times, com, max_lag):
    """(lags, msd): the MSD of every lag up to max_lag (time), averaged over every origin of
    the frames and every body, with each frame's mean displacement (a drift of the whole
    system) removed."""
    x = com - com.mean(axis=1, keepdims=True)
    dt = times[1] - times[0]
    kmax = min(int(round(max_lag / dt)), len(times) - 1)
    msd = np.zeros(kmax + 1)
    for k in range(1, kmax + 1):
        d = x[k:] - x[:-k]
        msd[k] = np.mean(np.sum(d * d, axis=2))
    return dt * np.arange(kmax + 1), msd


def check_single_origin(times, com, msd_csv):
    """Compares the one-origin MSD of these centres (origin: the first frame) with the run's
    own on-the-fly MSD file (msd.csv or body_msd.csv, whose origin is the same time) at the
    common lags; raises SystemExit past a relative difference of 1e-6. It proves that the
    centres read from the trajectory (images, member averaging) are the engine's."""
    with open(msd_csv) as f:
        head = f.readline().strip().split(",")
        table = np.loadtxt(f, delimiter=",", ndmin=2)
    lag, ref = table[:, head.index("lag")], table[:, head.index("msd")]
    x = com - com.mean(axis=1, keepdims=True)
    mine = np.mean(np.sum((x - x[0]) ** 2, axis=2), axis=1)
    worst, matched = 0.0, 0
    for t, m in zip(times - times[0], mine):
        k = int(np.argmin(np.abs(lag - t)))
        if abs(lag[k] - t) < 1e-6 * max(1.0, t):
            matched += 1
            worst = max(worst, abs(m - ref[k]) / max(ref[k], 1e-12))
    if matched < min(3, len(times)) or worst > 1e-6:
        raise SystemExit(f"{msd_csv}: the trajectory's centres give another MSD than the run's "
                         f"(worst relative difference {worst:.3g} over {matched} lags)")
    return matched


def check_all_origins(mesopart, trajectory, times, com, max_lag, scratch):
    """For a trajectory of one line per body (hard cubes): compares msd_all_origins with the
    engine's own all-origin MSD (`mesopart analyze msd --origins all`, C++ MsdAccumulator) up
    to max_lag; raises SystemExit past a relative difference of 1e-6."""
    import subprocess
    subprocess.run([mesopart, "analyze", "msd", trajectory, "-o", scratch, "--origins", "all"],
                   check=True, capture_output=True)
    with open(scratch) as f:
        head = f.readline().strip().split(",")
        table = np.loadtxt(f, delimiter=",", ndmin=2)
    lags, mine = msd_all_origins(times, com, max_lag)
    ref = table[: len(mine), head.index("msd")]
    worst = np.max(np.abs(mine[1:] - ref[1:]) / ref[1:])
    if len(ref) != len(mine) or worst > 1e-6:
        raise SystemExit(f"{trajectory}: the all-origin MSD differs from mesopart analyze msd's "
                         f"(worst relative difference {worst:.3g})")


def diffusion(times, com, fit_start, fit_end):
    """D = slope / 6 of the all-origin MSD over lags [fit_start, fit_end]."""
    lags, msd = msd_all_origins(times, com, fit_end)
    window = (lags >= fit_start - 1e-9) & (lags <= fit_end + 1e-9)
    if window.sum() < 3:
        raise SystemExit(f"the fit window [{fit_start}, {fit_end}] holds fewer than 3 lags "
                         f"(frames every {times[1] - times[0]}, run of {times[-1] - times[0]})")
    return np.polyfit(lags[window], msd[window], 1)[0] / 6.0


def block_diffusion(times, com, fit_start, fit_end, blocks):
    """D of each of `blocks` disjoint, equal stretches of the frames."""
    edges = np.linspace(0, len(times), blocks + 1).astype(int)
    return [diffusion(times[a:b], com[a:b], fit_start, fit_end)
            for a, b in zip(edges[:-1], edges[1:])]


def main():
    if len(sys.argv) not in (5, 6):
        raise SystemExit(__doc__)
    t, com = centres(sys.argv[1], float(sys.argv[2]))
    lo, hi = float(sys.argv[3]), float(sys.argv[4])
    print(f"D = {diffusion(t, com, lo, hi):.6g} ({len(t)} frames, {com.shape[1]} bodies)")
    if len(sys.argv) == 6:
        print("blocks:", " ".join(f"{d:.6g}" for d in
                                  block_diffusion(t, com, lo, hi, int(sys.argv[5]))))


if __name__ == "__main__":
    main()
