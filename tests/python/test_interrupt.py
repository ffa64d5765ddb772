"""Ctrl-C during Simulation.run(): the run stops within a fraction of a second, writes a
checkpoint of the step it reached and raises KeyboardInterrupt; the checkpoint resumes to the
same trajectory as a run that was never interrupted. The run is a child process that gets a
real SIGINT, as a notebook kernel or a terminal sends it."""
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import mesopart

CHILD = r"""
import sys, mesopart
sim = mesopart.Simulation.from_toml(sys.argv[1], output_dir=sys.argv[2])
sim.add_callback(lambda s: print("running", flush=True) if s.step == 200 else None, 100)
try:
    sim.run(10**9)
except KeyboardInterrupt:
    print("interrupted", sim.step, flush=True)
    sys.exit(0)
sys.exit(3)
"""


def by_tag(sim, name):
    return getattr(sim, name)[np.argsort(sim.tags)].copy()


def test_ctrl_c_checkpoints_the_step_reached_and_resumes(tmp_path, example):
    toml = example("soft_spheres.toml")
    out = str(tmp_path / "interrupted")
    child = subprocess.Popen([sys.executable, "-c", CHILD, toml, out], stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True, env=os.environ.copy())
    try:
        assert child.stdout.readline().strip() == "running", child.stderr.read()
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        line = child.stdout.readline().split()
        stopped = time.monotonic() - sent
        assert child.wait(timeout=30) == 0, child.stderr.read()
    finally:
        if child.poll() is None:
            child.kill()
    assert line[0] == "interrupted", line
    # The callback printed at step 200; the stop check after that step's observers may already
    # see the signal, so the run stops at step 200 or later.
    step = int(line[1])
    assert step >= 200, step
    # 0.1 s between checks, plus writing the checkpoint; generous for a loaded CI machine.
    assert stopped < 5.0, stopped
    # [output.checkpoint] file = "soft_spheres.ckpt": the checkpoint of the step reached.
    ckpt = os.path.join(out, "soft_spheres.ckpt")
    assert os.path.exists(ckpt), os.listdir(out)

    resumed = mesopart.Simulation.from_toml(toml, output_dir=out, resume=ckpt)
    assert resumed.step == step
    resumed.run(50)
    straight = mesopart.Simulation.from_toml(toml, output_dir=str(tmp_path / "straight"))
    straight.run(step + 50)
    assert np.array_equal(by_tag(resumed, "positions"), by_tag(straight, "positions"))
    assert np.array_equal(by_tag(resumed, "velocities"), by_tag(straight, "velocities"))


def test_ctrl_c_inside_a_callback_is_an_interrupt_not_a_failure(tmp_path, example):
    # Ctrl-C while the callback's own Python code runs raises KeyboardInterrupt there: the run
    # stops after that step with the checkpoint of the step, as a signal between steps does
    # (not as a failed callback, which leaves the step's state in failed.ckpt only).
    toml = example("soft_spheres.toml")
    out = str(tmp_path)
    sim = mesopart.Simulation.from_toml(toml, output_dir=out)

    def callback(s):
        if s.step == 300:
            raise KeyboardInterrupt

    sim.add_callback(callback, 100)
    with pytest.raises(KeyboardInterrupt):
        sim.run(10**9)
    assert sim.step == 300
    assert "failed.ckpt" not in os.listdir(out)
    resumed = mesopart.Simulation.from_toml(toml, output_dir=out,
                                            resume=os.path.join(out, "soft_spheres.ckpt"))
    assert resumed.step == 300
