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
`confirm_s` 0.25 s, its wait timing the striker's change rather than each
role offered), the faster push kick and the striker's kick range, settle
and smoothed spot test (issue 16), and localisation's one-landmark resetting,
glances when the evidence is low, and teammates' balls weighed by their pose
uncertainty (issue 14). The session's speed-ups (the team's body sensors in one
read, the walk's and head tracker's arithmetic, the shared YUV conversion) and
the split of `coordination/world_model.py` left their parents' hashes unchanged.

They were re-recorded a fifth time, once, after session 7's changes had all
landed together. One changes play on purpose, in camera perception only: the
ERS-7 camera model hands the detectors its native YUV, with the ers7 colour
tables rebuilt by `switchsim calibrate` on it (issue 15). (The lost robot's
whole-pan scan of issue 14 was merged on and then turned off by default, so
it is not in these hashes; docs/localisation.md says why.) The `global`,
`global-physics-thread`, `4v4-league` and `every-verb` cases changed in
their `summary` hash only: ball touches are now counted at every
physics step (first touch and possession; issue 13), and the summary no longer
carries the `referee_stand_ups` counter, which nothing fed. Their `qpos`,
traces, events and role switches are unchanged.

They were re-recorded a sixth time, once, after session 8's changes had all
landed together. Play changes on purpose in camera perception and in held
robots only: an ERS-7 brain's ball estimate allows for the trot's pitch error
(issue 13), a held trunk's accelerometer reads a trunk at rest and the
localiser leaves the walk's odometry out while the trunk does not move, and
the head's search times its looks from the head's arrival and gazes at a team
ball only within the pan's reach (issue 13). So `camera`, `boxes-camera`,
`boxes-camera-physics-thread` and `every-verb` (its held robot) changed. The
referee's free return spots (issue 16) left every case as it was (no 20-s
case has a return onto a taken spot), and so did the `global`,
`global-physics-thread` and `4v4-league` cases.

They were re-recorded a seventh time, once, after session 9's changes had all
landed together, and every case changed on purpose. Under camera localisation
the own ball belief moves with each correction of the pose estimate (`[match]
ball_reanchor`, issue 13); and at every perception level two options became
defaults: a clear, fresh change of striker on a sighting within 1 m skips the
`confirm_s` wait (`confirm_margin` 0.3 with `confirm_range`), and a searching
robot whose team ball has just gone starts its search over (`search_restart`,
issue 13). The session's speed-ups (the team's head aims in stacked arrays, a
cheaper filter, landmark detector and camera pose; issues 14 and 19) are
bit-identical: before the two defaults changed, `global`,
`global-physics-thread`, `4v4-league` and `every-verb` were still as recorded
in session 8.

