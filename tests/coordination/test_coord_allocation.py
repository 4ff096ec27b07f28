"""Allocation strategies: hand cases, fewer and more robots, REC, and properties (hypothesis)."""

import math
from collections import Counter

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arena.dimensions import DEFAULT_FIELD
from coordination.allocation import STRATEGIES, allocate, get_strategy, role_slots, total_utility
from coordination.config import CoordinationConfig
from coordination.roles import Role
from coordination.utilities import RobotInput, utility

CFG = CoordinationConfig(rec=0.3)  # The numbers below were worked out with REC = 0.3 m.
F = DEFAULT_FIELD
S, D, P, G = Role.STRIKER, Role.DEFENDER, Role.SUPPORTER, Role.GOALKEEPER


def robot(player, x, y, ball=(0.0, 0.0), role=None, heading=0.0, ball_distance=None):
    if ball_distance is None:
        ball_distance = math.hypot(ball[0] - x, ball[1] - y) if ball is not None else CFG.lost_ball_distance
    return RobotInput(player, (x, y, heading), ball_distance, ball, role)


def kickoff_team(ball=(0.0, 0.0)):
    return [robot(1, -2.6, 0.0, ball), robot(2, -0.3, 0.0, ball),  # 2 right behind the ball.
            robot(3, -1.8, 0.5, ball),  # 3 nearest the own goal.
            robot(4, 0.5, -1.0, ball)]  # 4 nearest the opponent goal.


def test_switch_hand_case():
    assert allocate(kickoff_team(), CFG) == {1: G, 2: S, 3: D, 4: P}


def test_switch_follows_the_ball():
    # Ball moved next to player 4: it becomes striker; 3 stays defender; 2 supports.
    assert allocate(kickoff_team(ball=(0.8, -1.0)), CFG) == {1: G, 2: P, 3: D, 4: S}


def test_fewer_robots_fill_roles_in_priority_order():
    team = kickoff_team()
    assert allocate(team[:1], CFG) == {1: G}
    assert allocate([team[2]], CFG) == {3: S}
    assert allocate([team[0], team[2], team[3]], CFG) == {1: G, 3: D, 4: S}  # Without 2: no supporter.
    assert allocate([], CFG) == {}


def test_goalkeeper_absent_nobody_becomes_goalkeeper():
    out = allocate(kickoff_team()[1:], CFG)
    assert G not in out.values()
    assert sorted(out.values()) == sorted([S, D, P])


def test_spare_robots_become_supporters():
    team = [robot(p, -2.0 + 0.5 * p, 0.2 * p) for p in range(1, 8)]
    out = allocate(team, CFG)
    assert Counter(out.values()) == Counter({G: 1, S: 1, D: 1, P: 4})
    assert role_slots(5) == [S, D, P, P, P]


def test_noswitch_every_field_player_is_a_striker():
    out = allocate(kickoff_team(), CFG.replace(strategy="noswitch"))
    assert out == {1: G, 2: S, 3: S, 4: S}


def test_static_roles_by_player_number_even_when_some_are_missing():
    static = CFG.replace(strategy="static")
    assert allocate(kickoff_team(), static) == {1: G, 2: S, 3: D, 4: P}
    team = kickoff_team(ball=(0.8, -1.0))  # Ball position does not matter.
    assert allocate(team, static) == {1: G, 2: S, 3: D, 4: P}
    assert allocate([team[0], team[2], team[3]], static) == {1: G, 3: D, 4: P}  # No striker without 2.
    custom = static.replace(static_roles=("defender", "striker"))
    assert allocate(team + [robot(5, 0.0, 1.0)], custom) == {1: G, 2: D, 3: S, 4: P, 5: P}


def test_optimal_beats_greedy_where_greedy_is_myopic():
    ball = (-1.2, 0.0)
    a = robot(2, -2.2, 0.0, ball)  # Best striker (1.0 m) and by far the best defender (0.5 m).
    b = robot(3, -0.1, 0.0, ball)  # Almost as good a striker (1.1 m), a poor defender (2.6 m).
    greedy = allocate([a, b], CFG)
    optimal = allocate([a, b], CFG.replace(strategy="optimal"))
    assert greedy == {2: S, 3: D}
    assert optimal == {2: D, 3: S}
    assert total_utility(greedy, [a, b], CFG) == pytest.approx(1.0 + 2.6 + 2 * CFG.rec)
    assert total_utility(optimal, [a, b], CFG) == pytest.approx(1.1 + 0.5 + 2 * CFG.rec)


