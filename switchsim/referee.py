"""The referee: goals, ball out, penalties and fallen robots.

The referee reads the simulator's truth (it is the only one that may) once per
brain step (32 ms by default): `observe` returns its decisions as typed values
(`Goal`, `BallOut`, `BallStuck`, `Penalty` and its `BallHolding`, `Unpenalise`, `Obstruction`, in
`switchsim.decisions`), and
`apply` carries one out on the pitch (`switchsim.pitch.Pitch`) and logs it.
As a hook of the match loop (`before_step`) it does both. Its only physical
powers are the named teleports of the rules: placing the ball, and placing a
penalised robot (off the field, and back when its time is up, on the halfway
line where it touches no other robot and not the ball: `decisions.return_position`;
a robot serving a penalty stays off the field through a kick-off). It never stands
a fallen robot up: robots get up through their own actuators
(`controllers.getup`).

Rules (docs/reference.md, "League rules"; the 2006–2007 Four-Legged League, simplified):
- Goal: the whole ball over the goal line, between the posts, under the bar.
  Under `paper` rules the ball goes back to the centre and play goes on (the
  paper's experiments); under `league` rules both teams are placed for a
  kick-off.
- Ball out over a side or end line (not a goal): the ball returns 0.5 m inside
  the line, then 1 m toward the own goal of the team that touched it last.
- Penalties, detected under both rule sets, applied (30 s off the field) only
  under `league` rules, so `paper` runs can tell "if the pushing rule would be
  applied" (the paper's words):
  * illegal defender: a field player's trunk centre inside its own penalty area;
  * pushing: an opponent driving into another robot for more than 3 s, as
    the league judges it: the two in contact (a break shorter than a trot
    step, 0.4 s, does not count) while the carpet pushes the driver's stepping
    paws toward the other with at least 1 N (its drive, low-passed over
    0.5 s: `switchsim.contacts.Contacts.drive`). A robot that is pushed
    back, or shoved while it stands, is not driving. Between teammates the
    same thing is not a foul: it is reported as a `teammate_obstruction`
    event (never a penalty) under both rule sets;
  * ball holding: one robot in contact with the ball for more than 3 s
    (`BallHolding`; the striker's grab-and-turn releases it before,
    `controllers.striker_play.GRAB_HOLD_LIMIT`); under `league` rules the
    holder leaves the field, which releases the ball where it lies.
- Fallen robot, under both rule sets: a robot still down (trunk tilted over
  60°) after 10 s is taken off the field as a penalty (`fallen_robot`,
  30 s, counted as its own offence), as a human referee removes a robot that
  cannot get up (docs/reference.md, "League rules").
- Stuck ball: a ball that has not moved 5 cm in 20 s (`[match] stuck_ball_s`;
  0 turns the rule off) (wedged against a wall,
  a post or a jam of robots, or resting on a goal line out of every robot's
  reach) is put back as an out ball is, 0.5 m inside the nearest lines — what
  a human referee does so the game goes on. Counted in the summary.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any

import numpy as np

from arena.dimensions import BALL_RADIUS, GOALKEEPER_PLAYER, FieldDimensions, TEAM_SIGN
from arena.goals import goal_scored
from switchsim.decisions import (BallHolding, BallOut, BallStuck, Decision, Goal, Obstruction,  # noqa: F401 - re-exported
                                 Penalty, ReturnDelayed, Unpenalise, off_field_position, return_position)
from switchsim.hooks import Hook

if TYPE_CHECKING:
    from switchsim.pitch import Pitch

PENALTY_DURATION = 30.0  # Seconds off the field.
PUSHING_TIME = 3.0  # Seconds of continuous driving contact before a pushing call.
BALL_HOLDING_TIME = 3.0  # Seconds of continuous ball contact before a holding call.
FALLEN_ROBOT_TIME = 10.0  # Seconds down before a robot is taken off as a `fallen_robot` penalty.
ALWAYS_APPLIED = frozenset({"fallen_robot"})  # Offences whose penalty is applied under `paper` rules too.
OUT_INSIDE = 0.5  # Metres inside the line where an out ball returns.
OUT_BACK = 1.0  # Metres toward the last toucher's own goal.
PUSH_SPEED = 0.03  # m/s: closing speed that counts as driving, for callers that give no drive (see `observe`).
PUSH_FORCE = 1.0  # Newtons: a low-passed drive toward the other robot at least this strong is driving into it.
DRIVE_TAU = 0.5  # Seconds: time constant of the drive's low-pass (about a trot period: the steps' pushes average out).
CONTACT_GAP = 0.1  # Seconds: a contact broken for less than this still counts as continuous.
PUSH_GAP = 0.4  # Seconds: the same for pushing (the pusher's steps break the contact now and then).
STUCK_BALL_TIME = 20.0  # Seconds without the ball moving STUCK_BALL_DISTANCE before the referee moves it (default).
STUCK_BALL_DISTANCE = 0.05  # Metres.


def ball_out_line(ball: np.ndarray, dims: FieldDimensions) -> str | None:
    """Which line the whole ball is over ("side" or "end"), None while in play or in a goal."""
    x, y = ball[0], ball[1]
    if abs(y) > dims.half_width + BALL_RADIUS:
        return "side"
    if abs(x) > dims.half_length + BALL_RADIUS and abs(y) > dims.goal_width / 2 - BALL_RADIUS:
        return "end"
    return None


def out_restart_position(ball: np.ndarray, last_touch: str | None, dims: FieldDimensions) -> tuple[float, float]:
    """Where an out ball is put back: 0.5 m inside the line, then 1 m toward the last toucher's own goal."""
    x = float(np.clip(ball[0], -dims.half_length + OUT_INSIDE, dims.half_length - OUT_INSIDE))
    y = float(np.clip(ball[1], -dims.half_width + OUT_INSIDE, dims.half_width - OUT_INSIDE))
    if last_touch is not None:
        x -= TEAM_SIGN[last_touch] * OUT_BACK  # Own goal of blue is at -x, of red at +x.
        x = float(np.clip(x, -dims.half_length + OUT_INSIDE, dims.half_length - OUT_INSIDE))
    return x, y


