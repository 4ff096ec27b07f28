"""Perception figures: detection rate, false positives, distance and bearing errors, detector and render time.

Seeded ball placements 0.2–3 m from a standing robot on the full field with
four robots on it. For each placement the head is aimed near the ball (with a
random offset, so the ball lands all over the picture), the head camera is
rendered, the detector runs and the ball is estimated from the head joint
readings exactly as a brain does. A benchmark sets the head joints directly
(no physics step): it measures perception, not the walk. Half the frames put
the ball behind the robot, out of view, to count false positives. Each camera
model (`--camera-models`, default ideal and ers7) sees the same placements,
through its own calibrated colour table (`perception.colour_table`).

Two motions (`--motion`, default both): `still` (the robot stands, the head is
still: no motion blur) and `moving` (the same placements, with the head and
trunk turning during the exposure, so the camera model's motion blur applies:
head tilt and pan rates uniform within ±4 rad/s, the head tracker's limit in
`controllers.head`; trunk yaw rate uniform within ±2 rad/s, the skills' turn
limit in `controllers.skills`; trunk roll and pitch rates Gaussian with
σ 1 rad/s, a 3° rms wobble, docs/camera_model.md, at the gait's 3.1 Hz,
`controllers.gait`). The rendered picture is the capture instant's (the blur
is the camera model's), the head joints are read at that instant.

Then match frames (`--match-seconds`, 0 to leave out): every robot's frames of
a short seeded camera match, one match per camera model, as its brains got
them, with the capture instant's truth (`switchsim.bench.perception_match`):
detection where the ball lies wholly in the picture and unhidden, false
positives where it lies wholly outside it, and misplaced detections (a
detection not on the ball's true disc) in any frame. These are what a match
shows the detector and the placements above do not: robots close up, goals
and beacons from anywhere, a ball under the chin or pressed on the lens.

Last, a micro-benchmark of the camera model alone: CPU milliseconds per
frame (`time.process_time`), median over `--cost-repeats` applications to
frames of the run, for a still camera, smears of 1, 3 and 6 pixels and the
moving trials' own camera spins, interleaved; then, still and moving, the model
with the detectors' conversion after it, from its YUV and through RGB.
"""

from __future__ import annotations

import argparse
import math
import time

import mujoco
import numpy as np

from arena import composer
from arena.dimensions import BALL_RADIUS
from controllers.head import HeadTracker
from controllers.walk import HEAD_LOWER, HEAD_UPPER
from models.ers7 import constants as c
from perception.ball_estimate import EstimateConfig, camera_in_robot, estimate_ball
from perception.camera_geometry import DEFAULT_INTRINSICS, camera_frame_from_mujoco
from perception.colour_table import convert_frame, default_table, yuv_cells
from perception.detector import BallDetector
from render.camera_model import CameraModel
from render.head_cameras import HeadCameras
from switchsim import arg_types
from switchsim.body_sensors import TROT_PITCH_ERROR, BodySensorParams, ball_estimate_config
from switchsim.config import CAMERA_MODELS

BANDS = ((0.2, 0.5), (0.5, 1.0), (1.0, 1.5), (1.5, 2.0), (2.0, 3.0))  # Metres.
MOTIONS = ("still", "moving")
HEAD_RATE = 4.0  # rad/s: HeadTracker's max_rate (controllers/head.py).
TRUNK_YAW_RATE = 2.0  # rad/s: the skills' max_turn (controllers/skills.py).
TRUNK_WOBBLE_RATE = 1.0  # rad/s rms: 3° rms wobble (docs/camera_model.md) at the gait's 3.1 Hz (0.32 s period).
COST_SMEARS_PX = (0.0, 1.0, 3.0, 6.0)  # Smear lengths of the camera model's micro-benchmark.
TARGET_DETECTION = 0.90  # Issue 15's targets: detection within 2 m,
TARGET_FALSE_POSITIVES = 0.01  # false positives per frame with no ball in view,
TARGET_DISTANCE_ERROR = 0.10  # median distance error within 1.5 m (fraction),
TARGET_MODEL_MS = 0.5  # camera model cost per frame.


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--samples", type=arg_types.positive_int, default=600, help="ball placements in view (default 600)")
    parser.add_argument("--seed", type=arg_types.seed, default=0, help="seed of the placements (default 0)")
    parser.add_argument("--camera-models", type=arg_types.choice_list(CAMERA_MODELS), default="ideal,ers7",
                        metavar="LIST", help="comma-separated camera models to measure on the same placements "
                                             "(default ideal,ers7)")
    parser.add_argument("--motion", type=arg_types.choice_list(MOTIONS), default="still,moving", metavar="LIST",
                        help="comma-separated motions: still (no blur) and/or moving (head and trunk turning "
                             "during the exposure; the same placements) (default still,moving)")
    parser.add_argument("--match-seconds", type=arg_types.non_negative_float, default=20.0,
                        help="game seconds of the seeded camera match whose frames are scored too, one match "
                             "per camera model (0: none; default 20)")
    parser.add_argument("--match-seed", type=arg_types.seed, default=None,
                        help="seed of that match (default: --seed)")
    parser.add_argument("--cost-repeats", type=arg_types.positive_int, default=300,
                        help="applications per smear length in the camera model's micro-benchmark (default 300)")


