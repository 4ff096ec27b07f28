"""Drawing on rendered frames: where world points fall in a fixed camera's image, and the
overlays a match video shows (robot labels and roles, targets, each robot's estimated pose beside
its true one, the ball ring, the scoreboard, a robot's head-camera inset). Used by `render.video`; see its docstring for what each overlay means.
"""

from __future__ import annotations

import dataclasses
import math

import cv2
import mujoco
import numpy as np

from arena.dimensions import BALL_RADIUS
from render import replay

_LABEL_Z = 0.30  # Metres above the carpet where a robot's label sits (the head's top is ~0.2 m).
_HEADING_ARROW = 0.25  # Metres: length of a target's heading arrow.
_GOAL_BANNER_S = 2.0  # Game seconds the "GOAL" banner stays up.
_HEAD_INSET = 0.36  # Height of the head-camera inset, as a fraction of the video's height.
_MARGIN = 6  # Pixels between an overlay box and the frame's edge.
_FONT = cv2.FONT_HERSHEY_SIMPLEX
_WHITE, _BLACK, _PANEL = (255, 255, 255), (0, 0, 0), (25, 25, 25)
_DETECTION_GREEN = (0, 255, 0)
_POSE_ARROW = 0.2  # Metres: length of a pose's heading arrow on the carpet.
_POSE_MARK_R = 0.06  # Metres: radius of the ring at a robot's estimated position.


# --- Projection ---------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class CameraView:
    """A MuJoCo camera as a pinhole: its pose in the world, its vertical field of view, the image size.

    Attributes:
        position: (3,) optical centre, world frame, metres.
        rotation: (3, 3) MuJoCo's `cam_xmat`: columns are the camera's x (image right),
            y (image up) and z (backwards: the camera looks along -z) in the world frame.
        fovy_deg: vertical field of view, degrees (MuJoCo's `fovy`).
        width, height: image size, pixels.
    """

    position: np.ndarray
    rotation: np.ndarray
    fovy_deg: float
    width: int
    height: int

    @classmethod
    def of(cls, model: mujoco.MjModel, data: mujoco.MjData, camera: str, width: int, height: int) -> "CameraView":
        """The view of `model`'s camera `camera` in state `data` (after mj_forward)."""
        cam = model.camera(camera)
        return cls(position=data.cam_xpos[cam.id].copy(), rotation=data.cam_xmat[cam.id].reshape(3, 3).copy(),
                   fovy_deg=float(model.cam_fovy[cam.id]), width=width, height=height)

    @property
    def focal_px(self) -> float:
        """Focal length in pixels: f = (H/2) / tan(fovy/2) (square pixels, as MuJoCo renders)."""
        return (self.height / 2) / math.tan(math.radians(self.fovy_deg) / 2)

    def project(self, points_world) -> np.ndarray:
        """Pixels (N, 2) of world points (N, 3) or (3,): see `project`."""
        return project(points_world, self.position, self.rotation, self.fovy_deg, self.width, self.height)


def project(points_world, cam_position, cam_rotation, fovy_deg: float, width: int, height: int) -> np.ndarray:
    """Pixel coordinates (u, v) of world points as a MuJoCo camera renders them.

    `cam_position` (3,) and `cam_rotation` (3, 3 or 9; MuJoCo's `cam_xmat`) are the
    camera's pose, `fovy_deg` its vertical field of view, `width` × `height` the
    image. u is the column, v the row, both in pixel-index coordinates (the centre
    of pixel (i, j) is (i, j), row 0 at the top), as OpenCV draws and as
    `perception.camera_geometry` counts: the optical axis meets the image at
    ((W − 1)/2, (H − 1)/2). Returns an (N, 2) array ((2,) for one point); points
    on or behind the camera's plane get NaN. Points outside the image are not
    clipped.
    """
    points = np.asarray(points_world, dtype=float)
    single = points.ndim == 1
    points = points.reshape(-1, 3)
    rotation = np.asarray(cam_rotation, dtype=float).reshape(3, 3)
    local = (points - np.asarray(cam_position, dtype=float)) @ rotation  # Camera frame: x right, y up, z back.
    depth = -local[:, 2]
    f = (height / 2) / math.tan(math.radians(fovy_deg) / 2)
    with np.errstate(divide="ignore", invalid="ignore"):
        u = (width - 1) / 2 + f * local[:, 0] / depth
        v = (height - 1) / 2 - f * local[:, 1] / depth
    pixels = np.column_stack([u, v])
    pixels[depth <= 1e-9] = np.nan
    return pixels[0] if single else pixels


# --- Overlays -----------------------------------------------------------------------------------

def _point(p) -> tuple[int, int] | None:
    """A pixel as OpenCV wants it, or None when off the camera's side (NaN) or absurdly far out."""
    if not np.all(np.isfinite(p)) or np.any(np.abs(p) > 1e5):
        return None
    return int(round(p[0])), int(round(p[1]))


