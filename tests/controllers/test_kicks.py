"""controllers/kicks.py, kick_choice.py, striker_play.py: the kicks' keyframes, the striker's choice,
the grab's hold limit; and, in the match's own world, that a kick moves the ball only by contact."""

from __future__ import annotations

import math

import numpy as np
import pytest

from arena.body import joint_limits
from arena.dimensions import DEFAULT_FIELD
from controllers import kicks
from controllers.kick_choice import ChoiceParams, Situation, choose, path_blocked
from controllers.skills import SkillInput
from controllers.striker_play import GRAB_HOLD_LIMIT, KICK_SETTLE, ChoosingStriker, GrabTurn
from controllers.walk import STOP
from models.ers7 import constants as c
from switchsim.referee import BALL_HOLDING_TIME

GOAL = DEFAULT_FIELD.opponent_goal_centre()
LO, HI = joint_limits().of(c.JOINTS)


# --- keyframes -------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", sorted(kicks.KICKS))
def test_every_kick_stays_within_the_joint_ranges_and_ends_standing(name):
    kick = kicks.KICKS[name]
    player = kicks.MotionPlayer()
    player.start(kick)
    out = []
    while player.playing:
        out.append(player.step())
    out = np.array(out)
    assert len(out) == pytest.approx(kick.duration / player.control_dt, abs=len(kick.keyframes) + 1)
    assert np.all(out >= LO - 1e-9) and np.all(out <= HI + 1e-9)
    if name != "grab":  # The trap ends in the trap pose, held while the robot turns.
        assert out[-1] == pytest.approx(kicks.STAND)
    assert player.step() is None


def test_frames_repeat_the_last_target_after_the_end():
    player = kicks.MotionPlayer()
    player.start(kicks.RELEASE)
    n = int(round(kicks.RELEASE.duration / player.control_dt))
    frames = player.frames(n + 5)
    assert not player.playing
    assert np.allclose(frames[-6:], frames[-1])


def test_bad_keyframes_are_named():
    with pytest.raises(ValueError, match="duration"):
        kicks.Keyframe(0.0, tuple(kicks.STAND))
    with pytest.raises(ValueError, match="targets"):
        kicks.Keyframe(0.1, (0.0,) * 3)


# --- the choice ------------------------------------------------------------------------------------

def test_far_ball_is_dribbled():
    assert choose(Situation((0.0, 0.0, 0.0), (1.0, 0.0), GOAL)) == "dribble"


def test_aligned_ball_within_range_is_kicked_and_out_of_range_dribbled():
    assert choose(Situation((1.5, 0.0, 0.0), (1.67, 0.0), GOAL)) == "kick"  # 1.03 m from the goal.
    assert choose(Situation((0.8, 0.0, 0.0), (0.97, 0.0), GOAL)) == "dribble"  # 1.7 m: beyond kick_range.
    assert choose(Situation((-1.5, 0.0, 0.0), (-1.33, 0.0), GOAL)) == "dribble"  # 4 m from the goal.


def test_only_a_robot_in_the_cone_changes_the_kick():
    assert choose(Situation((1.5, 0.0, 0.0), (1.67, 0.0), GOAL, others=[(2.2, 0.9)])) == "kick"
    assert choose(Situation((1.5, 0.0, 0.0), (1.67, 0.0), GOAL, others=[(1.0, 0.0)])) == "kick"  # Behind.


def test_facing_away_is_a_grab_and_a_goal_to_the_side_a_side_kick():
    assert choose(Situation((1.0, 0.0, math.pi), (0.83, 0.0), GOAL)) == "grab"
    # Near the goal with it 50 degrees to the left: a side kick to the left.
    ball = (2.2, -0.55)
    heading = math.atan2(GOAL[1] - ball[1], GOAL[0] - ball[0]) - math.radians(50)
    pose = (ball[0] - 0.17 * math.cos(heading), ball[1] - 0.17 * math.sin(heading), heading)
    assert choose(Situation(pose, ball, GOAL)) == "side_left"
    mirrored = (pose[0], -pose[1], -pose[2])
    assert choose(Situation(mirrored, (ball[0], -ball[1]), GOAL)) == "side_right"


def test_path_blocked_geometry():
    assert path_blocked((0.0, 0.0), (2.0, 0.0), [(1.0, 0.1)], math.radians(10), 0.05)
    assert not path_blocked((0.0, 0.0), (2.0, 0.0), [(1.0, 0.5)], math.radians(10), 0.05)
    assert not path_blocked((0.0, 0.0), (2.0, 0.0), [(3.0, 0.0)], math.radians(10), 0.05)  # Beyond the goal.