def _wholly_in_view(cam_pos, cam_mat, ball) -> bool:
    """Whether the ball's whole disc projects inside the picture (true camera pose)."""
    rel = camera_frame_from_mujoco(cam_mat).T @ (ball - cam_pos)  # Our camera frame: x forward, y left, z up.
    if rel[0] <= BALL_RADIUS:
        return False
    uv = DEFAULT_INTRINSICS.project(rel)
    if uv is None:
        return False
    r = DEFAULT_INTRINSICS.focal_px * BALL_RADIUS / rel[0]
    u, v = uv
    return r <= u <= c.CAMERA_WIDTH - 1 - r and r <= v <= c.CAMERA_HEIGHT - 1 - r


def run(args: argparse.Namespace) -> int:
    models = args.camera_models  # A list: argparse applies the type to the default too.
    world = composer.compose(blue=4, red=0)
    model = world.model
    slot = world.robots[1]  # blue/2, at (-0.43, 0) facing +x.
    index = world.indices[slot]
    cam_name = model.camera(index.camera_id).name
    cameras = HeadCameras(model, [cam_name])
    results = {}
    samples: list[np.ndarray] = []  # A few rendered frames for the micro-benchmark.
    try:
        for motion in args.motion:
            for name in models:
                results[motion, name] = _measure(name, motion, args, world, index, cameras, cam_name, samples)
    finally:
        cameras.close()
    print(f"Ball perception on the field, 4 robots, seed {args.seed}: {args.samples} placements wholly in view "
          f"(the same for every camera model and motion), as many with the ball out of view; its own pose is "
          f"exact; with ers7, the head joints read through the encoder noise of switchsim.body_sensors")
    for motion in args.motion:
        _print_motion(motion, models, results)
    if args.match_seconds > 0:
        _print_match(models, args)
    if "ers7" in models:
        print()
        moving = results.get(("moving", "ers7"))
        _print_cost(samples, args.cost_repeats, moving["spins"] if moving else [])
    print("(wall-clock times: measured while this machine runs nothing else gives the fairest figures)")
    return 0


