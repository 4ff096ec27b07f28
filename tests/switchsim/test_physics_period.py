"""One brain period of physics in one `rollout` call, and the optional physics thread.

The rollout must give the numbers `mj_step` gives row by row; the physics
thread must change only when frames are played (one period late), never the
numbers through thread timing.
"""

import threading

import mujoco
import numpy as np
import pytest

from switchsim import config, match
from switchsim.physics_thread import InlineWorker, PhysicsThread


def _cfg(**m):
    return config.Config().replace(match={"minutes": 0.1, "perception": "global", "seed": 2, **m})


def test_period_rollout_equals_mj_step_row_by_row():
    """The period stepper's `play` against a plain mj_step loop from a copy of the same state, bit for bit."""
    m = match.Match(_cfg())
    m.play(0.5)  # Robots walking, contacts made.
    mc = m.config.match
    rng = np.random.default_rng(0)
    twin = mujoco.MjData(m.model)
    for _ in range(5):
        frames = m.data.ctrl + rng.normal(0.0, 0.05, (mc.motion_frames, m.model.nu))
        state = np.empty(mujoco.mj_stateSize(m.model, mujoco.mjtState.mjSTATE_INTEGRATION))
        mujoco.mj_getState(m.model, m.data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        mujoco.mj_setState(m.model, twin, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        mujoco.mj_forward(m.model, twin)
        twin.qacc_warmstart[:] = m.data.qacc_warmstart
        for row in frames:
            twin.ctrl[:] = row
            mujoco.mj_step(m.model, twin, m.config.control_every)
        m.stepper.play(frames, m.actions)
        for field in ("time", "qpos", "qvel", "xpos", "sensordata", "qacc_warmstart", "ctrl"):
            np.testing.assert_array_equal(getattr(m.data, field), getattr(twin, field), err_msg=field)
    m.close()


def test_trace_records_within_a_period_match_the_live_data():
    """Records read back from the rollout's states equal those taken from the data as it is stepped."""
    fast = match.Match(_cfg(trace_hz=50.0))
    held = match.Match(_cfg(trace_hz=50.0))
    held.stepper.step_by_step = True  # The path a hold takes, which records from the live data.
    for m in (fast, held):
        m.play(0.5)
    assert len(fast.trace.t) == len(held.trace.t) > 20
    np.testing.assert_array_equal(np.array(fast.trace.t), np.array(held.trace.t))
    np.testing.assert_array_equal(np.array(fast.trace.qpos), np.array(held.trace.qpos))
    np.testing.assert_array_equal(np.array(fast.trace.poses), np.array(held.trace.poses))
    for m in (fast, held):
        m.close()


def test_physics_thread_plays_frames_one_period_late():
    """The first period plays the kick-off posture; the brains' first frames come one period later."""
    m = match.Match(_cfg(physics_thread=True))
    home = m.data.ctrl.copy()
    m.tick()
    np.testing.assert_array_equal(m.data.ctrl, home)  # Still the kick-off posture.
    assert any(a is not None for a in m.actions)  # But the brains have decided.
    decided = m.stepper.frames[-1].copy()  # The next period's frames.
    m.tick()
    np.testing.assert_array_equal(m.data.ctrl, decided)
    m.close()


def test_physics_thread_numbers_do_not_depend_on_the_thread():
    """Stepping on the worker or inline after thinking: the same match, twice over."""
    runs = []
    for inline in (False, True, False):
        m = match.Match(_cfg(physics_thread=True), physics_worker=InlineWorker() if inline else None)
        m.play(2.0)
        runs.append((m.data.qpos.copy(), np.array(m.trace.qpos), m.stats.figures(m.data.time, m.events, m.names,
                                                                              m.radio, m.referee)["role_switches"]))
        m.close()
    for other in runs[1:]:
        np.testing.assert_array_equal(runs[0][0], other[0])
        np.testing.assert_array_equal(runs[0][1], other[1])
        assert runs[0][2] == other[2]


def test_physics_thread_robots_still_walk_and_play():
    """One period of latency must not stop the team: the striker reaches the ball."""
    m = match.Match(_cfg(physics_thread=True, seed=0))
    start = m.world.ball_position(m.data)[:2].copy()
    m.play(6.0)
    touched = m.stats.figures(m.data.time, m.events, m.names, m.radio, m.referee)
    moved = np.hypot(*(m.world.ball_position(m.data)[:2] - start))
    assert moved > 0.1 or m.score["blue"] > 0, touched
    m.close()


def test_physics_thread_runs_jobs_and_hands_back_errors():
    worker = PhysicsThread()
    seen = []
    worker.start(lambda: seen.append(threading.current_thread().name))
    worker.join()
    assert seen == ["switchsim-physics"]

    def fail():
        raise ValueError("boom")

    worker.start(fail)
    with pytest.raises(ValueError, match="boom"):
        worker.join()
    worker.start(lambda: seen.append("again"))  # Still usable after an error.
    with pytest.raises(RuntimeError, match="join"):
        worker.start(lambda: None)
    worker.close()
    assert seen[-1] == "again"
    with pytest.raises(RuntimeError, match="closed"):
        worker.start(lambda: None)
    worker.close()  # Twice is fine.


def test_physics_thread_must_be_a_bool():
    with pytest.raises(config.ConfigError, match="physics_thread"):
        config.Config().replace(match={"physics_thread": "yes"})


@pytest.mark.parametrize("physics_thread", [False, True])
def test_an_unstable_simulation_is_an_error_naming_the_warning(physics_thread, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # MuJoCo logs the warning to MUJOCO_LOG.TXT in the working folder.
    m = match.Match(_cfg(physics_thread=physics_thread))
    m.play(0.1)
    m.data.qvel[m.world.ball_qvel] = np.nan  # MuJoCo's step reports a bad qvel.
    with pytest.raises(match.SimulationError, match=r"unstable simulation near t=.*mjWARN_BADQVEL") as error:
        m.tick()
    m.close()
    # The game time it names is the match's, not the clock MuJoCo reset after the bad step.
    assert float(str(error.value).split("near t=")[1].split(" s")[0]) >= 0.09