def test_rec_is_the_hysteresis_in_the_allocation():
    # Player 2 holds the striker role 1.0 m from the ball; player 3 is closer by less than REC.
    ball = (0.0, 0.0)
    holder = robot(2, -1.0, 0.0, ball, role=S)
    for d3, expected in ((0.8, 2), (0.75, 2), (0.65, 3), (0.5, 3)):  # Hand over only when 1.0 − d3 > 0.3.
        challenger = robot(3, -d3, 0.0, ball, role=P)
        out = allocate([holder, challenger], CFG)
        assert [p for p, r in out.items() if r is S] == [expected], d3
    # Without REC the closer robot always wins.
    out = allocate([holder, robot(3, -0.95, 0.0, ball, role=P)], CFG.replace(rec=0.0))
    assert out[3] is S


def test_unknown_strategy_and_duplicates_are_errors():
    with pytest.raises(ValueError, match="switch, noswitch, static, optimal"):
        get_strategy("greedy")
    with pytest.raises(ValueError, match="'greedy'"):
        allocate(kickoff_team(), CFG, strategy="greedy")
    with pytest.raises(ValueError, match="player 2 appears twice"):
        allocate(kickoff_team() + [robot(2, 0.0, 0.0)], CFG)
    assert set(STRATEGIES) == {"switch", "noswitch", "static", "optimal"}


def test_lost_ball_robot_is_not_striker_while_another_sees_it():
    ball = (0.0, 0.0)
    blind = robot(2, -0.2, 0.0, ball=None, role=S)  # Right at the ball, but it has not seen it.
    seer = robot(3, -2.0, 1.0, ball)
    assert allocate([blind, seer], CFG)[3] is S


# --- properties -----------------------------------------------------------------------------------

coords = st.tuples(st.floats(-F.half_length, F.half_length), st.floats(-F.half_width, F.half_width))
maybe_role = st.one_of(st.none(), st.sampled_from(list(Role)))


@st.composite
def teams(draw, max_players=8):
    players = draw(st.lists(st.integers(1, max_players), min_size=0, max_size=max_players, unique=True))
    ball = draw(coords)
    out = []
    for p in players:
        x, y = draw(coords)
        seen = draw(st.booleans()) or draw(st.booleans())
        own_ball = ball if seen else None
        d = math.hypot(ball[0] - x, ball[1] - y) + draw(st.floats(0, 0.3)) if seen else CFG.lost_ball_distance
        out.append(RobotInput(p, (x, y, draw(st.floats(-math.pi, math.pi))), d, own_ball, draw(maybe_role)))
    return out


configs = st.builds(CoordinationConfig, strategy=st.sampled_from(list(STRATEGIES)),
                    rec=st.floats(0, 1), w_angle=st.floats(0, 2),
                    angle_term=st.sampled_from(["goal_alignment", "facing"]))


@settings(max_examples=200, deadline=None)
@given(team=teams(), cfg=configs)
def test_every_available_player_gets_exactly_one_role_and_the_goalkeeper_is_fixed(team, cfg):
    out = allocate(team, cfg)
    assert sorted(out) == sorted(r.player for r in team)
    for r in team:
        assert isinstance(out[r.player], Role)
        # Player 1 is the goalkeeper whatever it claimed to hold; nobody else ever is.
        assert (out[r.player] is G) == (r.player == 1)


@settings(max_examples=200, deadline=None)
@given(team=teams(), cfg=configs)
def test_priorities_hold(team, cfg):
    out = allocate(team, cfg)
    field = [r for r in team if r.player != 1]
    n = len(field)
    counts = Counter(out[r.player] for r in field)
    if cfg.strategy in ("switch", "optimal"):
        assert counts == Counter(role_slots(n))
    if cfg.strategy == "noswitch":
        assert counts == Counter({S: n} if n else {})
    if cfg.strategy == "switch" and n:
        # Striker has the least striker utility of all; defender the least defender utility of the rest.
        striker = next(r for r in field if out[r.player] is S)
        assert utility(striker, S, cfg) == min(utility(r, S, cfg) for r in field)
        rest = [r for r in field if r is not striker]
        if rest:
            defender = next(r for r in rest if out[r.player] is D)
            assert utility(defender, D, cfg) == min(utility(r, D, cfg) for r in rest)


@settings(max_examples=200, deadline=None)
@given(team=teams(), cfg=configs, data=st.data())
def test_reordering_the_robots_changes_nothing(team, cfg, data):
    shuffled = data.draw(st.permutations(team))
    assert allocate(shuffled, cfg) == allocate(team, cfg)


@settings(max_examples=200, deadline=None)
@given(team=teams(), cfg=configs)
def test_optimal_is_never_worse_than_switch(team, cfg):
    greedy = allocate(team, cfg, strategy="switch")
    optimal = allocate(team, cfg, strategy="optimal")
    assert total_utility(optimal, team, cfg) <= total_utility(greedy, team, cfg) + 1e-9
