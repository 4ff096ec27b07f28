"""localisation/: the particle filter on synthetic percepts (convergence, kidnap, placement), odometry."""

from __future__ import annotations

import math

import numpy as np
import pytest

from localisation.mcl import MonteCarloLocaliser
from localisation.mcl_config import MCLConfig
from localisation.odometry import Odometry, OdometryConfig, compose
from perception.landmarks import LandmarkPercept, landmark_map

LANDMARKS = {lm.name: (lm.x, lm.y) for lm in landmark_map().all()}
FOV = 0.5  # Radians either side of the heading a synthetic camera sees.


def _percepts(pose, rng, fov=FOV):
    """What a robot at `pose` sees: each landmark within the view, bearing and distance with noise."""
    out = []
    for name, (x, y) in LANDMARKS.items():
        bearing = (math.atan2(y - pose[1], x - pose[0]) - pose[2] + math.pi) % (2 * math.pi) - math.pi
        if abs(bearing) <= fov:
            d = math.hypot(x - pose[0], y - pose[1])
            out.append(LandmarkPercept(name, bearing + rng.normal(0.0, 0.02), 0.035,
                                       d * (1.0 + rng.normal(0.0, 0.04)), 0.08 * d, 0.0, 0.0, False))
    return out


def _error(mcl, pose):
    est = mcl.estimate().pose
    return math.hypot(est[0] - pose[0], est[1] - pose[1]), abs((est[2] - pose[2] + math.pi) % (2 * math.pi) - math.pi)


def _turn_and_look(mcl, pose, rng, periods, turn=0.06):
    """The robot turns on the spot, sensing every period; returns the pose it ends at."""
    pose = list(pose)
    for _ in range(periods):
        pose[2] = (pose[2] + turn + math.pi) % (2 * math.pi) - math.pi
        mcl.predict((0.0, 0.0, turn))
        seen = _percepts(pose, rng)
        if seen:
            mcl.update(seen)
    return tuple(pose)


def test_converges_from_a_spread_start():
    rng = np.random.default_rng(1)
    mcl = MonteCarloLocaliser(LANDMARKS, MCLConfig(), np.random.default_rng(2))  # Uniform over the carpet.
    assert mcl.estimate().std_xy > 1.0
    pose = _turn_and_look(mcl, (0.6, -0.8, 0.3), rng, 120)
    dxy, dth = _error(mcl, pose)
    assert dxy < 0.15 and dth < math.radians(5), (dxy, math.degrees(dth))
    assert mcl.estimate().std_xy < 0.2


def test_sensor_resetting_recovers_a_kidnapped_robot_and_is_what_recovers_it():
    def run(config):
        rng = np.random.default_rng(5)
        mcl = MonteCarloLocaliser(LANDMARKS, config, np.random.default_rng(6), start=(1.0, 0.5, 0.0))
        _turn_and_look(mcl, (1.0, 0.5, 0.0), rng, 40)
        assert _error(mcl, mcl.estimate().pose)[0] == 0.0
        kidnapped = (-1.5, -1.0, 2.0)  # Carried away; the filter is not told.
        _turn_and_look(mcl, kidnapped, rng, 1)
        pose = _turn_and_look(mcl, (kidnapped[0], kidnapped[1], kidnapped[2] + 0.06), rng, 60)
        return _error(mcl, pose), mcl.resets

    (dxy, dth), resets = run(MCLConfig())
    assert dxy < 0.3 and dth < math.radians(15) and resets > 0
    # Control: the same with resetting off (a threshold no evidence falls below, no augmented
    # resetting) stays lost.
    (dxy_off, _), resets_off = run(MCLConfig(reset_threshold=1e-9, augmented=False))
    assert resets_off == 0 and dxy_off > 1.0


def test_augmented_resetting_alone_finds_a_kidnapped_robot():
    # The absolute threshold off (no evidence falls below 1e-9): only w_fast / w_slow resets.
    (dxy, dth), resets = _kidnap_after(MCLConfig(reset_threshold=1e-9, augmented=True))
    assert resets > 0 and dxy < 0.3 and dth < math.radians(15), (dxy, math.degrees(dth), resets)
    (dxy_off, _), resets_off = _kidnap_after(MCLConfig(reset_threshold=1e-9, augmented=False))
    assert resets_off == 0 and dxy_off > 1.0


