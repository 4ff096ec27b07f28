"""Coordination inside a real match: roles are taken, messages flow at 5 Hz, strategies differ."""

import numpy as np
import pytest

from coordination.roles import Role
from switchsim import config, match
from switchsim.bench.roles import PLAIN


def _match(**m):
    cfg = config.Config().replace(match={"minutes": 1, "perception": "global", **m})
    return match.Match(cfg)


@pytest.mark.parametrize("plain", [False, True], ids=["defaults", "plain-switch"])
def test_switch_gives_one_role_each_and_broadcasts_at_5_hz(plain):
    cfg = config.Config().replace(match={"minutes": 1, "perception": "global"},
                                  coordination=PLAIN if plain else {})
    m = match.Match(cfg)
    m.play(5.0)
    roles = [a.role for a in m.actions]
    assert roles[0] == Role.GOALKEEPER
    assert sorted(roles[1:]) == [Role.STRIKER, Role.DEFENDER, Role.SUPPORTER]
    sent = m.radio.counters("blue").sent
    assert 4 * 5 * 5 - 4 <= sent <= 4 * 5 * 5 + 4  # Four robots, 5 Hz, 5 s.
    s = m.summary()
    # Only the start-up, before a robot has heard its teammates (alone, it is the striker), may
    # see two strikers: a tick or a few; with `confirm_s`, the strikers too many also wait that
    # long before they leave the role (measured: 0.35 s with the defaults' 0.25 s).
    allowed = 0.1 + cfg.coordination.confirm_s
    assert s["seconds_multiple_strikers"]["blue"] <= allowed


def test_noswitch_makes_every_field_player_a_striker():
    m = _match(coordination="noswitch")
    m.play(1.0)
    assert [a.role for a in m.actions[1:]] == [Role.STRIKER] * 3


def test_striker_is_the_robot_nearest_the_ball():
    m = _match()
    # Referee placement of the ball right in front of player 4 (kick-off spot (-1.215, -0.81)).
    m.place_ball(-0.95, -0.81)
    m.play(1.5)
    roles = {m.names[i]: a.role for i, a in enumerate(m.actions)}
    assert roles["blue/4"] == Role.STRIKER
    assert sum(r == Role.STRIKER for r in roles.values()) == 1


def test_radio_loss_is_counted():
    cfg = config.Config().replace(match={"minutes": 1, "perception": "global"}, radio={"loss": 0.3})
    m = match.Match(cfg)
    m.play(10.0)
    c = m.radio.counters("blue")
    assert c.copies > 500
    assert 0.22 < c.lost / c.copies < 0.38
