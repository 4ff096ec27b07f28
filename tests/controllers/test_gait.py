"""The trot's parameters, phase table and foot locus (pure functions)."""

import math

import numpy as np
import pytest

from controllers import gait
from controllers import leg_kinematics as lk
from models.ers7 import constants as c


def test_phase_table_pairs_the_diagonals():
    t = gait.PHASE_TABLE
    assert t["fl"] == t["hr"] and t["fr"] == t["hl"]
    assert math.isclose(abs(t["fl"] - t["fr"]), 0.5)
    assert set(t) == set(c.LEGS)


@pytest.mark.parametrize("field,value", [("period", 0.0), ("duty", 0.4), ("body_height", 0.5),
                                         ("front_x", -0.1), ("step_height", float("nan"))])
def test_params_reject_bad_values(field, value):
    with pytest.raises(ValueError, match=field):
        gait.TrotParams().replace(**{field: value})


def test_replace_rejects_unknown_fields():
    with pytest.raises(ValueError, match="unknown"):
        gait.TrotParams().replace(speed=1.0)


def test_zero_step_keeps_stance_feet_on_neutral_ground():
    p = gait.TrotParams()
    feet = gait.foot_locus(np.array([0.1, 0.2, 0.3, 0.4]), np.zeros((4, 2)), p)
    np.testing.assert_allclose(feet, gait.neutral_feet(p))
    assert np.allclose(feet[:, 2], -(p.body_height - c.PAW_RADIUS))


def test_locus_is_continuous_and_lifts_in_swing():
    p = gait.TrotParams()
    steps = gait.step_vectors(0.4, 0.1, 0.5, p)
    phases = np.linspace(0, 1, 2001)
    traj = np.array([gait.foot_locus(np.full(4, ph), steps, p) for ph in phases])
    jumps = np.linalg.norm(np.diff(traj, axis=0), axis=-1)
    assert jumps.max() < 0.002  # Metres per 1/2000 of a cycle: no jumps.
    np.testing.assert_allclose(traj[0], traj[-1], atol=1e-9)  # Periodic.
    mid_swing = gait.foot_locus(np.full(4, p.duty + (1 - p.duty) / 2), steps, p)
    np.testing.assert_allclose(mid_swing[:, 2] - gait.neutral_feet(p)[:, 2], p.step_height)
    assert np.all(gait.in_stance(np.full(4, 0.1), p))


def test_stance_moves_the_foot_backward_for_a_forward_command():
    p = gait.TrotParams()
    steps = gait.step_vectors(0.3, 0.0, 0.0, p)
    start = gait.foot_locus(np.zeros(4), steps, p)
    end = gait.foot_locus(np.full(4, p.duty - 1e-9), steps, p)
    np.testing.assert_allclose(start[:, 0] - end[:, 0], 0.3 * p.stance_time, atol=1e-6)


def test_turning_strokes_are_tangential():
    p = gait.TrotParams()
    steps = gait.step_vectors(0.0, 0.0, 1.0, p)
    feet = gait.neutral_feet(p)[:, :2]
    np.testing.assert_allclose(np.sum(steps * feet, axis=1), 0.0, atol=1e-12)
    assert np.all(feet[:, 0] * steps[:, 1] - feet[:, 1] * steps[:, 0] > 0)  # Counter-clockwise.


@pytest.mark.parametrize("v,exact", [((0.6, 0, 0), True), ((-0.4, 0, 0), True), ((0, 0, 3.0), True),
                                     ((0.3, 0.15, 1.0), True),
                                     # Fast sideways: the inner paws pass inside the -10° abductor limit
                                     # by up to ~1 cm at the end of their stroke; the IK clips there.
                                     ((0, 0.4, 0), False), ((0.4, 0.3, 1.5), False)])
def test_default_loci_are_reachable_over_a_cycle(v, exact):
    p = gait.TrotParams()
    steps = gait.step_vectors(*v, p)
    scale = min(1.0, p.max_step_length / np.max(np.linalg.norm(steps, axis=1)))
    for ph in np.linspace(0, 1, 50, endpoint=False):
        target = gait.level_to_trunk(gait.foot_locus(gait.leg_phases(ph), steps * scale, p), p.body_pitch)
        ik = lk.inverse(target)
        if exact:
            assert ik.reachable.all(), (v, ph)
        assert np.linalg.norm(lk.forward(ik.q) - target, axis=-1).max() < 0.012, (v, ph)


def test_level_trunk_round_trip():
    pts = np.random.default_rng(0).normal(size=(10, 3))
    np.testing.assert_allclose(gait.trunk_to_level(gait.level_to_trunk(pts, 0.2), 0.2), pts, atol=1e-12)
    # Nose down: the front paws come up (toward the trunk) in the trunk frame.
    front = gait.level_to_trunk(np.array([0.1, 0.0, -0.1]), 0.1)
    assert front[2] > -0.1