def _kidnap_after(config):
    rng = np.random.default_rng(5)
    mcl = MonteCarloLocaliser(LANDMARKS, config, np.random.default_rng(6), start=(1.0, 0.5, 0.0))
    _turn_and_look(mcl, (1.0, 0.5, 0.0), rng, 40)
    pose = _turn_and_look(mcl, (-1.5, -1.0, 2.0), rng, 60)
    return _error(mcl, pose), mcl.resets


@pytest.mark.parametrize("rot", [0.8, -0.8, 1.2])
def test_a_sure_wrong_cloud_that_explains_one_landmark_of_two_is_reset(rot):
    # The failure seen in a match (docs/localisation.md, "Kidnap recovery (session 11)"): the cloud
    # sits, sure, at a wrong pose that explains one landmark exactly (on its ring, facing it at the
    # seen bearing: what a reset from that one landmark leaves) and the second not at all. The
    # frame evidence (a per-percept geometric mean) stays ~0.15-0.35, above reset_threshold, so the
    # threshold alone never resets; against the evidence it had while tracking, it is a drop.
    # (Turned by 0.3 or 0.5 rad about the post, the wrong pose explains the second post well enough
    # that reset_ratio 0.7 does not reset either: 0.8 resets at 0.5, neither at 0.3.)
    true = (1.0, 0.3, 0.0)  # Both red goal posts in view.

    def periods_to_recover(config):
        rng = np.random.default_rng(5)
        mcl = MonteCarloLocaliser(LANDMARKS, config, np.random.default_rng(6), start=true)
        for _ in range(60):  # Tracking: the averages learn the evidence of seeing both posts.
            mcl.predict((0.0, 0.0, 0.0))
            mcl.update(_percepts(true, rng))
        seen = _percepts(true, rng)
        assert [p.name for p in seen] == ["goal_red_post_left", "goal_red_post_right"]
        ax, ay = LANDMARKS[seen[0].name]
        c, s = math.cos(rot), math.sin(rot)  # The true pose turned by `rot` about the left post.
        wrong = (ax + c * (true[0] - ax) - s * (true[1] - ay), ay + s * (true[0] - ax) + c * (true[1] - ay),
                 true[2] + rot)
        n = len(mcl.particles)
        mcl.particles[:] = np.asarray(wrong) + rng.normal(0.0, 0.05, (n, 3))
        mcl.weights.fill(1.0 / n)
        for k in range(150):
            mcl.predict((0.0, 0.0, 0.0))
            mcl.update(_percepts(true, rng))
            dxy, dth = _error(mcl, true)
            if dxy < 0.3 and dth < math.radians(15):
                return k, mcl.resets
        return None, mcl.resets

    k_off, resets_off = periods_to_recover(MCLConfig(augmented=False))
    assert k_off is None and resets_off == 0  # 150 periods (4.8 s) lost, not one reset.
    k_on, resets_on = periods_to_recover(MCLConfig(augmented=True))
    assert k_on is not None and k_on <= 20 and resets_on > 0, (k_on, resets_on)


def test_a_known_placement_resets_around_the_pose():
    mcl = MonteCarloLocaliser(LANDMARKS, MCLConfig(), np.random.default_rng(0))
    mcl.reset((-2.0, 1.0, -1.0))
    est = mcl.estimate()
    assert est.pose == pytest.approx((-2.0, 1.0, -1.0), abs=0.03)
    assert 0.02 < est.std_xy < 0.1 and est.covariance.shape == (3, 3)


