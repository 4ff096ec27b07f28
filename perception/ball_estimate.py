"""From a detected blob to the ball's position in the robot frame and the field frame (docs/architecture.md §6).

Pure numpy: no MuJoCo. Per camera frame:

    camera = camera_in_robot(neck_tilt, head_pan, head_nod, trunk_height, trunk_roll, trunk_pitch)
    estimate = estimate_ball(detection, camera, robot_pose=(x, y, theta))
    estimate.distance, estimate.bearing      # robot frame
    estimate.field_xy, estimate.covariance   # field frame (the frame robot_pose is given in)

Robot frame: origin on the ground below the trunk's centre, x along the
robot's heading, y left, z up. Field frame: whichever planar frame the robot's
pose (x, y, theta) is given in — the team frame inside a brain.

Bearing comes from the pixel. The distance is fused from two measurements:

* size: the ball's apparent radius gives its angular radius ρ, and the range
  from the camera is R / sin ρ. Good near (a 1-pixel error at 0.5 m is ~3 %),
  poor far (at 3 m the ball is ~3 px in radius).
* ground: the ray through the blob's centre meets the plane z = R (the plane
  of the ball's centre when it lies on the carpet). Good far as long as the
  camera's height and tilt are known; poor where the ray grazes the plane.

They are weighted by their inverse variances, so the ground ray dominates
when the ball is small and the size when the ball is near or the ray is near
the horizon.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np

from arena.dimensions import BALL_RADIUS
from perception.camera_geometry import (DEFAULT_INTRINSICS, Intrinsics, Pose, axis_angle_matrix,
                                        head_camera_in_trunk, rotation_rpy)
from perception.detector import Detection


@dataclasses.dataclass(frozen=True)
class EstimateConfig:
    """Noise model and limits of the ball estimate.

    The defaults suit the simulator's crisp renders and exact joint sensors;
    set `angle_sigma` (and the localisation terms) from the noise the robot's
    pose readings carry: the fusion's weights follow from them.

    Attributes:
        ball_radius: metres.
        apparent_radius_ratio: the rendered ball's area-equivalent outline over
            its true radius. MuJoCo draws a sphere as a polygon of `numslices` ×
            `numstacks` (12 × 6 in the arena and `render.head_cameras`), whose
            outline is ~3 % smaller than the sphere's: measured 0.97. Set 1.0
            for a smooth sphere.
        radius_sigma_px: standard deviation of the measured apparent radius, pixels
            (quantisation of a small blob; measured ~0.06 px on crisp renders,
            so this is conservative).
        radius_sigma_rel: further standard deviation proportional to the radius (shading, ellipse).
        edge_radius_factor: multiplies the radius' deviation when the ball is cut by the image edge.
        angle_sigma: radians; uncertainty of the ray's direction from the camera pose
            (joint readings, trunk tilt); pixel quantisation is added apart.
        min_depression: radians; rays less steep below the horizontal do not use the ground plane.
        max_range: metres; estimates farther away are clipped (beyond the carpet's diagonal).
        min_sigma: metres; added in quadrature to the covariance along both axes
            (what the model leaves out: a ball not quite on the plane, rendering).
        localisation_sigma_xy: metres; the robot's own position error, added to the
            field-frame covariance (0: the caller's pose is taken as exact). Set it
            (and the heading's) to the noise of the pose the robot is given, or
            the filter downstream will trust single frames too much.
        localisation_sigma_theta: radians; the robot's heading error, likewise.
        disagreement_sigmas: where size and ground differ by more than this many
            standard deviations, the confidence drops (a ball in the air, or not a ball).
    """

    ball_radius: float = BALL_RADIUS
    apparent_radius_ratio: float = 0.97
    radius_sigma_px: float = 0.25
    radius_sigma_rel: float = 0.02
    edge_radius_factor: float = 2.5
    angle_sigma: float = math.radians(0.3)
    min_depression: float = math.radians(1.0)
    max_range: float = 8.0
    min_sigma: float = 0.01
    localisation_sigma_xy: float = 0.0
    localisation_sigma_theta: float = 0.0
    disagreement_sigmas: float = 4.0

    def __post_init__(self):
        for field in dataclasses.fields(self):
            value = getattr(self, field.name)
            nonneg = field.name.startswith("localisation") or field.name in ("min_depression", "min_sigma")
            ok = isinstance(value, (int, float)) and math.isfinite(value) and (value >= 0 if nonneg else value > 0)
            if not ok:
                raise ValueError(f"EstimateConfig.{field.name} must be a {'non-negative' if nonneg else 'positive'} "
                                 f"number, got {value!r}")


class BallEstimate(NamedTuple):
    """The ball as one camera frame saw it.

    Attributes:
        robot_xy: (2,) metres, the ball's centre in the robot frame (x forward, y left).
        distance: metres, on the ground from the robot frame's origin to the ball's centre.
        bearing: radians, atan2(y, x) in the robot frame (positive: to the left).
        field_xy: (2,) metres, the ball's centre in the field frame of `robot_pose`.
        covariance: (2, 2) m², of field_xy.
        confidence: in [0, 1]: the detection's, lowered when size and ground disagree.
        range_size: metres from the camera by the apparent radius (nan if unusable).
        range_ground: metres from the camera by the ground plane (nan if the ray misses it).
        range_fused: metres from the camera, the fused range used for the position.
    """

    robot_xy: np.ndarray
    distance: float
    bearing: float
    field_xy: np.ndarray
    covariance: np.ndarray
    confidence: float
    range_size: float
    range_ground: float
    range_fused: float


_CENTROID_SIGMA_PX = 0.2  # Pixels: a blob's centroid error (measured ≤ 0.15 px on synthetic discs).


def robot_frame_from_trunk(trunk_height: float, trunk_roll: float = 0.0, trunk_pitch: float = 0.0) -> Pose:
    """Pose of the trunk in the robot frame: `trunk_height` above the ground, tilted by roll and pitch.

    Positive pitch tips the nose down (rotation about +y), as in `camera_geometry.rotation_rpy`.
    """
    return Pose(np.array([0.0, 0.0, trunk_height]), rotation_rpy(trunk_roll, trunk_pitch, 0.0))


def camera_in_robot(neck_tilt: float, head_pan: float, head_nod: float, trunk_height: float,
                    trunk_roll: float = 0.0, trunk_pitch: float = 0.0) -> Pose:
    """Head camera pose in the robot frame from the head joint readings and the trunk's height and tilt."""
    return robot_frame_from_trunk(trunk_height, trunk_roll, trunk_pitch).compose(
        head_camera_in_trunk(neck_tilt, head_pan, head_nod))


def split_trunk_pose(trunk: Pose) -> tuple[tuple[float, float, float], Pose]:
    """Split a full trunk pose in a field frame into the planar robot pose and the trunk in the robot frame.

    Returns ((x, y, theta), trunk_in_robot): theta is the heading of the
    trunk's x axis projected on the ground. Use it when the robot knows its
    trunk's 3-D pose (e.g. the simulator's, plus noise):

        robot_pose, trunk_in_robot = split_trunk_pose(trunk)
        camera = trunk_in_robot.compose(head_camera_in_trunk(tilt, pan, nod))
    """
    r = np.asarray(trunk.rotation, dtype=float)
    theta = math.atan2(r[1, 0], r[0, 0])
    robot = Pose(np.array([trunk.position[0], trunk.position[1], 0.0]), axis_angle_matrix((0.0, 0.0, 1.0), theta))
    trunk_in_robot = robot.inverse().compose(Pose(np.asarray(trunk.position, dtype=float), r))
    return (float(trunk.position[0]), float(trunk.position[1]), theta), trunk_in_robot


def _angular_radius(radius_px: float, off_axis: float, focal_px: float) -> float:
    """Angular radius ρ of a sphere whose image has area-equivalent radius `radius_px` at `off_axis` radians.

    The image of a sphere seen at angle α off the optical axis is an ellipse of
    semi-axes a = f·sinρ·cosρ / (cos²α − sin²ρ) and b = f·sinρ / √(cos²α − sin²ρ);
    the blob's area gives √(ab) = f·sinρ·√cosρ / (cos²α − sin²ρ)^¾, increasing
    in sinρ. Solved for sinρ by fixed-point iteration, which converges in a few
    steps for balls farther than ~0.15 m; nearer ones fall back to bisection.
    Without this, a ball at the image's edge would look ~15 % too near.
    """
    c2 = math.cos(off_axis) ** 2
    k = radius_px / focal_px

    def apparent(s: float) -> float:  # √(ab) / f as a function of s = sin ρ.
        return s * (1.0 - s * s) ** 0.25 / max(c2 - s * s, 1e-12) ** 0.75

    s = min(0.99, k * c2 ** 0.75)
    for _ in range(6):
        s = min(0.99, k * max(c2 - s * s, 1e-12) ** 0.75 / (1.0 - s * s) ** 0.25)
    if abs(apparent(s) - k) > 1e-6 * k:
        lo, hi = 0.0, min(0.999, math.sqrt(c2))
        for _ in range(50):
            s = 0.5 * (lo + hi)
            lo, hi = (s, hi) if apparent(s) < k else (lo, s)
    return math.asin(s)


def _centre_ray_tan(tan_centroid: float, tan_rho: float) -> float:
    """Tangent of the off-axis angle of the sphere's centre, given that of its image's centre.

    The ellipse's centre lies slightly farther from the optical axis than the
    centre's projection: tan α_e = tan α (1 + t²) / (1 − tan²α t²), t = tan ρ.
    """
    t2 = tan_rho * tan_rho
    a = tan_centroid * t2
    if abs(a) < 1e-12:
        return tan_centroid / (1.0 + t2)
    b = 1.0 + t2
    return (-b + math.sqrt(b * b + 4.0 * a * tan_centroid)) / (2.0 * a)


def centre_ray(detection: Detection, intrinsics: Intrinsics = DEFAULT_INTRINSICS,
               apparent_radius_ratio: float = 1.0) -> tuple[np.ndarray, float]:
    """Unit ray (3,) in the camera frame toward the ball's centre, and the ball's angular radius ρ (radians).

    `apparent_radius_ratio` divides the measured radius first (see `EstimateConfig`).
    """
    f = intrinsics.focal_px
    du, dv = detection.u - intrinsics.cx, detection.v - intrinsics.cy
    tan_e = math.hypot(du, dv) / f
    off_axis = math.atan(tan_e)
    rho = _angular_radius(detection.radius_px / apparent_radius_ratio, off_axis, f)
    if tan_e > 0.0:
        scale = _centre_ray_tan(tan_e, math.tan(rho)) / tan_e
        du, dv = du * scale, dv * scale
    ray = np.array([1.0, -du / f, -dv / f])
    return ray / np.linalg.norm(ray), rho


def estimate_ball(detection: Detection, camera: Pose, robot_pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
                  intrinsics: Intrinsics = DEFAULT_INTRINSICS,
                  config: EstimateConfig = EstimateConfig()) -> BallEstimate | None:
    """The ball's position from one detection.

    Args:
        detection: from `BallDetector.detect`.
        camera: the camera's pose (our camera frame: x forward, y left, z up) in
            the robot frame, e.g. from `camera_in_robot`.
        robot_pose: (x, y, theta) of the robot frame in the field frame (metres, radians).
        intrinsics: the camera's (default: the ERS-7 at 208×160).
        config: the noise model.

    Returns:
        A `BallEstimate`, or None when neither size nor ground gives a range
        (no radius and the ray above the horizon).
    """
    cfg = config
    ray_cam, rho = centre_ray(detection, intrinsics, cfg.apparent_radius_ratio)
    ray = camera.rotation @ ray_cam  # Robot frame.
    origin = np.asarray(camera.position, dtype=float)
    f = intrinsics.focal_px

    # Size: range = R / sin ρ; its deviation follows the radius' (dD/D = dr/r for small ρ).
    r_px = detection.radius_px
    sigma_r = cfg.radius_sigma_px + cfg.radius_sigma_rel * r_px
    if detection.touches_edge:
        sigma_r *= cfg.edge_radius_factor
    range_size, var_size = math.nan, math.inf
    if r_px > 0.0 and rho > 0.0:
        range_size = min(cfg.ball_radius / math.sin(rho), cfg.max_range)
        var_size = (range_size * sigma_r / r_px) ** 2

    # Ground: where the ray meets the plane of the ball's centre.
    sigma_angle = math.hypot(cfg.angle_sigma, _CENTROID_SIGMA_PX / f)
    height = origin[2] - cfg.ball_radius
    depression = -math.asin(max(-1.0, min(1.0, ray[2])))
    range_ground, var_ground = math.nan, math.inf
    if height > 0.0 and depression > cfg.min_depression:
        range_ground = min(height / math.sin(depression), cfg.max_range)
        sigma_ground = height * math.cos(depression) / math.sin(depression) ** 2 * sigma_angle
        var_ground = sigma_ground ** 2

    if math.isinf(var_size) and math.isinf(var_ground):
        return None
    if math.isinf(var_ground):
        fused, var_fused = range_size, var_size
    elif math.isinf(var_size):
        fused, var_fused = range_ground, var_ground
    else:
        w_size = var_ground / (var_size + var_ground)
        fused = w_size * range_size + (1.0 - w_size) * range_ground
        var_fused = var_size * var_ground / (var_size + var_ground)

    confidence = float(detection.confidence)
    if not (math.isinf(var_size) or math.isinf(var_ground)):
        z = abs(range_size - range_ground) / math.sqrt(var_size + var_ground)
        if z > cfg.disagreement_sigmas:
            confidence *= math.exp(-0.5 * (z - cfg.disagreement_sigmas) ** 2)

    centre = origin + fused * ray
    robot_xy = centre[:2].copy()
    distance = float(math.hypot(robot_xy[0], robot_xy[1]))
    bearing = float(math.atan2(robot_xy[1], robot_xy[0]))

    # Covariance: along the ray's ground direction from the range, across it from the angle.
    horizontal = math.hypot(ray[0], ray[1])
    sigma_radial = math.sqrt(var_fused) * horizontal
    sigma_tangential = max(math.hypot(centre[0] - origin[0], centre[1] - origin[1]), 1e-3) * sigma_angle
    heading = math.atan2(ray[1], ray[0])
    x, y, theta = (float(p) for p in robot_pose)
    c, s = math.cos(theta + heading), math.sin(theta + heading)
    rot = np.array([[c, -s], [s, c]])
    cov = rot @ np.diag([sigma_radial ** 2, sigma_tangential ** 2]) @ rot.T + np.eye(2) * cfg.min_sigma ** 2
    ct, st = math.cos(theta), math.sin(theta)
    field_xy = np.array([x + ct * robot_xy[0] - st * robot_xy[1], y + st * robot_xy[0] + ct * robot_xy[1]])
    if cfg.localisation_sigma_xy > 0.0 or cfg.localisation_sigma_theta > 0.0:
        # A heading error swings the ball about the robot: σ = distance · σθ, across the line of sight.
        cb, sb = math.cos(theta + bearing), math.sin(theta + bearing)
        across = np.array([-sb, cb])
        cov = cov + np.eye(2) * cfg.localisation_sigma_xy ** 2 \
            + np.outer(across, across) * (distance * cfg.localisation_sigma_theta) ** 2
    return BallEstimate(robot_xy, distance, bearing, field_xy, cov, confidence,
                        float(range_size), float(range_ground), float(fused))


# Where a missing detection means the ball is not there (`expected_in_view`): near enough to be
# detected for sure (bench perception: 100 % up to 3 m), far enough not to hide under the chin.
VIEW_MIN_RANGE = 0.15  # Metres from the robot.
VIEW_MAX_RANGE = 2.5  # Metres from the robot.
VIEW_MARGIN_PX = 4.0  # Pixels, beyond half the ball's radius, its centre must lie inside the border.


def expected_in_view(ball_xy, camera: Pose, robot_pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
                     intrinsics: Intrinsics = DEFAULT_INTRINSICS, ball_radius: float = BALL_RADIUS) -> bool:
    """Whether a ball lying at field point `ball_xy` would be (mostly) in this camera's picture.

    `camera` is the camera's pose in the robot frame (`camera_in_robot`), `robot_pose`
    the robot's (x, y, theta) in the field frame. Only balls between VIEW_MIN_RANGE
    and VIEW_MAX_RANGE from the robot count: there the detector does not miss a
    visible ball, so a frame without a detection is evidence that it is not there.
    (A teammate standing in front of it can still hide it: the ball filter asks for
    several such frames in a row.)
    """
    x, y, theta = (float(p) for p in robot_pose)
    dx, dy = float(ball_xy[0]) - x, float(ball_xy[1]) - y
    distance = math.hypot(dx, dy)
    if not VIEW_MIN_RANGE <= distance <= VIEW_MAX_RANGE:
        return False
    c, s = math.cos(theta), math.sin(theta)
    in_robot = np.array([c * dx + s * dy, -s * dx + c * dy, ball_radius])
    in_camera = camera.inverse().apply(in_robot)
    pixel = intrinsics.project(in_camera)
    if pixel is None:
        return False
    r_px = intrinsics.focal_px * ball_radius / max(float(in_camera[0]), 1e-6)
    # Most of the ball inside the picture: the detector finds a ball the border cuts (circle fit),
    # and a ball just before the chin is never wholly in view of a head that cannot tilt further.
    margin = 0.5 * r_px + VIEW_MARGIN_PX
    u, v = pixel
    return margin <= u <= intrinsics.width - margin and margin <= v <= intrinsics.height - margin
