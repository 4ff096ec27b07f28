"""The explicit striker claim with its tie-break (`striker_claim`): a robot made striker while the
holder, deaf to it (a loss burst), still claims the role leaves it to the older claim; with no loss
nothing changes; two robots that hear each other never both give the role up."""

import math

import pytest

from coordination.config import CoordinationConfig
from coordination.messages import CoordinationMessage
from coordination.roles import Role
from coordination.world_model import WorldModel

S, D = Role.STRIKER, Role.DEFENDER
BALL = (0.0, 0.0)


def msg(sender, t, pose, role, ball=BALL):
    dist = math.hypot(ball[0] - pose[0], ball[1] - pose[1])
    return CoordinationMessage(team="blue", sender=sender, seq=int(round(t * 5)), send_time=t, pose=pose, ball=ball,
                               ball_age=0.0, ball_confidence=1.0, ball_distance=dist, role=role)


def _taker(cfg):
    """Player 3, 0.3 m from the ball, hears player 2 (2 m away) claiming striker since t = 0."""
    wm = WorldModel("blue", 3, cfg)
    wm.role = D
    wm.ingest(msg(2, 0.0, (-2.0, 0.0, 0.0), S), now=0.01)
    wm.ingest(msg(2, 0.2, (-2.0, 0.0, 0.0), S), now=0.21)
    wm.update_own(0.4, (-0.3, 0.0, 0.0), ball=BALL)
    wm.make_message(0.4)  # Still a defender in this message.
    assert wm.decide(0.4) is S  # The allocation makes it striker: it takes the role...
    wm.update_own(0.6, (-0.3, 0.0, 0.0), ball=BALL)
    wm.make_message(0.6)  # ...and claims it from 0.6.
    return wm


def test_a_holder_that_heard_the_claim_yields_and_the_taker_keeps_the_role():
    wm = _taker(CoordinationConfig(striker_claim=True, confirm_s=0.0))
    wm.ingest(msg(2, 0.8, (-2.0, 0.0, 0.0), D), now=0.81)
    assert wm.decide(0.81) is S


def test_a_taker_defers_to_a_holder_that_keeps_claiming_after_its_claim_went_out():
    wm = _taker(CoordinationConfig(striker_claim=True, confirm_s=0.0))
    wm.ingest(msg(2, 0.8, (-2.0, 0.0, 0.0), S), now=0.81)  # Sent 0.2 s after the claim: it did not hear.
    assert wm.decide(0.81) is D
    assert wm.last_assignment[2] is S and list(wm.last_assignment.values()).count(S) == 1
    wm.update_own(1.0, (-0.3, 0.0, 0.0), ball=BALL)
    wm.make_message(1.0)
    wm.ingest(msg(2, 1.0, (-2.0, 0.0, 0.0), S), now=1.01)
    assert wm.decide(1.01) is D  # The same run of claims: it still defers.
    wm.ingest(msg(2, 1.2, (-2.0, 0.0, 0.0), D), now=1.21)  # The holder heard at last and gave it up.
    assert wm.decide(1.21) is S


def test_a_claim_sent_before_the_taker_s_claim_could_arrive_is_not_deferred_to():
    wm = _taker(CoordinationConfig(striker_claim=True, confirm_s=0.0))
    wm.ingest(msg(2, 0.61, (-2.0, 0.0, 0.0), S), now=0.62)  # Within the grace: it may not have heard yet.
    assert wm.decide(0.62) is S


def test_without_the_option_both_play_striker():
    wm = _taker(CoordinationConfig(striker_claim=False, confirm_s=0.0))
    wm.ingest(msg(2, 0.8, (-2.0, 0.0, 0.0), S), now=0.81)
    assert wm.decide(0.81) is S


def _claimant(me, mine, other, theirs, last):
    """Player `me` claims striker since `mine` (its own row 0.3 m from the ball); it hears `other`
    (0.5 m from the ball) claim since `theirs`, last in a message sent at `last`."""
    wm = WorldModel("blue", me, CoordinationConfig(striker_claim=True, confirm_s=0.0))
    wm.role = S
    wm.update_own(mine, (-0.3, 0.0, 0.0), ball=BALL)
    wm.make_message(mine)
    wm.update_own(last - 0.05, (-0.3, 0.0, 0.0), ball=BALL)
    wm.make_message(last - 0.05)
    wm.ingest(msg(other, theirs, (-0.5, 0.0, 0.0), S), now=theirs + 0.01)
    wm.ingest(msg(other, last, (-0.5, 0.0, 0.0), S), now=last + 0.01)
    return wm.decide(last + 0.01)


@pytest.mark.parametrize("start2, start3", [(0.0, 0.6), (0.6, 0.0), (0.4, 0.4), (0.2, 0.8)])
def test_two_claimants_that_hear_each_other_never_both_give_the_role_up(start2, start3):
    """Each robot's own row makes it the striker, and each hears the other still claim 0.3 s after
    the younger claim began (past the grace, within `claim_deaf_s`): only the younger one defers
    (equal claims: the higher player number)."""
    last = max(start2, start3) + 0.3
    roles = {2: _claimant(2, start2, 3, start3, last), 3: _claimant(3, start3, 2, start2, last)}
    assert list(roles.values()).count(S) == 1
    younger = max((start2, 2), (start3, 3))[1]
    assert roles[younger] is D


def test_the_older_claimant_defers_to_a_younger_one_that_does_not_hear_it():
    """The younger claimant still claims 1 s after its claim began: it is deaf to the older one."""
    assert _claimant(2, 0.0, 3, 0.6, 0.6 + 0.3) is S  # Within claim_deaf_s: the older keeps it.
    assert _claimant(2, 0.0, 3, 0.6, 1.6) is D
