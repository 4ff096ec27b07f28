"""Videos of a finished run: `switchsim render DIR --out match.mp4`.

A video is made from a run's `trace.npz`, never inside the physics loop: each
recorded state (`qpos`) is put into a fresh `MjData` of the same world (built
as the match built it, from `summary.json`), positions are computed with
`mj_forward`, and a fixed camera (`broadcast`, or `top`) renders it offscreen.
OpenCV then draws the overlays:

- each robot's name and believed role (GK, STR, DEF, SUP; "-" before its
  first decision), in the role's colour, above its trunk;
- its target pose (a cross on the carpet, a line from the robot to it and an
  arrow for the heading), when its role has one;
- each robot's own estimate of its pose beside the true one (`pose_estimates`
  of the trace): a ring and heading arrow in its team's colour at the
  estimate, a thin white arrow for the true heading, a line joining the two;
- a ring around the ball, the score and the game clock (a "GOAL" banner for
  two seconds after each goal);
- with `head="blue/2"`, that robot's head-camera view in the top-right corner,
  with what its ball detector finds in it (a green circle).

World points become pixels with the camera's pose and `fovy` (`project`); the
drawing lives in `render.overlays`.

Encoding: H.264 (libx264) in an MP4 container, pixel format yuv420p and the
index at the front of the file (`-movflags +faststart`), so browsers and
phones play it; ffmpeg is the binary bundled with the `imageio-ffmpeg`
package. The file appears only when complete (written under a temporary name,
then renamed).

    info = render_video("runs/default", "runs/default/match.mp4")
    info.frames, info.width, info.height, info.fps

The frame rate is the trace's (`match.trace_hz`, 10 Hz by default: choppy;
`switchsim run --video` records at `VIDEO_TRACE_HZ`); one frame per sample.
"""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib
import time

import mujoco
import numpy as np

from render import replay
from render.overlays import _WHITE, CameraView, draw_head_inset, draw_overlays, _recent_goal
from render.overlays import project  # noqa: F401 - re-exported: the projection is part of this module's interface
from render.replay import RenderError

CAMERAS = ("broadcast", "top")  # Fixed cameras of arena/field.py.
DEFAULT_CAMERA = "broadcast"
DEFAULT_SIZE = (640, 360)  # Pixels (width, height).
MAX_SIZE = (3840, 2160)  # Pixels: beyond this the CPU renderer takes minutes a second of game.
VIDEO_TRACE_HZ = 25.0  # Trace samples per game second that `switchsim run --video` records (smooth motion).
VIDEO_SUFFIX = ".mp4"

_CODEC = "libx264"
_PIXEL_FORMAT = "yuv420p"  # 4:2:0 chroma: the only H.264 layout every browser decodes; needs even sizes.
# Constant quality (lower is better; 23 is x264's default) and a fast preset: overlays and a
# flat carpet compress well, and encoding runs beside the renderer on the same few cores.
_ENCODER_OPTIONS = ["-crf", "23", "-preset", "veryfast", "-movflags", "+faststart"]



# --- Options ------------------------------------------------------------------------------------

def parse_size(text: str) -> tuple[int, int]:
    """"640x360" → (640, 360); RenderError unless both are even and within MAX_SIZE (yuv420p halves the chroma)."""
    try:
        width, height = (int(part) for part in str(text).lower().split("x"))
    except ValueError:
        raise RenderError(f"--size {text!r} is not WIDTHxHEIGHT, e.g. 640x360") from None
    check_size((width, height))
    return width, height


def check_size(size: tuple[int, int]) -> None:
    width, height = size
    if not (16 <= width <= MAX_SIZE[0] and 16 <= height <= MAX_SIZE[1]):
        raise RenderError(f"video size {width}x{height} must lie between 16x16 and {MAX_SIZE[0]}x{MAX_SIZE[1]}")
    if width % 2 or height % 2:
        raise RenderError(f"video size {width}x{height} must be even in both directions (H.264 in yuv420p)")


def check_out_path(path) -> pathlib.Path:
    """The video's path; RenderError unless it ends with .mp4 and is not a folder."""
    path = pathlib.Path(path)
    if path.suffix.lower() != VIDEO_SUFFIX:
        raise RenderError(f"video file {str(path)!r} must end with {VIDEO_SUFFIX} (H.264 in an MP4 container)")
    if path.is_dir():
        raise RenderError(f"video file {str(path)!r} is a folder")
    return path


def trace_fps(t: np.ndarray) -> float:
    """Samples per second of a trace (its mean spacing; the control tick makes single gaps uneven)."""
    if len(t) < 2 or not t[-1] > t[0]:
        return 10.0  # One sample: any rate shows it; MatchConfig.trace_hz's default.
    rate = (len(t) - 1) / float(t[-1] - t[0])
    # Samples fall on control ticks (8 ms), so the mean spacing of a 10 Hz trace reads 9.99:
    # snap to the nearest half hertz when that is within 1 %.
    nice = round(rate * 2) / 2
    return nice if nice > 0 and abs(rate - nice) <= 0.01 * nice else round(rate, 3)


def frame_indices(t: np.ndarray, fps: float | None) -> np.ndarray:
    """Which trace samples become frames: all of them at the trace's own rate; the nearest in time at another."""
    if fps is None or len(t) < 2:
        return np.arange(len(t))
    times = t[0] + np.arange(int(math.floor((t[-1] - t[0]) * fps + 1e-9)) + 1) / fps
    after = np.clip(np.searchsorted(t, times), 1, len(t) - 1)
    before = after - 1
    return np.where(np.abs(t[after] - times) < np.abs(times - t[before]), after, before)



