"""A scenario's hold (robots in boxes): the trunk stays put, and its accelerometer reads a trunk at rest.

Before, MuJoCo's accelerometer of a held trunk was computed at each step's start from the free trunk's
dynamics (falling, pushed by its legs), which the hold then undid: a held robot read near free fall,
and its attitude filter kept a stale tilt (docs/coordination.md, "Fifth round")."""

import numpy as np
import pytest

from switchsim import config as cfg, match as match_lib


def _match(**match):
    config = cfg.Config().replace(match={"perception": "global", "seed": 0, "minutes": 0.2, "team_size": 4,
                                         "stuck_ball_s": 0.0, **match})
    return match_lib.Match(config)


def test_a_held_trunks_accelerometer_reads_the_supports_reaction_to_gravity():
    m = _match()
    try:
        i = m.names.index("blue/2")
        m.stepper.holds.hold(i)
        r = m.stepper.robots[i]
        readings = []
        for _ in range(40):  # 1.3 s: its legs walk toward the ball meanwhile.
            m.tick()
            readings.append(r.sensor(m.data, "trunk_accel").copy())
        site = [k for k in range(m.model.nsensor) if int(m.model.sensor_adr[k]) == r.sensors["trunk_accel"].start][0]
        rot = m.data.site_xmat[int(m.model.sensor_objid[site])].reshape(3, 3)
        expected = rot.T @ -np.asarray(m.model.opt.gravity)
        assert np.allclose(readings, expected, atol=1e-9)
        assert abs(np.linalg.norm(expected) - 9.81) < 1e-6
    finally:
        m.close()


@pytest.mark.slow
def test_a_held_robot_does_not_walk_off_in_its_own_estimate():
    """Camera localisation: the walk's odometry is left out while the trunk does not move
    (`controllers.trunk_motion`), so a held robot whose legs walk for 6 s keeps its pose;
    with the test off it drifts with the walk's command."""
    errors = {}
    for test in (True, False):
        m = _match(perception="camera", trunk_motion_test=test)
        try:
            held = [m.names.index(f"blue/{p}") for p in (2, 3, 4)]
            for i in held:
                m.stepper.holds.hold(i)
            m.place_ball(-0.15, 0.0)
            for _ in range(int(round(6.0 / m.tick_dt))):
                m.tick()
            errors[test] = []
            for i in held:
                x, y, _ = m.sensors.true_pose(m.data, i)
                ex, ey, _ = m.brains[i].world_model._own_pose
                errors[test].append(float(np.hypot(ex - x, ey - y)))
            if test:
                assert all(m.brains[i].localiser.held_periods > 0 for i in held)
        finally:
            m.close()
    assert max(errors[True]) < 0.2, errors
    assert max(errors[False]) > max(errors[True]), errors
