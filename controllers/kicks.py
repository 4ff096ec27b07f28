"""Kicks: scripted joint-space motions of the ERS-7, played by its position servos.

Pure numpy (no MuJoCo). A kick is a list of keyframes — 15 joint targets
(actuator order, `models.ers7.constants.JOINTS`) and the time to reach them —
that `MotionPlayer` eases through one control tick (8 ms) at a time, as the
get-up does (`controllers.getup`). Nothing here touches the ball: the ball
moves only when a paw, a shin, the chest or the head meets it, and its speed
and direction are whatever the contact gives. Where the ball must lie for a
kick to meet it (`Kick.ball_spot`, robot frame) and the direction it tends to
leave in (`Kick.direction`) were measured with `switchsim bench kick` and its
sweep (`python -m switchsim.bench.kick --sweep`); docs/kicks.md has the
figures and why each keyframe is what it is.

The kicks (2005–06 Four-Legged League moves, docs/reference.md "ERS-7"):
    "push_left" / "push_right": the two-paw push. The hind legs throw the
        trunk forward while both forelegs swing forward together; the paw in
        front of the ball strikes it. Nearly straight ahead; the strongest.
    "side_left" / "side_right": the sideways paw sweep (in place of the
        league's head kick, which these head servos cannot drive: see
        `side_kick`). The foreleg of that side abducts outward as fast as its
        servo goes and knocks the ball beside it to that side.
    "grab": the grab-and-turn. The chest lowers and the neck drops the head
        over the ball (chin trap); the robot then walks round the ball with
        its head held on it (`controllers.striker_play.GrabTurn`), then lifts
        its head and lets it go (`RELEASE`). The keyframes here are the trap
        and the release; the turn in between is the walk's.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from arena.body import joint_limits
from controllers.walk import CONTROL_DT, OmniWalk
from models.ers7 import constants as c

_LO, _HI = joint_limits().of(c.JOINTS)  # Radians, from the ERS-7's compiled MJCF (arena.body).
STAND = OmniWalk().stand_targets()  # The walk's standing pose: every kick starts and ends in it.
STAND.setflags(write=False)

# Indices into the 15 targets (LEGS order fl, fr, hl, hr; then the head).
_ROT = {leg: 3 * k for k, leg in enumerate(c.LEGS)}
_ABD = {leg: 3 * k + 1 for k, leg in enumerate(c.LEGS)}
_KNEE = {leg: 3 * k + 2 for k, leg in enumerate(c.LEGS)}
NECK, PAN, NOD = 12, 13, 14


@dataclasses.dataclass(frozen=True)
class Keyframe:
    """Joint targets to reach and how long the move to them takes (seconds).

    The targets are eased in over the first `ease` fraction of `duration`
    (a half-cosine, as the get-up's), then held: `ease` near 0 steps the
    servos' targets at once (the fastest the servos can follow, the torque
    limit and the damping then set the joints' speed).
    """

    duration: float
    targets: tuple[float, ...]
    ease: float = 0.6

    def __post_init__(self):
        if not (math.isfinite(self.duration) and self.duration > 0):
            raise ValueError(f"Keyframe.duration must be a positive number of seconds, got {self.duration!r}")
        if len(self.targets) != c.NUM_ACTUATORS or not all(math.isfinite(v) for v in self.targets):
            raise ValueError(f"Keyframe.targets must be {c.NUM_ACTUATORS} finite angles, got {self.targets!r}")
        if not 0.0 <= self.ease <= 1.0:
            raise ValueError(f"Keyframe.ease must be in [0, 1], got {self.ease!r}")


@dataclasses.dataclass(frozen=True)
class Kick:
    """One kick: its keyframes and where it wants the ball.

    Attributes:
        name: "push_left", "push_right", "side_left", "side_right", "grab", "release".
        keyframes: played in order from the pose the robot is in.
        ball_spot: (x, y) of the ball's centre in the robot's frame (metres
            from the trunk centre, x forward, y left) where the kick meets it
            best (measured).
        spot_tolerance: (dx, dy) half-widths around `ball_spot` within which
            the kick still meets the ball (measured), metres.
        direction: the ball's usual direction, radians in the robot's frame
            (0 straight ahead, positive to the left), measured.
    """

    name: str
    keyframes: tuple[Keyframe, ...]
    ball_spot: tuple[float, float]
    spot_tolerance: tuple[float, float]
    direction: float

    @property
    def duration(self) -> float:
        return sum(k.duration for k in self.keyframes)


def _pose(**joints: float) -> np.ndarray:
    """The standing pose with some joints changed, clipped to the joints' ranges.

    Keys: `fl_rotator` …, or the shorthands `front_rot`, `front_abd`,
    `front_knee`, `hind_rot`, `hind_abd`, `hind_knee` (both legs of a pair)
    and `neck`, `pan`, `nod`.
    """
    q = STAND.copy()
    pairs = {"front": c.FRONT_LEGS, "hind": c.HIND_LEGS}
    table = {"rot": _ROT, "abd": _ABD, "knee": _KNEE}
    for key, value in joints.items():
        if key in ("neck", "pan", "nod"):
            q[{"neck": NECK, "pan": PAN, "nod": NOD}[key]] = value
            continue
        leg, kind = key.split("_", 1)
        kind = {"rotator": "rot", "abductor": "abd"}.get(kind, kind)
        legs = pairs.get(leg, (leg,))
        for name in legs:
            q[table[kind][name]] = value
    return np.clip(q, _LO, _HI)


def _frame(duration: float, q: np.ndarray, ease: float = 0.6) -> Keyframe:
    return Keyframe(duration, tuple(float(v) for v in q), ease)


# --- The kicks, as functions of the few numbers the sweep varies -----------------------------------


def push_kick(side: int = 1, lead: float = 0.048, hind_rot: float = -0.65, hind_knee: float = 0.95,
              back_rot: float = -0.65, back_knee: float = -0.2, swing: float = 0.65, knee: float = 2.1,
              load_rot: float = 0.75, load_knee: float = 1.1, wind_up: float = 0.20) -> Kick:
    """The two-paw push, meeting the ball with the left (`side` = 1) or the right (-1) forepaw.

    Both forelegs swing forward together while the hind legs throw the trunk forward, so the
    paw in front of the ball strikes it with the legs' speed and the trunk's. (A ball centred
    between the forepaws would pass through the 0.126 m gap between them, so the ball is put
    in front of one paw.)

    Args:
        lead: seconds the hind legs' push starts before the forelegs' strike.
        hind_rot, hind_knee: the hind legs' push (radians): a smaller rotator swings the hind
            paws back, a smaller knee extends the leg, both drive the trunk forward.
        back_rot, back_knee: the forelegs' wind-up (radians): drawn back, elbows straight.
        swing, knee: the forelegs at the end of the strike: rotator forward, elbow flexed, which
            swings the forepaw forward fastest (both joints add to the paw's speed).
        load_rot, load_knee: the hind legs during the wind-up (radians): paws a little forward and
            the legs straighter than standing, so the push that follows has a longer stroke.
        wind_up: seconds of the wind-up.

    The numbers (docs/kicks.md, "How the push kick's numbers were chosen"): a local random
    search around the first version's, in the match's world, five ball spots within the
    tolerance per candidate; the chosen one moves the trunk forward at the strike (the hind
    push's longer stroke) and flexes the elbows fully (2.1 rad of the knee's 2.13), which
    turns the forearm's swing into the paw's forward speed late, as the paw meets the ball.
    """
    s = 1 if side >= 0 else -1
    abd_in = float(joint_limits().of(["fl_abductor"])[0][0])  # Forepaws inward as far as they go: one meets the ball's centre.
    wind = _pose(front_rot=back_rot, front_knee=back_knee, front_abd=abd_in, hind_rot=load_rot, hind_knee=load_knee)
    push = _pose(front_rot=back_rot, front_knee=back_knee, front_abd=abd_in, hind_rot=hind_rot, hind_knee=hind_knee)
    hit = _pose(front_rot=swing, front_knee=knee, front_abd=abd_in, hind_rot=hind_rot, hind_knee=hind_knee)
    keys = (_frame(wind_up, wind, ease=0.4), _frame(lead, push, ease=0.02), _frame(0.15, hit, ease=0.02),
            _frame(0.15, hit), _frame(0.40, _pose(front_rot=0.2, front_knee=1.0)), _frame(0.40, STAND))
    return Kick(f"push_{'left' if s > 0 else 'right'}", keys, ball_spot=(0.17, s * 0.045),
                spot_tolerance=(0.015, 0.012), direction=s * math.radians(0.0))


def side_kick(side: int = 1, rot: float = 0.3, knee: float = 1.2, sweep: float = 1.5, turn: float = 0.0) -> Kick:
    """The sideways paw sweep to the left (`side` = 1, the left foreleg) or the right (-1).

    The foreleg of that side is lifted, tucked in, then abducted outward as fast as its servo
    goes, knocking the ball lying beside it to that side. (A head swipe was tried first: the
    head's servos, 0.6 N·m against 0.3 N·m·s/rad of damping, turn it at most 2 rad/s and gave
    the ball 0.08 m/s; `docs/kicks.md`.)

    Args:
        rot, knee: the sweeping leg's rotator and knee (radians): the paw forward at the ball's height.
        sweep: its abductor at the end of the sweep (radians, outward).
        turn: the other foreleg's abductor during the sweep (radians): spreads it to carry the chest.
    """
    s = 1 if side >= 0 else -1
    leg, other = (c.FRONT_LEGS[0], c.FRONT_LEGS[1]) if s > 0 else (c.FRONT_LEGS[1], c.FRONT_LEGS[0])
    abd_in = float(joint_limits().of([f"{leg}_abductor"])[0][0])
    tuck = _pose(**{f"{leg}_rotator": rot, f"{leg}_knee": knee, f"{leg}_abductor": abd_in,
                    f"{other}_abductor": 0.35 + turn, "pan": s * 0.6})
    hit = _pose(**{f"{leg}_rotator": rot, f"{leg}_knee": knee, f"{leg}_abductor": sweep,
                   f"{other}_abductor": 0.35 + turn, "pan": s * 0.6})
    keys = (_frame(0.25, tuck, ease=0.5), _frame(0.15, hit, ease=0.02), _frame(0.10, hit), _frame(0.35, STAND))
    return Kick(f"side_{'left' if s > 0 else 'right'}", keys, ball_spot=(0.15, s * 0.13),
                spot_tolerance=(0.015, 0.015), direction=s * math.radians(75.0))


def grab_trap(neck: float = -1.2, nod: float = -0.26, spread: float = 0.5, front_rot: float = -0.5,
              front_knee: float = 2.0) -> Kick:
    """The grab's trap: the head drops over the ball, chin down, the chest lowered, the forelegs spread.

    Args:
        neck: neck tilt of the trap (radians; negative lowers the head).
        nod: head nod of the trap (radians; negative lowers the chin onto the ball).
        spread: front abductor angle (radians).
        front_rot, front_knee: the forelegs drawn back and bent (radians): the chest comes down so
            the head reaches the ball's top.
    """
    low = _pose(neck=neck, nod=nod, front_abd=spread, front_rot=front_rot, front_knee=front_knee)
    keys = (_frame(0.25, low), _frame(0.15, low))
    return Kick("grab", keys, ball_spot=(0.17, 0.0), spot_tolerance=(0.03, 0.03), direction=0.0)


def grab_release(trap: Kick) -> Kick:
    """Lift the head off the trapped ball and stand: the ball is free again."""
    keys = (_frame(0.25, _pose(neck=0.0, nod=0.5, front_rot=-0.5, front_knee=1.6)), _frame(0.25, STAND))
    return Kick("release", keys, ball_spot=trap.ball_spot, spot_tolerance=trap.spot_tolerance, direction=0.0)


GRAB_POSE = np.array(grab_trap().keyframes[-1].targets)  # Held while turning with the ball.
GRAB_POSE.setflags(write=False)

KICKS: dict[str, Kick] = {k.name: k for k in (push_kick(1), push_kick(-1), side_kick(1), side_kick(-1), grab_trap())}
RELEASE = grab_release(KICKS["grab"])


class MotionPlayer:
    """Plays one kick's keyframes, one control tick per `step`.

    Args:
        control_dt: seconds per `step`.
    """

    def __init__(self, control_dt: float = CONTROL_DT):
        if not (math.isfinite(control_dt) and control_dt > 0):
            raise ValueError(f"control_dt={control_dt!r} must be a positive number of seconds")
        self.control_dt = control_dt
        self.kick: Kick | None = None
        self.elapsed = 0.0
        self._index = 0
        self._timer = 0.0
        self._from = STAND.copy()

    @property
    def playing(self) -> bool:
        return self.kick is not None

    def start(self, kick: Kick, current: np.ndarray | None = None) -> None:
        """Begin `kick` from the targets now in force (`current`; the standing pose when None)."""
        self.kick = kick
        self.elapsed = 0.0
        self._index = 0
        self._timer = 0.0
        self._from = STAND.copy() if current is None else np.asarray(current, dtype=float).copy()

    def stop(self) -> None:
        self.kick = None

    def step(self) -> np.ndarray | None:
        """The next tick's 15 targets, or None once the kick has ended (then `playing` is False)."""
        if self.kick is None:
            return None
        key = self.kick.keyframes[self._index]
        target = np.asarray(key.targets)
        self._timer += self.control_dt
        self.elapsed += self.control_dt
        ramp = key.duration * key.ease
        a = 1.0 if ramp <= 0 else min(1.0, self._timer / ramp)
        out = self._from + (target - self._from) * (0.5 - 0.5 * math.cos(math.pi * a))
        if self._timer >= key.duration - 1e-9:
            self._index += 1
            self._from = target.copy()
            self._timer = 0.0
            if self._index >= len(self.kick.keyframes):
                self.kick = None
        return out

    def frames(self, n: int) -> np.ndarray:
        """`n` ticks at once (a brain's motion frames); after the end, the last target repeats."""
        out = []
        last = self._from
        for _ in range(n):
            q = self.step()
            last = q if q is not None else last
            out.append(last)
        return np.array(out)