def _print_motion(motion: str, models, results) -> None:
    what = ("the robot stands still (no motion blur)" if motion == "still" else
            f"head tilt/pan turning at up to {HEAD_RATE:g} rad/s and the trunk at up to {TRUNK_YAW_RATE:g} rad/s "
            f"yaw, {TRUNK_WOBBLE_RATE:g} rad/s rms roll/pitch during the exposure")
    print(f"\n== {motion}: {what}" + (" (ideal: the render as it is, never blurred)" if motion == "moving" else ""))
    head = f"{'band (m)':>10}"
    for name in models:
        head += f" | {name + ' frames':>12} {'detected':>9} {'dist p50':>9} {'p90':>7} {'bear p50':>9} {'p90':>6}"
    print(head)
    for band in BANDS:
        line = f"{band[0]:>4.1f}–{band[1]:<4.1f}"
        for name in models:
            row = results[motion, name]["rows"][band]
            dist, bear = np.array(row["dist"]), np.array(row["bear"])
            rate = f"{row['hit'] / row['n']:.1%}" if row["n"] else "-"
            line += (f" | {row['n']:>12d} {rate:>9} {_pct(dist, 50, True):>9} {_pct(dist, 90, True):>7} "
                     f"{_pct(bear, 50, False):>9} {_pct(bear, 90, False):>6}")
        print(line)
    for name in models:
        r = results[motion, name]
        within2 = [row for b, row in r["rows"].items() if b[1] <= 2.0]
        n2 = sum(row["n"] for row in within2)
        detection = sum(row["hit"] for row in within2) / max(n2, 1)
        fp = r["false_pos"] / max(r["empty"], 1)
        near = np.concatenate([np.array(row["dist"]) for b, row in r["rows"].items() if b[1] <= 1.5] or [[]])
        error = float(np.median(near)) if near.size else math.nan
        print(f"[{motion} {name}] detection within 2 m: {detection:.1%} (target >= {TARGET_DETECTION:.0%}: "
              f"{_met(detection >= TARGET_DETECTION)}); false positives: {r['false_pos']}/{r['empty']} = {fp:.2%} "
              f"of frames with no ball in view (target <= {TARGET_FALSE_POSITIVES:.0%}: "
              f"{_met(fp <= TARGET_FALSE_POSITIVES)}); median distance error within 1.5 m: {_pct(near, 50, True)} "
              f"(target <= {TARGET_DISTANCE_ERROR:.0%}: {_met(error <= TARGET_DISTANCE_ERROR)})")
        if r["centre_err"]:
            e = np.array(r["centre_err"])
            radial = e[:, 2][np.isfinite(e[:, 2])]
            print(f"[{motion} {name}] within 1.5 m, N {len(e)}: signed distance error median "
                  f"{np.median(r['signed']):+.2%}; blob centre vs true projection |Δ| p50 "
                  f"{np.median(np.hypot(e[:, 0], e[:, 1])):.2f} px, mean Δu {e[:, 0].mean():+.2f} Δv "
                  f"{e[:, 1].mean():+.2f} px, radial (away from the picture's centre) mean "
                  f"{radial.mean() if radial.size else math.nan:+.2f} px; radius error mean {e[:, 3].mean():+.2f} px; "
                  f"a trunk pitch read 1° off moves the estimate by {np.median(r['per_degree']):.1%} (median)")
        print(f"[{motion} {name}] trunk pitch read ±{math.degrees(TROT_PITCH_ERROR):.2f}° off (the trot's rms "
              f"error), median distance error within 1.5 m / 1.5-3 m: "
              + "; ".join(f"{key} noise model {_pct(np.array(near), 50, True)} / {_pct(np.array(far), 50, True)}"
                          for key, (near, far) in r["trot"].items()))
        blur = np.array(r["blur_px"])
        blurred = f"; smear p50 {np.median(blur):.2f} px, max {blur.max():.2f} px" if blur.size and blur.max() > 0 else ""
        print(f"[{motion} {name}] detector: {r['detect_s'] / r['frames'] * 1e3:.3f} ms a frame; render: "
              f"{r['render_s'] / r['frames'] * 1e3:.3f} ms; camera model: "
              f"{r['model_s'] / r['frames'] * 1e3:.3f} ms a frame (mean over the run){blurred}")


def _print_match(models, args) -> None:
    """Detection, false positives and misplaced detections on the frames of a short seeded match."""
    from switchsim.bench import perception_match as pm

    seed = args.seed if args.match_seed is None else args.match_seed
    print(f"\n== match frames: a {args.match_seconds:g}-s camera match per camera model (seed {seed}, 4 robots, "
          f"no opponents, everything else the defaults; the two matches part ways), every robot's frames as "
          f"its brain got them")
    for name in models:
        r = pm.score(name, seed, args.match_seconds, BallDetector(table=default_table(name)))
        n2, hit2 = r["near_in_view"], r["near_hit"]
        rate2 = hit2 / max(n2, 1)
        fp = r["false_pos"] / max(r["out_of_view"], 1)
        print(f"[match {name}] {r['frames']} frames: ball wholly in view and unhidden {r['in_view']} "
              f"(detected {r['in_view_hit'] / max(r['in_view'], 1):.1%}), within 2 m {n2} (detected {rate2:.1%}, "
              f"target >= {TARGET_DETECTION:.0%}: {_met(rate2 >= TARGET_DETECTION)}); ball wholly outside the "
              f"picture: false positives {r['false_pos']}/{r['out_of_view']} = {fp:.2%} (target <= "
              f"{TARGET_FALSE_POSITIVES:.0%}: {_met(fp <= TARGET_FALSE_POSITIVES)}); misplaced detections (not on "
              f"the ball's true disc), all frames: {r['misplaced']}/{r['detections']}; ball on the lens (camera "
              f"within {pm.LENS_M * 100:.0f} cm of its surface): {r['lens']} frames, {r['lens_hit']} with a detection")


