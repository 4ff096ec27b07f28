"""Scenarios: validated before the match; the paper's held-robots test; a killed striker is replaced."""

import pathlib

import pytest

from coordination.roles import Role
from switchsim import cli, match, scenario
from switchsim.bench.roles import PLAIN

SCENARIOS = pathlib.Path(__file__).resolve().parents[2] / "scenarios"


def _parse(text):
    return scenario.parse(scenario.cfg.tomllib.loads(text))


@pytest.mark.parametrize("text,fragment", [
    ('[[action]]\nt = 1\ndo = "jump"\n', "do='jump'"),
    ('[[action]]\nt = 1\ndo = "hold"\nrobot = "blue/7"\n', "robot='blue/7'"),
    ('[[action]]\nt = 1\ndo = "hold"\nrobot = "red/2"\n', "robot='red/2'"),
    ('[[action]]\nt = 2\ndo = "end"\n[[action]]\nt = 1\ndo = "end"\n', "before the previous"),
    ('[[action]]\nt = 1\ndo = "place_ball"\nx = 0\n', "missing y"),
    ('[[action]]\nt = 1\ndo = "kill"\nrobot = "blue/2"\nspeed = 3\n', "unknown field(s) speed"),
    ('[[action]]\nt = 1\ndo = "radio"\nloss = 2.0\n', "loss"),
    ('[match]\nminutes = 0.1\n[[action]]\nt = 60\ndo = "end"\n', "after the match's end"),
])
def test_bad_scenarios_are_named(text, fragment):
    with pytest.raises(scenario.ScenarioError) as e:
        _parse(text)
    assert fragment in str(e.value)


def test_bad_scenario_file_exits_2(tmp_path, capsys):
    p = tmp_path / "bad.toml"
    p.write_text('[[action]]\nt = 1\ndo = "fly"\n')
    with pytest.raises(SystemExit) as e:
        cli.main(["scenario", str(p), "--out", str(tmp_path / "o")])
    assert e.value.code == 2 and "fly" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_shipped_scenarios_are_valid():
    files = sorted(SCENARIOS.glob("*.toml"))
    assert files
    for f in files:
        scenario.load(f)


def _strikers(m):
    return [m.names[i] for i, a in enumerate(m.actions) if a is not None and a.role == Role.STRIKER]


def test_held_robots_striker_follows_the_ball():
    sc = _parse("""
[match]
minutes = 0.5
perception = "global"
[[action]]
t = 0
do = "hold"
robot = "blue/2"
[[action]]
t = 0
do = "hold"
robot = "blue/3"
[[action]]
t = 0
do = "hold"
robot = "blue/4"
[[action]]
t = 0
do = "place_ball"
x = -0.15
y = 0.0
""")
    m = match.Match(sc.config, scenario=sc)
    m.play(3.0)
    assert _strikers(m) == ["blue/2"]
    # Held: the trunk has not moved although the legs were driven.
    assert abs(m.data.xpos[m.robots[1].trunk_body_id, 0] - (-0.43)) < 0.02
    m.place_ball(-0.93, 0.81)  # In front of blue/3.
    m.play(3.0)
    assert _strikers(m) == ["blue/3"]


@pytest.mark.parametrize("plain", [False, True], ids=["defaults", "plain-switch"])
def test_killed_striker_is_replaced(plain):
    """A dead striker falls silent: its teammates drop its row after `teammate_timeout` and one
    of them takes over, within a message round or two (and `confirm_s`) of that. The plain
    switch's 1.5-s timeout hands over within 2 s; the defaults' 4-s one (chosen for a bursty
    radio, docs/coordination.md) takes about 4.3 s."""
    cfg = scenario.cfg.Config().replace(match={"minutes": 1, "perception": "global"},
                                        coordination=PLAIN if plain else {})
    m = match.Match(cfg)
    m.play(3.0)
    (striker,) = _strikers(m)
    m.kill(m.names.index(striker))
    coord = cfg.coordination
    limit = 2.0 if plain else coord.teammate_timeout + coord.confirm_s + 0.5
    m.play(limit)
    alive = _strikers(m)
    assert len(alive) == 1 and alive[0] != striker
