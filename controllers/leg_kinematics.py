"""Forward and inverse kinematics of the ERS-7's 3-joint legs, vectorised over the four legs.

Pure numpy (no MuJoCo). Every function works in the trunk frame (x forward, y
left, z up, origin at the trunk centre) and takes or returns arrays whose last
two axes are (leg, xyz) or (leg, joint), with the legs in `LEGS` order
(fl, fr, hl, hr) and the joints in `LEG_JOINT_KINDS` order (rotator, abductor,
knee). Leading axes broadcast, so a whole trajectory can be solved at once.

The chain (see `models/ers7/constants.py` for the sign conventions): the hip
point H; J1 (rotator, pitch about -y, positive swings the paw forward); J2
(abductor, roll about ±x in the J1 frame, positive moves the paw outward); the
upper leg straight down L1 to the knee; J3 (knee, pitch; positive flexes,
which swings a front paw forward and a hind paw backward); the lower leg
straight down L2 to the paw sphere's centre.

In the frame after J2 the paw sits at v = (k·L2·sin q3, 0, -(L1 + L2·cos q3)),
with k = +1 for front legs and -1 for hind legs. Then p = H + R1(q1)·R2(q2)·v.
The inverse solves q3 from |p - H|, q2 from the lateral offset and q1 from the
remaining pitch-plane angle; it uses the flexed-knee branch (q3 >= 0), the one
the real robot walks on.
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np

from arena.body import joint_limits
from arena.dimensions import wrap_angle
from models.ers7 import constants as c

# Per-leg constants as arrays in LEGS order, shape (4,) or (4, 3).
HIPS = np.array([c.HIP_POSITIONS[leg] for leg in c.LEGS])  # Metres, trunk frame.
L1 = np.full(len(c.LEGS), c.UPPER_LEG_LENGTH)  # Metres.
L2 = np.array([c.LOWER_LEG_LENGTH[leg] for leg in c.LEGS])  # Metres.
# +1 where the knee flex swings the paw forward (front legs), -1 where backward (hind).
KNEE_SIGN = np.array([1.0 if leg in c.FRONT_LEGS else -1.0 for leg in c.LEGS])
# +1 for left legs (outward = +y), -1 for right legs (outward = -y).
SIDE_SIGN = np.array([1.0 if leg in c.LEFT_LEGS else -1.0 for leg in c.LEGS])
# Joint limits, shape (4, 3): radians, read from the ERS-7's compiled MJCF (arena.body), not copied.
JOINT_LOWER, JOINT_UPPER = (np.array(a) for a in zip(*(joint_limits().of(c.LEG_JOINTS[leg]) for leg in c.LEGS)))

# The inverse's constant subexpressions, computed once (the same numbers as inline).
_L1_SQ, _L2_SQ = L1 ** 2, L2 ** 2
_TWO_L1_L2 = 2 * L1 * L2
_KNEE_L2 = KNEE_SIGN * L2
_ABDUCTOR_LOWER, _ABDUCTOR_UPPER = JOINT_LOWER[..., 1], JOINT_UPPER[..., 1]

_REACH_TOLERANCE = 1e-6  # Metres: how far the clipped solution's FK may miss the target and still count as reached.


def forward(q: np.ndarray) -> np.ndarray:
    """Paw-centre positions in the trunk frame from leg joint angles.

    Args:
        q: joint angles, shape (..., 4, 3): legs in LEGS order, joints
            (rotator, abductor, knee), radians.

    Returns:
        Paw-sphere centres, shape (..., 4, 3), metres, trunk frame.
    """
    q = np.asarray(q, dtype=float)
    q1, q2, q3 = q[..., 0], q[..., 1], q[..., 2]
    vx = _KNEE_L2 * np.sin(q3)
    r = L1 + L2 * np.cos(q3)  # Length of the leg's projection on the J2 frame's -z axis.
    # R2: roll about SIDE_SIGN·x: (vx, 0, -r) -> (vx, side·r·sin q2, -r·cos q2).
    y = SIDE_SIGN * r * np.sin(q2)
    w = r * np.cos(q2)
    # R1: pitch about -y: (x, z) -> (x·c1 - z·s1, x·s1 + z·c1) with z = -w.
    c1, s1 = np.cos(q1), np.sin(q1)
    x = vx * c1 + w * s1
    z = vx * s1 - w * c1
    return np.stack([x, y, z], axis=-1) + HIPS


@dataclasses.dataclass(frozen=True)
class IKResult:
    """The outcome of `inverse`.

    Attributes:
        q: joint angles, shape (..., 4, 3), radians, always inside the joint
            limits (clipped where the exact solution lies outside them).
        target: the paw targets asked for, shape (..., 4, 3).
        reachable: shape (..., 4), True where the target is reached exactly
            (within 1 µm) by angles inside the limits. Computed on first use
            (a forward-kinematics check the walk does not need every tick).
    """

    q: np.ndarray
    target: np.ndarray

    @functools.cached_property
    def reachable(self) -> np.ndarray:
        return np.linalg.norm(forward(self.q) - self.target, axis=-1) <= _REACH_TOLERANCE


def _clip(x: np.ndarray, lo, hi) -> np.ndarray:
    # np.minimum/np.maximum: a few microseconds cheaper than np.clip on these tiny arrays.
    return np.minimum(np.maximum(x, lo), hi)


def inverse(p: np.ndarray) -> IKResult:
    """Joint angles that put each paw centre at a trunk-frame target.

    Targets out of reach are handled gracefully: the distance is clamped to
    the leg's span, the lateral offset to what the bent leg allows, and the
    angles to the joint limits; `reachable` says where that happened.

    Args:
        p: paw-centre targets, shape (..., 4, 3), metres, trunk frame.

    Returns:
        An `IKResult` with angles of shape (..., 4, 3) and a (..., 4) mask.
    """
    p = np.asarray(p, dtype=float)
    d = p - HIPS
    dx, dy, dz = d[..., 0], d[..., 1], d[..., 2]
    dist2 = dx * dx + dy * dy + dz * dz
    # Knee from the hip-to-paw distance (law of cosines), flexed branch q3 >= 0.
    cos_q3 = (dist2 - _L1_SQ - _L2_SQ) / _TWO_L1_L2
    q3 = np.arccos(_clip(cos_q3, -1.0, 1.0))
    vx = _KNEE_L2 * np.sin(q3)
    r = L1 + L2 * np.cos(q3)
    # Abductor from the lateral offset: y = side·r·sin q2.
    sin_q2 = np.where(r > 1e-9, SIDE_SIGN * dy / np.maximum(r, 1e-9), 0.0)
    q2 = np.arcsin(_clip(sin_q2, -1.0, 1.0))
    w = r * np.cos(q2)
    # Rotator: (x, z) is (vx, -w) rotated by q1 in the pitch plane.
    pitch_angle = np.arctan2(dz, dx)
    q1 = pitch_angle - np.arctan2(-w, vx)
    q1 = wrap_angle(q1)
    # Where the abductor limit binds, re-aim the rotator for the clipped roll so
    # the paw still lands as close as it can in the pitch plane.
    q2c = _clip(q2, _ABDUCTOR_LOWER, _ABDUCTOR_UPPER)
    bound = q2c != q2
    if bound.any():
        q1 = np.where(bound, pitch_angle - np.arctan2(-r * np.cos(q2c), vx), q1)
        q1 = wrap_angle(q1)
    q = np.empty(p.shape)
    q[..., 0], q[..., 1], q[..., 2] = q1, q2c, q3
    return IKResult(q=_clip(q, JOINT_LOWER, JOINT_UPPER), target=p)


def leg_angles_to_ctrl(q: np.ndarray) -> np.ndarray:
    """Flatten (..., 4, 3) leg angles into the first 12 entries of actuator order (`JOINTS`)."""
    q = np.asarray(q, dtype=float)
    return q.reshape(q.shape[:-2] + (12,))


def ctrl_to_leg_angles(ctrl: np.ndarray) -> np.ndarray:
    """The inverse of `leg_angles_to_ctrl`: the first 12 actuator entries as (..., 4, 3)."""
    ctrl = np.asarray(ctrl, dtype=float)
    return ctrl[..., :12].reshape(ctrl.shape[:-1] + (4, 3))
