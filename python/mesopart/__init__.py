"""mesopart from Python: the engine's runs and analyses on NumPy arrays.

    import mesopart
    sim = mesopart.Simulation.from_toml("examples/soft_spheres.toml", output_dir="out")
    sim.run(1000)
    print(sim.thermo()["pressure"], sim.positions.shape)

The model is the TOML input's (docs/input-reference.md); Simulation.from_dict builds it from a
dict with the same keys, and takes the particles from NumPy arrays. docs/python.md has the rest.
"""
import os as _os

# OpenMP threads that spin 0.3 ms before sleeping (libgomp's default) take the cores of the
# working threads on a busy machine: 10,000 spins, as `mesopart run` sets (docs/performance.md,
# "Threads on a busy machine"). libgomp reads it when it is loaded, i.e. by the import below,
# unless something imported earlier loaded it; a user's own setting is kept.
if "OMP_WAIT_POLICY" not in _os.environ:
    _os.environ.setdefault("GOMP_SPINCOUNT", "10000")

from ._mesopart import Error, EventDriven, __version__, analysis, styles  # noqa: E402
from ._mesopart import Simulation as _Simulation  # noqa: E402
from .toml_text import to_toml  # noqa: E402

__all__ = ["Simulation", "EventDriven", "Error", "analysis", "styles", "to_toml", "from_dict",
           "__version__"]


class Simulation(_Simulation):
    """A step-based run (soft spheres, DPD, granular DEM, rigid bodies)."""

    @staticmethod
    def from_dict(model, particles=None, output_dir="", name="model.toml", resume=""):
        """Builds the run of `model`, a dict with the keys of a TOML input.

        particles: a dict of arrays for [particles] source = "arrays" (set by this call when
        given): positions (n, 3) and species (n names, or one name), and optionally velocities,
        omega (n, 3), radii, masses, tags (n,) and images (n, 3). The box is the model's [box].
        Errors name the key as the TOML reader does, with `name` for the file. resume: a
        checkpoint of the same model (and particles) to continue from, as from_toml's.
        """
        model = dict(model)
        if particles is not None:
            table = dict(model.get("particles", {}))
            table["source"] = "arrays"
            model["particles"] = table
        return _Simulation._from_toml_string(to_toml(model), name, output_dir, particles, resume)


def from_dict(model, particles=None, output_dir="", name="model.toml"):
    """Simulation.from_dict, or EventDriven for a model with an [event_driven] table."""
    if "event_driven" in model:
        if particles is not None:
            raise ValueError("particles: event-driven runs place their own (the model's keys)")
        return EventDriven._from_toml_string(to_toml(model), name, output_dir)
    return Simulation.from_dict(model, particles, output_dir, name)
