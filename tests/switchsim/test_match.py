"""A short headless match writes its outputs, is deterministic, and its referee counts a goal."""

import json

import numpy as np
import pytest

from switchsim import config, match, outputs


def _cfg(**m):
    return config.Config().replace(match={"minutes": 0.05, "perception": "global", **m})


def test_run_writes_the_three_outputs(tmp_path):
    summary = match.run(_cfg(), out_dir=tmp_path)
    assert summary["complete"] is True
    on_disk = json.loads((tmp_path / outputs.SUMMARY).read_text())
    assert on_disk["complete"] is True and on_disk["config"]["match"]["seed"] == 0
    assert on_disk["versions"]["mujoco"]
    events = [json.loads(line) for line in (tmp_path / outputs.EVENTS).read_text().splitlines()]
    assert events[0]["type"] == "kickoff" and all("t" in e for e in events)
    trace = np.load(tmp_path / outputs.TRACE)
    assert trace["qpos"].shape[0] == trace["t"].shape[0] > 0
    assert trace["poses"].shape[1:] == (4, 3)
    assert summary["real_time_factor"] > 0


def test_same_seed_same_match():
    a = match.Match(_cfg(seed=3))
    b = match.Match(_cfg(seed=3))
    a.play(1.0)
    b.play(1.0)
    assert np.array_equal(a.data.qpos, b.data.qpos)


def test_ball_rolled_into_goal_is_counted():
    m = match.Match(_cfg())
    # The test rolls the ball (a referee-style placement with a velocity) at the yellow goal.
    m.place_ball(2.3, 0.0)
    m.data.qvel[m.world.ball_qvel] = 2.0
    while m.score["blue"] == 0 and m.data.time < 2.0:
        m.tick()
    assert m.score["blue"] == 1
    goals = m.events.of_type("goal")
    assert goals and goals[0]["team"] == "blue"
    # Paper rules: the ball went back to the centre, at once.
    assert m.events.of_type("ball_to_centre")[0]["t"] == goals[0]["t"]
    assert np.hypot(*m.world.ball_position(m.data)[:2]) < 0.05


@pytest.mark.slow
def test_striker_scores_within_a_few_minutes_without_opponents():
    m = match.Match(config.Config().replace(match={"minutes": 3, "perception": "global", "seed": 1}))
    # Played in 5-s pieces and stopped at the first goal: the claim is "a goal within 3 minutes".
    while m.data.time < m.config.match.duration_s and m.score["blue"] == 0:
        m.play(5.0)
    assert m.score["blue"] >= 1, m.events.of_type("ball_out")


def test_dump_camera_writes_pngs(tmp_path):
    cfg = config.Config().replace(match={"minutes": 0.03, "perception": "camera"})
    match.run(cfg, dump_camera=tmp_path / "frames")
    pngs = sorted((tmp_path / "frames" / "blue-2").glob("*.png"))
    assert pngs and pngs[0].stat().st_size > 0


def test_threaded_cameras_give_the_same_match_every_time():
    """Rendering on a worker thread must not let thread timing into the match."""
    cfg = config.Config().replace(match={"perception": "camera", "seed": 5})
    runs = []
    for _ in range(2):
        m = match.Match(cfg)
        m.play(1.0)
        runs.append((m.data.qpos.copy(), m.stats.frames, list(m.stats.detection_errors)))
        m.close()
    np.testing.assert_array_equal(runs[0][0], runs[1][0])
    assert runs[0][1:] == runs[1][1:]
    assert runs[0][1] > 0  # Frames did reach the brains.
