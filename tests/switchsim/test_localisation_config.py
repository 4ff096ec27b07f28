"""The `localisation` setting: TOML, validation, `--localisation`, and what each level builds."""

from __future__ import annotations

import pytest

from switchsim import cli, config as cfg


def test_auto_is_camera_under_camera_perception_and_noisy_otherwise():
    assert cfg.MatchConfig().localisation == "auto"
    assert cfg.MatchConfig().localisation_level == "camera"
    assert cfg.MatchConfig(perception="oracle").localisation_level == "noisy"
    assert cfg.MatchConfig(perception="global", localisation="truth").localisation_level == "truth"


@pytest.mark.parametrize("match, message", [
    (dict(localisation="gps"), "match.localisation='gps' is not one of"),
    (dict(localisation="camera", perception="global"), "needs match.perception='camera'"),
    (dict(active_vision="yes"), "match.active_vision"),
    (dict(trunk_motion_test=1), "match.trunk_motion_test"),
    (dict(landmark_scan="on"), "match.landmark_scan"),
])
def test_bad_localisation_values_are_named(match, message):
    with pytest.raises(cfg.ConfigError, match=message):
        cfg.Config().replace(match=match)


def test_localisation_from_a_toml_file(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('[match]\nlocalisation = "truth"\nactive_vision = false\n')
    loaded = cfg.load(path)
    assert loaded.match.localisation == "truth" and loaded.match.active_vision is False
    path.write_text('[match]\nlocalisation = "magic"\n')
    with pytest.raises(cfg.ConfigError, match="localisation"):
        cfg.load(path)


def test_the_command_line_flag_overrides_and_a_bad_one_exits_2(tmp_path, capsys):
    args = cli.build_parser().parse_args(["run", "--localisation", "noisy"])
    assert cli.config_from_args(args).match.localisation == "noisy"
    out = tmp_path / "o"
    with pytest.raises(SystemExit) as e:
        cli.main(["run", "--localisation", "sonar", "--minutes", "0.01", "--out", str(out)])
    assert e.value.code == 2 and "localisation" in capsys.readouterr().err and not out.exists()


def _camera_brains(**match) -> list:
    """Two blue camera-perception brains built as a match builds them, with `match` settings on top."""
    from types import SimpleNamespace

    import numpy as np

    from arena.dimensions import DEFAULT_FIELD, Team
    from switchsim import team

    radio = SimpleNamespace(join=lambda team, player: None)
    robots = [SimpleNamespace(slot=SimpleNamespace(team=Team.BLUE, player=p)) for p in (1, 2)]
    config = cfg.Config().replace(match={"perception": "camera", **match})
    rngs = [np.random.default_rng(k) for k in range(len(robots))]
    return team.build_brains(config, robots, radio, DEFAULT_FIELD, rngs)


def test_the_landmark_scan_setting_reaches_every_brain_s_glances():
    """`[match] landmark_scan` turns the lost robot's whole-pan scan on in each camera-localising brain
    (`controllers.head.LandmarkGlance.scan`); it is off by default."""
    assert cfg.MatchConfig().landmark_scan is False
    for scan in (False, True):
        brains = _camera_brains(landmark_scan=scan)
        assert [b.localiser.glancer.scan for b in brains] == [scan, scan]


def test_the_landmark_variety_setting_reaches_every_brain_s_glances_and_is_checked():
    """`[match] landmark_variety_s` sets each camera-localising brain's `LandmarkGlance.variety_s`
    (0, the default, is off); a negative value is refused with its name."""
    assert cfg.MatchConfig().landmark_variety_s == 0.0
    for seconds in (0.0, 4.0):
        brains = _camera_brains(landmark_variety_s=seconds)
        assert [b.localiser.glancer.variety_s for b in brains] == [seconds, seconds]
        assert all(len(b.localiser.glancer.names) == len(b.localiser.glancer.landmarks) for b in brains)
    with pytest.raises(cfg.ConfigError, match="landmark_variety_s"):
        cfg.MatchConfig(landmark_variety_s=-1.0)


def test_the_augmented_resetting_setting_reaches_every_brain_s_filter_and_is_checked():
    """`[match] augmented_resetting` turns on each camera-localising brain's Augmented MCL resetting
    (`MCLConfig.augmented`; off by default); a non-boolean is refused with its name."""
    assert cfg.MatchConfig().augmented_resetting is False
    for on in (False, True):
        brains = _camera_brains(augmented_resetting=on)
        assert [b.localiser.mcl.config.augmented for b in brains] == [on, on]
    with pytest.raises(cfg.ConfigError, match="augmented_resetting"):
        cfg.MatchConfig(augmented_resetting="yes")
