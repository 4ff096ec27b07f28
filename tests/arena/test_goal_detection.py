"""Goal detection: the pure rule, and a ball rolled into each goal that enters, stays in and is detected."""

import mujoco
import numpy as np
import pytest
from hypothesis import given, strategies as st

from arena import field
from arena.dimensions import BALL_RADIUS, DEFAULT_FIELD, FieldDimensions
from arena.goals import goal_containing_ball, goal_scored

R = BALL_RADIUS
IN_X = 2.7 + 0.025 + R + 0.01  # Just wholly over the goal line's outer edge.


@pytest.mark.parametrize("pos, scorer", [
    ((IN_X, 0.0, R), "blue"),  # In the yellow goal (red defends it): blue scores.
    ((-IN_X, 0.0, R), "red"),
    ((2.9, 0.3, R), "blue"),
    ((2.7 + 0.025 + R - 0.005, 0.0, R), None),  # Part of the ball still over the line.
    ((2.72, 0.0, R), None),
    ((0.0, 0.0, R), None),
    ((2.9, 0.4 - R + 0.005, R), None),  # Overlaps the post's line.
    ((2.9, 0.6, R), None),  # Beside the goal.
    ((2.9, 0.0, 0.3), None),  # Over the bar.
    ((3.2, 0.0, R), None),  # Behind the goal.
])
def test_goal_rule(pos, scorer):
    assert goal_scored(pos) == scorer


def test_owner_and_scorer_differ():
    assert goal_containing_ball((IN_X, 0.0, R)) == "red"
    assert goal_containing_ball((-IN_X, 0.0, R)) == "blue"


@given(st.floats(-3.5, 3.5), st.floats(-2.5, 2.5), st.floats(0.0, 0.5))
def test_rule_is_symmetric_under_the_half_turn(x, y, z):
    swap = {"blue": "red", "red": "blue", None: None}
    assert goal_scored((-x, -y, z)) == swap[goal_scored((x, y, z))]


def test_rule_follows_the_dimensions():
    dims = FieldDimensions(length=4.0, width=3.0, carpet_length=4.8, carpet_width=3.4)
    assert goal_scored((2.1, 0.0, R), dims) == "blue"
    assert goal_scored((2.1, 0.0, R)) is None


@pytest.mark.parametrize("bad", [(1.0, 2.0), (float("nan"), 0.0, 0.0), (0.0, float("inf"), 0.0)])
def test_rejects_bad_positions(bad):
    with pytest.raises(ValueError, match="ball_pos"):
        goal_scored(bad)


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return field.build_field_spec().compile()


def _roll(model, start_xy, velocity_xy, seconds):
    """Roll the ball (without slipping) from `start_xy` at `velocity_xy`; its positions at every step."""
    data = mujoco.MjData(model)
    q = model.joint(field.BALL_JOINT).qposadr[0]
    v = model.joint(field.BALL_JOINT).dofadr[0]
    data.qpos[q:q + 2] = start_xy
    vx, vy = velocity_xy
    data.qvel[v:v + 2] = (vx, vy)
    data.qvel[v + 3:v + 5] = (-vy / R, vx / R)  # Angular velocity of rolling: w = z x v / R.
    positions = []
    for _ in range(int(seconds / model.opt.timestep)):
        mujoco.mj_step(model, data)
        positions.append(data.qpos[q:q + 3].copy())
    for warning in data.warning:
        assert warning.number == 0
    return np.array(positions)


@pytest.mark.parametrize("goal_sign, scorer", [(1, "blue"), (-1, "red")])
@pytest.mark.parametrize("speed, y0, vy", [(1.2, 0.0, 0.0), (3.0, 0.2, -0.1), (5.0, -0.25, 0.0), (8.0, 0.1, 0.0)])
def test_rolled_ball_enters_stays_in_and_is_detected(model, goal_sign, scorer, speed, y0, vy):
    positions = _roll(model, (goal_sign * 2.0, y0), (goal_sign * speed, vy), seconds=3.0)
    detected = [goal_scored(p) for p in positions]
    assert scorer in detected
    first = detected.index(scorer)
    assert all(d == scorer for d in detected[first:]), "the ball came back out"
    assert np.all(positions[:, 2] < DEFAULT_FIELD.goal_height)  # Never over the back panel.


def test_ball_beside_the_goal_is_no_goal_and_stays_on_the_carpet(model):
    positions = _roll(model, (2.0, 0.8), (4.0, 0.0), seconds=2.0)
    assert not any(goal_scored(p) for p in positions)
    assert np.all(np.abs(positions[:, 0]) < 3.0) and np.all(positions[:, 2] < 0.2)


def test_ball_shot_at_a_side_wall_stays_on_the_carpet(model):
    positions = _roll(model, (0.5, 1.0), (0.5, 4.0), seconds=2.0)
    assert np.all(np.abs(positions[:, 1]) < 2.0)
