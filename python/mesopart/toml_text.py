"""A dict as TOML text, for the engine's TOML reader: the Python front end builds the same
document the input file would be, so both are read (and checked, and reported) by one reader.

Tables are dicts, arrays of tables ([[pair]]) lists of dicts; values are str, bool, int, float,
lists of those (NumPy scalars and 1-D arrays too). Floats are written with repr, which reads
back to the same double.
"""
import math
import numbers

__all__ = ["to_toml"]


def _key(k):
    if not isinstance(k, str) or not k:
        raise TypeError(f"TOML keys are non-empty strings, not {k!r}")
    if all(c.isalnum() or c in "_-" for c in k):
        return k
    return '"' + k.replace("\\", "\\\\").replace('"', '\\"') + '"'


def _value(v, where):
    if hasattr(v, "tolist") and not isinstance(v, (str, bytes)):
        v = v.tolist()  # NumPy scalars and arrays
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, numbers.Integral):
        return str(int(v))
    if isinstance(v, numbers.Real):
        f = float(v)
        if math.isnan(f):
            return "nan"
        if math.isinf(f):
            return "inf" if f > 0 else "-inf"
        return repr(f)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{_key(k)} = {_value(x, f'{where}.{k}')}"
                                for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_value(x, where) for x in v) + "]"
    raise TypeError(f"{where}: a {type(v).__name__} has no TOML form")


def _is_table_array(v):
    return isinstance(v, (list, tuple)) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def _table(d, path, out):
    plain = [(k, v) for k, v in d.items() if not isinstance(v, dict) and not _is_table_array(v)]
    for k, v in plain:
        out.append(f"{_key(k)} = {_value(v, '.'.join(path + [k]))}")
    for k, v in d.items():
        if isinstance(v, dict):
            out.append("")
            out.append("[" + ".".join(_key(p) for p in path + [k]) + "]")
            _table(v, path + [k], out)
        elif _is_table_array(v):
            for item in v:
                out.append("")
                out.append("[[" + ".".join(_key(p) for p in path + [k]) + "]]")
                _table(item, path + [k], out)


def to_toml(model):
    """The TOML text of `model` (a dict of tables)."""
    if not isinstance(model, dict):
        raise TypeError("a model is a dict of TOML tables")
    out = []
    _table(model, [], out)
    return "\n".join(out).lstrip("\n") + "\n"
