"""Active vision (`controllers.head.LandmarkGlance`): aimed glances when unsure, whole-reach scans when lost."""

from __future__ import annotations

import math

import numpy as np
import pytest

from controllers.head import HeadTracker, LandmarkGlance

LOOKS = [(-1.35, 1.95, 0.3), (-1.35, -1.95, 0.3), (1.35, 1.95, 0.3), (1.35, -1.95, 0.3),
         (2.7, 0.42, 0.15), (2.7, -0.42, 0.15), (-2.7, 0.42, 0.15), (-2.7, -0.42, 0.15)]
STEP = 0.032


def _pans(glance, pose, t0, seconds, std_xy, std_theta, evidence=1.0):
    pans = []
    for k in range(int(round(seconds / STEP))):
        target = glance.target(t0 + k * STEP, pose, std_xy, std_theta, evidence)
        pans.append(None if target is None else float(HeadTracker.aim(pose, target)[1]))
    return pans


def test_a_sure_robot_watches_the_ball():
    glance = LandmarkGlance(LOOKS)
    assert all(p is None for p in _pans(glance, (0.0, 0.0, 0.0), 0.0, 3.0, 0.05, 0.05, 0.5))
    assert glance.glances == 0


def test_an_unsure_robot_glances_about_the_landmark_nearest_its_heading():
    glance = LandmarkGlance(LOOKS)
    pose = (0.0, 0.0, 0.9)  # Beacon (1.35, 1.95) lies 0.07 rad to the left, the goal 0.75 rad right.
    pans = _pans(glance, pose, 0.0, glance.glance_s, 0.05, 0.2, 0.5)
    assert glance.glances == 1 and glance.scans == 0
    bearing = math.atan2(1.95, 1.35) - pose[2]
    assert all(p is not None and abs(p - bearing) <= glance.sweep + 1e-9 for p in pans)


@pytest.mark.parametrize("std_xy, std_theta, evidence", [(0.6, 0.05, 0.5), (0.05, 0.6, 0.5), (0.05, 0.05, 0.1)])
def test_a_lost_robot_scans_the_pans_whole_reach_whatever_it_believes(std_xy, std_theta, evidence):
    for heading in (0.0, 2.0, -2.5):
        glance = LandmarkGlance(LOOKS, scan=True)
        pose = (2.6, -0.35, heading)
        pans = _pans(glance, pose, 0.0, glance.scan_s, std_xy, std_theta, evidence)
        assert glance.scans == 1 and all(p is not None for p in pans)
        # Monotone from one side to the other, over (nearly) all of the reach, robot-relative.
        assert np.all(np.diff(pans) * np.sign(pans[-1] - pans[0]) >= -1e-9)
        assert max(pans) > glance.max_pan - 0.1 and min(pans) < -glance.max_pan + 0.1


def test_scans_alternate_their_direction_and_keep_their_interval():
    glance = LandmarkGlance(LOOKS, scan=True)
    pose = (0.0, 0.0, 0.0)
    first = _pans(glance, pose, 0.0, glance.scan_interval_s, 0.6, 0.6, 0.1)
    n = int(round(glance.scan_s / STEP))
    assert all(p is None for p in first[n + 1:])  # Back on the ball until the interval is over.
    second = _pans(glance, pose, glance.scan_interval_s, glance.scan_s, 0.6, 0.6, 0.1)
    assert glance.scans == 2
    assert np.sign(first[n - 1] - first[0]) == -np.sign(second[-1] - second[0])


@pytest.mark.parametrize("kwargs", [{"scan_s": 0.0}, {"scan_s": 2.0, "scan_interval_s": 1.0}, {"scan_range": 0.0}])
def test_scan_settings_are_validated(kwargs):
    with pytest.raises(ValueError, match="scan"):
        LandmarkGlance(LOOKS, **kwargs)


def test_by_default_a_lost_robot_aims_glances_and_never_scans():
    """The scan is off by default (it hid placed balls from held robots; `LandmarkGlance.scan`)."""
    glance = LandmarkGlance(LOOKS)
    pose = (0.0, 0.0, 0.9)
    pans = _pans(glance, pose, 0.0, 6.0, 0.6, 0.6, 0.1)
    assert glance.scans == 0 and glance.glances >= 2
    bearing = math.atan2(1.95, 1.35) - pose[2]
    assert all(p is None or abs(p - bearing) <= glance.sweep + 1e-9 for p in pans)


