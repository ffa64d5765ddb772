"""Every script of examples/python runs (short: the step or time argument each takes) and prints
what it promises."""
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

SHORT = {"soft_spheres.py": "300", "dpd_from_arrays.py": "500", "granular_pour.py": "2000",
         "rigid_cubes.py": "200", "hard_spheres.py": "2"}
EXPECT = {"soft_spheres.py": "first peak", "dpd_from_arrays.py": "Groot-Warren",
          "granular_pour.py": "<Z>", "rigid_cubes.py": "T_rot", "hard_spheres.py": "Carnahan"}


def test_every_example_is_listed():
    scripts = sorted(f for f in os.listdir(os.path.join(SOURCE_DIR, "examples", "python"))
                     if f.endswith(".py"))
    assert scripts == sorted(SHORT), scripts


@pytest.mark.parametrize("script", sorted(SHORT))
def test_example_runs(script, tmp_path):
    path = os.path.join(SOURCE_DIR, "examples", "python", script)
    r = subprocess.run([sys.executable, path, SHORT[script]], cwd=tmp_path, capture_output=True,
                       text=True, timeout=300, env=dict(os.environ, OMP_NUM_THREADS="1"))
    assert r.returncode == 0, r.stderr
    assert EXPECT[script] in r.stdout, r.stdout
