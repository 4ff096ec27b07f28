"""The striker's play: dribble, kick or grab-and-turn, chosen each brain period (`controllers.kick_choice`).

Pure Python (no MuJoCo). `ChoosingStriker.act` is the striker's role skill
(`controllers.role_skills.ROLE_SKILLS`); it returns a walk command like every
role skill and, when it wants a kick, leaves the kick in `take_motion()` for
the brain, which then plays the kick's keyframes on the servos
(`controllers.kicks.MotionPlayer`) instead of the walk. Its options are
registered by name in `STRIKER_OPTIONS`, as roles are in `ROLE_SKILLS`:

    "dribble": `skills.Striker` (approach from behind, push the ball goalward).
    "kick": walk until the ball lies at a push kick's spot, aligned with the
        goal, then ask for the kick (`KickSetup`).
    "side_left"/"side_right": the same for a side kick.
    "grab": `GrabTurn`: trap the ball under the chin, turn toward the goal with
        the head held down, release it; the whole hold stays under
        `GRAB_HOLD_LIMIT`, inside the league's 3-second ball-holding limit
        (`switchsim.referee.BALL_HOLDING_TIME`).

A kick once chosen is kept while its set-up lasts (up to `SETUP_TIMEOUT`); a
set-up that times out goes back to dribbling for `SETUP_COOLDOWN`. Kicks and
the grab's turn aim where `kick_choice.choose_with_aim` says: the goal's
centre, or beside it when a known robot stands in the way.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping

import numpy as np

from arena.dimensions import FieldDimensions, wrap_angle
from controllers import kicks, skills
from controllers.kick_choice import ChoiceParams, Situation, choose_with_aim
from controllers.walk import STOP, WalkCommand

Pose = tuple[float, float, float]
SETUP_TIMEOUT = 3.0  # Seconds a kick's set-up may take before the striker dribbles instead.
SETUP_COOLDOWN = 2.0  # Seconds of dribbling after a set-up timed out.
ESCAPE_COOLDOWN = 2.0  # Seconds of dribbling after a grab that turned away from a blocked goal.
GRAB_HOLD_LIMIT = 2.4  # Seconds from the trap to the release's start: the release (0.5 s) ends before 3 s.
GRAB_TURN_RATE = 1.5  # rad/s while turning with the ball.
ALIGNED = math.radians(8.0)  # A heading this close to the wanted one counts as aligned for a kick.
KICK_SETTLE = 0.25  # Seconds the robot stands at the kick's spot before kicking: the push was tuned from a standing
# robot, and started from the walk's last stride it sent the ball up to 20 deg off (switchsim bench kick, striker rows).
SPOT_SMOOTHING = 0.2  # Per brain period (32 ms): a low-pass of ~0.14 s; it cuts 2-cm white pose noise to ~0.7 cm.
SEARCH_TURN_RATE = 1.0  # rad/s without a ball, as `controllers.role_skills.SEARCH_TURN_RATE`.


class KickSetup:
    """Walk so that the ball lies at `kick.ball_spot` (robot frame) with the kick aimed at `goal`.

    `step` returns (command, ready): ready when the ball is within the kick's
    spot tolerance and the heading within `ALIGNED` of the one that sends the
    ball (in the kick's measured direction) at the goal. The test reads the
    ball's place and the heading error low-passed (`SPOT_SMOOTHING`), not one
    period's: a brain's own pose is noisy (2 cm under `global` perception's
    `noisy` localisation, against a spot tolerance of 1.2-1.5 cm), and the
    raw test was then true only now and then, in any pose near the spot.
    `reset` forgets the filter (a new set-up).
    """

    def __init__(self):
        self._goto = skills.GoToParams(max_speed=0.25, far_distance=0.25, gain=2.0, min_speed=0.05,
                                       turn_gain=3.0)
        self.reset()

    def reset(self) -> None:
        self._smooth: np.ndarray | None = None  # Low-passed (ball x, ball y in the robot's frame, heading error).

    def step(self, inp: skills.SkillInput, kick: kicks.Kick, goal: tuple[float, float]) -> tuple[WalkCommand, bool]:
        bx, by = inp.ball
        heading = wrap_angle(math.atan2(goal[1] - by, goal[0] - bx) - kick.direction)
        c, s = math.cos(heading), math.sin(heading)
        sx, sy = kick.ball_spot
        target = (bx - (c * sx - s * sy), by - (s * sx + c * sy), heading)
        rx, ry = skills.to_robot_frame(inp.pose, (bx, by))
        now = np.array([rx, ry, wrap_angle(heading - inp.pose[2])])
        self._smooth = now if self._smooth is None else self._smooth + SPOT_SMOOTHING * (now - self._smooth)
        rx, ry, err = self._smooth
        dx, dy = kick.spot_tolerance
        ready = abs(rx - sx) <= dx and abs(ry - sy) <= dy and abs(err) <= ALIGNED
        if ready:
            return STOP, True
        return skills.go_to_command(inp.pose, target, self._goto), False


class GrabTurn:
    """Trap the ball, turn toward the goal holding it, release it.

    States (`state`): "approach" (walk until the ball is at the trap's spot),
    "trap" (the trap keyframes are asked for), "turn" (walk-turn on the spot,
    head held down on the ball: `head`), "release" (the release keyframes are
    asked for), then "done".
    """

    def __init__(self):
        self.setup = KickSetup()
        self.reset()

    def reset(self) -> None:
        self.setup.reset()
        self.state = "approach"
        self.since = 0.0
        self.motion: kicks.Kick | None = None

    @property
    def head(self) -> np.ndarray | None:
        """The head targets while turning with the ball (None otherwise)."""
        return kicks.GRAB_POSE[12:15] if self.state == "turn" else None

    def step(self, inp: skills.SkillInput, goal: tuple[float, float], t: float) -> WalkCommand:
        trap = kicks.KICKS["grab"]
        if self.state == "approach":
            # Face the ball (not the goal): the trap does not aim. Aim at a point beyond the ball on
            # the line from the robot through it.
            bx, by = inp.ball
            command, ready = self.setup.step(inp, trap, (2 * bx - inp.pose[0], 2 * by - inp.pose[1]))
            if ready:
                self.state, self.since, self.motion = "trap", t, trap
                return STOP
            return command
        if self.state == "trap":
            self.state = "turn"
        if self.state == "turn":
            err = wrap_angle(math.atan2(goal[1] - inp.pose[1], goal[0] - inp.pose[0]) - inp.pose[2])
            if abs(err) < ALIGNED or t - self.since > GRAB_HOLD_LIMIT:
                self.state, self.motion = "release", kicks.RELEASE
                return STOP
            # Pivot about the ball, not the trunk: the ball stays where it is while the robot walks
            # round it (turning about the trunk would sweep the ball sideways out from under the chin).
            rx, _ = skills.to_robot_frame(inp.pose, inp.ball)
            omega = math.copysign(GRAB_TURN_RATE, err)
            return WalkCommand(0.0, -omega * max(rx, 0.0), omega)
        if self.state == "release":
            self.state = "done"
        return STOP


StrikerOption = Callable[[], object]
STRIKER_OPTIONS: Mapping[str, StrikerOption] = {
    "dribble": skills.Striker,
    "kick": KickSetup,
    "side_left": KickSetup,
    "side_right": KickSetup,
    "grab": GrabTurn,
}


class ChoosingStriker:
    """The striker's role skill: each period choose dribble / kick / grab-and-turn and play it.

    Args:
        dims: the field.
        params: the choice's thresholds.
        options: the skills by option name (`STRIKER_OPTIONS`).
    """

    def __init__(self, dims: FieldDimensions, params: ChoiceParams | None = None,
                 options: Mapping[str, StrikerOption] = STRIKER_OPTIONS):
        self.goal = dims.opponent_goal_centre()
        # The dribble aims at the middle of the goal's interior, not its mouth: a ball on the goal line
        # must still be pushed in, not back out toward the mouth's centre.
        self.dribble = skills.Striker(target=(dims.half_length + dims.goal_depth / 2, 0.0))
        self.params = params or ChoiceParams()
        self.options = {name: (self.dribble if name == "dribble" else factory()) for name, factory in options.items()}
        self.option = "dribble"
        self.kick: kicks.Kick | None = None  # The kick being set up.
        self.aim: tuple[float, float] = self.goal  # Where the kick or the grab's turn sends the ball.
        self._since = 0.0
        self._cooldown_until = -math.inf
        self._pending: kicks.Kick | None = None
        self._ready_since = math.nan  # When the set-up last became ready (NaN: not ready).
        self.head: np.ndarray | None = None  # Head targets the brain must use instead of its own, or None.
        self.counts = {name: 0 for name in ("push", "side", "grab")}

    def take_motion(self) -> kicks.Kick | None:
        """The kick to play now, once (None when there is none)."""
        k, self._pending = self._pending, None
        return k

    def act(self, inp, others: list[tuple[float, float]] | None = None) -> tuple[WalkCommand, Pose | None]:
        """The role skill's call (`controllers.role_skills.RoleInput`); `others`: known robots (team
        frame), read from the world model's teammates when None."""
        self.head = None
        ball = inp.ball
        if ball is None:
            self.option, self.kick = "dribble", None
            return WalkCommand(0.0, 0.0, SEARCH_TURN_RATE), None
        if others is None:
            model = getattr(inp, "world_model", None)
            others = [m.pose[:2] for m in model.teammates(inp.t).values()] if model is not None else []
        si = skills.SkillInput(pose=inp.pose, ball=ball, t=inp.t)
        target = (ball[0], ball[1], 0.0)
        t = inp.t
        grab = self.options.get("grab")
        holding = self.option == "grab" and grab.state not in ("approach", "done")
        if not holding and self.option != "dribble" and t - self._since > SETUP_TIMEOUT:
            # The set-up is taking too long (the ball keeps moving, or the estimate jitters): dribble.
            self._cooldown_until = t + SETUP_COOLDOWN
            self.option, self.kick = "dribble", None
        if self.option == "dribble" and t >= self._cooldown_until:
            wanted, self.aim = choose_with_aim(Situation(inp.pose, ball, self.goal, others), self.params)
            if wanted in self.options and wanted != "dribble":
                self.option, self._since = wanted, t
                if wanted == "grab":
                    grab.reset()
                else:
                    self.kick = self._kick_for(wanted, inp.pose, ball)
                    self.options[wanted].reset()
                    self._ready_since = math.nan
        if self.option == "grab":
            return self._grab(si, grab, t), target
        if self.option != "dribble":
            command, ready = self.options[self.option].step(si, self.kick, self.aim)
            if not ready:
                self._ready_since = math.nan
                return command, target
            if math.isnan(self._ready_since):
                self._ready_since = t
            if t - self._ready_since < KICK_SETTLE:
                return STOP, target  # Stand still at the spot first: the kick was measured from a standing robot.
            self._pending = self.kick
            self.counts["push" if self.kick.name.startswith("push") else "side"] += 1
            self.option, self.kick = "dribble", None
            self._cooldown_until = t + self._pending.duration + 0.5  # Let the kicked ball go before choosing again.
            return STOP, target
        return self.dribble.step(si), target

    def _kick_for(self, option: str, pose: Pose, ball: tuple[float, float]) -> kicks.Kick:
        if option == "kick":
            _, ry = skills.to_robot_frame(pose, ball)
            return kicks.KICKS["push_left" if ry >= 0 else "push_right"]
        return kicks.KICKS[option]

    def _grab(self, si: skills.SkillInput, grab: GrabTurn, t: float) -> WalkCommand:
        command = grab.step(si, self.aim, t)
        if grab.motion is not None:
            self._pending, grab.motion = grab.motion, None
            if self._pending.name == "grab":
                self.counts["grab"] += 1
        self.head = grab.head
        if grab.state == "done":
            self.option = "dribble"
            # After a grab that turned away from a blocked goal (its aim is off the goal line), dribble
            # a while before choosing again; else the next choice would grab again on the spot.
            escaped = abs(self.aim[0] - self.goal[0]) > 1e-9
            self._cooldown_until = t + (ESCAPE_COOLDOWN if escaped else 0.6)
        return command
