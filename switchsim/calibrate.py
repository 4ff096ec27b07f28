"""`switchsim calibrate`: build the ball's (or the landmarks') colour table from labelled head-camera frames.

As a league team did with a robot on the field and a labelling tool, but with
the labels drawn by geometry instead of by hand: a robot is put at seeded
places on the full field (eight robots, goals, lines), the ball at seeded
places around it, the head aimed near the ball or anywhere; the head camera is
rendered, passed through the camera model (`render.camera_model`, with a
seeded head spin so blurred edges are seen too), and the ball's disc is
projected from the true camera and ball poses into a mask (this is a tool run
offline, like a labelling session; no brain runs here). Pixels near the disc's
outline, and balls hidden behind something (a ray from the camera to the ball's
centre hits another geom first), are left out. The counts become a
`perception.colour_table.ColourTable`.

    switchsim calibrate --out perception/tables/ball-ers7.npz
    switchsim calibrate --camera-model ideal --out perception/tables/ball-ideal.npz

Same arguments, same renderer: the same table, bit for bit.

`--target landmarks` builds the landmarks' colour classes instead (beacon
pink, goal sky-blue, goal yellow: `perception.landmark_colours`). The robot is
put at seeded places, its head aimed near a seeded beacon or goal (or
anywhere), and each pixel is labelled by the geom MuJoCo's segmentation render
of the same camera finds there: the merged static meshes `static_beacon_pink`,
`static_goal_sky_blue`, `static_goal_yellow` give the classes, anything else
(robots, ball, carpet, lines, walls, the beacons' white) is "other"; pixels
within `_LANDMARK_EDGE_PX` (plus the blur) of a class boundary are left out.

    switchsim calibrate --target landmarks --out perception/tables/landmarks-ers7.npz
"""

from __future__ import annotations

import argparse
import math
import pathlib
import sys

import numpy as np

DEFAULT_FRAMES = 400
DEFAULT_SEED = 0
DEFAULT_LANDMARK_FRAMES = 300
_OUTLINE_BAND_PX = 2.0  # Pixels either side of the projected outline that are left out (mixed pixels).


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from switchsim import arg_types

    parser.add_argument("--out", metavar="FILE.npz", required=True, type=arg_types.out_file,
                        help="where to write the colour table")
    parser.add_argument("--target", choices=("ball", "landmarks"), default="ball",
                        help="what to label: the ball (default) or the landmarks' colours (beacons, goals)")
    parser.add_argument("--camera-model", choices=("ers7", "ideal"), default="ers7",
                        help="the camera model the frames go through (default ers7)")
    parser.add_argument("--frames", type=arg_types.positive_int, default=None, metavar="N",
                        help=f"labelled frames to count (default {DEFAULT_FRAMES}; "
                             f"{DEFAULT_LANDMARK_FRAMES} for landmarks)")
    parser.add_argument("--seed", type=arg_types.seed,
                        default=DEFAULT_SEED, metavar="N", help=f"seed of the placements (default {DEFAULT_SEED})")


def _usage_error(message: str) -> int:
    print(f"switchsim calibrate: error: {message}", file=sys.stderr)
    return 2


def run(args: argparse.Namespace) -> int:
    """`switchsim calibrate`: exit 0, or 2 with a message naming the bad value."""
    out = pathlib.Path(args.out)
    if out.suffix != ".npz":
        return _usage_error(f"--out {args.out!r} must end in .npz")
    if not out.parent.is_dir():
        return _usage_error(f"--out {args.out!r}: folder {str(out.parent)!r} does not exist")
    landmarks = getattr(args, "target", "ball") == "landmarks"
    frames = args.frames if args.frames is not None else (DEFAULT_LANDMARK_FRAMES if landmarks else DEFAULT_FRAMES)
    table = (calibrate_landmarks if landmarks else calibrate)(args.camera_model, frames, args.seed)
    try:
        table.save(out)
    except OSError as e:
        return _usage_error(f"cannot write --out {args.out!r}: {e.strerror}")
    if landmarks:
        print(f"landmark colour tables for camera model {args.camera_model}: "
              + ", ".join(f"{name} {int(t.ball.sum())} cells" for name, t in table.tables.items())
              + f" ({frames} frames, seed {args.seed}) -> {out}")
        return 0
    cells = int(table.ball.sum())
    print(f"colour table for camera model {args.camera_model}: {cells} ball cells of {table.ball.size} "
          f"({table.meta['ball_pixels']} ball pixels, {table.meta['other_pixels']} others, "
          f"{frames} frames, seed {args.seed}) -> {out}")
    return 0


