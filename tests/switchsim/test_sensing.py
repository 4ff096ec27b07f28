"""switchsim/sensing.py: from the simulator's truth to what each brain may see, at each perception level.

Includes the information-honesty guard (docs/architecture.md, "Perception
levels"): in `camera` mode the true ball and the teammates reach a brain only
through its rendered image.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np
import pytest

from arena import composer
from arena.dimensions import Team, world_to_team
from controllers.attitude import FALL_TILT, tilt_angle
from controllers import walk
from controllers.brain import Brain
from coordination.config import CoordinationConfig
from perception.detector import BallDetector
from switchsim import config as cfg
from switchsim.match import Match
from switchsim.sensing import Sensing

BALL_IN_VIEW = (0.5, 0.0)  # World metres: ~0.9 m in front of blue/2 at kick-off, in its camera's view.


def _world(blue: int = 2, ball=BALL_IN_VIEW):
    w = composer.compose(blue=blue, red=0)
    data = mujoco.MjData(w.model)
    w.reset_to_kickoff(data)
    w.place_ball(data, *ball)
    mujoco.mj_forward(w.model, data)
    return w, data


def _match_config(**match):
    return cfg.Config().replace(match=match).match


def _sensing(w, perception: str, seed: int = 0, **match) -> Sensing:
    robots = [w.indices[s] for s in w.robots]
    return Sensing(w.model, robots, _match_config(perception=perception, **match), w.dims,
                   np.random.default_rng(seed))


def _moved_copy(w, data, ball=None, robot=None):
    """A copy of the state with the ball (world x, y) and/or robot (index, (x, y, heading)) moved."""
    twin = mujoco.MjData(w.model)
    mujoco.mj_copyData(twin, w.model, data)
    if ball is not None:
        w.place_ball(twin, *ball)
    if robot is not None:
        i, pose = robot
        w.place_robot(twin, w.robots[i], pose)
    mujoco.mj_forward(w.model, twin)
    return twin


def _inputs(obs) -> dict:
    """Every brain input of an observation but the image itself (frames: their capture-time facts)."""
    out = {}
    for f in dataclasses.fields(obs):
        value = getattr(obs, f.name)
        if f.name == "frame" and value is not None:
            value = {g.name: getattr(value, g.name) for g in dataclasses.fields(value) if g.name != "pixels"}
        out[f.name] = value
    return out


def _first_states_image(ob, oa) -> None:
    """Hand `ob` the image of `oa`'s frame, as taken (its pixels in its space): the state change
    behind `ob` is not rendered."""
    ob.frame = dataclasses.replace(ob.frame, pixels=oa.frame.pixels, space=oa.frame.space)


def _assert_same_inputs(a, b) -> None:
    ia, ib = _inputs(a), _inputs(b)
    assert ia.keys() == ib.keys()
    for key in ia:
        va, vb = ia[key], ib[key]
        if isinstance(va, dict):
            for k in va:
                np.testing.assert_array_equal(va[k], vb[k], err_msg=f"frame.{k}")
        else:
            np.testing.assert_array_equal(va, vb, err_msg=key)


# --- what each level hands over ------------------------------------------------------------------

def test_every_level_reports_the_pose_in_the_team_frame_with_seeded_noise():
    w, data = _world(blue=1)
    index = w.indices[w.robots[0]]
    for level in ("camera", "oracle", "global"):
        exact = _sensing(w, level, pose_noise_xy=0.0, pose_noise_heading=0.0, camera_thread=False,
                         body_sensors="ideal", localisation="noisy")
        try:
            obs = exact.sense(data, 0.0, None)[0]
            truth = exact.true_pose(data, 0)
            assert obs.pose == pytest.approx(world_to_team(Team.BLUE, *truth))
            np.testing.assert_array_equal(obs.joints, data.qpos[index.joint_qpos])
            assert obs.trunk_height == pytest.approx(data.xpos[index.trunk_body_id, 2])
            assert abs(obs.trunk_roll) < 0.1 and abs(obs.trunk_pitch) < 0.1  # Standing.
        finally:
            exact.close()
    truth = _sensing(w, "global", localisation="truth")  # Exact, whatever the noise settings.
    assert truth.sense(data, 0.0, None)[0].pose == pytest.approx(world_to_team(Team.BLUE, *truth.true_pose(data, 0)))
    noisy = [_sensing(w, "global", seed=7) for _ in range(2)]
    a, b = (s.sense(data, 0.0, None)[0] for s in noisy)
    assert a.pose == b.pose  # Same seed, same noise.
    assert a.pose != pytest.approx(world_to_team(Team.BLUE, *noisy[0].true_pose(data, 0)), abs=1e-6)


def test_global_hands_every_robot_the_true_ball_and_camera_none():
    w, data = _world()
    s = _sensing(w, "global")
    for i, obs in enumerate(s.sense(data, 0.0, None)):
        team = w.robots[i].team
        assert obs.frame is None
        assert obs.ball_percept.xy == pytest.approx(world_to_team(team, *BALL_IN_VIEW))


def test_oracle_hands_the_ball_only_inside_the_view_cone():
    w, data = _world()
    s = _sensing(w, "oracle")
    seen = s.sense(data, 0.0, None)[1]  # blue/2 faces the ball, 0.9 m ahead.
    assert seen.frame is None and seen.ball_percept is not None
    assert seen.ball_percept.xy == pytest.approx(BALL_IN_VIEW, abs=0.2)
    behind = _moved_copy(w, data, ball=(-1.5, 0.0))  # Behind blue/2; ~0.9 m ahead of the goalkeeper.
    obs = s.sense(behind, 0.032, None)
    assert obs[1].ball_percept is None  # Behind blue/2's camera.
    assert obs[0].ball_percept is not None  # In front of the goalkeeper.


def test_camera_frames_come_at_the_camera_rate_with_their_capture_facts():
    w, data = _world(blue=1)
    s = _sensing(w, "camera", camera_thread=False)
    try:
        period = 1.0 / s.match.camera_hz
        frames = [s.sense(data, k * 0.032, None)[0].frame for k in range(16)]  # 0.512 s of brain periods.
        times = [f.t for f in frames if f is not None]
        # A frame is taken at the first brain period at or after it is due: 30 a second on average.
        assert len(times) == math.floor(15 * 0.032 / period) + 1
        assert {round(b - a, 6) for a, b in zip(times, times[1:])} == {0.032, 0.064}
        f = next(f for f in frames if f is not None)
        assert f.image.shape == (160, 208, 3) and f.image.dtype == np.uint8
    finally:
        s.close()


def test_a_tilted_trunk_counts_as_fallen():
    w, data = _world(blue=1)
    index = w.indices[w.robots[0]]
    s = _sensing(w, "global")
    s.sense(data, 0.0, None)
    assert s.last_fallen == [False]
    tilt = FALL_TILT + 0.1  # About the world x axis.
    data.qpos[index.root_qpos + 3:index.root_qpos + 7] = (math.cos(tilt / 2), math.sin(tilt / 2), 0.0, 0.0)
    mujoco.mj_forward(w.model, data)
    s.sense(data, 0.032, None)
    assert s.last_fallen == [True]


def test_ers7_body_sensors_are_noisy_encoders_an_accelerometer_and_no_gyro():
    w, data = _world(blue=1)
    index = w.indices[w.robots[0]]
    s = _sensing(w, "global", seed=2)  # body_sensors = "ers7" is the default.
    obs = s.sense(data, 0.0, None)[0]
    truth = data.qpos[index.joint_qpos]
    assert obs.yaw_rate is None  # The ERS-7 had no gyro.
    assert not np.array_equal(obs.joints, truth)
    np.testing.assert_allclose(obs.joints, truth, atol=0.03)
    # Standing: height from the legs within a centimetre of the truth, attitude level.
    assert obs.trunk_height == pytest.approx(float(data.xpos[index.trunk_body_id, 2]), abs=0.01)
    assert abs(obs.trunk_roll) < 0.05 and abs(obs.trunk_pitch) < 0.05
    tilted = _moved_copy(w, data)
    tilt = FALL_TILT + 0.3
    tilted.qpos[index.root_qpos + 3:index.root_qpos + 7] = (math.cos(tilt / 2), math.sin(tilt / 2), 0.0, 0.0)
    tilted.qpos[index.root_qpos + 2] = 0.3
    mujoco.mj_forward(w.model, tilted)
    # A robot at rest on its side: the accelerometer reads gravity's reaction sideways.
    tilted.sensordata[index.sensors["trunk_accel"]] = (0.0, 9.81 * math.sin(tilt), 9.81 * math.cos(tilt))
    for k in range(1, 12):
        obs = s.sense(tilted, 0.032 * k, None)[0]
    assert tilt_angle(obs.trunk_quat) > FALL_TILT  # The get-up's fast filter notices the fall in 0.35 s...
    for k in range(12, 160):
        obs = s.sense(tilted, 0.032 * k, None)[0]
    assert obs.trunk_roll == pytest.approx(tilt, abs=0.05)  # ...the slow one (roll, pitch) follows in seconds.


# --- the information-honesty guard ---------------------------------------------------------------

@pytest.mark.parametrize("camera_thread", [False, True])
def test_camera_mode_brain_inputs_do_not_depend_on_the_true_ball_or_teammates(camera_thread):
    """Moving the ball or a teammate without re-rendering changes nothing a brain is given.

    Two sensings from one seed read two states that differ only in the ball's (then a teammate's)
    position. With the images of the first state handed to both (the state change not rendered),
    every other observation field must be equal, and two brains fed them must act alike.
    """
    w, data = _world()
    ball_seen = BallDetector().detect  # The ball is really in view: the image does carry it.
    probe = _sensing(w, "camera", camera_thread=False)
    try:
        assert ball_seen(probe.sense(data, 0.0, None)[1].frame.image) is not None
    finally:
        probe.close()
    moves = {"ball": dict(ball=(1.6, -1.0)),
             "teammate": dict(robot=(0, (-1.0, 1.2, 0.5)))}  # blue/1 moved: blue/2's inputs must not change.
    watched = {"ball": (0, 1), "teammate": (1,)}
    for what, move in moves.items():
        other = _moved_copy(w, data, **move)
        a, b = (_sensing(w, "camera", seed=3, camera_thread=camera_thread) for _ in range(2))
        brains = [[_brain(w, i) for i in range(len(w.robots))] for _ in range(2)]
        try:
            frames = 0
            for k in range(6):
                t = k * 0.032
                obs_a, obs_b = a.sense(data, t, None), b.sense(other, t, None)
                for i in watched[what]:
                    oa, ob = obs_a[i], obs_b[i]
                    _assert_same_inputs(oa, ob)
                    if oa.frame is not None:
                        frames += 1
                        _first_states_image(ob, oa)
                    _assert_same_actions(_act(brains[0][i], oa), _act(brains[1][i], ob))
            assert frames >= 2 * len(watched[what]), what
        finally:
            a.close()
            b.close()


def test_camera_localisation_hands_no_pose_only_announced_placements():
    w, data = _world(blue=1)
    s = _sensing(w, "camera", camera_thread=False)  # localisation "auto" is "camera" here.
    try:
        assert s.localisation == "camera"
        assert s.sense(data, 0.0, None)[0].pose is None
        s.placements[0] = (-1.0, 0.5, 0.25)  # As `switchsim.pitch.Pitch.place_robot` leaves it.
        first, second = s.sense(data, 0.032, None)[0], s.sense(data, 0.064, None)[0]
        assert first.placed == pytest.approx((-1.0, 0.5, 0.25)) and first.pose is None
        assert second.placed is None  # Handed over once.
    finally:
        s.close()


@pytest.mark.parametrize("localisation, same", [("camera", True), ("noisy", False)])
def test_camera_localisation_brain_inputs_do_not_depend_on_the_true_pose(localisation, same):
    """Move a robot's own true pose in a copy of the state, without re-rendering: under camera
    localisation no input of its brain may change (its pose comes from its images and odometry),
    and two brains fed them act alike. Under `noisy` the pose is the truth plus noise, so there the
    same check must fail: the test can tell."""
    w, data = _world()
    moved = _moved_copy(w, data, robot=(1, (-1.0, 1.2, 0.5)))  # blue/2 itself, in its home posture.
    moved.sensordata[:] = data.sensordata  # Same body-sensor readings; only the truth moved.
    a, b = (_sensing(w, "camera", seed=3, camera_thread=False, localisation=localisation) for _ in range(2))
    brains = [_brain(w, 1, localisation, seed=4) for _ in range(2)]
    try:
        frames = 0
        for k in range(6):
            t = k * 0.032
            oa, ob = a.sense(data, t, None)[1], b.sense(moved, t, None)[1]
            if not same:
                with pytest.raises(AssertionError):
                    _assert_same_inputs(oa, ob)
                return
            _assert_same_inputs(oa, ob)
            if oa.frame is not None:
                frames += 1
                _first_states_image(ob, oa)
            _assert_same_actions(_act(brains[0], oa), _act(brains[1], ob))
            assert oa.pose == ob.pose  # The brains' own estimates, written back, agree too.
        assert frames >= 2
    finally:
        a.close()
        b.close()


@pytest.mark.parametrize("body_sensors, same", [("ers7", True), ("ideal", False)])
def test_camera_mode_body_inputs_come_from_the_modelled_sensors_only(body_sensors, same):
    """Lift a robot's trunk in a copy of the state while its accelerometer and joints read the same:
    under ers7 body sensors no brain input may change (height comes from the legs, attitude from the
    accelerometer). The `ideal` sensors read the truth, so there the same check must fail: the test
    can tell."""
    w, data = _world(blue=1)
    index = w.indices[w.robots[0]]
    lifted = _moved_copy(w, data)
    lifted.qpos[index.root_qpos + 2] += 0.05
    mujoco.mj_forward(w.model, lifted)
    lifted.sensordata[:] = data.sensordata  # Same sensor readings; the simulator's truth moved.
    a, b = (_sensing(w, "camera", seed=3, camera_thread=False, body_sensors=body_sensors) for _ in range(2))
    try:
        for k in range(3):
            oa, ob = a.sense(data, 0.032 * k, None)[0], b.sense(lifted, 0.032 * k, None)[0]
            if same:
                _assert_same_inputs(oa, ob)
            else:
                with pytest.raises(AssertionError):
                    _assert_same_inputs(oa, ob)
    finally:
        a.close()
        b.close()


def test_camera_mode_frames_go_through_the_camera_model():
    """ers7 frames are not the render: noise (seeded, so equal across two sensings of one seed)."""
    w, data = _world(blue=1)
    raw = _sensing(w, "camera", camera_thread=False, camera_model="ideal")
    a, b = (_sensing(w, "camera", seed=9, camera_thread=False) for _ in range(2))
    try:
        ideal = raw.sense(data, 0.0, None)[0].frame.image
        fa, fb = a.sense(data, 0.0, None)[0].frame.image, b.sense(data, 0.0, None)[0].frame.image
        np.testing.assert_array_equal(fa, fb)
        assert np.abs(fa.astype(int) - ideal.astype(int)).mean() > 1.0
        assert a.camera_model.frames == 1 and raw.camera_model is None
    finally:
        for s in (raw, a, b):
            s.close()


def test_an_invisible_ball_is_never_believed():
    """A camera match with the ball's geom made invisible: no robot ever holds a ball estimate."""
    config = cfg.Config().replace(match={"perception": "camera", "team_size": 4, "seed": 1})
    m = Match(config)
    try:
        m.model.geom_rgba[m.world.ball_geom_id, 3] = 0.0  # MuJoCo draws no geom of alpha 0.
        m.place_ball(0.4, 0.0)  # Where blue/2 looks at kick-off.
        frames = {"n": 0}

        def check(match):
            for i, brain in enumerate(match.brains):
                action = match.actions[i]
                assert action is None or action.ball is None, match.names[i]
                assert brain.last_detection is None, match.names[i]
                assert brain.world_model.shared_ball(match.data.time) is None, match.names[i]
            frames["n"] = match.stats.frames

        m.play(2.0, on_tick=check)
        assert frames["n"] > 4 * 2.0 * 25  # Every robot saw ~30 frames a second, none with a ball.
    finally:
        m.close()


