"""The striker's choice between dribbling, kicking and grab-and-turn. Pure Python (no MuJoCo).

`choose_with_aim(situation, params)` (and `choose`, without the aim) is a pure function of what the striker believes
(team frame): its pose, the ball, the goal it attacks and the robots it knows
of. In a match those are its teammates' positions from their radio messages
(`coordination.world_model.WorldModel.teammates`); a robot sees no opponents
(no robot detector is modelled), so opponents in the way are not known and do
not count. The rule, in order:

1. "dribble" while the ball is far from the robot or not yet in front of it:
   the dribble's approach brings it there.
2. The aim: the goal's centre, else a point just inside either post, the
   first whose cone from the ball (`cone_half_angle`, `cone_clearance`) holds
   no robot (`aim_point`). With all three blocked: "grab", turning to a point
   off to the freer side (`escape_point`).
3. "grab" when the robot faces well away from the aim (`grab_angle`): trap
   the ball, turn with it, release it facing the aim.
4. "side_left" / "side_right" when the aim is off to a side (between
   `aim_tolerance` and `side_angle`) and close: a sideways paw kick toward it.
5. "kick" when aligned with the aim (within `aim_tolerance`) and within
   `kick_range` of it.
6. otherwise "dribble".

Distances in metres, angles in radians.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

from arena.dimensions import wrap_angle

CHOICES = ("dribble", "kick", "grab", "side_left", "side_right")


@dataclasses.dataclass(frozen=True)
class ChoiceParams:
    """Thresholds of `choose`. Metres, radians.

    Attributes:
        kick_range: the ball nearer the aim than this may be kicked. The push rolls ~2.6 m
            (`switchsim bench kick`) but its direction spreads (p90 7-8 deg) and the striker's
            set-up adds its own: at 2.2 m, 7 of 10 from 2 m went in, at 1.5 m 10 of 10 (the
            striker dribbles nearer first; `switchsim bench kick --seed 0`, N = 10 per distance).
        reach: the ball nearer the trunk centre than this counts as at the robot's feet.
        aim_tolerance: |angle| between the robot's heading and the ball-to-goal
            direction within which a forward kick is taken.
        side_angle: beyond `aim_tolerance` and within this, a side kick to that side.
        side_range: side kicks only this near the goal (they are weak).
        grab_angle: beyond this the robot faces away: grab and turn.
        cone_half_angle: half-angle of the cone from the ball to the aim that must be clear (the push
            kick's direction error is 5° median, 8° at the 90th percentile: `switchsim bench kick`).
        cone_clearance: a robot (trunk centre) this near the ball-to-aim segment blocks it, whatever
            the angle: half a robot's width with its legs (~0.075 m) and the ball's radius.
        aim_offset: the aims beside the centre lie this far inside the posts' line from it
            (the goal is 0.8 m wide: 0.25 m leaves a ball's width and more to each post).
        escape_angle: with every aim blocked, the grab turns this far off the goal's direction.
    """

    kick_range: float = 1.5
    reach: float = 0.30
    aim_tolerance: float = math.radians(12.0)
    side_angle: float = math.radians(75.0)
    side_range: float = 0.9
    grab_angle: float = math.radians(100.0)
    cone_half_angle: float = math.radians(8.0)
    cone_clearance: float = 0.12
    aim_offset: float = 0.25
    escape_angle: float = math.radians(70.0)

    def __post_init__(self):
        for f in dataclasses.fields(self):
            v = getattr(self, f.name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ValueError(f"ChoiceParams.{f.name} must be a positive number, got {v!r}")
        if not self.aim_tolerance < self.side_angle < self.grab_angle <= math.pi:
            raise ValueError("ChoiceParams needs aim_tolerance < side_angle < grab_angle <= pi")


@dataclasses.dataclass(frozen=True)
class Situation:
    """What the striker believes, team frame.

    Attributes:
        pose: own (x, y, heading).
        ball: (x, y) of the ball.
        goal: the point it attacks (the opponent goal's centre).
        others: (x, y) of the other robots it knows of.
    """

    pose: tuple[float, float, float]
    ball: tuple[float, float]
    goal: tuple[float, float]
    others: Sequence[tuple[float, float]] = ()


def aim_error(s: Situation) -> float:
    """Signed angle from the robot's heading to the ball-to-goal direction (positive: goal to the left)."""
    push = math.atan2(s.goal[1] - s.ball[1], s.goal[0] - s.ball[0])
    return wrap_angle(push - s.pose[2])


def path_blocked(ball: tuple[float, float], goal: tuple[float, float], others: Sequence[tuple[float, float]],
                 half_angle: float, clearance: float) -> bool:
    """Whether any of `others` stands in the cone from `ball` to `goal` (or within `clearance` of the segment)."""
    gx, gy = goal[0] - ball[0], goal[1] - ball[1]
    length = math.hypot(gx, gy)
    if length < 1e-9:
        return False
    ux, uy = gx / length, gy / length
    for ox, oy in others:
        dx, dy = ox - ball[0], oy - ball[1]
        along = dx * ux + dy * uy
        if along <= 0.0 or along > length:
            continue  # Behind the ball or beyond the goal.
        across = abs(-dx * uy + dy * ux)
        if across <= clearance or across <= along * math.tan(half_angle):
            return True
    return False


def aim_point(s: Situation, p: ChoiceParams) -> tuple[float, float] | None:
    """Where to send the ball: the goal's centre, else a point `aim_offset` inside either post,
    whichever's cone from the ball is clear first; None when all three are blocked."""
    gx, gy = s.goal
    for point in ((gx, gy), (gx, gy + p.aim_offset), (gx, gy - p.aim_offset)):
        if not path_blocked(s.ball, point, s.others, p.cone_half_angle, p.cone_clearance):
            return point
    return None


def escape_point(s: Situation, p: ChoiceParams) -> tuple[float, float]:
    """With every aim blocked: a point 1 m from the ball, `escape_angle` off the goal's direction,
    on the side with fewer robots near the ball-to-goal line (the left on a tie)."""
    bx, by = s.ball
    to_goal = math.atan2(s.goal[1] - by, s.goal[0] - bx)
    c, sn = math.cos(to_goal), math.sin(to_goal)
    across = [-sn * (ox - bx) + c * (oy - by) for ox, oy in s.others]
    left, right = sum(1 for a in across if a > 0), sum(1 for a in across if a < 0)
    side = 1.0 if left <= right else -1.0
    a = to_goal + side * p.escape_angle
    return bx + math.cos(a), by + math.sin(a)


def choose_with_aim(s: Situation, params: ChoiceParams | None = None) -> tuple[str, tuple[float, float]]:
    """One of `CHOICES` and the point the ball is to go to (the module docstring gives the rule)."""
    p = params or ChoiceParams()
    x, y, heading = s.pose
    bx, by = s.ball
    dist_ball = math.hypot(bx - x, by - y)
    c, sn = math.cos(heading), math.sin(heading)
    ahead = c * (bx - x) + sn * (by - y)
    if dist_ball > p.reach or ahead <= 0.0:
        return "dribble", s.goal
    aim = aim_point(s, p)
    if aim is None:
        return "grab", escape_point(s, p)
    err = wrap_angle(math.atan2(aim[1] - by, aim[0] - bx) - heading)
    goal_distance = math.hypot(aim[0] - bx, aim[1] - by)
    if abs(err) > p.grab_angle:
        return "grab", aim
    if p.aim_tolerance < abs(err) <= p.side_angle and goal_distance <= p.side_range:
        return ("side_left" if err > 0 else "side_right"), aim
    if abs(err) <= p.aim_tolerance and goal_distance <= p.kick_range:
        return "kick", aim
    return "dribble", aim


def choose(s: Situation, params: ChoiceParams | None = None) -> str:
    """One of `CHOICES` for the situation (`choose_with_aim` without the aim)."""
    return choose_with_aim(s, params)[0]