def test_the_motion_update_moves_the_cloud_in_the_robot_frame():
    mcl = MonteCarloLocaliser(LANDMARKS, MCLConfig(), np.random.default_rng(0), start=(0.0, 0.0, math.pi / 2))
    for _ in range(10):
        mcl.predict((0.05, 0.0, 0.0))  # Forward, i.e. +y in the field.
    x, y, th = mcl.estimate().pose
    assert x == pytest.approx(0.0, abs=0.05) and y == pytest.approx(0.5, abs=0.05)
    assert mcl.estimate().std_xy > MCLConfig().place_xy  # Motion adds uncertainty.


def test_the_same_seed_gives_the_same_estimates():
    def run():
        mcl = MonteCarloLocaliser(LANDMARKS, MCLConfig(), np.random.default_rng(9))
        _turn_and_look(mcl, (0.0, 0.0, 0.0), np.random.default_rng(3), 20)
        return mcl.estimate().pose

    assert run() == run()


def test_a_percept_of_an_unknown_landmark_is_dropped_and_counted():
    mcl = MonteCarloLocaliser(LANDMARKS, MCLConfig(), np.random.default_rng(0), start=(0.0, 0.0, 0.0))
    assert math.isnan(mcl.update([LandmarkPercept("nothing", 0.0, 0.1, None, None, 0, 0, False)]))
    assert mcl.dropped == 1


def test_odometry_scales_the_command_and_keeps_the_motion_since_a_capture():
    odo = Odometry(OdometryConfig(forward_gain=0.8, turn_gain=1.0))
    a = odo.step(0.0, (0.5, 0.0, 0.0), 0.032)
    assert a == pytest.approx((0.8 * 0.5 * 0.032, 0.0, 0.0))
    b = odo.step(0.032, (0.0, 0.0, 1.0), 0.032)
    assert odo.since(0.032) == pytest.approx(b)
    assert odo.since(0.0) == pytest.approx(compose(a, b))


@pytest.mark.parametrize("bad, message", [
    (dict(particles=5), "particles"), (dict(outlier=0.0), "outlier"), (dict(trans_noise=-1.0), "trans_noise"),
    (dict(bounds=(3.0, 0.0)), "bounds"), (dict(reset_min_percepts=0), "reset_min_percepts"),
    (dict(alpha_slow=0.0), "alpha_slow"), (dict(alpha_fast=1.5), "alpha_fast"),
    (dict(alpha_slow=0.2, alpha_fast=0.1), "less than"), (dict(augmented=1), "augmented"),
])
def test_config_is_validated(bad, message):
    with pytest.raises(ValueError, match=message):
        MCLConfig(**bad)
    with pytest.raises(ValueError, match="forward_gain"):
        OdometryConfig(forward_gain=0.0)


def test_localisation_and_landmarks_import_no_mujoco_and_localisation_no_opencv():
    import subprocess
    import sys

    code = ("import sys; import localisation, localisation.mcl, localisation.odometry; "
            "bad = [m for m in sys.modules if m.split('.')[0] in ('mujoco', 'cv2')]; assert not bad, bad; "
            # (controllers is not checked: it reads the robot's joint limits from its compiled MJCF.)
            "import perception.landmarks, perception.landmark_colours; "
            "bad = [m for m in sys.modules if m.split('.')[0] == 'mujoco']; assert not bad, bad")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr


def test_a_kidnap_is_a_placement_the_robot_is_not_told_of():
    """Scenario verbs: `place_robot` announces the pose to the robot (the referee's), `kidnap` does not;
    both are checked like a placement (on the carpet)."""
    from switchsim import match, scenario

    base = {"match": {"minutes": 0.05, "perception": "global", "localisation": "truth"}}
    with pytest.raises(scenario.ScenarioError, match="off the carpet"):
        scenario.parse({**base, "action": [{"t": 0.5, "do": "kidnap", "robot": "blue/2", "x": 5.0, "y": 0.0,
                                             "heading": 0.0}]}, "t")
    sc = scenario.parse({**base, "action": [
        {"t": 0.5, "do": "kidnap", "robot": "blue/2", "x": 1.0, "y": 1.0, "heading": 0.0},
        {"t": 1.0, "do": "place_robot", "robot": "blue/3", "x": -1.0, "y": -1.0, "heading": 0.5}]}, "t")
    m = match.Match(sc.config, scenario=sc)
    told = []  # (t, robot, placed) as the brains were given them.
    sense = m.sensors.sense

    def spy(data, t, brains):
        out = sense(data, t, brains)
        told.extend((t, i, o.placed) for i, o in enumerate(out) if o.placed is not None)
        return out

    m.sensors.sense = spy
    try:
        assert set(m.pitch.announced) == {0, 1, 2, 3}  # Kick-off: every robot is told its pose.
        m.play(1.5)
    finally:
        m.close()
    later = [(i, placed) for t, i, placed in told if t > 0.0]
    assert [i for i, _ in later] == [2]  # blue/3's placement was told; blue/2's kidnap was not.
    assert later[0][1] == pytest.approx((-1.0, -1.0, 0.5))


