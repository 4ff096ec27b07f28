"""The trot: its parameters, its phase table and the foot locus, as pure functions.

Pure numpy (no MuJoCo, no state). `controllers.walk.OmniWalk` turns these into
joint targets tick by tick.

Foot order everywhere: fl, fr, hl, hr (front-left, front-right, hind-left,
hind-right), as `models.ers7.constants.LEGS`.

The trot moves the diagonal pairs together: fl with hr, then fr with hl half a
period later (`PHASE_TABLE`). Each foot's cycle starts at touch-down: for the
first `duty` of the cycle it is in stance and moves backward along the ground
(relative to the trunk) by one step vector; for the rest it swings forward
through the air, `step_height` high at mid-swing, and lands one half step
ahead of its neutral point.

Frames: the "level frame" has its origin at the trunk centre, z up against
gravity and x along the trunk's heading; the trunk frame is the level frame
pitched by `body_pitch` (positive = nose down). Loci are built in the level
frame, where the ground is the plane z = -body_height, and rotated into the
trunk frame for the inverse kinematics.
"""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from models.ers7 import constants as c

# The phase at which each foot's cycle (touch-down, stance, lift-off, swing)
# starts, as a fraction of the period. Diagonal pairs move together.
PHASE_TABLE: dict[str, float] = {
    "fl": 0.0,
    "hr": 0.0,
    "fr": 0.5,
    "hl": 0.5,
}
PHASE_OFFSETS = np.array([PHASE_TABLE[leg] for leg in c.LEGS])  # In LEGS order (fl, fr, hl, hr).


@dataclasses.dataclass(frozen=True)
class TrotParams:
    """Shape of the trot. Lengths in metres, times in seconds, angles in radians.

    Attributes:
        period: one full cycle of every foot.
        duty: fraction of the cycle a foot is on the ground (0.5: a pure trot,
            each diagonal pair touches down as the other lifts off).
        step_height: paw lift at mid-swing, above the ground plane.
        max_step_length: the longest stance stroke (the distance a foot travels
            backward along the ground relative to the trunk during one stance);
            commands that would need more are scaled down.
        body_height: trunk centre above the ground.
        body_pitch: trunk pitch, positive nose down.
        front_x: neutral x of the front paws, from the trunk centre (level frame).
        hind_x: neutral x of the hind paws (negative: behind the centre).
        stance_width: neutral |y| of every paw (half the track width).
    """

    # Defaults tuned in simulation on models/ers7 (see switchsim bench gait):
    # a ~3 Hz trot, paws a little inside the CMPack stance (front 0.12 / hind -0.09)
    # so that the head-heavy trunk stays over the support diagonal.
    period: float = 0.32
    duty: float = 0.5
    step_height: float = 0.03
    max_step_length: float = 0.12
    body_height: float = 0.115
    body_pitch: float = 0.1
    front_x: float = 0.095
    hind_x: float = -0.075
    stance_width: float = 0.075

    def __post_init__(self):
        checks = {
            "period": 0.05 <= self.period <= 5.0,
            # At least half: the walk stops on a half-period boundary, where every foot must be down.
            "duty": 0.5 <= self.duty <= 0.9,
            "step_height": 0.0 <= self.step_height <= 0.08,
            "max_step_length": 0.0 <= self.max_step_length <= 0.2,
            "body_height": 0.04 <= self.body_height <= 0.16,
            "body_pitch": abs(self.body_pitch) <= math.radians(30),
            "front_x": 0.0 < self.front_x <= 0.2,
            "hind_x": -0.2 <= self.hind_x < 0.0,
            "stance_width": 0.03 <= self.stance_width <= 0.15,
        }
        for name, ok in checks.items():
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and ok):
                raise ValueError(f"TrotParams.{name}={value!r} is out of its range")

    @property
    def stance_time(self) -> float:
        """Seconds a foot spends on the ground in each cycle."""
        return self.duty * self.period

    def replace(self, **overrides) -> "TrotParams":
        """A copy with some fields changed; an unknown name is an error."""
        names = {f.name for f in dataclasses.fields(self)}
        unknown = set(overrides) - names
        if unknown:
            raise ValueError(f"unknown TrotParams field(s): {sorted(unknown)}")
        return dataclasses.replace(self, **overrides)


@functools.lru_cache(maxsize=64)
def neutral_feet(params: TrotParams) -> np.ndarray:
    """Neutral paw-centre positions in the level frame, shape (4, 3), LEGS order (read-only).

    Cached: the walk asks for them every tick and `TrotParams` is frozen.
    """
    z = -(params.body_height - c.PAW_RADIUS)  # The paw centre sits one radius above the ground.
    feet = []
    for leg in c.LEGS:
        x = params.front_x if leg in c.FRONT_LEGS else params.hind_x
        y = params.stance_width if leg in c.LEFT_LEGS else -params.stance_width
        feet.append((x, y, z))
    feet = np.array(feet)
    feet.setflags(write=False)
    return feet