def test_choice_params_are_checked():
    with pytest.raises(ValueError, match="kick_range"):
        ChoiceParams(kick_range=-1.0)
    with pytest.raises(ValueError, match="aim_tolerance"):
        ChoiceParams(aim_tolerance=2.0)


# --- the striker asks for kicks; the grab lets go in time ---------------------------------------

class _Inp:
    def __init__(self, pose, ball, t):
        self.pose, self.ball, self.t, self.world_model = pose, ball, t, None


def test_the_striker_asks_for_a_push_once_the_ball_is_at_its_spot():
    striker = ChoosingStriker(DEFAULT_FIELD)
    kick = kicks.KICKS["push_left"]
    heading = -kick.direction  # The push's measured direction then points at the goal's centre.
    bx, by = 1.5, 0.0
    heading = math.atan2(GOAL[1] - by, GOAL[0] - bx) - kick.direction
    sx, sy = kick.ball_spot
    pose = (bx - (math.cos(heading) * sx - math.sin(heading) * sy),
            by - (math.sin(heading) * sx + math.cos(heading) * sy), heading)
    t = 0.0
    while t < KICK_SETTLE:  # At the spot, it first stands still for KICK_SETTLE.
        command, _ = striker.act(_Inp(pose, (bx, by), t))
        assert striker.take_motion() is None and command == STOP
        t += 0.032
    striker.act(_Inp(pose, (bx, by), t))
    asked = striker.take_motion()
    assert asked is kick
    assert striker.take_motion() is None  # Handed over once.


def _at_push_spot(bx=1.5, by=0.0):
    kick = kicks.KICKS["push_left"]
    heading = math.atan2(GOAL[1] - by, GOAL[0] - bx) - kick.direction
    sx, sy = kick.ball_spot
    return kick, (bx - (math.cos(heading) * sx - math.sin(heading) * sy),
                  by - (math.sin(heading) * sx + math.cos(heading) * sy), heading)


def test_the_striker_restarts_its_settle_when_the_ball_leaves_the_spot():
    striker = ChoosingStriker(DEFAULT_FIELD)
    kick, pose = _at_push_spot()
    t, period = 0.0, 0.032
    for _ in range(3):
        striker.act(_Inp(pose, (1.5, 0.0), t))
        t += period
    for _ in range(4):  # The ball rolls 0.15 m off the spot: not ready, the wait starts again.
        striker.act(_Inp(pose, (1.65, 0.0), t))
        assert striker.take_motion() is None
        t += period
    back = t
    while t < back + 2.0:
        striker.act(_Inp(pose, (1.5, 0.0), t))
        if striker.take_motion() is not None:
            break
        t += period
    assert back + KICK_SETTLE <= t < back + 1.0


def test_the_striker_still_kicks_with_a_noisy_pose():
    # Under `global` perception a brain's pose has 2 cm / 0.02 rad of white noise (MatchConfig): more than the
    # push's spot tolerance. The set-up's low-pass must still let the kick come, and soon.
    rng = np.random.default_rng(3)
    striker = ChoosingStriker(DEFAULT_FIELD)
    kick, (x, y, h) = _at_push_spot()
    t = 0.0
    while t < 1.5:
        noisy = (x + rng.normal(0, 0.02), y + rng.normal(0, 0.02), h + rng.normal(0, 0.02))
        striker.act(_Inp(noisy, (1.5, 0.0), t))
        asked = striker.take_motion()
        if asked is not None:
            break
        t += 0.032
    assert asked is not None and asked.name.startswith("push") and t < 1.0


def test_the_grab_releases_before_the_holding_limit():
    grab = GrabTurn()
    pose, ball = (0.0, 0.0, 0.0), (0.17, 0.0)
    t, asked = 0.0, []
    goal_behind = (-3.0, 0.0)  # Never aligned: only the hold limit ends the turn.
    while grab.state != "done" and t < 10.0:
        command = grab.step(SkillInput(pose, ball, t), goal_behind, t)
        if grab.motion is not None:
            asked.append((t, grab.motion.name))
            grab.motion = None
        if grab.state == "turn":
            assert command.omega != 0 and command.vy == pytest.approx(-command.omega * 0.17)  # Pivots on the ball.
        t += 0.032
    (t_trap, first), (t_release, second) = asked
    assert (first, second) == ("grab", "release")
    assert t_release - t_trap <= GRAB_HOLD_LIMIT + 0.04
    assert GRAB_HOLD_LIMIT + kicks.RELEASE.duration < BALL_HOLDING_TIME


