"""Match frames for `bench perception`: the head-camera frames of a short seeded match, with their truth.

`bench perception`'s own placements put the ball in front of a standing robot
or straight behind it; a match shows the detector other pictures (robots close
up, the goals and beacons from anywhere, the ball half hidden, a head in
motion). This plays a short camera-perception match (the default paper setup:
four blue robots, no opponents; `camera_model` as asked, everything else the
defaults) and takes every robot's frame as its brain got it (after the camera
model), with the capture instant's truth, computed from the captured `qpos`
exactly as the camera thread renders it (`mj_kinematics`):

- `in view`: the ball's whole disc lies inside the picture, at least a pixel
  from the border, and a ray from the camera to the ball's centre meets the
  ball first (not hidden behind a robot or a post);
- `out of view`: the ball's disc lies wholly outside the picture, at least one
  ball radius beyond the border (or behind the camera): any detection is false;
- everything else (cut by the border, hidden) is counted but not scored.

The match plays on its own generator (its seed): nothing here draws from it.
"""

from __future__ import annotations

import dataclasses
import math

import mujoco
import numpy as np

from arena.dimensions import BALL_RADIUS
from controllers.observation import CameraFrame
from models.ers7 import constants as c
from perception.camera_geometry import DEFAULT_INTRINSICS, camera_frame_from_mujoco
from perception.colour_table import convert_frame

IN_VIEW, OUT_OF_VIEW, OTHER = "in view", "out of view", "other"
NEAR_M = 2.0  # Metres: issue 15's detection target is within 2 m.
LENS_M = 0.02  # Metres from the camera to the ball's surface under which the ball is "on the lens".
MISPLACED_MARGIN_PX = 3.0  # A detection whose centre lies further than this outside the two discs' reach.


@dataclasses.dataclass
class MatchFrame:
    """One robot's camera frame of the match and its truth.

    Attributes:
      t: capture time, game seconds.
      robot: the robot's name ("blue/2").
      frame: the camera frame its brain got (`controllers.observation.CameraFrame`: its `yuv`, what
        the detector reads, and its `image`, RGB).
      view: IN_VIEW, OUT_OF_VIEW or OTHER (see the module docstring).
      distance: ground distance from the camera to the ball, metres.
      uv, radius_px: the ball centre's true projection and apparent radius (pixels), or None behind the camera.
      gap: metres from the camera to the ball's surface.
    """

    t: float
    robot: str
    frame: CameraFrame
    view: str
    distance: float
    uv: tuple[float, float] | None
    radius_px: float
    gap: float


def classify_view(cam_pos: np.ndarray, cam_mat: np.ndarray, ball: np.ndarray, hidden: bool):
    """(view, uv, radius_px) of the ball for a camera at `cam_pos` / `cam_mat` (MuJoCo's camera frame)."""
    rel = camera_frame_from_mujoco(cam_mat).T @ (ball - cam_pos)  # x forward, y left, z up.
    if rel[0] <= BALL_RADIUS:
        return OUT_OF_VIEW if rel[0] < -BALL_RADIUS else OTHER, None, math.nan
    uv = DEFAULT_INTRINSICS.project(rel)
    if uv is None:
        return OTHER, None, math.nan
    r = DEFAULT_INTRINSICS.focal_px * BALL_RADIUS / math.sqrt(max(rel @ rel - BALL_RADIUS ** 2, 1e-12))
    u, v = uv
    w, h = c.CAMERA_WIDTH, c.CAMERA_HEIGHT
    # Distance of the disc's centre beyond the picture's edges (<= 0 inside), per axis.
    out_u = max(-u, u - (w - 1))
    out_v = max(-v, v - (h - 1))
    if max(out_u, out_v) >= 2 * r:  # The disc's near edge is a radius or more beyond the border.
        return OUT_OF_VIEW, (u, v), r
    inside = r + 1 <= u <= w - 2 - r and r + 1 <= v <= h - 2 - r
    if inside and not hidden:
        return IN_VIEW, (u, v), r
    return OTHER, (u, v), r