@dataclasses.dataclass
class _Timer:
    """Continuous-condition timer that tolerates gaps shorter than CONTACT_GAP."""

    start: float = math.nan
    last: float = -math.inf
    gap: float = CONTACT_GAP

    def update(self, t: float, on: bool) -> float:
        """Seconds the condition has held, 0 when it does not."""
        if on:
            if t - self.last > self.gap:
                self.start = t
            self.last = t
            return t - self.start
        return 0.0 if t - self.last > self.gap else t - self.start


class Referee(Hook):
    """Watches one match; `observe(...)` once a brain step returns the decisions, `apply` carries
    one out. As a hook of the match loop, `before_step` does both from the pitch's truth.

    Args:
      dims: the field.
      robots: (team, player) of every robot, in the match's robot order.
      rules: "paper" or "league".
      stuck_ball_s: seconds a resting ball may lie before the referee moves it; 0 never.
    """

    stage = "referee"

    def __init__(self, dims: FieldDimensions, robots: list[tuple[str, int]], rules: str,
                 stuck_ball_s: float = STUCK_BALL_TIME):
        self.dims = dims
        self.stuck_ball_s = stuck_ball_s
        self.robots = robots
        self.names = [f"{team}/{player}" for team, player in robots]
        self.rules = rules
        n = len(robots)
        self.last_touch: str | None = None
        self.last_touch_robot: int | None = None
        self._push_timers = {(i, j): _Timer(gap=PUSH_GAP) for i in range(n) for j in range(i + 1, n)}
        self._drive = np.zeros((n, 2))  # Each robot's low-passed drive (N, world frame).
        self._drive_t: float | None = None
        self._hold_timers = [_Timer() for _ in range(n)]
        self._fallen_since = [math.nan] * n
        self._illegal = [False] * n
        self.penalised_until = [-math.inf] * n
        self._pushing_called: set[tuple[int, int]] = set()
        self.counts = {"illegal_defender": 0, "pushing": 0, "ball_holding": 0, "fallen_robot": 0,
                       "teammate_obstruction": 0, "ball_stuck": 0}
        self._ball_anchor: tuple[float, np.ndarray] | None = None  # (since when, where) the ball rests.

    def is_penalised(self, i: int, t: float) -> bool:
        return t < self.penalised_until[i]

    def observe(self, t: float, ball: np.ndarray, trunk_xy: np.ndarray, trunk_vel_xy: np.ndarray,
                fallen: list[bool], robot_contacts: set[tuple[int, int]],
                ball_contacts: set[int], drive: np.ndarray | None = None) -> list[Decision]:
        """The calls at game time `t`.

        Args:
          ball: ball centre (x, y, z), world frame.
          trunk_xy: (n, 2) trunk centres; trunk_vel_xy: (n, 2) their velocities.
          fallen: whether each robot is fallen now.
          robot_contacts: pairs (i < j) of robots touching now.
          ball_contacts: robots touching the ball now.
          drive: (n, 2) each robot's drive now (`switchsim.contacts.Contacts.drive`, newtons, world
            frame). Without it (a caller that has no forces) a robot closing on another at over
            PUSH_SPEED counts as driving into it instead.
        """
        decisions: list[Decision] = []
        if ball_contacts:
            # With two touching at once, the one nearer the ball's centre counts.
            i = min(ball_contacts, key=lambda k: float(np.hypot(*(trunk_xy[k] - ball[:2]))))
            self.last_touch, self.last_touch_robot = self.robots[i][0], i

        team = goal_scored(ball, self.dims)
        if team is not None:
            decisions.append(Goal(team, self.last_touch_robot if self.last_touch == team else None))
            return decisions
        line = ball_out_line(ball, self.dims)
        if line is not None:
            x, y = out_restart_position(ball, self.last_touch, self.dims)
            decisions.append(BallOut(line, (round(float(ball[0]), 3), round(float(ball[1]), 3)),
                                     self.last_touch, (x, y)))
            self._ball_anchor = None
        elif self.stuck_ball_s > 0 and self._ball_stuck(t, ball):
            x, y = out_restart_position(ball, None, self.dims)
            self.counts["ball_stuck"] += 1
            decisions.append(BallStuck((round(float(ball[0]), 3), round(float(ball[1]), 3)), (x, y)))

        for i, (team_i, player) in enumerate(self.robots):
            if self.is_penalised(i, t):
                continue
            if t >= self.penalised_until[i] > -math.inf:
                self.penalised_until[i] = -math.inf
                decisions.append(Unpenalise(i))
            # Illegal defender: called once each time a field player enters its own area.
            sign = TEAM_SIGN[team_i]
            inside = player != GOALKEEPER_PLAYER and self.dims.in_own_penalty_area(sign * trunk_xy[i, 0], sign * trunk_xy[i, 1])
            if inside and not self._illegal[i]:
                decisions.append(self._penalty(i, "illegal_defender", t))
            self._illegal[i] = inside
            # Ball holding: the league's 3-second limit (a grab must release the ball before it).
            held = self._hold_timers[i].update(t, i in ball_contacts)
            if held > BALL_HOLDING_TIME:
                decisions.append(self._holding(i, t, held))
                self._hold_timers[i] = _Timer()
            # Falls: a robot that has not got up by itself in time leaves the field.
            if fallen[i]:
                if math.isnan(self._fallen_since[i]):
                    self._fallen_since[i] = t
                elif t - self._fallen_since[i] > FALLEN_ROBOT_TIME:
                    self._fallen_since[i] = math.nan
                    decisions.append(self._penalty(i, "fallen_robot", t))
            else:
                self._fallen_since[i] = math.nan

        if drive is not None:
            a = 1.0 if self._drive_t is None else 1.0 - math.exp(-max(t - self._drive_t, 0.0) / DRIVE_TAU)
            self._drive += a * (np.asarray(drive, dtype=float) - self._drive)
            self._drive_t = t
        for (i, j), timer in self._push_timers.items():
            driving = self._driver(i, j, trunk_xy, trunk_vel_xy, fallen, drive is not None) \
                if (i, j) in robot_contacts else -1
            if timer.update(t, driving >= 0) > PUSHING_TIME and driving >= 0:
                pushed = j if driving == i else i
                if self.robots[i][0] == self.robots[j][0]:
                    self.counts["teammate_obstruction"] += 1
                    decisions.append(Obstruction(driving, pushed))
                elif not (self.is_penalised(i, t) or self.is_penalised(j, t)):
                    decisions.append(self._penalty(driving, "pushing", t, pushed=pushed, teammates=False))
                self._push_timers[(i, j)] = _Timer(gap=PUSH_GAP)
        return decisions

    def _driver(self, i: int, j: int, trunk_xy: np.ndarray, trunk_vel_xy: np.ndarray, fallen: list[bool],
                forces: bool) -> int:
        """Which of two touching robots drives into the other now (the stronger if both), -1 if neither."""
        d = trunk_xy[j] - trunk_xy[i]
        d = d / max(float(np.hypot(*d)), 1e-9)
        if forces:
            push = (float(self._drive[i] @ d), float(-(self._drive[j] @ d)))
            threshold = PUSH_FORCE
        else:
            push = (float(trunk_vel_xy[i] @ d), float(-(trunk_vel_xy[j] @ d)))
            threshold = PUSH_SPEED
        push = tuple(-math.inf if fallen[k] else p for k, p in zip((i, j), push))  # A robot down drives nothing.
        if max(push) <= threshold:
            return -1
        return i if push[0] >= push[1] else j

    def _ball_stuck(self, t: float, ball: np.ndarray) -> bool:
        """Whether the ball has rested within STUCK_BALL_DISTANCE for `stuck_ball_s` (then the clock restarts)."""
        xy = np.asarray(ball[:2], dtype=float)
        if self._ball_anchor is None or float(np.hypot(*(xy - self._ball_anchor[1]))) > STUCK_BALL_DISTANCE:
            self._ball_anchor = (t, xy.copy())
            return False
        if t - self._ball_anchor[0] > self.stuck_ball_s:
            self._ball_anchor = None
            return True
        return False

    def ball_placed(self) -> None:
        """The ball was put somewhere by hand (a goal, a restart, a scenario): its rest clock starts over."""
        self._ball_anchor = None

    def _penalty(self, i: int, offence: str, t: float, **extra: Any) -> Penalty:
        self.counts[offence] += 1
        applied = self.rules == "league" or offence in ALWAYS_APPLIED
        if applied:
            self.penalised_until[i] = t + PENALTY_DURATION
        return Penalty(i, offence, applied, PENALTY_DURATION if applied else 0.0, **extra)

    def _holding(self, i: int, t: float, held: float) -> BallHolding:
        """The ball-holding call: a `Penalty` (applied under league rules) that says how long the ball was held."""
        p = self._penalty(i, "ball_holding", t)
        return BallHolding(i, "ball_holding", p.applied, p.duration, held_s=held)

    def penalise(self, pitch: "Pitch", i: int, t: float, duration: float, offence: str = "scenario") -> None:
        """A penalty from outside the rules (a scenario's): robot i off the field for `duration` s."""
        self.penalised_until[i] = t + duration
        self.apply(pitch, Penalty(i, offence, True, duration), t)

    # --- On the pitch -----------------------------------------------------------------------------

    def apply(self, pitch: "Pitch", decision: Decision, t: float) -> None:
        """Log `decision` as an event and carry it out (as `decision.resolve` finds it can be: a
        returning robot goes where it touches nothing)."""
        decision = decision.resolve(pitch, self, t)
        pitch.events.add(t, decision.kind, **decision.fields(self.names))
        decision.enforce(pitch, self, t)

    def before_step(self, pitch: "Pitch", t: float, actions: list) -> None:
        """The loop's hook: look at the pitch's truth at t and carry out every call."""
        robot_contacts, ball_contacts = pitch.contacts
        for decision in self.observe(t, pitch.ball().copy(), pitch.trunk_xy(), pitch.trunk_velocity_xy(),
                                     pitch.fallen, robot_contacts, ball_contacts, drive=pitch.drive):
            self.apply(pitch, decision, t)

    def on_ball_placed(self) -> None:
        self.ball_placed()

    def robot_fallen_for(self, i: int, t: float) -> float:
        s = self._fallen_since[i]
        return 0.0 if math.isnan(s) else t - s