# --- physics: the ball moves by contact only ------------------------------------------------------

@pytest.fixture(scope="module")
def sim():
    from switchsim.bench.field_sim import FieldSim
    return FieldSim()


def test_push_kick_moves_the_ball_by_contact_only(sim):
    from switchsim.bench.kick import kick_trial
    kick = kicks.KICKS["push_left"]
    hit = kick_trial(sim, kick, kick.ball_spot)
    assert hit["touched"] and hit["speed"] >= 1.5 and hit["rolled"] > 1.5  # Issue 16's target: >= 1.5 m/s.
    assert abs(math.degrees(hit["direction"] - kick.direction)) < 15
    missed = kick_trial(sim, kick, (kick.ball_spot[0] + 0.6, kick.ball_spot[1]))
    assert not missed["touched"] and missed["speed"] == 0.0 and missed["rolled"] < 1e-6


@pytest.mark.slow
@pytest.mark.parametrize("name", ["push_right", "side_left", "side_right"])
def test_every_kick_moves_the_ball_by_contact_only(sim, name):
    from switchsim.bench.kick import kick_trial
    kick = kicks.KICKS[name]
    hit = kick_trial(sim, kick, kick.ball_spot)
    assert hit["touched"] and hit["speed"] > 0.3
    assert abs(math.degrees(hit["direction"] - kick.direction)) < 20
    missed = kick_trial(sim, kick, (kick.ball_spot[0] + 0.6, kick.ball_spot[1]))
    assert not missed["touched"] and missed["speed"] == 0.0


# --- the brain plays a kick a role skill asks for ---------------------------------------------------

def test_the_brain_plays_the_kick_the_striker_asks_for_then_walks_again():
    from arena.dimensions import Team
    from controllers.brain import Brain
    from controllers.observation import BallPercept, Observation
    from controllers.walk import WalkCommand
    from coordination.config import CoordinationConfig
    from coordination.roles import Role
    dt, frames = 0.008, 4
    step = dt * frames

    class _Kicker:
        def __init__(self):
            self.asked = False

        def act(self, inp):
            return WalkCommand(0.1, 0.0, 0.0), None

        def take_motion(self):
            if self.asked:
                return None
            self.asked = True
            return kicks.KICKS["side_left"]

    registry = {role: (lambda dims: _Kicker()) for role in Role}
    brain = Brain(Team.BLUE, 2, 1, CoordinationConfig(), perception="global", dims=DEFAULT_FIELD,
                  control_dt=dt, motion_frames=frames, skill_registry=registry)

    def obs(t):
        return Observation(t=t, pose=(-1.0, 0.0, 0.0), trunk_height=0.14, trunk_roll=0.0, trunk_pitch=0.0,
                           trunk_quat=np.array([1.0, 0.0, 0.0, 0.0]), yaw_rate=0.0, joints=kicks.STAND.copy(),
                           ball_percept=BallPercept((0.5, 0.0)))

    actions = [brain.think(obs(k * step)) for k in range(60)]
    kicking = [a.ctrl is not None for a in actions]
    first = kicking.index(True)
    n = sum(kicking)
    assert n == math.ceil(kicks.KICKS["side_left"].duration / step - 1e-6)  # The whole kick, in motion frames.
    assert all(kicking[first:first + n]) and actions[first].ctrl.shape == (4, c.NUM_ACTUATORS)
    assert actions[first + n].motion is not None  # Walking again afterwards.


def test_a_blocked_centre_aims_beside_it_and_a_blocked_goal_turns_away():
    from controllers.kick_choice import choose_with_aim
    pose, ball = (1.0, 0.0, 0.0), (1.17, 0.0)
    option, aim = choose_with_aim(Situation(pose, ball, GOAL, others=[(2.0, 0.0)]))
    assert aim != GOAL and aim[0] == GOAL[0] and abs(aim[1]) == pytest.approx(0.25)
    assert option in ("kick", "side_left", "side_right", "dribble")
    wall = [(1.8, y) for y in (-0.4, -0.2, 0.0, 0.2, 0.4)] + [(1.9, 0.5)]
    option, aim = choose_with_aim(Situation(pose, ball, GOAL, others=wall))
    assert option == "grab" and aim[0] < GOAL[0] and aim[1] < 0.0  # The right side has fewer robots.