def _met(ok: bool) -> str:
    return "met" if ok else "NOT met"


def _print_cost(samples: list[np.ndarray], repeats: int, spins: list[np.ndarray]) -> None:
    """The camera model's cost alone: median ms per frame over `repeats` applications per case, interleaved.

    Cases: a still camera, smears of `COST_SMEARS_PX`, and `moving` (the camera spins of the moving
    trials, in turn). The clock is the process's CPU time (`time.process_time`: every thread of this
    process, OpenCV's workers included; not the time spent waiting for a core), so a shared machine
    inflates it far less than wall time; wall time is printed beside it. The model is timed as a brain
    gets its frames (`CameraModel.sense`, YUV); then, still and moving, with the conversion a brain
    makes after it (`convert_frame`: the 16-bit colour codes both tables read), beside the same
    through RGB (`apply` then `yuv_cells`: the round trip the detectors' input took before the model
    handed over YUV)."""
    if not samples:
        return
    camera = CameraModel(np.random.default_rng(0))
    bits = default_table("ers7").bits  # The ball table's, which decides a brain's conversion.
    f_t = camera.params.focal_px * camera.params.exposure_s  # Pixels of smear per rad/s.
    cases = [(f"{px:g} px", [(0.0, px / f_t, 0.0)]) for px in COST_SMEARS_PX]
    if spins:
        cases.append(("moving", spins))
    paths = {"sense": lambda image, spin: camera.sense(image, spin),
             "sense + convert_frame": lambda image, spin: convert_frame(camera.sense(image, spin), bits),
             "apply (RGB) + yuv_cells": lambda image, spin: yuv_cells(camera.apply(image, spin))}
    jobs = [(name, "sense") for name, _ in cases]
    for name, _ in (cases[0], cases[-1]):
        jobs += [(name, "sense + convert_frame"), (name, "apply (RGB) + yuv_cells")]
    spins_of = dict(cases)
    cpu = {job: [] for job in jobs}
    wall = {job: [] for job in jobs}
    for i in range(repeats):
        image = samples[i % len(samples)]
        for job in jobs[i % len(jobs):] + jobs[:i % len(jobs)]:  # Interleaved, the order turning each round.
            case_spins = spins_of[job[0]]
            spin = case_spins[i % len(case_spins)]
            run = paths[job[1]]
            t0, c0 = time.perf_counter(), time.process_time()
            run(image, spin)
            cpu[job].append(time.process_time() - c0)
            wall[job].append(time.perf_counter() - t0)

    def cell(job, times) -> str:
        t = times[job]
        return f"{np.median(t) * 1e3:.3f} (IQR {np.percentile(t, 25) * 1e3:.3f}–{np.percentile(t, 75) * 1e3:.3f})"

    for clock, times in (("CPU (process_time)", cpu), ("wall", wall)):
        cells = ", ".join(f"{name} {cell((name, 'sense'), times)}" for name, _ in cases)
        print(f"camera model alone (ers7, sense), {clock} ms a frame, median of {repeats} per case, "
              f"interleaved: {cells}")
    for name in dict.fromkeys((cases[0][0], cases[-1][0])):
        print(f"  {name}, CPU ms with the detectors' conversion: "
              + "; ".join(f"{path} {cell((name, path), cpu)}" for path in list(paths)[1:]))
    still = float(np.median(cpu[cases[0][0], "sense"])) * 1e3
    moving = float(np.median(cpu[cases[-1][0], "sense"])) * 1e3 if spins else math.nan
    print(f"[cost ers7] camera model, CPU ms a frame: still {still:.3f} (target <= {TARGET_MODEL_MS} ms: "
          f"{_met(still <= TARGET_MODEL_MS)}), moving {moving:.3f} (target <= {TARGET_MODEL_MS} ms: "
          f"{_met(moving <= TARGET_MODEL_MS)}); the moving trials' smears: the camera spins of `moving` above")