def test_the_same_ball_visible_is_believed():
    """The control for the test above: with the ball drawn, the same match does find it."""
    config = cfg.Config().replace(match={"perception": "camera", "team_size": 4, "seed": 1})
    m = Match(config)
    try:
        m.place_ball(0.4, 0.0)
        believed = set()

        def check(match):
            believed.update(match.names[i] for i, a in enumerate(match.actions) if a is not None and a.ball)

        m.play(1.0, on_tick=check)
        assert "blue/2" in believed
    finally:
        m.close()


# --- helpers that need a brain ----------------------------------------------------------------

def _brain(w, i: int, localisation: str = "camera", seed: int = 0) -> Brain:
    slot = w.robots[i]
    return Brain(slot.team, slot.player, len(w.robots), CoordinationConfig(), perception="camera", dims=w.dims,
                 control_dt=0.008, motion_frames=4, localisation=localisation,
                 localisation_rng=np.random.default_rng(seed))


def _act(brain, obs):
    """One brain period of `brain` as the match plays it: think, then the legs' joint targets."""
    action = brain.think(obs)
    if action.motion is not None:
        brain.finish(action, walk.joint_targets([action.motion])[0])
    return action


def _assert_same_actions(a, b) -> None:
    for name in ("message", "role", "target", "ball", "fallen"):
        assert getattr(a, name) == getattr(b, name), name
    np.testing.assert_array_equal(a.ctrl, b.ctrl)
