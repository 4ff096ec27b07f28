"""The same seed plays the same match, bit for bit, as on the commit the hashes below came from.

A guard for refactoring the match loop: the final `qpos`, every trace array,
every event, the role switches and the summary's figures of a few 20-second
matches are hashed and compared with hashes recorded before the refactoring.

The expected hashes were first recorded on commit 69d4b77 (before issue 17's
match split), and the split was shown to leave every one of them unchanged.
They were re-recorded once since, on purpose, when this round's changes of
play landed together: the role-quality fixes of issue 13 (team-ball distance,
refuted ball beliefs, gated fusion, the near-first head scan), the ERS-7
camera model, colour tables and body sensors of issue 15 (with the attitude
estimator chosen by its sweep), and the radio counters `dropped_left` and
`in_flight` in the summary (issue 18). They were re-recorded a second time
for issue 17's robot interface, which changes play slightly on purpose in two
ways: the controllers clip to the joint limits read from the compiled MJCF
(`arena.body.joint_limits`) instead of a degree-exact copy, which differs from
the MJCF's six-digit radians by up to 1e-5 rad; and a brain's joint readings
come from the MJCF `jointpos` sensors, computed with the accelerometer and the
body poses at the start of the last physics step, instead of the `qpos` after
it (up to 0.016 rad apart over a trot, 2 ms of motion). The limits alone
already altered the `global` case's hashes. The other commits of that change
(render settings moved out of the robot's file, `Team` values, `[match] robot`,
one name per meaning, `kickoff_placements`) were checked to leave the `global`
and `global-physics-thread` hashes as they were.

They were re-recorded a third time, once, after session 5's changes of play
had all landed together: kicks and the choosing striker (issue 16), the get-up
from every side, the contact values and no referee stand-up (issue 16), camera
localisation by default under camera perception and the trace's estimated
poses (issue 14), the camera model's noise pool and the rebuilt colour tables
(issue 15), and the roles' second round (issue 13: the centring head tracker,
search glances, given-up team-ball spots, supersession). Every refactoring
commit of that session (the physics settings at their defaults, the session
and physics-options modules) left the hashes of its parent unchanged.

They were re-recorded a fourth time, once, after session 6's changes of play
had all landed together: the roles' defaults chosen by their sweeps (issue 13:
`teammate_timeout` 4 s, heard rows standing as sent, the striker claim,
`confirm_s` 0.25 s), the faster push kick and the striker's kick range, settle
and smoothed spot test (issue 16), and localisation's one-landmark resetting,
glances when the evidence is low, and teammates' balls weighed by their pose
uncertainty (issue 14). The session's speed-ups (the team's body sensors in one
read, the walk's and head tracker's arithmetic, the shared YUV conversion) and
the split of `coordination/world_model.py` left their parents' hashes unchanged.

A branch that changes play on purpose (a new skill, a retuned walk, another
allocation) must update them, and say in its commit message why the match
changed. Print the current ones with
`SWITCHSIM_PRINT_FINGERPRINTS=1 python -m pytest tests/switchsim/test_same_match.py -s -m ''`.
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib

import numpy as np
import pytest

from switchsim import config, match, scenario

SCENARIOS = pathlib.Path(__file__).resolve().parents[2] / "scenarios"
SECONDS = 20.0


def _digest(*parts: bytes) -> str:
    h = hashlib.sha256()
    for p in parts:
        h.update(p)
    return h.hexdigest()[:16]


def _array_digest(a: np.ndarray) -> str:
    a = np.ascontiguousarray(a)
    return _digest(str(a.dtype).encode(), str(a.shape).encode(), a.tobytes())


def _fingerprint(m: match.Match) -> dict[str, str]:
    arrays = m.trace.arrays(m.names)
    summary = m.summary()
    out = {"qpos": _array_digest(m.data.qpos), "time": repr(float(m.data.time))}
    for name in sorted(arrays):
        out[f"trace.{name}"] = _array_digest(arrays[name])
    out["events"] = _digest(json.dumps(m.events.events, sort_keys=True, default=repr).encode())
    out["role_switches"] = json.dumps(summary["role_switches"], sort_keys=True)
    out["summary"] = _digest(json.dumps(summary, sort_keys=True, default=repr).encode())
    return out


def _config(**match_keys) -> config.Config:
    return config.Config().replace(match={"seed": 4, "minutes": SECONDS / 60.0, **match_keys})


def _boxes(**match_keys) -> scenario.Scenario:
    """scenarios/boxes.toml cut to 20 s: three held robots, the ball put in front of each in turn."""
    values = scenario.cfg.read_toml(SCENARIOS / "boxes.toml", "scenario", scenario.ScenarioError)
    values["match"] = {**values["match"], "seed": 4, "minutes": SECONDS / 60.0, **match_keys}
    actions = [dict(a) for a in values["action"] if a["do"] != "end"]
    for a in actions:
        a["t"] = a["t"] / 3.0  # 0, 6.67, 13.33 s.
    values["action"] = actions
    return scenario.parse(values, "boxes (20 s)")


def _every_verb() -> scenario.Scenario:
    """Every scenario verb, in an 18-s match under league rules (so penalties are applied): also a ball
    out and an illegal defender (blue/2 put in its own penalty area), so the referee's rulings are played."""
    return scenario.parse({
        "match": {"seed": 4, "minutes": SECONDS / 60.0, "perception": "global", "rules": "league"},
        "action": [
            {"t": 0.0, "do": "hold", "robot": "blue/3"},
            {"t": 2.0, "do": "place_ball", "x": 0.8, "y": 0.4},
            {"t": 3.0, "do": "radio", "loss": 0.2, "latency_s": 0.05},
            {"t": 4.0, "do": "place_robot", "robot": "blue/3", "x": 0.5, "y": -0.5, "heading": 1.0},
            {"t": 6.0, "do": "penalise", "robot": "blue/2", "duration": 5.0},
            {"t": 9.0, "do": "release", "robot": "blue/3"},
            {"t": 10.0, "do": "kill", "robot": "blue/4"},
            {"t": 12.0, "do": "place_ball", "x": 0.5, "y": 1.9},  # Over the side line: ball out.
            {"t": 13.0, "do": "place_robot", "robot": "blue/2", "x": -2.4, "y": 0.3, "heading": 0.0},
            {"t": 18.0, "do": "end"},
        ]}, "every verb")