def _pct(a: np.ndarray, q: float, pct: bool) -> str:
    if not a.size:
        return "-"
    return f"{np.percentile(a, q) * (100 if pct else 1):.2f}" + ("%" if pct else "°")


def _measure(camera_model: str, motion: str, args, world, index, cameras, cam_name, samples) -> dict:
    """Detection statistics of one camera model under one motion over the seeded placements."""
    rng = np.random.default_rng(args.seed)  # The same placements for every camera model and motion.
    camera_rng, joint_rng = rng.spawn(2)
    motion_rng = rng.spawn(1)[0] if motion == "moving" else None  # A third child: placements unchanged.
    camera = CameraModel(camera_rng) if camera_model == "ers7" else None
    joint_sigma = BodySensorParams().joint_sigma if camera_model == "ers7" else 0.0
    model, data = world.model, mujoco.MjData(world.model)
    world.reset_to_kickoff(data)
    detector = BallDetector(table=default_table(camera_model))
    head_qpos = index.joint_qpos[12:15]
    head_qvel = index.joint_qvel[12:15]
    trunk_spin = slice(index.root_qvel + 3, index.root_qvel + 6)  # Free joint's angular velocity, trunk frame.
    mujoco.mj_forward(model, data)
    x0, y0 = data.xpos[index.trunk_body_id, :2]
    pose = (float(x0), float(y0), 0.0)
    rows = {band: {"n": 0, "hit": 0, "dist": [], "bear": []} for band in BANDS}
    centre_err = []  # (du, dv, radial, radius error) px of each detection within 1.5 m against the true projection.
    signed = []  # Signed distance errors (estimate - truth) / truth within 1.5 m.
    per_degree = []  # Change of the estimate within 1.5 m when the trunk pitch reads 1° off, fraction of truth.
    # |Distance error| with the trunk pitch read ±TROT_PITCH_ERROR off (the trot's rms error), under the
    # default noise model and under an ERS-7 brain's (`ball_estimate_config`): (near: within 1.5 m, far: 1.5-3 m).
    trot = {"default": ([], []), "ers7 brain": ([], [])}
    trot_configs = {"default": EstimateConfig(), "ers7 brain": ball_estimate_config("ers7")}
    false_pos = empty = 0
    render_s = detect_s = model_s = 0.0
    frames = 0
    in_view_done = 0
    blur_px = []
    spins = []  # The camera's spin at each capture (rad/s, camera frame), for the cost micro-benchmark.
    velocity = np.zeros(6)
    lo, hi = HEAD_LOWER, HEAD_UPPER
    while in_view_done < args.samples:
        behind = frames % 2 == 1
        d = float(rng.uniform(0.2, 3.0))
        bearing = float(rng.uniform(-0.6, 0.6)) + (math.pi if behind else 0.0)
        ball = np.array([x0 + d * math.cos(bearing), y0 + d * math.sin(bearing), BALL_RADIUS])
        world.place_ball(data, float(ball[0]), float(ball[1]))
        look = HeadTracker.aim(pose, (ball[0], ball[1], BALL_RADIUS)) if not behind else np.array([-0.3, 0.0, 0.0])
        look = look + rng.normal(0.0, [0.08, 0.12, 0.0])
        data.qpos[head_qpos] = np.clip(look, lo, hi)
        if motion_rng is not None:
            data.qvel[head_qvel] = [*motion_rng.uniform(-HEAD_RATE, HEAD_RATE, 2), 0.0]
            data.qvel[trunk_spin] = [*motion_rng.normal(0.0, TRUNK_WOBBLE_RATE, 2),
                                     motion_rng.uniform(-TRUNK_YAW_RATE, TRUNK_YAW_RATE)]
        mujoco.mj_forward(model, data)
        spin = (0.0, 0.0, 0.0)
        if motion_rng is not None:  # The head camera's own angular velocity, camera frame (as switchsim.sensing).
            mujoco.mj_objectVelocity(model, data, mujoco.mjtObj.mjOBJ_CAMERA, index.camera_id, velocity, 1)
            spin = velocity[:3].copy()
        t0 = time.perf_counter()
        image = cameras.render(data, cam_name)
        t1 = time.perf_counter()
        if len(samples) < 8 and not behind:
            samples.append(image.copy())
        cells = None
        if camera is not None:
            image = camera.sense(image, spin)  # YUV, as a brain gets it.
            blur_px.append(math.hypot(*camera.blur_px(spin)))
            spins.append(np.array(spin))
        t2 = time.perf_counter()
        if camera is not None:  # As a brain reads its frame: converted once, no RGB in between.
            cells = convert_frame(image, detector.table.bits)
        det = detector.detect(None if cells is not None else image, cells)
        t3 = time.perf_counter()
        render_s += t1 - t0
        model_s += t2 - t1
        detect_s += t3 - t2
        frames += 1
        visible = _wholly_in_view(data.cam_xpos[index.camera_id], data.cam_xmat[index.camera_id].reshape(3, 3), ball)
        if behind:
            empty += 1
            false_pos += det is not None
            continue
        if not visible:
            continue
        in_view_done += 1
        band = next(b for b in BANDS if b[0] <= d < b[1] or (b[1] == 3.0 and d <= 3.0))
        row = rows[band]
        row["n"] += 1
        if det is None:
            continue
        row["hit"] += 1
        m = data.xmat[index.trunk_body_id]
        pitch = math.atan2(m[2], m[8])
        roll = math.atan2(-m[5], m[8])
        head = data.qpos[head_qpos] + joint_rng.normal(0.0, joint_sigma, 3)  # Encoder readings.
        height = float(data.xpos[index.trunk_body_id, 2])
        cam = camera_in_robot(*head, height, roll, pitch)
        est = estimate_ball(det, cam, pose)
        if est is None:
            continue
        true_d = math.hypot(ball[0] - x0, ball[1] - y0)
        row["dist"].append(abs(est.distance - true_d) / true_d)
        if true_d < 1.5:
            signed.append((est.distance - true_d) / true_d)
            tilted = estimate_ball(det, camera_in_robot(*head, height, roll, pitch + math.radians(1.0)), pose)
            if tilted is not None:
                per_degree.append(abs(tilted.distance - est.distance) / true_d)
            centre_err.append(_centre_error(det, data.cam_xpos[index.camera_id],
                                            data.cam_xmat[index.camera_id].reshape(3, 3), ball))
        trot_cams = [camera_in_robot(*head, height, roll, pitch + sign * TROT_PITCH_ERROR) for sign in (-1.0, 1.0)]
        for name, config in trot_configs.items():
            for trot_cam in trot_cams:
                off = estimate_ball(det, trot_cam, pose, config=config)
                if off is not None:
                    trot[name][0 if true_d < 1.5 else 1].append(abs(off.distance - true_d) / true_d)
        row["bear"].append(abs(math.degrees(est.bearing - math.atan2(ball[1] - y0, ball[0] - x0))))
    return dict(rows=rows, false_pos=false_pos, empty=empty, frames=frames, render_s=render_s,
                detect_s=detect_s, model_s=model_s, blur_px=blur_px, spins=spins, centre_err=centre_err, signed=signed,
                per_degree=per_degree, trot=trot)


def _centre_error(det, cam_pos, cam_mat, ball) -> tuple[float, float, float, float]:
    """The detection's centre minus the ball centre's true projection (du, dv px), its component away
    from the picture's centre (radial, px: > 0 pulled outward), and radius minus the true radius (px)."""
    rel = camera_frame_from_mujoco(cam_mat).T @ (ball - cam_pos)
    u, v = DEFAULT_INTRINSICS.project(rel)
    du, dv = det.u - u, det.v - v
    ou, ov = u - DEFAULT_INTRINSICS.cx, v - DEFAULT_INTRINSICS.cy
    r = math.hypot(ou, ov)
    radial = (du * ou + dv * ov) / r if r > 10.0 else math.nan
    true_radius = DEFAULT_INTRINSICS.focal_px * BALL_RADIUS / float(np.linalg.norm(rel))
    return du, dv, radial, det.radius_px - true_radius