def _labelling_world(seed: int):
    """The world both calibrations label frames in: 4 v 4 at kick-off, blue/2's head camera.
    Returns (placement rng, camera-model rng, world, model, data, blue/2's slot and index, its camera)."""
    import mujoco

    from arena import composer
    from render.head_cameras import HeadCameras

    rng = np.random.default_rng(seed)
    camera_rng, = rng.spawn(1)
    world = composer.compose(blue=4, red=4)
    model, data = world.model, mujoco.MjData(world.model)
    world.reset_to_kickoff(data)
    slot = world.robots[1]
    index = world.indices[slot]
    cam_name = model.camera(index.camera_id).name
    cameras = HeadCameras(model, [cam_name])
    return rng, camera_rng, world, model, data, slot, index, cameras


def _seeded_views(camera_model: str, frames: int, seed: int, aim):
    """The placement loop both labellers share: for each of `frames` seeded placements, blue/2 put
    anywhere on the field, `aim(rng, view, pose)` placing what it needs (the ball) and giving the
    head's look angles (clipped to the head's range) or None (the head aimed anywhere), the head
    camera rendered and passed through the camera model with a seeded spin. Yields (view, yuv, blur):
    `view` the world, model, data, blue/2's index and camera name (one object, updated); `yuv` the
    frame in YUV, as the detectors read it; `blur` the smear, pixels. The generator's draws, in
    order: robot x, y, heading; `aim`'s; the head's (if `aim` gave None); the spin."""
    import types

    import cv2
    import mujoco

    from controllers.walk import HEAD_LOWER, HEAD_UPPER
    from render.camera_model import CameraModel

    rng, camera_rng, world, model, data, slot, index, cameras = _labelling_world(seed)
    cam_name = model.camera(index.camera_id).name
    camera = CameraModel(camera_rng) if camera_model == "ers7" else None
    head_qpos = index.joint_qpos[12:15]
    lo, hi = HEAD_LOWER, HEAD_UPPER
    half_x, half_y = world.dims.length / 2 - 0.2, world.dims.width / 2 - 0.2
    view = types.SimpleNamespace(world=world, model=model, data=data, index=index, cam_name=cam_name,
                                 half_x=half_x, half_y=half_y)
    try:
        for _ in range(frames):
            x, y = rng.uniform(-half_x, half_x), rng.uniform(-half_y, half_y)
            heading = rng.uniform(-math.pi, math.pi)
            world.place_robot(data, slot, (x, y, heading))
            look = aim(rng, view, (x, y, heading))
            data.qpos[head_qpos] = np.clip(look, lo, hi) if look is not None else rng.uniform(lo, hi)
            mujoco.mj_forward(model, data)
            image = cameras.render(data, cam_name)
            spin = rng.normal(0.0, 1.0, 3)  # rad/s: a head in motion now and then blurs the edges.
            # YUV, as the detectors read it: the camera model's native output, else OpenCV's conversion.
            yuv = camera.sense(image, spin) if camera is not None else cv2.cvtColor(image, cv2.COLOR_RGB2YUV)
            blur = 0.0 if camera is None else math.hypot(*camera.blur_px(spin))
            yield view, yuv, blur
    finally:
        cameras.close()


def labelled_frames(camera_model: str, frames: int, seed: int):
    """Yield (yuv, ball_mask, ignore_mask) for `frames` seeded placements (see the module docstring)."""
    import mujoco

    from arena.dimensions import BALL_RADIUS
    from controllers.head import HeadTracker
    from models.ers7 import constants as c
    from perception.camera_geometry import DEFAULT_INTRINSICS, camera_frame_from_mujoco

    def place_ball_and_aim(rng, view, pose):
        x, y, heading = pose
        d = rng.uniform(0.12, 3.5)
        bearing = heading + (rng.uniform(-0.7, 0.7) if rng.random() < 0.75 else rng.uniform(-math.pi, math.pi))
        bx = float(np.clip(x + d * math.cos(bearing), -view.half_x, view.half_x))
        by = float(np.clip(y + d * math.sin(bearing), -view.half_y, view.half_y))
        view.world.place_ball(view.data, bx, by)
        if rng.random() < 0.6:  # Look near the ball (it lands all over the picture), else anywhere.
            return HeadTracker.aim(pose, (bx, by, BALL_RADIUS)) + rng.normal(0.0, [0.1, 0.15, 0.0])
        return None

    rows, cols = np.mgrid[0:c.CAMERA_HEIGHT, 0:c.CAMERA_WIDTH]
    f = DEFAULT_INTRINSICS.focal_px
    geom_id = np.zeros(1, dtype=np.int32)
    for view, image, blur in _seeded_views(camera_model, frames, seed, place_ball_and_aim):
        world, model, data, index = view.world, view.model, view.data, view.index
        own_head = int(model.cam_bodyid[index.camera_id])  # The ray starts inside the head...
        ball = data.xpos[world.ball_body_id]
        cam_pos, cam_mat = data.cam_xpos[index.camera_id], data.cam_xmat[index.camera_id].reshape(3, 3)
        rel = camera_frame_from_mujoco(cam_mat).T @ (ball - cam_pos)
        uv = DEFAULT_INTRINSICS.project(rel)
        ball_mask = np.zeros(rows.shape, dtype=bool)
        ignore = np.zeros(rows.shape, dtype=bool)
        if uv is not None and rel[0] > BALL_RADIUS:
            radius = f * BALL_RADIUS / math.sqrt(max(rel @ rel - BALL_RADIUS ** 2, 1e-9))
            r_px = np.hypot(cols - uv[0], rows - uv[1])
            band = _OUTLINE_BAND_PX + blur
            direction = (ball - cam_pos) / np.linalg.norm(ball - cam_pos)
            hit = mujoco.mj_ray(model, data, cam_pos, direction, None, 1, own_head, geom_id)
            hidden = hit >= 0 and geom_id[0] != world.ball_geom_id
            if hidden:
                ignore = r_px <= radius + band
            else:
                ball_mask = r_px < radius - band
                ignore = (r_px >= radius - band) & (r_px <= radius + band)
        yield image, ball_mask, ignore


