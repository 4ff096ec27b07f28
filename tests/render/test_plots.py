"""Plots: a run's role timeline and heat map are written, goals are found, box plots per metric, CLI errors."""

from __future__ import annotations

import os
import pathlib

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from render import plots, replay  # noqa: E402
from switchsim import cli, config, match  # noqa: E402

_PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    cfg = config.Config().replace(match={"minutes": 0.05, "perception": "global"})
    assert match.run(cfg, out)["complete"]
    return out


def _is_png(path: pathlib.Path) -> bool:
    return path.is_file() and path.stat().st_size > 5000 and path.read_bytes()[:8] == _PNG


def test_plot_run_writes_timeline_and_heatmap(run_dir, tmp_path):
    paths = plots.plot_run(run_dir, tmp_path / "p")
    assert [p.name for p in paths] == [plots.TIMELINE_PNG, plots.HEATMAP_PNG]
    assert all(_is_png(p) for p in paths)
    default = plots.plot_run(run_dir)  # Default: DIR/plots.
    assert all(p.parent == run_dir / plots.DEFAULT_PLOT_DIR and _is_png(p) for p in default)


def _fake_run(tmp_path, events):
    t = np.arange(6) * 0.1
    roles = np.array([[1, 0], [1, 2], [1, 2], [1, 3], [1, 3], [1, 3]], dtype=np.int8)
    score = np.array([[0, 0], [0, 0], [1, 0], [1, 0], [1, 1], [1, 1]])
    poses = np.zeros((6, 2, 3))
    poses[:, 1, 0] = 1.0
    trace = {"t": t, "roles": roles, "score": score, "poses": poses, "robots": np.array(["blue/1", "red/2"])}
    return replay.Run(path=tmp_path, summary={}, trace=trace, events=events)


def test_goals_from_events_else_from_the_score(tmp_path):
    run = _fake_run(tmp_path, [])
    assert replay.goal_times(run) == [(pytest.approx(0.2), "blue"), (pytest.approx(0.4), "red")]
    run = _fake_run(tmp_path, [{"t": 0.17, "type": "goal", "team": "blue"}])
    assert replay.goal_times(run) == [(0.17, "blue")]


def test_role_bands_and_team_frame(tmp_path):
    run = _fake_run(tmp_path, [])
    bands = plots._role_runs(run.trace["t"], run.trace["roles"][:, 1])
    assert [(round(a, 3), round(d, 3), r) for a, d, r in bands] == [(0.0, 0.1, 0), (0.1, 0.2, 2), (0.3, 0.3, 3)]
    xy, _ = plots._team_frame_positions(run)
    assert xy[0, 1, 0] == -1.0  # Red's world +x is its own half: team-frame -x.
    assert _is_png(plots.role_timeline(run, tmp_path / "t.png"))
    assert _is_png(plots.role_heatmaps(run, tmp_path / "h.png"))


def test_box_plots_one_file_per_metric(tmp_path):
    rows = {"switch": [{"goals": {"blue": 3}, "switches": 10}, {"goals": {"blue": 4}, "switches": None}],
            "noswitch": [{"goals": {"blue": 2}, "switches": 0}, {"goals": {"blue": 3}}]}
    paths = plots.box_plots(rows, ["goals.blue", "switches"], tmp_path / "box")
    assert [p.name for p in paths] == ["box_goals_blue.png", "box_switches.png"]
    assert all(_is_png(p) for p in paths)
    with pytest.raises(ValueError, match="gols"):
        plots.box_plots(rows, ["gols"], tmp_path / "box")
    with pytest.raises(ValueError, match="not a number"):
        plots.box_plots(rows, ["goals"], tmp_path / "box")
    with pytest.raises(ValueError):
        plots.box_plots({}, ["goals.blue"], tmp_path / "box")


def test_cli_plot(run_dir, tmp_path, capsys):
    assert cli.main(["plot", str(run_dir), "--out", str(tmp_path / "cli")]) == 0
    assert plots.TIMELINE_PNG in capsys.readouterr().out
    with pytest.raises(SystemExit) as e:
        cli.main(["plot", str(tmp_path / "missing")])
    assert e.value.code == 2
    (tmp_path / "file").write_text("x")
    with pytest.raises(SystemExit) as e:
        cli.main(["plot", str(run_dir), "--out", str(tmp_path / "file")])
    assert e.value.code == 2