def leg_phases(phase: float, offsets: np.ndarray = PHASE_OFFSETS) -> np.ndarray:
    """Each foot's own cycle phase in [0, 1) from the gait phase, shape (4,)."""
    return np.mod(phase - np.asarray(offsets), 1.0)


def in_stance(leg_phase: np.ndarray, params: TrotParams) -> np.ndarray:
    """True where a foot with that cycle phase is (nominally) on the ground."""
    return np.asarray(leg_phase) < params.duty


def step_vectors(vx: float, vy: float, omega: float, params: TrotParams) -> np.ndarray:
    """Each foot's stance stroke for a body velocity, shape (4, 2), level frame.

    The stroke is the ground's displacement under the foot over one stance,
    seen from the trunk, with the sign flipped: the vector from where the foot
    lifts off to where it touched down. For a body moving at (vx, vy) and
    turning at omega about the trunk centre, a foot at neutral (x, y) moves
    relative to the trunk at -(vx - omega*y, vy + omega*x).
    """
    feet = neutral_feet(params)
    vel = np.stack([vx - omega * feet[:, 1], vy + omega * feet[:, 0]], axis=-1)
    return vel * params.stance_time


def step_vectors_batch(drives: np.ndarray, params: TrotParams) -> np.ndarray:
    """`step_vectors` for many body velocities at once: drives (F, 3) of (vx, vy, omega) → (F, 4, 2)."""
    feet = neutral_feet(params)
    vx, vy, omega = drives[:, 0:1], drives[:, 1:2], drives[:, 2:3]
    vel = np.stack([vx - omega * feet[:, 1], vy + omega * feet[:, 0]], axis=-1)
    return vel * params.stance_time


def max_stroke(vx: float, vy: float, omega: float, params: TrotParams) -> float:
    """The longest foot stroke (metres) the command would need."""
    return float(np.max(np.linalg.norm(step_vectors(vx, vy, omega, params), axis=-1)))


def foot_locus(leg_phase: np.ndarray, steps: np.ndarray, params: TrotParams,
               lift: float = 1.0) -> np.ndarray:
    """Paw targets in the level frame for given cycle phases and strokes.

    Args:
        leg_phase: each foot's cycle phase in [0, 1), shape (..., 4).
        steps: each foot's stroke (touch-down minus lift-off), shape (..., 4, 2).
        params: the trot's shape.
        lift: scale of the swing height in [0, 1] (0 while coming to a stop), a
            number or an array broadcasting against `leg_phase`.

    Returns:
        Paw-centre targets, shape (..., 4, 3), level frame.
    """
    leg_phase = np.asarray(leg_phase, dtype=float)
    steps = np.asarray(steps, dtype=float)
    feet = neutral_feet(params)
    stance = leg_phase < params.duty
    # Stance: straight back along the ground at constant speed, from +step/2 to -step/2.
    s = np.minimum(np.maximum(leg_phase / params.duty, 0.0), 1.0)
    # Swing: forward from -step/2 to +step/2 with zero speed at both ends, lifted on a half sine.
    u = np.minimum(np.maximum((leg_phase - params.duty) / (1.0 - params.duty), 0.0), 1.0)
    along = np.where(stance, 0.5 - s, -0.5 + 0.5 * (1.0 - np.cos(np.pi * u)))
    height = np.where(stance, 0.0, lift * params.step_height * np.sin(np.pi * u))
    out = np.broadcast_to(feet, leg_phase.shape + (3,)).copy()
    out[..., :2] += along[..., None] * steps
    out[..., 2] += height
    return out


def level_to_trunk(points: np.ndarray, pitch: float) -> np.ndarray:
    """Rotate level-frame points (..., 3) into the trunk frame of a trunk pitched nose-down by `pitch`."""
    cp, sp = math.cos(pitch), math.sin(pitch)
    points = np.asarray(points, dtype=float)
    x, y, z = points[..., 0], points[..., 1], points[..., 2]
    # Nose down by `pitch` is a rotation of the trunk by +pitch about +y; a
    # level-frame vector seen from the trunk is rotated by -pitch.
    out = np.empty(points.shape)
    out[..., 0], out[..., 1], out[..., 2] = cp * x - sp * z, y, sp * x + cp * z
    return out


def trunk_to_level(points: np.ndarray, pitch: float) -> np.ndarray:
    """The inverse of `level_to_trunk`."""
    return level_to_trunk(points, -pitch)