# --- Encoding -----------------------------------------------------------------------------------

class _Encoder:
    """Raw RGB frames in, an H.264 MP4 out, through imageio-ffmpeg's bundled ffmpeg."""

    def __init__(self, path: pathlib.Path, size: tuple[int, int], fps: float):
        import imageio_ffmpeg

        self._writer = imageio_ffmpeg.write_frames(
                str(path), size, fps=fps, codec=_CODEC, pix_fmt_in="rgb24", pix_fmt_out=_PIXEL_FORMAT,
                quality=None, macro_block_size=2, ffmpeg_log_level="error", output_params=list(_ENCODER_OPTIONS))
        self._writer.send(None)  # Starts ffmpeg.

    def write(self, frame: np.ndarray) -> None:
        self._writer.send(np.ascontiguousarray(frame))

    def close(self) -> None:
        self._writer.close()  # Waits for ffmpeg to finish the file.


# --- The whole video ----------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class VideoInfo:
    """What `render_video` wrote: the file, its frame count, size and rate, and the wall time it took."""

    path: pathlib.Path
    frames: int
    width: int
    height: int
    fps: float
    wall_s: float


class _HeadView:
    """One robot's head camera replayed, with its ball detector."""

    def __init__(self, world, robot: str):
        from perception.detector import BallDetector
        from render.head_cameras import HeadCameras

        self.name = robot
        body = world.robot_model  # Its head camera's name and image size (models.robot.RobotModel).
        self.camera = robot + "/" + body.camera
        # The cheap settings the match's robots see with.
        self.cameras = HeadCameras(world.model, [self.camera], body.camera_width, body.camera_height)
        self.detector = BallDetector()
        self.team_colour = replay.TEAM_COLOURS.get(robot.split("/")[0], _WHITE)

    def draw(self, image: np.ndarray, data: mujoco.MjData) -> None:
        head = self.cameras.render(data, self.camera)
        draw_head_inset(image, head, self.detector.detect(head), self.name, self.team_colour)

    def close(self) -> None:
        self.cameras.close()


def render_video(run_dir, out_path=None, camera: str = DEFAULT_CAMERA, size: tuple[int, int] = DEFAULT_SIZE,
                 fps: float | None = None, head: str | None = None, progress: bool = False) -> VideoInfo:
    """Render run `run_dir`'s trace to an H.264 MP4 at `out_path` (default DIR/match.mp4).

    Args:
        run_dir: the --out folder of `switchsim run` (summary.json and trace.npz).
        out_path: the video file (.mp4); its folder is created.
        camera: "broadcast" (the stand's view) or "top" (straight down).
        size: (width, height) in pixels, both even.
        fps: frames per game second; None: the trace's rate, one frame per sample.
        head: a robot name ("blue/2") whose head-camera view goes in a corner.
        progress: a tqdm progress bar over the frames.

    Raises:
        RenderError: a missing or malformed run, or a bad option (named).
        render.head_cameras.HeadCameraError: no OpenGL context could be made.
    """
    start = time.perf_counter()
    if camera not in CAMERAS:
        raise RenderError(f"camera {camera!r} is not one of {', '.join(CAMERAS)}")
    check_size(size)
    size = (int(size[0]), int(size[1]))
    if fps is not None and not (math.isfinite(fps) and 0 < fps <= 240):
        raise RenderError(f"fps={fps!r} must be a number in (0, 240]")
    run = replay.load_run(run_dir)
    out = check_out_path(out_path if out_path is not None else run.path / "match.mp4")
    if head is not None and head not in run.robots:
        raise RenderError(f"--head {head!r} is not a robot of this run; robots: {', '.join(run.robots)}")
    trace = run.trace
    indices = frame_indices(trace["t"], fps)
    rate = trace_fps(trace["t"]) if fps is None else float(fps)
    goals = replay.goal_times(run)

    from render.head_cameras import HeadCameras

    world = replay.compose_world(run)
    data = mujoco.MjData(world.model)
    width, height = size
    # Broadcast cameras first: its GL context is made before a head view lowers the model's quality further.
    scene = HeadCameras(world.model, [camera], width, height)
    head_view = _HeadView(world, head) if head is not None else None
    out.parent.mkdir(parents=True, exist_ok=True)
    partial = out.with_name(out.stem + ".partial" + VIDEO_SUFFIX)
    encoder = None
    try:
        encoder = _Encoder(partial, size, rate)
        replay.show_state(world, data, trace["qpos"][indices[0]])
        view = CameraView.of(world.model, data, camera, width, height)  # A fixed camera: one pose for all frames.
        frames = np.empty((height, width, 3), dtype=np.uint8)
        for k in _progress(indices, progress):
            replay.show_state(world, data, trace["qpos"][k])
            scene.render(data, camera, out=frames)
            draw_overlays(frames, view, trace, int(k), _recent_goal(goals, float(trace["t"][k])))
            if head_view is not None:
                head_view.draw(frames, data)
            encoder.write(frames)
        encoder.close()
        encoder = None
        os.replace(partial, out)
    finally:
        if encoder is not None:
            try:
                encoder.close()
            except Exception:  # ffmpeg already gone: the original error matters more.
                pass
        partial.unlink(missing_ok=True)
        scene.close()
        if head_view is not None:
            head_view.close()
    return VideoInfo(path=out, frames=len(indices), width=width, height=height, fps=rate,
                     wall_s=time.perf_counter() - start)


def _progress(indices: np.ndarray, enabled: bool):
    if not enabled:
        return indices
    from tqdm import tqdm

    return tqdm(indices, unit="frame", desc="video", leave=False)
