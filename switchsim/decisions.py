"""The referee's calls as typed values, and how each is carried out on the pitch.

`switchsim.referee.Referee.observe` returns them; `Referee.apply` logs one as
an event (`kind`, `fields`) and calls its `enforce`, which changes the pitch
only through its teleports (`switchsim.pitch.Pitch`). Robots are indices here;
their names appear only in the events.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TYPE_CHECKING, Any, ClassVar, Sequence

from arena.dimensions import TEAM_SIGN, FieldDimensions

if TYPE_CHECKING:
    from switchsim.pitch import Pitch
    from switchsim.referee import Referee


class Decision:
    """One call of the referee. `kind` is its event type; `fields(names)` the event's fields;
    `enforce(pitch, referee, t)` carries it out on the pitch."""

    kind: ClassVar[str]

    def fields(self, names: list[str]) -> dict[str, Any]:
        raise NotImplementedError

    def enforce(self, pitch: "Pitch", referee: "Referee", t: float) -> None:
        """What the call changes on the pitch (most calls place something)."""

    def resolve(self, pitch: "Pitch", referee: "Referee", t: float) -> "Decision":
        """The call as it will be carried out, once the referee has looked at the pitch (where a
        returning robot can be put down); most calls are what they are. `Referee.apply` logs and
        enforces what this returns."""
        return self


@dataclasses.dataclass(frozen=True)
class Goal(Decision):
    """`team` scored; `scorer` is the robot that touched the ball last, if of that team."""

    team: str
    scorer: int | None
    kind: ClassVar[str] = "goal"

    def fields(self, names):
        return {"team": self.team, "scorer": None if self.scorer is None else names[self.scorer]}

    def enforce(self, pitch, referee, t):
        pitch.goal(t, self.team)
        if referee.rules == "league":  # Robots serving a penalty wait it out off the field.
            pitch.kickoff(off_field=[i for i in range(len(referee.robots)) if referee.is_penalised(i, t)])
        else:
            pitch.ball_to_centre(t)


@dataclasses.dataclass(frozen=True)
class BallOut(Decision):
    """The whole ball over a side or end `line` at `at`; it goes back in at `restart`."""

    line: str
    at: tuple[float, float]
    last_touch: str | None
    restart: tuple[float, float]
    kind: ClassVar[str] = "ball_out"

    def fields(self, names):
        return {"line": self.line, "at": list(self.at), "last_touch": self.last_touch,
                "restart": list(self.restart)}

    def enforce(self, pitch, referee, t):
        pitch.restart(t, *self.restart)


@dataclasses.dataclass(frozen=True)
class BallStuck(Decision):
    """The ball has rested at `at` for `stuck_ball_s`; it goes back in at `restart`."""

    at: tuple[float, float]
    restart: tuple[float, float]
    kind: ClassVar[str] = "ball_stuck"

    def fields(self, names):
        return {"at": list(self.at), "restart": list(self.restart)}

    def enforce(self, pitch, referee, t):
        pitch.restart(t, *self.restart)


@dataclasses.dataclass(frozen=True)
class Penalty(Decision):
    """Robot `robot` committed `offence`; `applied`: it leaves the field for `duration` s.
    For pushing, `pushed` is the robot pushed and `teammates` whether the two are of one team."""

    robot: int
    offence: str
    applied: bool
    duration: float
    pushed: int | None = None
    teammates: bool | None = None
    kind: ClassVar[str] = "penalty"

    def fields(self, names):
        out = {"robot": names[self.robot], "offence": self.offence, "applied": self.applied,
               "duration": self.duration}
        if self.pushed is not None:
            out.update(pushed=names[self.pushed], teammates=self.teammates)
        return out

    def enforce(self, pitch, referee, t):
        if self.applied:
            pitch.place_robot(self.robot, *off_field_position(self.robot, referee.dims))


@dataclasses.dataclass(frozen=True)
class BallHolding(Penalty):
    """Robot `robot` held the ball (touched it without a break longer than the referee's contact
    gap) for `held_s` seconds, past the league's limit (`switchsim.referee.BALL_HOLDING_TIME`, 3 s).
    A `Penalty` with offence "ball_holding": under `league` rules the robot leaves the field, which
    releases the ball where it lies; under `paper` rules it is detected and counted only, as every
    penalty is there."""

    held_s: float = 0.0

    def fields(self, names):
        out = super().fields(names)
        out["held_s"] = round(float(self.held_s), 3)
        return out


@dataclasses.dataclass(frozen=True)
class Obstruction(Decision):
    """Robot `robot` has driven into its teammate `blocked` for the pushing time: reported, never a foul."""

    robot: int
    blocked: int
    kind: ClassVar[str] = "teammate_obstruction"

    def fields(self, names):
        return {"robot": names[self.robot], "blocked": names[self.blocked]}


@dataclasses.dataclass(frozen=True)
class Unpenalise(Decision):
    """Robot `robot`'s penalty is over: it comes back on the halfway line by a side line.

    The referee puts it down only where it touches no robot and not the ball
    (`return_position`): `at` is where (world x, y, heading; filled in by
    `resolve`), `moved` how far along the line that is from the spot the rule
    names, which another robot or the ball took (0 when it was free). Its
    event names `at` and `moved_m` only when the robot was moved. A moved
    robot is not told where it was put (`Pitch.place_robot(announced=False)`):
    the rules name only the first spot."""

    robot: int
    at: tuple[float, float, float] | None = None
    moved: float = 0.0
    kind: ClassVar[str] = "unpenalise"

    def fields(self, names):
        out: dict[str, Any] = {"robot": names[self.robot]}
        if self.moved > 0 and self.at is not None:
            out.update(at=[round(float(v), 3) for v in self.at[:2]], moved_m=round(float(self.moved), 3))
        return out

    def resolve(self, pitch, referee, t):
        team, player = referee.robots[self.robot]
        spot = return_position(team, player, referee.dims, pitch.occupied(self.robot),
                               pitch.world.footprint_radius)
        if spot is None:
            return ReturnDelayed(self.robot)
        rule_x, rule_y, _ = return_position(team, player, referee.dims)
        return dataclasses.replace(self, at=spot, moved=math.hypot(spot[0] - rule_x, spot[1] - rule_y))

    def enforce(self, pitch, referee, t):
        resolved = self if self.at is not None else self.resolve(pitch, referee, t)
        if not isinstance(resolved, Unpenalise):
            # Enforced without `Referee.apply`'s resolve, and the line is taken: the robot still
            # waits and is tried again, as the resolved call would have had it.
            resolved.enforce(pitch, referee, t)
            return
        if resolved.at is not None:
            # Told where it is only at the rule's own spot: a robot knew that one from the rules,
            # not how far along the line a referee carried it (then it finds itself, as after a kidnap).
            pitch.place_robot(self.robot, *resolved.at, announced=resolved.moved == 0)


@dataclasses.dataclass(frozen=True)
class ReturnDelayed(Decision):
    """Robot `robot`'s penalty is over, but the whole halfway line is taken: it waits off the
    field `RETURN_RETRY_S` more and the referee tries again."""

    robot: int
    kind: ClassVar[str] = "return_delayed"

    def fields(self, names):
        return {"robot": names[self.robot], "retry_s": RETURN_RETRY_S}

    def enforce(self, pitch, referee, t):
        referee.penalised_until[self.robot] = t + RETURN_RETRY_S


RETURN_SIDE_INSET = 0.15  # Metres inside the side line of the spot the rule names.
RETURN_OWN_HALF = 0.3  # Metres from the halfway line into the robot's own half.
# Metres the referee moves a returning robot along the line per try when the spot is taken: a
# fraction of the robot's 0.166 m footprint radius, so no free gap much wider than a robot is missed.
RETURN_STEP = 0.05
RETURN_RETRY_S = 1.0  # Seconds a robot waits when no spot on the line is free (then tried again).


def return_line(team: str, index_on_team: int, dims: FieldDimensions) -> list[tuple[float, float, float]]:
    """The spots a returning robot may be put down on, in the order the referee tries them.

    World frame (x, y, heading). First the spot the rule names (`return_position`
    without obstacles), then every `RETURN_STEP` along the line toward the field's
    centre line (y = 0); then the same from the other side line. The robot faces
    into the field, away from the side line it is nearer to.
    """
    first = 1.0 if index_on_team % 2 == 0 else -1.0
    x = -TEAM_SIGN[team] * RETURN_OWN_HALF  # Just inside the own half.
    far = dims.half_width - RETURN_SIDE_INSET
    steps = int(far // RETURN_STEP)
    spots = []
    for side in (first, -first):
        for k in range(steps + 1):
            y = side * (far - k * RETURN_STEP)
            spots.append((x, y, -side * math.pi / 2))
    return spots


def return_position(team: str, index_on_team: int, dims: FieldDimensions,
                    occupied: Sequence[tuple[float, float, float]] = (),
                    footprint: float = 0.0) -> tuple[float, float, float] | None:
    """Where a penalised robot comes back: by the halfway line, facing into the field.

    World frame. The rule's spot is on the own half by a side line; robots
    alternate between the two side lines by their number. A human referee never
    puts a robot down on another: a robot whose `footprint` (its reach from the
    trunk centre, metres) would overlap any of the `occupied` discs (x, y,
    radius: the other robots' collision geoms and the ball, `Pitch.occupied`)
    goes to the first free spot of `return_line`; None when every spot is taken.
    With no obstacles it is the rule's spot.
    """
    for x, y, heading in return_line(team, index_on_team, dims):
        if all(math.hypot(x - ox, y - oy) >= footprint + r for ox, oy, r in occupied):
            return x, y, heading
    return None


def off_field_position(robot_index: int, dims: FieldDimensions) -> tuple[float, float, float]:
    """Where a penalised robot waits: beyond the far end of the carpet, out of play, one slot each."""
    return (-dims.carpet_length / 2 + 0.3 + 0.35 * robot_index, dims.carpet_width / 2 + 0.6, 0.0)
