"""Ideal positions (paper §4) in the team frame: hand cases and invariants."""

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from arena.dimensions import DEFAULT_FIELD
from coordination.config import CoordinationConfig
from coordination.positions import (defender_position, goalkeeper_position, ideal_pose, striker_target,
                                    supporter_position, supporter_side)
from coordination.roles import Role

F = DEFAULT_FIELD
G = F.own_goal_centre()
R = F.penalty_semicircle_radius
balls = st.tuples(st.floats(-F.half_length, F.half_length), st.floats(-F.half_width, F.half_width))


def _bearing(frm, to):
    return math.atan2(to[1] - frm[1], to[0] - frm[0])


def test_defender_at_kickoff():
    x, y, h = defender_position((0.0, 0.0))
    assert (x, y) == pytest.approx(((G[0] + R) / 2, 0.0))
    assert h == pytest.approx(0.0)  # Faces the ball.


@given(ball=balls)
def test_defender_is_never_inside_the_semicircle_and_stays_between_ball_and_goal(ball):
    x, y, h = defender_position(ball)
    assert math.hypot(x - G[0], y - G[1]) >= R - 1e-9
    assert not F.in_own_penalty_area(x, y) or math.hypot(x - G[0], y) >= R - 1e-9
    assert -F.half_length <= x <= F.half_length and abs(y) <= F.half_width
    # On the goal → ball ray.
    if math.hypot(ball[0] - G[0], ball[1]) > 1e-6:
        assert _bearing(G, (x, y)) == pytest.approx(_bearing(G, ball), abs=1e-9)


def test_defender_clamped_to_the_semicircle_when_the_ball_is_inside():
    ball = (G[0] + 0.2, -0.3)
    x, y, h = defender_position(ball)
    assert math.hypot(x - G[0], y) == pytest.approx(R)
    assert h == pytest.approx(_bearing((x, y), ball))


def test_supporter_hand_cases():
    # Ball left of centre → supporter goes right, halfway to the far corner (L/2, −W/2).
    x, y, h = supporter_position((0.0, 0.5))
    assert (x, y) == pytest.approx((F.half_length / 2, (0.5 - F.half_width) / 2))
    assert h == pytest.approx(_bearing((x, y), (0.0, 0.5)))
    x, y, _ = supporter_position((-1.0, -1.0))
    assert (x, y) == pytest.approx(((-1.0 + F.half_length) / 2, (-1.0 + F.half_width) / 2))
    # Forced side: toward the nearer side line.
    x, y, _ = supporter_position((0.0, 0.5), side=1)
    assert y == pytest.approx((0.5 + F.half_width) / 2)


def test_supporter_side_deadband_keeps_the_side():
    assert supporter_side(0.5) == -1 and supporter_side(-0.5) == 1 and supporter_side(0.0) == 1
    assert supporter_side(0.1, previous_side=1, deadband=0.2) == 1  # Would be −1 without the deadband.
    assert supporter_side(0.3, previous_side=1, deadband=0.2) == -1


@given(ball=balls)
def test_goalkeeper_inside_its_area_between_ball_and_goal(ball):
    x, y, h = goalkeeper_position(ball)
    assert F.in_own_penalty_area(x, y)
    assert math.hypot(x - G[0], y) == pytest.approx(CoordinationConfig().goalkeeper_distance)
    if ball[0] > G[0] + 1e-6:
        assert _bearing(G, (x, y)) == pytest.approx(_bearing(G, ball), abs=1e-9)


def test_goalkeeper_hand_case():
    x, y, h = goalkeeper_position((G[0] + 3.0, 4.0), distance=0.5)  # 3-4-5 direction.
    assert (x, y) == pytest.approx((G[0] + 0.3, 0.4))


def test_striker_target_is_the_ball_facing_the_goal():
    x, y, h = striker_target((1.7, 1.0))
    assert (x, y) == (1.7, 1.0)
    assert h == pytest.approx(-math.pi / 4)


def test_ideal_pose_dispatches_and_handles_no_ball():
    ball = (0.4, -0.6)
    assert ideal_pose(Role.STRIKER, ball) == striker_target(ball)
    assert ideal_pose(Role.DEFENDER, ball) == defender_position(ball)
    assert ideal_pose(Role.SUPPORTER, ball) == supporter_position(ball)
    assert ideal_pose(Role.SUPPORTER, ball, supporter_side_now=-1) == supporter_position(ball, side=-1)
    cfg = CoordinationConfig(goalkeeper_distance=0.4)
    assert ideal_pose(Role.GOALKEEPER, ball, config=cfg) == goalkeeper_position(ball, distance=0.4)
    assert ideal_pose(Role.DEFENDER, None) == defender_position((0.0, 0.0))
