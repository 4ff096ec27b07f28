"""Pinhole camera geometry and the ERS-7 head's forward kinematics.

Pure numpy (no MuJoCo), so the step from pixels to rays can be tested alone.

Frames (docs/architecture.md, "Frames and units"; right-handed, metres, radians):

* trunk frame: origin at the trunk's centre, x forward, y left, z up.
* camera frame (the robot model's `camera_site`): origin at the optical centre,
  x along the optical axis (forward), y left, z up in the picture. MuJoCo's own
  camera frame looks along its −z with +y up and +x to the right of the picture;
  `MUJOCO_CAMERA_IN_CAMERA_FRAME` converts between the two.
* pixel coordinates (u, v): u is the column, v the row, both measured in pixel
  *indices*, row 0 at the top of the picture (as `mujoco.Renderer` returns it).
  The centre of pixel (i, j) is (u, v) = (i, j), so the optical axis crosses
  the image at ((W − 1)/2, (H − 1)/2).

A pose is a pair (position (3,), rotation (3, 3)); the rotation's columns are
the child frame's axes written in the parent frame, so that a point p_child
maps to `position + rotation @ p_child` — the convention of MuJoCo's `xmat`.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from models.ers7 import constants as ers7


class Pose(NamedTuple):
    """A rigid transform: child frame's origin and axes in the parent frame.

    Attributes:
        position: (3,) metres.
        rotation: (3, 3); its columns are the child's x, y, z axes in the parent frame.
    """

    position: np.ndarray
    rotation: np.ndarray

    def compose(self, child: "Pose") -> "Pose":
        """The pose of `child` (given in this pose's frame) in this pose's parent frame."""
        return Pose(self.position + self.rotation @ child.position, self.rotation @ child.rotation)

    def apply(self, point: np.ndarray) -> np.ndarray:
        """Map a point (3,) or points (N, 3) from the child frame into the parent frame."""
        point = np.asarray(point, dtype=float)
        return point @ self.rotation.T + self.position

    def inverse(self) -> "Pose":
        """The parent frame's pose in the child frame."""
        rt = self.rotation.T
        return Pose(-rt @ self.position, rt)


IDENTITY = Pose(np.zeros(3), np.eye(3))

# MuJoCo's camera axes (x right, y up, z backward) written in our camera frame
# (x forward, y left, z up): the columns are (−y, +z, −x). The robot model
# mounts `head_camera` with xyaxes="0 -1 0 0 0 1" in the nod body, which is
# exactly this matrix. For a MuJoCo camera: R_ours = cam_xmat @ this.T.
MUJOCO_CAMERA_IN_CAMERA_FRAME = np.array([
    [0.0, 0.0, -1.0],
    [-1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
])


def camera_frame_from_mujoco(cam_xmat: np.ndarray) -> np.ndarray:
    """Convert a MuJoCo camera's rotation (`data.cam_xmat[i]`, 9 or 3×3) to our camera frame's rotation."""
    return np.asarray(cam_xmat, dtype=float).reshape(3, 3) @ MUJOCO_CAMERA_IN_CAMERA_FRAME.T


@dataclasses.dataclass(frozen=True)
class Intrinsics:
    """A pinhole camera without distortion, as MuJoCo renders it.

    Attributes:
        width, height: image size in pixels.
        fovy_deg: vertical field of view in degrees (MuJoCo's `fovy`).
    """

    width: int = ers7.CAMERA_WIDTH
    height: int = ers7.CAMERA_HEIGHT
    fovy_deg: float = ers7.CAMERA_FOVY_DEG

    def __post_init__(self):
        for name in ("width", "height"):
            value = getattr(self, name)
            if not (isinstance(value, int) and value > 0):
                raise ValueError(f"Intrinsics.{name} must be a positive int, got {value!r}")
        if not (0.0 < self.fovy_deg < 180.0):
            raise ValueError(f"Intrinsics.fovy_deg must be in (0, 180), got {self.fovy_deg!r}")

    @property
    def focal_px(self) -> float:
        """Focal length in pixels: f = (H/2) / tan(fovy/2) (square pixels, as in MuJoCo)."""
        return (self.height / 2) / math.tan(math.radians(self.fovy_deg) / 2)

    @property
    def cx(self) -> float:
        """Column (pixel-index coordinates) where the optical axis meets the image."""
        return (self.width - 1) / 2

    @property
    def cy(self) -> float:
        """Row (pixel-index coordinates) where the optical axis meets the image."""
        return (self.height - 1) / 2

    @property
    def fovx_deg(self) -> float:
        """Horizontal field of view in degrees."""
        return math.degrees(2 * math.atan((self.width / 2) / self.focal_px))

    def pixel_to_ray(self, u: float, v: float) -> np.ndarray:
        """Unit ray (3,) in the camera frame (x forward, y left, z up) through pixel (u, v)."""
        f = self.focal_px
        ray = np.array([1.0, -(u - self.cx) / f, -(v - self.cy) / f])
        return ray / np.linalg.norm(ray)

    def project(self, point_camera: np.ndarray) -> tuple[float, float] | None:
        """Pixel (u, v) of a camera-frame point, or None when it lies behind the camera."""
        x, y, z = (float(c) for c in point_camera)
        if x <= 0.0:
            return None
        f = self.focal_px
        return self.cx - f * y / x, self.cy - f * z / x

    def off_axis_angle(self, u: float, v: float) -> float:
        """Angle in radians between the optical axis and the ray through pixel (u, v)."""
        f = self.focal_px
        return math.atan(math.hypot(u - self.cx, v - self.cy) / f)


DEFAULT_INTRINSICS = Intrinsics()


def axis_angle_matrix(axis: tuple[float, float, float] | np.ndarray, angle: float) -> np.ndarray:
    """Rotation matrix of `angle` radians about a unit `axis` (Rodrigues' formula)."""
    x, y, z = (float(a) for a in axis)
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array([
        [c + x * x * t, x * y * t - z * s, x * z * t + y * s],
        [y * x * t + z * s, c + y * y * t, y * z * t - x * s],
        [z * x * t - y * s, z * y * t + x * s, c + z * z * t],
    ])


def head_camera_in_trunk(neck_tilt: float, head_pan: float, head_nod: float) -> Pose:
    """Pose of the head camera (our camera frame) in the trunk frame, from the head joints' angles.

    The chain follows `models/ers7/constants.py`: the neck tilts about
    NECK_TILT_AXIS at NECK_TILT_POSITION; NECK_LENGTH above (along the neck),
    the head pans about HEAD_PAN_AXIS and then nods about HEAD_NOD_AXIS (pan
    and nod axes meet); the camera sits CAMERA_OFFSET from there in the nod
    frame, looking along the nod frame's +x with z up. Pass the angles as the
    robot reads them (its joint sensors), not as commanded.
    """
    position, rotation = _head_chain(neck_tilt, head_pan, head_nod)
    return Pose(np.array(position), np.array(rotation).reshape(3, 3))


def camera_in_robot(neck_tilt: float, head_pan: float, head_nod: float, trunk_height: float,
                    trunk_roll: float = 0.0, trunk_pitch: float = 0.0) -> Pose:
    """Head camera pose in the robot frame from the head joint readings and the trunk's height and tilt.

    The robot frame's origin is on the ground below the trunk's centre, z up, x along the trunk's
    heading: the trunk sits `trunk_height` above it, tilted by roll and pitch (`rotation_rpy` with
    no yaw), and the head chain (`head_camera_in_trunk`) follows. It runs for every frame of every
    robot, so it is computed in plain floats: a dozen 3 x 3 numpy calls cost several times the
    arithmetic (docs/localisation.md, "Cost").
    """
    head_p, head_r = _head_chain(neck_tilt, head_pan, head_nod)
    trunk_r = _matmul(_axis_angle((0.0, 1.0, 0.0), trunk_pitch), _axis_angle((1.0, 0.0, 0.0), trunk_roll))
    p = _matvec(trunk_r, head_p)
    return Pose(np.array((p[0], p[1], p[2] + trunk_height)), np.array(_matmul(trunk_r, head_r)).reshape(3, 3))


def _head_chain(neck_tilt: float, head_pan: float, head_nod: float) -> tuple[tuple, tuple]:
    """`head_camera_in_trunk` as plain floats: (position (3,), rotation row-major (9,))."""
    r_tilt = _axis_angle(ers7.NECK_TILT_AXIS, neck_tilt)
    r_head = _matmul(_matmul(r_tilt, _axis_angle(ers7.HEAD_PAN_AXIS, head_pan)),
                     _axis_angle(ers7.HEAD_NOD_AXIS, head_nod))
    neck = _matvec(r_tilt, (0.0, 0.0, ers7.NECK_LENGTH))
    offset = _matvec(r_head, ers7.CAMERA_OFFSET)
    base = ers7.NECK_TILT_POSITION
    return (base[0] + neck[0] + offset[0], base[1] + neck[1] + offset[1], base[2] + neck[2] + offset[2]), r_head


def _axis_angle(axis, angle: float) -> tuple:
    """`axis_angle_matrix` as a row-major 9-tuple of floats."""
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return (c + x * x * t, x * y * t - z * s, x * z * t + y * s,
            y * x * t + z * s, c + y * y * t, y * z * t - x * s,
            z * x * t - y * s, z * y * t + x * s, c + z * z * t)


def _matmul(a: tuple, b: tuple) -> tuple:
    """The product of two row-major 3 x 3 matrices (9-tuples)."""
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = a
    b0, b1, b2, b3, b4, b5, b6, b7, b8 = b
    return (a0 * b0 + a1 * b3 + a2 * b6, a0 * b1 + a1 * b4 + a2 * b7, a0 * b2 + a1 * b5 + a2 * b8,
            a3 * b0 + a4 * b3 + a5 * b6, a3 * b1 + a4 * b4 + a5 * b7, a3 * b2 + a4 * b5 + a5 * b8,
            a6 * b0 + a7 * b3 + a8 * b6, a6 * b1 + a7 * b4 + a8 * b7, a6 * b2 + a7 * b5 + a8 * b8)


def _matvec(a: tuple, v) -> tuple:
    """A row-major 3 x 3 matrix (9-tuple) times a 3-vector."""
    return (a[0] * v[0] + a[1] * v[1] + a[2] * v[2], a[3] * v[0] + a[4] * v[1] + a[5] * v[2],
            a[6] * v[0] + a[7] * v[1] + a[8] * v[2])


def rotation_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation matrix R = Rz(yaw) · Ry(pitch) · Rx(roll) (z-y-x Euler angles, radians)."""
    return (axis_angle_matrix((0.0, 0.0, 1.0), yaw)
            @ axis_angle_matrix((0.0, 1.0, 0.0), pitch)
            @ axis_angle_matrix((1.0, 0.0, 0.0), roll))


def trunk_pose_from_planar(x: float, y: float, theta: float, height: float,
                           roll: float = 0.0, pitch: float = 0.0) -> Pose:
    """Trunk pose in a field frame from a planar pose (x, y, heading) plus height and tilt.

    A robot's self-localisation gives (x, y, theta); its trunk height and
    roll/pitch come from its leg kinematics or IMU. Positive pitch tips the
    nose down (rotation about +y).
    """
    return Pose(np.array([x, y, height], dtype=float), rotation_rpy(roll, pitch, theta))


def head_camera_in_field(trunk: Pose, neck_tilt: float, head_pan: float, head_nod: float) -> Pose:
    """Pose of the head camera in the field (or world, or team) frame that `trunk` is given in."""
    return trunk.compose(head_camera_in_trunk(neck_tilt, head_pan, head_nod))
