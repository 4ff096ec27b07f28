"""Videos of a run: the projection, the frames that come out (count, size, H.264, yuv420p, faststart), the CLI."""

from __future__ import annotations

import argparse
import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import imageio_ffmpeg  # noqa: E402
import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from arena import composer  # noqa: E402
from perception.detector import BallDetector  # noqa: E402
from render import replay, video  # noqa: E402
from render.head_cameras import HeadCameras  # noqa: E402
from switchsim import cli, config, match  # noqa: E402

_SHORT = {"minutes": 0.05, "perception": "global"}  # 3 game seconds, no images: ~1 s.


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    """A tiny match with both teams (2 robots each), 10 Hz trace: about 30 samples."""
    out = tmp_path_factory.mktemp("run")
    cfg = config.Config().replace(match={**_SHORT, "team_size": 2, "opponents": "static"})
    summary = match.run(cfg, out)
    assert summary["complete"]
    return out


def _decode(path):
    """(metadata, frames as (H, W, 3) uint8 arrays) of a video file."""
    reader = imageio_ffmpeg.read_frames(str(path))
    meta = next(reader)
    width, height = meta["size"]
    frames = [np.frombuffer(f, np.uint8).reshape(height, width, 3) for f in reader]
    return meta, frames


# --- Projection ---------------------------------------------------------------------------------

def test_project_known_points():
    # A camera 10 m up looking straight down (MuJoCo's identity: looks along -z, image x = world x,
    # image up = world y), fovy 90°, 200 × 100 px: f = 50 px, optical axis at pixel (99.5, 49.5).
    args = (np.array([0.0, 0.0, 10.0]), np.eye(3), 90.0, 200, 100)
    assert video.project([0.0, 0.0, 0.0], *args) == pytest.approx([99.5, 49.5])
    pixels = video.project([[1.0, 2.0, 0.0], [-2.0, 0.0, 5.0], [0.0, 0.0, 11.0]], *args)
    assert pixels[0] == pytest.approx([99.5 + 50 * 0.1, 49.5 - 50 * 0.2])  # +y is up in the picture.
    assert pixels[1] == pytest.approx([99.5 - 50 * 2 / 5, 49.5])  # Nearer: farther from the centre.
    assert np.all(np.isnan(pixels[2]))  # Behind the camera.


def test_projection_finds_the_rendered_ball():
    """The top camera's projection of the ball's centre lands on the orange blob it renders."""
    world = composer.compose(blue=1, red=0)
    data = mujoco.MjData(world.model)
    world.reset_to_kickoff(data)
    width, height = 640, 360
    with HeadCameras(world.model, ["top"], width, height) as cameras:
        for x, y in ((1.0, 0.5), (-1.8, -1.1)):
            world.place_ball(data, x, y)
            mujoco.mj_forward(world.model, data)
            detection = BallDetector().detect(cameras.render(data, "top"))
            assert detection is not None
            view = video.CameraView.of(world.model, data, "top", width, height)
            u, v = view.project(world.ball_position(data))
            assert math.hypot(u - detection.u, v - detection.v) < 1.0, (u, v, detection)


def test_frame_rate_and_frame_choice():
    t = np.array([0.0, 0.104, 0.2, 0.304, 0.4])  # A 10 Hz trace on 8 ms control ticks.
    assert video.trace_fps(t) == 10.0
    assert list(video.frame_indices(t, None)) == [0, 1, 2, 3, 4]
    assert list(video.frame_indices(t, 5.0)) == [0, 2, 4]  # Nearest sample to 0, 0.2, 0.4 s.
    assert list(video.frame_indices(t, 20.0))[:3] == [0, 0, 1]
    assert video.parse_size("320x180") == (320, 180)
    for bad in ("320", "321x180", "axb", "8x8"):
        with pytest.raises(replay.RenderError):
            video.parse_size(bad)


# --- The video ----------------------------------------------------------------------------------

def test_video_decodes_to_every_sample(run_dir, tmp_path):
    out = tmp_path / "clip.mp4"
    info = video.render_video(run_dir, out, size=(320, 180), head="blue/2")
    samples = len(np.load(run_dir / "trace.npz")["t"])
    meta, frames = _decode(out)
    assert info.frames == samples == len(frames) > 20
    assert meta["size"] == (320, 180) and frames[0].shape == (180, 320, 3)
    assert meta["codec"] == "h264" and meta["pix_fmt"].startswith("yuv420p")
    assert meta["fps"] == pytest.approx(10.0)
    data = out.read_bytes()
    assert data.index(b"moov") < data.index(b"mdat")  # faststart: the index comes first.
    assert not list(tmp_path.glob("*.partial.mp4"))
    assert frames[5].std() > 10  # A picture, not a blank.


def test_top_camera_and_lower_fps(run_dir, tmp_path):
    info = video.render_video(run_dir, tmp_path / "top.mp4", camera="top", size=(160, 90), fps=5.0)
    t = np.load(run_dir / "trace.npz")["t"]
    meta, frames = _decode(info.path)
    assert len(frames) == info.frames == math.floor((t[-1] - t[0]) * 5.0 + 1e-9) + 1
    assert meta["fps"] == pytest.approx(5.0)