def _play_match(cfg: config.Config) -> dict[str, str]:
    m = match.Match(cfg)
    try:
        m.play()
    finally:
        m.close()
    return _fingerprint(m)


def _play_scenario(sc: scenario.Scenario) -> dict[str, str]:
    m = match.Match(sc.config, scenario=sc)
    try:
        m.play()
    finally:
        m.close()
    return _fingerprint(m)


CASES = {
    "global": lambda: _play_match(_config(perception="global")),
    "camera": lambda: _play_match(_config(perception="camera")),
    "global-physics-thread": lambda: _play_match(_config(perception="global", physics_thread=True)),
    "4v4-league": lambda: _play_match(_config(perception="global", opponents="switch", rules="league")),
    "boxes-camera": lambda: _play_scenario(_boxes()),
    "boxes-camera-physics-thread": lambda: _play_scenario(_boxes(physics_thread=True)),
    "every-verb": lambda: _play_scenario(_every_verb()),
}

# Recorded after session 6's changes of play (see the module docstring).
EXPECTED: dict[str, dict[str, str]] = {
    'global': {
        "qpos": "2e8c97e7021594a5",
        "time": "19.999999999999794",
        "trace.ball": "16c20e9a979dd706",
        "trace.ball_estimates": "ea88be48646b6c83",
        "trace.pose_estimates": "1b8f7074ba4adf9c",
        "trace.pose_std": "52b8d180afd64a90",
        "trace.poses": "a3e13ad2428e3492",
        "trace.qpos": "b968e582b25690f5",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "66773f88a4dba7e6",
        "trace.score": "687ed28952923ea1",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "c1ec457c727780e0",
        "events": "316ae0f5edccfbc3",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 1, \"blue/3\": 1, \"blue/4\": 2}",
        "summary": "6bc0c662bc15a822"
    },
    'camera': {
        "qpos": "25ae1d8c37d63ab6",
        "time": "19.999999999999794",
        "trace.ball": "42a8745b6829d0e8",
        "trace.ball_estimates": "8d805748b63c9379",
        "trace.pose_estimates": "ed6d93208bce6a03",
        "trace.pose_std": "30ce2565ff9adcab",
        "trace.poses": "0d7d90682d6c232c",
        "trace.qpos": "415d244df7d61a35",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "c1f5f378e25f8e97",
        "trace.score": "447ba29ac23edf57",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "938e9200bdb66442",
        "events": "08b6b24c2a7b53da",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 2, \"blue/3\": 2, \"blue/4\": 3}",
        "summary": "ad9640395eb4e6be"
    },
    'global-physics-thread': {
        "qpos": "27e26d3e7a112362",
        "time": "19.999999999999794",
        "trace.ball": "2a7b19c34886666e",
        "trace.ball_estimates": "8ba72b36768c70fd",
        "trace.pose_estimates": "62aff23bba0c5509",
        "trace.pose_std": "52b8d180afd64a90",
        "trace.poses": "6b830cf7cc0ff98e",
        "trace.qpos": "b25153b7d0f224f3",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "d412678c01a47631",
        "trace.score": "f0e3706844bb810c",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "a254e656297baadd",
        "events": "9dbf5e7cf58a2893",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 0, \"blue/3\": 1, \"blue/4\": 1}",
        "summary": "31ba035b6614be46"
    },
    '4v4-league': {
        "qpos": "05de66634d35cfd1",
        "time": "19.999999999999794",
        "trace.ball": "665da2e939653aab",
        "trace.ball_estimates": "13dce1fe956ceb7d",
        "trace.pose_estimates": "ac05e64d5aab784b",
        "trace.pose_std": "48e1ce29dbfe1056",
        "trace.poses": "678e04c69d25d729",
        "trace.qpos": "50b4405a6ad39b8f",
        "trace.robots": "365e8eca2faa7c04",
        "trace.roles": "55f4974f82e8d275",
        "trace.score": "f0e3706844bb810c",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "a120eab791c2ac96",
        "events": "3f14144c496fbfdf",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 1, \"blue/3\": 2, \"blue/4\": 2, \"red/1\": 0, \"red/2\": 1, \"red/3\": 2, \"red/4\": 1}",
        "summary": "06974755fef91ce8"
    },
    'boxes-camera': {
        "qpos": "7f3666702f920df3",
        "time": "19.999999999999794",
        "trace.ball": "e118cda954876a1f",
        "trace.ball_estimates": "30f9da3e9e372cab",
        "trace.pose_estimates": "5124de77981a27fa",
        "trace.pose_std": "a9b747b66091654b",
        "trace.poses": "4b1178633a3600eb",
        "trace.qpos": "2b067f63c9bebd41",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "5db862fea2b874b8",
        "trace.score": "f0e3706844bb810c",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "65f840153e293eaf",
        "events": "572c13a13e982a7b",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 6, \"blue/3\": 4, \"blue/4\": 4}",
        "summary": "545a80c64097cc7a"
    },
    'boxes-camera-physics-thread': {
        "qpos": "ec8996c607e6237f",
        "time": "19.999999999999794",
        "trace.ball": "edcedabe36939ae7",
        "trace.ball_estimates": "6b52b78992a043d6",
        "trace.pose_estimates": "131db430e1a6198f",
        "trace.pose_std": "b25ccc523ed246cd",
        "trace.poses": "d191273efb4fcd0a",
        "trace.qpos": "2f2a340e45662f9e",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "89243fd990119828",
        "trace.score": "f0e3706844bb810c",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "81b3bb6fc4518707",
        "events": "3152be13298f8296",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 7, \"blue/3\": 9, \"blue/4\": 5}",
        "summary": "57168cae3278e0da"
    },
    'every-verb': {
        "qpos": "a16778e6b01427ca",
        "time": "18.016000000000894",
        "trace.ball": "452a5637a0c07ea7",
        "trace.ball_estimates": "aa16accebbadb8a8",
        "trace.pose_estimates": "057644aaa0013abd",
        "trace.pose_std": "02ef3e14243e8b2c",
        "trace.poses": "7524a66d6262288d",
        "trace.qpos": "2a807a8c2ccaa6ca",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "6c1516dac1d6b646",
        "trace.score": "73db09f2d47a2ac8",
        "trace.t": "cd36300ffd557442",
        "trace.targets": "7765290c339754ba",
        "events": "a4403cd531f64671",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 3, \"blue/3\": 5, \"blue/4\": 1}",
        "summary": "a95eb620a08f9a99"
    },
}


@pytest.mark.parametrize("case", [pytest.param(c, marks=() if c == "global" else pytest.mark.slow)
                                  for c in CASES])
def test_same_match_as_before(case):
    got = CASES[case]()
    if os.environ.get("SWITCHSIM_PRINT_FINGERPRINTS"):
        print(f"\n    {case!r}: {json.dumps(got, indent=8)},")
    assert got == EXPECTED[case]
