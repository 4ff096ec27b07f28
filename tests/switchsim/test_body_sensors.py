"""switchsim/body_sensors.py: attitude from an accelerometer, height from the legs, encoder noise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from controllers.attitude import FALL_TILT, roll_pitch_in_heading_frame, tilt_angle, trunk_up_vector
from controllers.walk import OmniWalk
from switchsim.body_sensors import GRAVITY, BodySensorParams, BodySensors, attitude_from_up, height_from_legs


@pytest.mark.parametrize("roll, pitch", [(0.0, 0.0), (0.1, -0.05), (-0.3, 0.2), (1.2, 0.4)])
def test_attitude_from_the_up_vector_matches_the_exact_angles(roll, pitch):
    # The up vector of a trunk rolled, then pitched (heading 0): the third row of Ry(pitch) Rx(roll).
    up = np.array([-math.sin(pitch), math.cos(pitch) * math.sin(roll), math.cos(pitch) * math.cos(roll)])
    r, p, quat = attitude_from_up(up)
    assert (r, p) == pytest.approx((roll, pitch), abs=1e-9)
    np.testing.assert_allclose(trunk_up_vector(quat), up, atol=1e-9)
    # The trunk's z axis in the world is the third column of the same matrix.
    z = np.array([math.cos(roll) * math.sin(pitch), -math.sin(roll), math.cos(roll) * math.cos(pitch)])
    exact = roll_pitch_in_heading_frame(*z, 0.0)
    assert (r, p) == pytest.approx(exact, abs=0.02 + 0.1 * abs(roll * pitch))


def test_height_from_the_legs_of_the_standing_pose():
    stand = OmniWalk().stand_targets()
    level = height_from_legs(stand, 0.0, 0.0)
    assert 0.08 < level < 0.2
    assert height_from_legs(stand, 0.0, 0.1) != pytest.approx(level, abs=1e-4)  # The attitude enters.


def test_the_filter_averages_noise_and_skips_free_fall():
    sensors = BodySensors(1, 0.032, np.random.default_rng(0))
    joints = OmniWalk().stand_targets()
    rest = np.array([0.0, 0.0, GRAVITY])
    rolls = [sensors.read(0, joints, rest).trunk_roll for _ in range(200)]
    assert abs(np.mean(rolls)) < 0.005 and np.std(rolls) < 0.01
    before = sensors.read(0, joints, rest)
    falling = sensors.read(0, joints, np.zeros(3))
    assert falling.trunk_roll == pytest.approx(before.trunk_roll, abs=0.02)
    assert before.yaw_rate is None
    a, b = (BodySensors(1, 0.032, np.random.default_rng(5)).read(0, joints, rest) for _ in range(2))
    np.testing.assert_array_equal(a.joints, b.joints)  # Same seed, same readings.


@pytest.mark.parametrize("key", ["camera_model", "body_sensors"])
def test_the_model_settings_are_checked(key):
    from switchsim import config

    assert getattr(config.MatchConfig(), key) == "ers7"
    with pytest.raises(config.ConfigError, match=f"match.{key}='perfect'"):
        config.Config().replace(match={key: "perfect"})


def _trot_like(n: int, dt: float = 0.032) -> np.ndarray:
    """Accelerometer readings of a level trunk shaken as a trot shakes it: 4 m/s² sideways and
    fore-aft at the gait's 2 Hz, sampled at the brain rate (gravity's reaction on z)."""
    t = np.arange(n) * dt
    return np.stack([4.0 * np.sin(2 * math.pi * 2.0 * t + 1.0), 4.0 * np.sin(2 * math.pi * 2.0 * t),
                     np.full(n, GRAVITY)], axis=1)


def test_the_trunk_s_own_accelerations_do_not_read_as_tilt():
    """Roll and pitch come from the slow filter: a level trunk shaken at the trot's rate reads
    within a few degrees of level, where the old 0.05 s filter let most of the shaking through."""
    joints = OmniWalk().stand_targets()
    shaken = _trot_like(400)
    worst = {}
    for tau in (BodySensorParams().attitude_tau, 0.05):
        sensors = BodySensors(1, 0.032, np.random.default_rng(1), BodySensorParams(attitude_tau=tau))
        readings = [sensors.read(0, joints, a) for a in shaken][100:]  # After the filters settle.
        worst[tau] = max(max(abs(r.trunk_roll), abs(r.trunk_pitch)) for r in readings)
    assert worst[BodySensorParams().attitude_tau] < math.radians(3.0)
    assert worst[0.05] > 3 * worst[BodySensorParams().attitude_tau]


def test_the_fall_filter_ignores_a_trot_burst_but_sees_a_fall():
    """`trunk_quat` (the get-up's input) comes from the faster filter: a 0.1 s burst of 15 m/s²
    sideways (a stumble or a push) stays well under the fall tilt; lying on the side crosses it
    within half a second."""
    joints = OmniWalk().stand_targets()
    sensors = BodySensors(1, 0.032, np.random.default_rng(2))
    rest, burst = np.array([0.0, 0.0, GRAVITY]), np.array([0.0, 15.0, GRAVITY])
    for _ in range(50):
        sensors.read(0, joints, rest)
    tilts = [tilt_angle(sensors.read(0, joints, burst).trunk_quat) for _ in range(3)]
    assert max(tilts) < FALL_TILT - math.radians(20)
    side = np.array([0.0, GRAVITY, 0.0])
    tilts = [tilt_angle(sensors.read(0, joints, side).trunk_quat) for _ in range(16)]
    assert tilts[-1] > FALL_TILT


@pytest.mark.parametrize("name", ["attitude_tau", "fall_tau", "accel_sigma"])
def test_the_estimator_constants_are_checked(name):
    with pytest.raises(ValueError, match=f"BodySensorParams.{name}"):
        BodySensorParams(**{name: -1.0})


def test_after_turning_over_the_slow_attitude_restarts_from_the_fast_one():
    """Lying on the side, roll is within 15° after a second (the slow filter alone would still be
    32° short): once the two filters differ by more than SNAP_ANGLE the slow one restarts."""
    joints = OmniWalk().stand_targets()
    sensors = BodySensors(1, 0.032, np.random.default_rng(3))
    side = np.array([0.0, GRAVITY, 0.0])
    rolls = [sensors.read(0, joints, side).trunk_roll for _ in range(30)]  # 0.96 s.
    assert rolls[-1] == pytest.approx(math.pi / 2, abs=math.radians(15))


def test_the_sweep_s_estimator_is_the_body_sensors_one():
    """`switchsim.bench.attitude_sweep` scores the estimator the brains get, not a look-alike."""
    from switchsim.bench.attitude_sweep import estimate
    from switchsim.body_sensors import SNAP_ANGLE

    params = BodySensorParams(joint_sigma=0.0, accel_sigma=0.0)
    readings = np.concatenate([_trot_like(60), np.tile([0.0, GRAVITY, 0.0], (40, 1)), _trot_like(60)])
    sensors = BodySensors(1, 0.032, np.random.default_rng(0), params)
    joints = OmniWalk().stand_targets()
    model = [sensors.read(0, joints, a) for a in readings]
    swept = estimate(readings, params.attitude_tau, 0.032, params.fall_tau, SNAP_ANGLE)
    np.testing.assert_allclose(swept[:, 0], [r.trunk_roll for r in model], atol=1e-12)
    np.testing.assert_allclose(swept[:, 1], [r.trunk_pitch for r in model], atol=1e-12)


def test_reading_the_team_at_once_gives_each_robot_s_readings_bit_for_bit():
    """`read_all` (a match reads its team so) equals reading the robots one after another with the
    same generator: the same noise draws in the same order, the same filters, the same numbers —
    through free fall, a turn-over and a reset."""
    robots, stand = 4, OmniWalk().stand_targets()
    team, alone = (BodySensors(robots, 0.032, np.random.default_rng(11)) for _ in range(2))
    rng = np.random.default_rng(2)
    for step in range(120):
        joints = stand + rng.normal(0.0, 0.2, (robots, stand.size))
        accel = rng.normal(0.0, 3.0, (robots, 3)) + [0.0, 0.0, GRAVITY]
        accel[step % robots] = [(0.0, 0.0, 0.1), (0.0, GRAVITY, 0.0), (0.0, 0.0, -GRAVITY)][step % 3]
        if step == 60:
            team.reset(2)
            alone.reset(2)
        together = team.read_all(np.arange(robots), joints, accel)
        for i in range(robots):
            one = alone.read(i, joints[i], accel[i])
            np.testing.assert_array_equal(together[i].joints, one.joints)
            np.testing.assert_array_equal(together[i].trunk_quat, one.trunk_quat)
            assert (together[i].trunk_roll, together[i].trunk_pitch, together[i].trunk_height) == \
                (one.trunk_roll, one.trunk_pitch, one.trunk_height)


def test_the_ball_estimate_of_an_ers7_brain_allows_for_the_trot_pitch_error():
    """Under "ers7" the ball estimate expects the camera's direction to be off by the trot's pitch
    error (`TROT_PITCH_ERROR`), so a far ball's range follows its size, not a ground ray the wobble
    tilts; under "ideal" the noise model is the default one."""
    from perception.ball_estimate import EstimateConfig, camera_in_robot, estimate_ball
    from perception.camera_geometry import DEFAULT_INTRINSICS as K
    from perception.detector import Detection
    from switchsim.body_sensors import TROT_PITCH_ERROR, ball_estimate_config

    ideal, ers7 = ball_estimate_config("ideal", 0.02, 0.03), ball_estimate_config("ers7", 0.02, 0.03)
    assert ideal == EstimateConfig(localisation_sigma_xy=0.02, localisation_sigma_theta=0.03)
    assert ers7.angle_sigma == pytest.approx(math.hypot(EstimateConfig().angle_sigma, TROT_PITCH_ERROR))
    assert (ers7.localisation_sigma_xy, ers7.localisation_sigma_theta) == (0.02, 0.03)

    height = 0.14
    truth_camera = camera_in_robot(-0.15, 0.0, 0.0, height)
    worst = {}
    for name, config in (("ideal", ideal), ("ers7", ers7)):
        errors = []
        for distance in (1.5, 2.0, 2.5):
            ball = np.array([distance, 0.0, config.ball_radius])
            centre = truth_camera.rotation.T @ (ball - truth_camera.position)
            u, v = K.project(centre)
            r = K.focal_px * config.ball_radius / np.linalg.norm(centre) * config.apparent_radius_ratio
            detection = Detection(u, v, r, int(math.pi * r * r), 1.0, False)
            for pitch_error in (-math.radians(3.0), math.radians(3.0)):  # About the trot's rms error.
                read = camera_in_robot(-0.15, 0.0, 0.0, height, 0.0, pitch_error)
                est = estimate_ball(detection, read, config=config)
                errors.append(abs(est.distance / distance - 1.0))
        worst[name] = max(errors)
    assert worst["ers7"] < 0.1  # The size's own error at 2.5 m is a few per cent.
    assert worst["ideal"] > 0.3  # The default trusts the tilted ground ray.