def match_frames(camera_model: str, seed: int, seconds: float, every: int = 1, opponents: str = "none",
                 progress: bool = False):
    """Yield a `MatchFrame` for each robot's frame of every `every`-th capture of a `seconds`-long
    camera match with `seed`, `camera_model` and `opponents` (`[match] opponents`)."""
    from switchsim import config as cfg
    from switchsim.match import Match

    config = cfg.Config().replace(match={"minutes": seconds / 60.0, "seed": seed, "perception": "camera",
                                         "camera_model": camera_model, "opponents": opponents})
    m = Match(config)
    model = m.model
    scratch = mujoco.MjData(model)
    ball_body = m.world.ball_body_id
    ball_geom = m.world.ball_geom_id
    geom_id = np.zeros(1, dtype=np.int32)
    captures = []  # FIFO of capture-time truths; a capture's frames arrive in the same or the next tick.
    # The sensing's frame schedule (`switchsim.sensing.Sensing.sense`): due at t >= next, then next += period.
    state = {"seen": m.sensors.frames_rendered, "count": 0, "next": 0.0}
    period = 1.0 / config.match.camera_hz
    out: list[MatchFrame] = []

    def truth(match) -> list:
        np.copyto(scratch.qpos, match.data.qpos)
        mujoco.mj_kinematics(model, scratch)
        mujoco.mj_camlight(model, scratch)
        ball = scratch.xpos[ball_body].copy()
        rows = []
        for r in match.robots:
            cam_pos = scratch.cam_xpos[r.camera_id].copy()
            cam_mat = scratch.cam_xmat[r.camera_id].reshape(3, 3).copy()
            direction = ball - cam_pos
            dist3 = float(np.linalg.norm(direction))
            hit = mujoco.mj_ray(model, scratch, cam_pos, direction / dist3, None, 1,
                                int(model.cam_bodyid[r.camera_id]), geom_id)
            hidden = hit >= 0 and int(geom_id[0]) != ball_geom
            view, uv, radius = classify_view(cam_pos, cam_mat, ball, hidden)
            rows.append((view, float(np.hypot(*(ball - cam_pos)[:2])), uv, radius, dist3 - BALL_RADIUS))
        return rows

    def on_tick(match) -> None:
        sensors = match.sensors
        if sensors.frames_rendered != state["seen"]:  # Frames were attached during the last tick.
            state["seen"] = sensors.frames_rendered
            t, rows = captures.pop(0)
            if state["count"] % every == 0:
                for i, (view, distance, uv, radius, gap) in enumerate(rows):
                    out.append(MatchFrame(t, match.names[i], sensors.last_frames[i], view, distance, uv, radius,
                                          gap))
            state["count"] += 1
        if match.data.time >= state["next"] - 1e-9:
            state["next"] += period
            captures.append((float(match.data.time), truth(match)))

    try:
        ticks = int(round(seconds / m.tick_dt))
        iterator = range(ticks)
        if progress:
            from tqdm import tqdm

            iterator = tqdm(iterator, desc=f"match frames ({camera_model})", unit="tick", leave=False)
        for _ in iterator:
            on_tick(m)
            m.tick()
            while out:
                yield out.pop(0)
    finally:
        m.close()


def misplaced(frame: MatchFrame, detection) -> bool:
    """Whether `detection` is not on the ball's true disc in `frame` (its centre beyond both radii's reach)."""
    if frame.uv is None:
        return frame.gap >= LENS_M  # Behind the camera (a ball on the lens may still fill the picture).
    reach = frame.radius_px + detection.radius_px + MISPLACED_MARGIN_PX
    return math.hypot(detection.u - frame.uv[0], detection.v - frame.uv[1]) > reach


def score(camera_model: str, seed: int, seconds: float, detector, progress: bool = False) -> dict:
    """The detector's counts over the frames of one match (`match_frames`): see the keys."""
    r = dict(frames=0, in_view=0, in_view_hit=0, near_in_view=0, near_hit=0, out_of_view=0, false_pos=0,
             detections=0, misplaced=0, lens=0, lens_hit=0)
    for f in match_frames(camera_model, seed, seconds, progress=progress):
        # As a brain reads it: the frame converted once (an ERS-7 frame is YUV already, a render converted).
        found = detector.detect(None, convert_frame(f.frame.yuv, detector.table.bits)) \
            if detector.table is not None else detector.detect(f.frame.image)
        r["frames"] += 1
        r["detections"] += found is not None
        if f.gap < LENS_M:
            r["lens"] += 1
            r["lens_hit"] += found is not None
        if f.view == IN_VIEW:
            r["in_view"] += 1
            r["in_view_hit"] += found is not None
            if f.distance <= NEAR_M:
                r["near_in_view"] += 1
                r["near_hit"] += found is not None
        elif f.view == OUT_OF_VIEW:
            r["out_of_view"] += 1
            r["false_pos"] += found is not None
        if found is not None and misplaced(f, found):
            r["misplaced"] += 1
    return r