def test_bad_inputs_are_named(run_dir, tmp_path):
    with pytest.raises(replay.RenderError, match="does not exist"):
        video.render_video(tmp_path / "missing")
    (tmp_path / "empty").mkdir()
    with pytest.raises(replay.RenderError, match="summary.json"):
        video.render_video(tmp_path / "empty")
    with pytest.raises(replay.RenderError, match="red/4"):
        video.render_video(run_dir, tmp_path / "x.mp4", head="red/4")
    with pytest.raises(replay.RenderError, match="camera"):
        video.render_video(run_dir, tmp_path / "x.mp4", camera="side")
    with pytest.raises(replay.RenderError, match=".mp4"):
        video.render_video(run_dir, tmp_path / "x.avi")


# --- Command line -------------------------------------------------------------------------------

@pytest.mark.parametrize("extra", [["--size", "641x360"], ["--head", "blue/7"], ["--out", "x.webm"],
                                   ["--fps", "-3"], ["--camera", "side"]])
def test_cli_render_bad_options_exit_2(run_dir, extra):
    with pytest.raises(SystemExit) as e:
        cli.main(["render", str(run_dir), "--quiet", *extra])
    assert e.value.code == 2


def test_cli_render_missing_run_exits_2(tmp_path, capsys):
    (tmp_path / "no_trace").mkdir()
    (tmp_path / "no_trace" / "summary.json").write_text("{}")
    for folder, fragment in ((tmp_path / "nowhere", "does not exist"), (tmp_path / "no_trace", "trace.npz")):
        with pytest.raises(SystemExit) as e:
            cli.main(["render", str(folder)])
        assert e.value.code == 2
        assert fragment in capsys.readouterr().err


def test_cli_render(run_dir, tmp_path):
    out = tmp_path / "cli.mp4"
    assert cli.main(["render", str(run_dir), "--out", str(out), "--size", "160x90", "--quiet"]) == 0
    assert len(_decode(out)[1]) == len(np.load(run_dir / "trace.npz")["t"])


def test_cli_run_with_video_records_25_hz(tmp_path):
    out, clip = tmp_path / "run", tmp_path / "v" / "match.mp4"
    argv = ["run", "--minutes", "0.02", "--perception", "global", "--team-size", "2", "--out", str(out),
            "--video", str(clip), "--quiet"]
    assert cli.main(argv) == 0
    t = np.load(out / "trace.npz")["t"]
    assert np.median(np.diff(t)) == pytest.approx(1 / video.VIDEO_TRACE_HZ, abs=0.005)
    meta, frames = _decode(clip)
    assert len(frames) == len(t) and meta["fps"] == pytest.approx(25.0)


def test_cli_run_bad_video_name_exits_2_before_playing(tmp_path):
    with pytest.raises(SystemExit) as e:
        cli.main(["run", "--minutes", "0.02", "--out", str(tmp_path / "r"), "--video", str(tmp_path / "v.avi")])
    assert e.value.code == 2
    assert not (tmp_path / "r").exists()


def test_trace_hz_from_the_file_wins(tmp_path):
    file = tmp_path / "c.toml"
    file.write_text("[match]\ntrace_hz = 5.0\n")
    assert cli._trace_hz_in_file(argparse.Namespace(config=str(file)))
    file.write_text("[match]\nseed = 2\n")
    assert not cli._trace_hz_in_file(argparse.Namespace(config=str(file)))
    assert not cli._trace_hz_in_file(argparse.Namespace(config=None))


def test_the_estimated_pose_is_drawn_beside_the_true_one():
    """A robot's own estimate (the trace's `pose_estimates`) gets a ring in its team's colour where
    it believes it stands, joined to its true position; an unknown estimate draws nothing."""
    from render.overlays import CameraView, draw_overlays
    from render.replay import TEAM_COLOURS

    view = CameraView(np.array([0.0, 0.0, 10.0]), np.eye(3), 90.0, 400, 200)  # f = 100 px, 0.1 m = 1 px.
    trace = {"robots": np.array(["blue/2"]), "poses": np.array([[[0.0, 0.0, 0.0]]]),
             "roles": np.zeros((1, 1)), "targets": np.full((1, 1, 3), np.nan), "ball": np.array([[9.0, 9.0, 0.0]]),
             "t": np.zeros(1), "score": np.zeros((1, 2)), "pose_estimates": np.array([[[3.0, -1.0, math.pi / 2]]])}
    image = np.zeros((200, 400, 3), np.uint8)
    draw_overlays(image, view, trace, 0)
    blue = np.all(image == TEAM_COLOURS["blue"], axis=2)
    est_u, est_v = view.project([3.0, -1.0, 0.0])
    rows, cols = np.nonzero(blue)
    assert len(rows) > 20
    # The ring sits at the estimate, not at the true pose (0, 0) -> pixel (199.5, 99.5).
    near = np.hypot(cols - est_u, rows - est_v) <= 8
    assert near.sum() >= 10
    # The line to the true position (drawn anti-aliased): lit pixels halfway between the two, below
    # the robot's label.
    mid_u, mid_v = (int(round(c)) for c in view.project([1.5, -0.5, 0.0]))
    assert image[mid_v - 2:mid_v + 3, mid_u - 2:mid_u + 3].max() > 60
    unknown = dict(trace, pose_estimates=np.full((1, 1, 3), np.nan))
    image2 = np.zeros((200, 400, 3), np.uint8)
    draw_overlays(image2, view, unknown, 0)
    assert not np.any(np.all(image2 == TEAM_COLOURS["blue"], axis=2)[60:140, 200:300])