def calibrate(camera_model: str = "ers7", frames: int = DEFAULT_FRAMES, seed: int = DEFAULT_SEED):
    """The colour table counted from `labelled_frames(camera_model, frames, seed)`."""
    from perception.colour_table import ColourTable, TableRule

    rule = TableRule()
    ball, other = ColourTable.counts(labelled_frames(camera_model, frames, seed), rule.bits, space="yuv")
    meta = {"camera_model": camera_model, "frames": frames, "seed": seed,
            "ball_pixels": int(ball.sum()), "other_pixels": int(other.sum())}
    return ColourTable.from_counts(ball, other, rule, meta)


_LANDMARK_EDGE_PX = 1  # Pixels either side of a class boundary left out (mixed pixels).


def landmark_frames(camera_model: str, frames: int, seed: int):
    """Yield (yuv, {class: mask}, ignore_mask) for `frames` seeded placements (module docstring)."""
    import cv2
    import mujoco

    from controllers.head import HeadTracker
    from models.ers7 import constants as c
    from perception.landmark_colours import CLASSES
    from perception.landmarks import landmark_map

    targets = [(lm.x, lm.y, 0.3) for lm in landmark_map().beacons] + [(-2.7, 0.0, 0.15), (2.7, 0.0, 0.15)]

    def aim_near_a_landmark(rng, view, pose):
        if rng.random() < 0.75:  # Look near a landmark, else anywhere.
            tx, ty, tz = targets[rng.integers(len(targets))]
            return HeadTracker.aim(pose, (tx, ty, tz)) + rng.normal(0.0, [0.1, 0.25, 0.0])
        return None

    kernel = np.ones((3, 3), np.uint8)
    segmenter = class_of_geom = None
    try:
        for view, image, blur in _seeded_views(camera_model, frames, seed, aim_near_a_landmark):
            model = view.model
            if segmenter is None:  # The labelling world's model: made on the first frame.
                segmenter = mujoco.Renderer(model, c.CAMERA_HEIGHT, c.CAMERA_WIDTH)
                segmenter.enable_segmentation_rendering()
                class_of_geom = np.zeros(model.ngeom + 1, dtype=np.uint8)  # Index -1 (nothing) -> 0 via the +1 shift.
                for label, name in enumerate(CLASSES, start=1):
                    geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"static_{name}")
                    if geom < 0:
                        raise RuntimeError(f"the arena has no merged geom static_{name} to label from")
                    class_of_geom[geom + 1] = label
            segmenter.update_scene(view.data, camera=view.cam_name)
            seg = segmenter.render()
            geoms = np.where(seg[..., 1] == int(mujoco.mjtObj.mjOBJ_GEOM), seg[..., 0], -1)
            labels = class_of_geom[geoms + 1]
            # Mixed pixels: where the label changes within the band (a dilation differs from an erosion).
            width = _LANDMARK_EDGE_PX + int(math.ceil(blur))
            grown = cv2.dilate(labels, kernel, iterations=width)
            shrunk = cv2.erode(labels, kernel, iterations=width)
            ignore = grown != shrunk
            masks = {name: labels == label for label, name in enumerate(CLASSES, start=1)}
            yield image, masks, ignore
    finally:
        if segmenter is not None:
            segmenter.close()


def calibrate_landmarks(camera_model: str = "ers7", frames: int = DEFAULT_LANDMARK_FRAMES,
                        seed: int = DEFAULT_SEED):
    """The landmarks' colour classes counted from `landmark_frames(camera_model, frames, seed)`."""
    from perception.landmark_colours import LandmarkColours

    meta = {"camera_model": camera_model, "frames": frames, "seed": seed}
    return LandmarkColours.build(landmark_frames(camera_model, frames, seed), meta=meta, space="yuv")