def _text_box(image: np.ndarray, text: str, origin: tuple[int, int], colour, scale: float,
              anchor: str = "topleft") -> tuple[int, int, int, int]:
    """Text on a dark panel; `origin` is the panel's top-left corner, or its bottom centre with anchor='bottom'.

    Returns the panel's (x0, y0, x1, y1).
    """
    thickness = 1
    (w, h), baseline = cv2.getTextSize(text, _FONT, scale, thickness)
    pad = 2
    x, y = origin
    if anchor == "bottom":
        x, y = x - w // 2 - pad, y - h - baseline - 2 * pad
    x0, y0, x1, y1 = x, y, x + w + 2 * pad, y + h + baseline + 2 * pad
    cv2.rectangle(image, (x0, y0), (x1, y1), _PANEL, cv2.FILLED)
    cv2.putText(image, text, (x0 + pad, y0 + pad + h), _FONT, scale, colour, thickness, cv2.LINE_AA)
    return x0, y0, x1, y1


def _font_scale(height: int) -> float:
    return max(0.3, 0.38 * height / 360)


def draw_ball(image: np.ndarray, view: CameraView, ball: np.ndarray) -> None:
    """A ring around the ball, a little larger than the ball appears."""
    p = _point(view.project(ball))
    if p is None:
        return
    depth = float(-(np.asarray(ball) - view.position) @ view.rotation[:, 2])
    radius = max(4, int(round(view.focal_px * BALL_RADIUS / max(depth, 1e-6))) + 3)
    cv2.circle(image, p, radius + 1, _BLACK, 1, cv2.LINE_AA)
    cv2.circle(image, p, radius, _WHITE, 1, cv2.LINE_AA)


def draw_target(image: np.ndarray, view: CameraView, pose: np.ndarray, target: np.ndarray, colour) -> None:
    """The robot's target pose: a line from the robot to it, a cross on the carpet, an arrow for its heading."""
    if not np.all(np.isfinite(target[:2])):
        return
    tx, ty = float(target[0]), float(target[1])
    ends = [(tx, ty, 0.0), (float(pose[0]), float(pose[1]), 0.0)]
    heading = float(target[2]) if len(target) > 2 else math.nan
    if math.isfinite(heading):
        ends.append((tx + _HEADING_ARROW * math.cos(heading), ty + _HEADING_ARROW * math.sin(heading), 0.0))
    pixels = [_point(p) for p in view.project(np.array(ends))]
    target_px, robot_px = pixels[0], pixels[1]
    if target_px is None:
        return
    if robot_px is not None:
        cv2.line(image, robot_px, target_px, colour, 1, cv2.LINE_AA)
    if len(pixels) > 2 and pixels[2] is not None:
        cv2.arrowedLine(image, target_px, pixels[2], colour, 1, cv2.LINE_AA, tipLength=0.3)
    cv2.drawMarker(image, target_px, colour, cv2.MARKER_TILTED_CROSS, 9, 2, cv2.LINE_AA)


def draw_pose_estimate(image: np.ndarray, view: CameraView, true_pose: np.ndarray, estimate: np.ndarray,
                       colour) -> None:
    """What a robot believes of its own pose beside the truth, on the carpet: a ring with a heading
    arrow at the estimate (in `colour`), a thin white arrow for the true heading at the true position,
    and a line joining the two positions (its length is the position error). Nothing when the
    estimate is unknown (NaN)."""
    if not (np.all(np.isfinite(estimate[:3])) and np.all(np.isfinite(true_pose[:3]))):
        return
    ex, ey, eh = (float(v) for v in estimate[:3])
    tx, ty, th = (float(v) for v in true_pose[:3])
    points = np.array([(ex, ey, 0.0), (ex + _POSE_ARROW * math.cos(eh), ey + _POSE_ARROW * math.sin(eh), 0.0),
                       (tx, ty, 0.0), (tx + _POSE_ARROW * math.cos(th), ty + _POSE_ARROW * math.sin(th), 0.0),
                       (ex + _POSE_MARK_R, ey, 0.0)])
    est_px, est_tip, true_px, true_tip, rim = (_point(q) for q in view.project(points))
    if true_px is not None and true_tip is not None:
        cv2.arrowedLine(image, true_px, true_tip, _WHITE, 1, cv2.LINE_AA, tipLength=0.3)
    if est_px is None:
        return
    if true_px is not None:
        cv2.line(image, true_px, est_px, colour, 1, cv2.LINE_AA)
    radius = max(3, int(round(math.hypot(rim[0] - est_px[0], rim[1] - est_px[1])))) if rim is not None else 3
    cv2.circle(image, est_px, radius, colour, 2, cv2.LINE_AA)
    if est_tip is not None:
        cv2.arrowedLine(image, est_px, est_tip, colour, 2, cv2.LINE_AA, tipLength=0.3)


