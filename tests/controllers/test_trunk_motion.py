"""`controllers.trunk_motion`: a walking trunk that rocks moves; one whose attitude reads only noise is held."""

import math

import numpy as np
import pytest

from controllers.trunk_motion import TrunkMotion

DT = 0.032


def _quat(roll, pitch, yaw=0.0):
    """w, x, y, z of Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def _run(motion, attitudes, walking=True):
    return [motion.update(_quat(*a), walking) for a in attitudes]


def test_a_rocking_trunk_moves_and_a_still_one_is_held():
    rng = np.random.default_rng(0)
    t = np.arange(60) * DT
    # A trot rocks the trunk by a few degrees at ~2 Hz: 3-4 degrees rms between periods (measured).
    rocking = [(math.radians(4) * math.sin(2 * math.pi * 2 * s), math.radians(3) * math.cos(2 * math.pi * 2 * s))
               for s in t]
    assert not any(_run(TrunkMotion(DT), rocking))
    # A held trunk: the accelerometer's noise only, ~0.1 degree between periods.
    still = [tuple(rng.normal(0.0, math.radians(0.08), 2)) for _ in t]
    verdicts = _run(TrunkMotion(DT), still)
    grace = int(math.ceil(0.3 / DT))
    assert not any(verdicts[:grace - 1]) and all(verdicts[grace:])


def test_turning_on_the_spot_is_not_a_tilt_and_standing_is_never_held():
    """Only the trunk's up direction counts: a held robot's yaw changing (an ideal sensor's full
    quaternion) does not make it move; a robot that does not walk is never called held."""
    turning = [(0.0, 0.0, 0.1 * k) for k in range(40)]
    assert all(_run(TrunkMotion(DT), turning)[10:])
    assert not any(_run(TrunkMotion(DT), [(0.0, 0.0)] * 40, walking=False))


def test_a_walk_that_starts_from_standing_has_its_grace_then_the_rocking_counts():
    m = TrunkMotion(DT)
    _run(m, [(0.0, 0.0)] * 30, walking=False)
    t = np.arange(30) * DT
    rocking = [(math.radians(3) * math.sin(2 * math.pi * 2 * s), 0.0) for s in t]
    assert not any(_run(m, rocking))
    m.reset()
    assert m.held is False and m.mean_square == 0.0


@pytest.mark.parametrize("kwargs", [dict(think_dt=0.0), dict(think_dt=DT, tau=-1.0),
                                    dict(think_dt=DT, threshold_deg=math.nan), dict(think_dt=DT, grace_s=-0.1)])
def test_bad_settings_are_refused_by_name(kwargs):
    name = [k for k in kwargs if k != "think_dt"] or ["think_dt"]
    with pytest.raises(ValueError, match=name[-1]):
        TrunkMotion(**kwargs)