def test_one_landmark_a_frame_with_a_distance_is_enough_to_recover_from_a_kidnap():
    """A narrow view (one landmark at a time, seldom two): resetting from a single ranged landmark
    brings a robot carried 2.2 m back to within 0.6 m in 150 periods (the rest is slow: the particles
    on the ring narrow only by the motion noise of a robot turning on the spot); requiring two
    landmarks in one frame leaves it more than 1 m off."""
    def run(config):
        rng = np.random.default_rng(7)
        mcl = MonteCarloLocaliser(LANDMARKS, config, np.random.default_rng(8), start=(1.0, 0.5, 0.0))
        kidnapped = (-1.2, 0.9, -2.5)
        pose = list(kidnapped)
        singles = 0
        for _ in range(150):
            pose[2] = (pose[2] + 0.06 + math.pi) % (2 * math.pi) - math.pi
            mcl.predict((0.0, 0.0, 0.06))
            seen = _percepts(pose, rng, fov=0.12)
            singles += len(seen) == 1
            if seen:
                mcl.update(seen)
        return _error(mcl, tuple(pose)), mcl.resets, singles

    (dxy, dth), resets, singles = run(MCLConfig())
    assert singles > 20 and resets > 0
    assert dxy < 0.6 and dth < math.radians(15), (dxy, math.degrees(dth))
    (dxy_two, _), _, _ = run(MCLConfig(reset_from_ranged=False))
    assert dxy_two > 1.0


def test_a_frames_percepts_weigh_as_the_product_of_each_alone():
    """The likelihood's one (particles × percepts) pass, ranged and bearing-only mixed, all ranged,
    or one percept, is the product of the percepts' likelihoods taken one at a time."""
    mcl = MonteCarloLocaliser(LANDMARKS, MCLConfig(), np.random.default_rng(3))
    ranged = [LandmarkPercept("beacon_red_left", 0.3, 0.035, 2.0, 0.1, 0.0, 0.0, False),
              LandmarkPercept("goal_red_post_left", -0.2, 0.035, 2.5, 0.3, 0.0, 0.0, False)]
    bare = [LandmarkPercept("beacon_blue_right", 2.5, 0.08, None, None, 0.0, 0.0, True)]
    for frame in (ranged + bare, ranged, bare, ranged[:1]):
        like, used = mcl.likelihood(frame)
        alone = np.ones(len(mcl.particles))
        for percept in frame:
            alone *= mcl.likelihood([percept])[0]
        assert used == len(frame)
        np.testing.assert_allclose(like, alone, rtol=1e-12)
        assert like.min() >= mcl.config.outlier ** len(frame) - 1e-15 and like.max() <= 1.0


def test_particles_off_the_carpet_weigh_little():
    mcl = MonteCarloLocaliser(LANDMARKS, MCLConfig(), np.random.default_rng(4))
    like = np.ones(mcl.config.particles)
    hx, _ = mcl.config.bounds
    mcl.particles[:, 0] = 0.0
    assert mcl._weigh_carpet(like, mcl.particles) is like  # All on it: unchanged.
    mcl.particles[:5, 0] = hx + 0.1
    weighed = mcl._weigh_carpet(like, mcl.particles)
    assert np.all(weighed[:5] == mcl.config.outlier) and np.all(weighed[5:] == 1.0)