def draw_robot_label(image: np.ndarray, view: CameraView, name: str, pose: np.ndarray, role: int) -> None:
    """"blue/2 STR" above the robot: the text in its role's colour, a strip of its team's colour on the left."""
    p = _point(view.project((float(pose[0]), float(pose[1]), _LABEL_Z)))
    if p is None:
        return
    text = f"{name} {replay.ROLE_ABBREVIATIONS.get(int(role), '?')}"
    colour = replay.ROLE_COLOURS.get(int(role), _WHITE)
    x0, y0, x1, y1 = _text_box(image, text, p, colour, _font_scale(view.height) * 0.85, anchor="bottom")
    team = replay.TEAM_COLOURS.get(name.split("/")[0], _WHITE)
    cv2.rectangle(image, (x0, y0), (x0 + 2, y1), team, cv2.FILLED)


def draw_scoreboard(image: np.ndarray, t: float, score: np.ndarray, goal: tuple[float, str] | None) -> None:
    """Score and game clock (m:ss.s) in the top-left corner; a banner while `goal` is recent."""
    scale = _font_scale(image.shape[0])
    minutes, seconds = divmod(max(t, 0.0), 60.0)
    text = f"blue {int(score[0])} : {int(score[1])} red   {int(minutes)}:{seconds:04.1f}"
    _text_box(image, text, (_MARGIN, _MARGIN), _WHITE, scale)
    if goal is not None:
        team = goal[1]
        colour = replay.TEAM_COLOURS.get(team, _WHITE)
        banner = f"GOAL {team}"
        (w, _), _ = cv2.getTextSize(banner, _FONT, scale * 2, 2)
        x = (image.shape[1] - w) // 2
        cv2.putText(image, banner, (x, int(image.shape[0] * 0.16)), _FONT, scale * 2, _WHITE, 5, cv2.LINE_AA)
        cv2.putText(image, banner, (x, int(image.shape[0] * 0.16)), _FONT, scale * 2, colour, 2, cv2.LINE_AA)


def draw_head_inset(image: np.ndarray, head: np.ndarray, detection, name: str, team_colour) -> None:
    """The head-camera image scaled into the top-right corner, the detected ball (if any) circled in green."""
    frame_h, frame_w = image.shape[:2]
    inset_h = max(16, int(round(frame_h * _HEAD_INSET)))
    inset_w = int(round(inset_h * head.shape[1] / head.shape[0]))
    inset_w = min(inset_w, frame_w - 2 * _MARGIN)
    scale_x, scale_y = inset_w / head.shape[1], inset_h / head.shape[0]
    inset = cv2.resize(head, (inset_w, inset_h), interpolation=cv2.INTER_LINEAR)
    if detection is not None:
        # Pixel-index centres map as (i + 0.5) · scale − 0.5 under resizing.
        centre = (int(round((detection.u + 0.5) * scale_x - 0.5)), int(round((detection.v + 0.5) * scale_y - 0.5)))
        radius = max(2, int(round(detection.radius_px * scale_x)))
        cv2.circle(inset, centre, radius + 1, _DETECTION_GREEN, 1, cv2.LINE_AA)
        cv2.drawMarker(inset, centre, _DETECTION_GREEN, cv2.MARKER_CROSS, 6, 1)
    x0, y0 = frame_w - _MARGIN - inset_w, _MARGIN
    image[y0:y0 + inset_h, x0:x0 + inset_w] = inset
    cv2.rectangle(image, (x0 - 1, y0 - 1), (x0 + inset_w, y0 + inset_h), team_colour, 1)
    label = f"{name} camera" + ("" if detection is not None else ", no ball")
    scale = _font_scale(frame_h) * 0.8
    (_, text_h), baseline = cv2.getTextSize(label, _FONT, scale, 1)
    _text_box(image, label, (x0, y0 + inset_h - text_h - baseline - 4), _WHITE, scale)


def draw_overlays(image: np.ndarray, view: CameraView, trace: dict[str, np.ndarray], k: int,
                  goal: tuple[float, str] | None = None) -> None:
    """Every overlay of trace sample k (except the head inset) onto `image` (RGB, in place)."""
    names = [str(n) for n in trace["robots"]]
    poses, roles, targets = trace["poses"][k], trace["roles"][k], trace["targets"][k]
    for i in range(len(names)):
        draw_target(image, view, poses[i], targets[i], replay.ROLE_COLOURS.get(int(roles[i]), _WHITE))
    estimates = trace.get("pose_estimates")
    if estimates is not None and len(estimates) > k:
        for i, name in enumerate(names):
            draw_pose_estimate(image, view, poses[i], estimates[k][i],
                               replay.TEAM_COLOURS.get(name.split("/")[0], _WHITE))
    draw_ball(image, view, trace["ball"][k])
    for i, name in enumerate(names):
        draw_robot_label(image, view, name, poses[i], roles[i])
    draw_scoreboard(image, float(trace["t"][k]), trace["score"][k], goal)


def _recent_goal(goals: list[tuple[float, str]], t: float) -> tuple[float, str] | None:
    recent = [g for g in goals if 0.0 <= t - g[0] < _GOAL_BANNER_S]
    return recent[-1] if recent else None