NAMES = ["beacon_blue_left", "beacon_blue_right", "beacon_red_left", "beacon_red_right",
         "goal_red_post_left", "goal_red_post_right", "goal_blue_post_left", "goal_blue_post_right"]
POINT = dict(zip(NAMES, LOOKS))


def _direction(pose, point):
    return math.atan2(point[1] - pose[1], point[0] - pose[0])


def test_a_sure_robot_that_saw_landmarks_in_one_direction_only_glances_at_one_elsewhere():
    """`variety_s`: one goal's two posts (about 16 degrees apart from here) fix the pose only up to a
    sideways offset traded against the heading; a sure robot glances at a landmark that widens the
    spread of what it saw to `variety_angle` (here the red beacon on its left, 55 degrees off the goal)."""
    pose = (0.0, 0.0, 0.0)
    glance = LandmarkGlance(LOOKS, variety_s=4.0, names=NAMES)
    glance.saw(0.0, ["goal_red_post_left", "goal_red_post_right"])
    target = glance.target(1.0, pose, 0.05, 0.05, 0.8)
    assert target is not None and glance.glances == 1 and glance.variety_glances == 1
    seen = [_direction(pose, POINT[n]) for n in ("goal_red_post_left", "goal_red_post_right")]
    aimed = _direction(pose, target)
    assert min(abs((aimed - s + math.pi) % (2 * math.pi) - math.pi) for s in seen) > glance.variety_angle - glance.sweep
    # The glance ends; before the interval is over the head is back on the ball.
    assert glance.target(1.0 + glance.glance_s + 0.1, pose, 0.05, 0.05, 0.8) is None


def test_landmarks_wide_apart_or_the_option_off_leave_a_sure_robot_on_the_ball():
    pose = (0.0, 0.0, 0.0)
    wide = LandmarkGlance(LOOKS, variety_s=4.0, names=NAMES)
    wide.saw(0.0, ["goal_red_post_left"])
    wide.saw(0.5, ["beacon_red_left"])  # 55 degrees from the post: enough.
    assert all(p is None for p in _pans(wide, pose, 1.0, 3.0, 0.05, 0.05, 0.8))
    # Seen longer ago than `variety_s`: no longer counts, so the robot glances again.
    assert any(p is not None for p in _pans(wide, pose, 4.6, 1.0, 0.05, 0.05, 0.8))
    off = LandmarkGlance(LOOKS, names=NAMES)  # variety_s 0: the old policy.
    off.saw(0.0, ["goal_red_post_left"])
    assert all(p is None for p in _pans(off, pose, 1.0, 6.0, 0.05, 0.05, 0.8)) and off.glances == 0


def test_with_nothing_new_in_reach_a_sure_robot_does_not_glance():
    """Near its own goal line facing the field, the red beacons and posts are the only landmarks in
    the pan's reach; all seen, a glance could widen nothing."""
    pose = (-2.0, 0.0, 0.0)
    glance = LandmarkGlance(LOOKS, variety_s=4.0, names=NAMES, max_pan=math.radians(25.0))
    glance.saw(0.0, ["goal_red_post_left", "goal_red_post_right"])
    reach = [n for n in NAMES if abs(_direction(pose, POINT[n])) <= glance.max_pan]
    assert sorted(reach) == ["goal_red_post_left", "goal_red_post_right"]
    assert all(p is None for p in _pans(glance, pose, 1.0, 3.0, 0.05, 0.05, 0.8))


@pytest.mark.parametrize("kwargs, message", [
    ({"variety_s": -1.0, "names": NAMES}, "variety_s"), ({"variety_s": 4.0}, "names"),
    ({"names": NAMES[:3]}, "names"), ({"variety_s": 4.0, "names": NAMES, "variety_angle": 0.0}, "variety_angle"),
])
def test_variety_settings_are_validated(kwargs, message):
    with pytest.raises(ValueError, match=message):
        LandmarkGlance(LOOKS, **kwargs)
