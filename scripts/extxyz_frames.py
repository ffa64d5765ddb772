"""Reader for the extended-XYZ trajectories that mesopart writes (docs/outputs.md).

Importable by the scripts beside it (render.py, density_profile.py) and by validation scripts
(sys.path.insert(0, "<repo>/scripts")). Needs only numpy.

    from extxyz_frames import read_frame, read_frames, ExtxyzError
    frame = read_frame("trajectory.xyz", "last")        # or an index: 0, 1, -1, ...
    frame.n, frame.cell (3x3), frame.origin (3), frame.pbc (3 bools), frame.info["Step"]
    frame.columns["pos"]        # (n, 3) float array; every Properties= column by its name:
    frame.columns["species_name"], frame.columns["body"], frame.columns["radius"], ...

Columns of type R are float arrays, I integer arrays, S string arrays, L booleans; a column of
count 1 is one-dimensional, otherwise (n, count). Any problem (missing file, truncated frame, a
line with too few fields, a frame index out of range) raises ExtxyzError, whose message names
the file and the line.
"""

import re

import numpy as np


class ExtxyzError(Exception):
    """A problem with the file: the message names the file (and line)."""


class Frame:
    def __init__(self, n, cell, origin, pbc, info, columns):
        self.n = n
        self.cell = cell
        self.origin = origin
        self.pbc = pbc
        self.info = info
        self.columns = columns

    @property
    def lengths(self):
        return np.diag(self.cell).copy()

    def species_names(self):
        """The input's species names (species_name), else the element symbols (species)."""
        for key in ("species_name", "species"):
            if key in self.columns:
                return self.columns[key]
        raise ExtxyzError("frame has neither a species_name nor a species column")


_TYPES = {"R": float, "I": int, "S": str, "L": str}


def _parse_comment(path, lineno, comment):
    lattice = re.search(r'Lattice="([^"]*)"', comment)
    props = re.search(r"Properties=(\S+)", comment)
    if not lattice or not props:
        raise ExtxyzError(f"{path}:{lineno}: frame without Lattice= or Properties=")
    try:
        cell = np.array([float(v) for v in lattice.group(1).split()]).reshape(3, 3)
    except ValueError:
        raise ExtxyzError(f"{path}:{lineno}: Lattice= is not 9 numbers")
    origin_match = re.search(r'Origin="([^"]*)"', comment)
    origin = (np.array([float(v) for v in origin_match.group(1).split()])
              if origin_match else np.zeros(3))
    pbc_match = re.search(r'pbc="([^"]*)"', comment)
    pbc = ([v.upper().startswith("T") for v in pbc_match.group(1).split()]
           if pbc_match else [True, True, True])
    info = {}
    for key in ("Time", "Step"):
        m = re.search(rf"\b{key}=(\S+)", comment)
        if m:
            info[key] = float(m.group(1)) if key == "Time" else int(m.group(1))
    fields = props.group(1).split(":")
    if len(fields) % 3:
        raise ExtxyzError(f"{path}:{lineno}: Properties= is not name:type:count triples")
    layout, column = [], 0
    for k in range(0, len(fields), 3):
        name, kind, count = fields[k], fields[k + 1], int(fields[k + 2])
        if kind not in _TYPES:
            raise ExtxyzError(f"{path}:{lineno}: column '{name}' has unknown type '{kind}'")
        layout.append((name, kind, column, count))
        column += count
    return cell, origin, pbc, info, layout, column


def _frame_header(path, f, lineno):
    """Reads the count line and the comment line; None at the end of the file."""
    line = f.readline()
    while line and not line.strip():
        lineno += 1
        line = f.readline()
    if not line:
        return None
    try:
        n = int(line)
    except ValueError:
        raise ExtxyzError(f"{path}:{lineno + 1}: expected a particle count, got '{line.strip()[:40]}'")
    comment = f.readline()
    if not comment:
        raise ExtxyzError(f"{path}:{lineno + 2}: file ends after the particle count")
    return n, comment, lineno + 2


def _parse_body(path, f, n, comment_lineno, comment):
    cell, origin, pbc, info, layout, width = _parse_comment(path, comment_lineno, comment)
    rows = []
    for i in range(n):
        line = f.readline()
        if not line:
            raise ExtxyzError(f"{path}:{comment_lineno + i + 1}: file ends inside a frame "
                              f"({i} of {n} particle lines)")
        parts = line.split()
        if len(parts) < width:
            raise ExtxyzError(f"{path}:{comment_lineno + i + 1}: {len(parts)} fields, "
                              f"Properties= asks for {width}")
        rows.append(parts[:width])
    table = np.array(rows, dtype=str).reshape(n, width)
    columns = {}
    for name, kind, start, count in layout:
        raw = table[:, start:start + count]
        try:
            if kind == "R":
                values = raw.astype(float)
            elif kind == "I":
                values = raw.astype(np.int64)
            elif kind == "L":
                values = np.char.upper(raw.astype(str)) == "T"
            else:
                values = raw
        except ValueError:
            raise ExtxyzError(f"{path}:{comment_lineno}: column '{name}' of a frame holds a "
                              "value that is not of its type")
        columns[name] = values[:, 0] if count == 1 else values
    return Frame(n, cell, origin, pbc, info, columns)


def _skip(path, f, n, comment_lineno):
    for i in range(n):
        if not f.readline():
            raise ExtxyzError(f"{path}:{comment_lineno + i + 1}: file ends inside a frame "
                              f"({i} of {n} particle lines)")


def _open(path):
    try:
        return open(path)
    except OSError as e:
        raise ExtxyzError(f"cannot open '{path}': {e.strerror}")


def count_frames(path):
    """Number of frames, reading only the headers."""
    with _open(path) as f:
        lineno, count = 0, 0
        while True:
            header = _frame_header(path, f, lineno)
            if header is None:
                return count
            n, _, lineno = header
            _skip(path, f, n, lineno)
            lineno += n
            count += 1


def read_frames(path):
    """Yields every frame of the file in order."""
    with _open(path) as f:
        lineno = 0
        while True:
            header = _frame_header(path, f, lineno)
            if header is None:
                return
            n, comment, lineno = header
            yield _parse_body(path, f, n, lineno, comment)
            lineno += n


def read_frame(path, index="last"):
    """One frame: index 0, 1, ... from the start, -1, -2, ... from the end, or "last".
    Frames before it are skipped without being parsed."""
    total = None
    if index == "last":
        index = -1
    index = int(index)
    if index < 0:
        total = count_frames(path)
        if total == 0:
            raise ExtxyzError(f"'{path}' holds no frame")
        if index < -total:
            raise ExtxyzError(f"frame {index}: '{path}' holds {total} frame(s)")
        index += total
    with _open(path) as f:
        lineno, k = 0, 0
        while True:
            header = _frame_header(path, f, lineno)
            if header is None:
                raise ExtxyzError(f"frame {index}: '{path}' holds {k} frame(s)")
            n, comment, lineno = header
            if k == index:
                return _parse_body(path, f, n, lineno, comment)
            _skip(path, f, n, lineno)
            lineno += n
            k += 1
