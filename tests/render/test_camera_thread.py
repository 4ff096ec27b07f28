"""The head cameras on a worker thread: the same images as synchronous rendering, and clean errors."""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from arena import composer  # noqa: E402
from render.camera_thread import CameraThread  # noqa: E402
from render.head_cameras import HeadCameras  # noqa: E402


@pytest.fixture(scope="module")
def world():
    w = composer.compose(blue=2, red=0)
    data = mujoco.MjData(w.model)
    w.reset_to_kickoff(data)
    w.place_ball(data, -1.2, 0.1)
    mujoco.mj_forward(w.model, data)
    return w, data


def test_thread_renders_what_the_synchronous_cameras_render(world):
    w, data = world
    names = [w.model.camera(w.indices[s].camera_id).name for s in w.robots]
    sync = HeadCameras(w.model, names)
    expected = sync.render_all(data)
    sync.close()
    with CameraThread(w.model, names) as cameras:
        assert not cameras.pending
        cameras.submit(data.qpos)
        assert cameras.pending
        # The caller may step on while the frame renders: the thread draws the submitted pose.
        qpos = data.qpos.copy()
        data.qpos[0] += 0.5
        mujoco.mj_forward(w.model, data)
        images = cameras.collect()
        data.qpos[:] = qpos
        mujoco.mj_forward(w.model, data)
        for name in names:
            assert images[name].shape == (160, 208, 3)
            # Within a rounding level: the thread rebuilds the pose with mj_kinematics.
            assert np.mean(np.abs(images[name].astype(int) - expected[name].astype(int))) < 0.5
        cameras.submit(data.qpos)
        again = cameras.collect()
        for name in names:
            np.testing.assert_array_equal(again[name], images[name])


def test_collect_without_submit_and_double_submit_are_errors(world):
    w, data = world
    name = w.model.camera(w.indices[w.robots[0]].camera_id).name
    with CameraThread(w.model, [name]) as cameras:
        with pytest.raises(RuntimeError, match="nothing was submitted"):
            cameras.collect()
        cameras.submit(data.qpos)
        with pytest.raises(RuntimeError, match="collect"):
            cameras.submit(data.qpos)
        cameras.collect()


def test_unknown_camera_is_reported_in_the_callers_thread(world):
    w, _ = world
    with pytest.raises(ValueError, match="not in the model"):
        CameraThread(w.model, ["nobody/head_camera"])


def test_a_process_that_never_closes_its_cameras_still_exits_cleanly():
    """The thread's GL context is freed before the interpreter tears EGL down (no crash at exit)."""
    import subprocess
    import sys

    code = ("from arena import composer\n"
            "import mujoco\n"
            "from render.camera_thread import CameraThread\n"
            "w = composer.compose(blue=1, red=0)\n"
            "d = mujoco.MjData(w.model)\n"
            "c = CameraThread(w.model, [w.model.camera(w.indices[w.robots[0]].camera_id).name])\n"
            "c.submit(d.qpos)\n"
            "c.collect()\n")
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    done = subprocess.run([sys.executable, "-c", code], cwd=root, capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": root})
    assert done.returncode == 0, done.stderr
    assert "Traceback" not in done.stderr