They were re-recorded an eighth time, once, after session 11's changes had
all landed together. Play changes on purpose in camera perception only: the
landmark detector no longer reads a thin curve of goal colour (the ball's rim,
a beacon band's sliver) or a beacon's goal-coloured band as a goal (issue 14,
docs/localisation.md, "Landmark misreads"). So `camera`, `boxes-camera` and
`boxes-camera-physics-thread` changed; `global`, `global-physics-thread`,
`4v4-league` and `every-verb` are as recorded in session 9 (relayed rows and
augmented resetting are off by default, and leave them as they were).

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

# Recorded after session 11's changes (see the module docstring).
EXPECTED: dict[str, dict[str, str]] = {
    'global': {
        "qpos": "7721d10defaf9f6a",
        "time": "19.999999999999794",
        "trace.ball": "e56129692f0a6828",
        "trace.ball_estimates": "7e8291c4b2d7229d",
        "trace.pose_estimates": "7e1f21739580d671",
        "trace.pose_std": "52b8d180afd64a90",
        "trace.poses": "eb5772c00683e4c4",
        "trace.qpos": "20373a7baa50b52d",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "3fa6911b99f402ef",
        "trace.score": "f0e3706844bb810c",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "acfcc5b062314622",
        "events": "d86ae20ac7cd1847",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 0, \"blue/3\": 2, \"blue/4\": 1}",
        "summary": "15ccfd70389214d1"
    },
    'camera': {
        "qpos": "b01e1c21fd6f5ad2",
        "time": "19.999999999999794",
        "trace.ball": "ba439667a52f0397",
        "trace.ball_estimates": "3efa0f927cac7b4b",
        "trace.pose_estimates": "dc44f69b4feddc8d",
        "trace.pose_std": "bcffbc68a3bb6aa0",
        "trace.poses": "87f5e7d518bd22eb",
        "trace.qpos": "3b328d37bdc70df1",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "46bd58ace25aced6",
        "trace.score": "beb7f18c649783ad",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "40a36a83c1a72b7d",
        "events": "8a9076a8c33abc8c",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 3, \"blue/3\": 2, \"blue/4\": 3}",
        "summary": "c4d8d20b3ff9960e"
    },
    'global-physics-thread': {
        "qpos": "1a2a6744010f05f9",
        "time": "19.999999999999794",
        "trace.ball": "7dd082866b6c3f97",
        "trace.ball_estimates": "23b2ed78ab4814eb",
        "trace.pose_estimates": "2159296d16e93fb3",
        "trace.pose_std": "52b8d180afd64a90",
        "trace.poses": "95e85f71650397fe",
        "trace.qpos": "76c8bdbe55b420d1",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "98d658be84204916",
        "trace.score": "f0e3706844bb810c",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "3c5223d246e23326",
        "events": "7db7a413c724e420",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 0, \"blue/3\": 2, \"blue/4\": 1}",
        "summary": "47536b5aefd9f59c"
    },
    '4v4-league': {
        "qpos": "3b49168a65f750ad",
        "time": "19.999999999999794",
        "trace.ball": "a486834a69c374fa",
        "trace.ball_estimates": "2dbf9ea851ee0559",
        "trace.pose_estimates": "f602183b3db5513d",
        "trace.pose_std": "48e1ce29dbfe1056",
        "trace.poses": "1ce4971126585367",
        "trace.qpos": "2aae201c92477a99",
        "trace.robots": "365e8eca2faa7c04",
        "trace.roles": "dd8bb95d253d3dce",
        "trace.score": "f0e3706844bb810c",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "2c1ae8601681c0e6",
        "events": "19361fbfc47f1639",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 2, \"blue/3\": 3, \"blue/4\": 2, \"red/1\": 0, \"red/2\": 0, \"red/3\": 1, \"red/4\": 2}",
        "summary": "44a006beb69f97f2"
    },
    'boxes-camera': {
        "qpos": "9e845e120665fcac",
        "time": "19.999999999999794",
        "trace.ball": "6185d31f4d2e3a4f",
        "trace.ball_estimates": "509f1100a6315993",
        "trace.pose_estimates": "facb201fcbacc96e",
        "trace.pose_std": "323de1373d015b02",
        "trace.poses": "b678d8a6393b6536",
        "trace.qpos": "af4e8c1526ea617c",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "7886511e580f1c56",
        "trace.score": "f0e3706844bb810c",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "17549657ae28deec",
        "events": "6c570ae0fdc4f236",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 1, \"blue/3\": 3, \"blue/4\": 3}",
        "summary": "bcd1526e5a3777bd"
    },
    'boxes-camera-physics-thread': {
        "qpos": "e00badcff6fe673e",
        "time": "19.999999999999794",
        "trace.ball": "b01e23783244349f",
        "trace.ball_estimates": "2610e796890df35b",
        "trace.pose_estimates": "3f5d754fc537d8fc",
        "trace.pose_std": "394d2aef26993b70",
        "trace.poses": "58c2b8705905048f",
        "trace.qpos": "748062c1ed8e1e51",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "1df5406c872df2d9",
        "trace.score": "f0e3706844bb810c",
        "trace.t": "fdbcd88a113aa68f",
        "trace.targets": "d1105140108ac8cf",
        "events": "bb72df69382119dc",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 1, \"blue/3\": 3, \"blue/4\": 3}",
        "summary": "1020287fcb89a14a"
    },
    'every-verb': {
        "qpos": "67727014b1e70f13",
        "time": "18.016000000000894",
        "trace.ball": "dc683774f419b6de",
        "trace.ball_estimates": "90922b2ad6c9ccc5",
        "trace.pose_estimates": "550d91961435f24e",
        "trace.pose_std": "02ef3e14243e8b2c",
        "trace.poses": "6959adddd2ee42b3",
        "trace.qpos": "7ca7882f1661b0eb",
        "trace.robots": "164bf0cb3719953c",
        "trace.roles": "fd695317fea68aa2",
        "trace.score": "73db09f2d47a2ac8",
        "trace.t": "cd36300ffd557442",
        "trace.targets": "ff1223dd1a6cfefb",
        "events": "660d280d3db3d25c",
        "role_switches": "{\"blue/1\": 0, \"blue/2\": 3, \"blue/3\": 6, \"blue/4\": 1}",
        "summary": "d1b18c7672d13f26"
    }
}


@pytest.mark.parametrize("case", [pytest.param(c, marks=() if c == "global" else pytest.mark.slow)
                                  for c in CASES])
def test_same_match_as_before(case):
    got = CASES[case]()
    if os.environ.get("SWITCHSIM_PRINT_FINGERPRINTS"):
        print(f"\n    {case!r}: {json.dumps(got, indent=8)},")
    assert got == EXPECTED[case]
