"""CoordinationConfig and RadioConfig: defaults, validation naming the bad field, from_dict."""

import math

import pytest

from coordination.config import CoordinationConfig, RadioConfig


def test_defaults_are_valid_and_documented_choices():
    c = CoordinationConfig()
    assert c.strategy == "switch"
    assert c.angle_term == "goal_alignment"
    assert c.rec == pytest.approx(0.6)
    assert c.message_period == pytest.approx(0.2)
    assert c.lost_ball_distance > math.hypot(6.0, 4.0)  # Larger than the carpet's diagonal.
    RadioConfig()


@pytest.mark.parametrize("field, value", [
    ("w_distance", -1.0), ("w_angle", math.nan), ("rec", -0.1), ("rec", math.inf), ("lost_ball_distance", 0.0),
    ("ball_seen_timeout", -1), ("teammate_timeout", 0), ("message_rate_hz", 0.0), ("ball_age_tau", -2.0),
    ("supporter_side_deadband", -0.5), ("goalkeeper_distance", 0.0), ("rec", "0.3"), ("rec", True),
    ("centring_tracker", 1), ("search_glances", "yes"), ("gaze_give_up", None), ("glance_on_arrival", 0), ("gaze_in_reach", "no"),
])
def test_bad_coordination_values_name_the_field(field, value):
    with pytest.raises(ValueError, match=field):
        CoordinationConfig(**{field: value})


def test_unknown_strategy_lists_valid_ones():
    with pytest.raises(ValueError, match=r"strategy.*'bogus'.*switch, noswitch, static, optimal"):
        CoordinationConfig(strategy="bogus")


def test_unknown_angle_term_lists_valid_ones():
    with pytest.raises(ValueError, match=r"angle_term.*goal_alignment, facing"):
        CoordinationConfig(angle_term="sideways")


def test_static_roles_must_be_field_roles_and_become_a_tuple():
    assert CoordinationConfig(static_roles=["defender", "striker"]).static_roles == ("defender", "striker")
    with pytest.raises(ValueError, match="static_roles"):
        CoordinationConfig(static_roles=("goalkeeper",))
    with pytest.raises(ValueError, match="unknown role 'winger'"):
        CoordinationConfig(static_roles=("winger",))
    with pytest.raises(ValueError, match="static_roles"):
        CoordinationConfig(static_roles="striker")


def test_from_dict_builds_and_rejects_unknown_keys_by_name():
    c = CoordinationConfig.from_dict({"strategy": "optimal", "rec": 0.5})
    assert (c.strategy, c.rec) == ("optimal", 0.5)
    with pytest.raises(ValueError, match=r"unknown key\(s\) 'recc', 'zzz'"):
        CoordinationConfig.from_dict({"recc": 0.5, "zzz": 1})
    r = RadioConfig.from_dict({"loss": 0.2, "burst_length": 3})
    assert r.loss == 0.2
    with pytest.raises(ValueError, match="'latency'"):
        RadioConfig.from_dict({"latency": 0.1})


def test_replace_validates_again():
    with pytest.raises(ValueError, match="rec"):
        CoordinationConfig().replace(rec=-1.0)


@pytest.mark.parametrize("kwargs, field", [
    ({"loss": 1.5}, "loss"), ({"loss": -0.1}, "loss"), ({"latency_s": -0.01}, "latency_s"),
    ({"jitter_s": math.nan}, "jitter_s"), ({"corruption": 2.0}, "corruption"),
    ({"burst_length": 0.5}, "burst_length"), ({"loss": 0.8, "burst_length": 2.0}, "burst_length"),
])
def test_bad_radio_values_name_the_field(kwargs, field):
    with pytest.raises(ValueError, match=field):
        RadioConfig(**kwargs)


def test_gilbert_parameters_give_the_configured_loss_and_burst():
    r = RadioConfig(loss=0.2, burst_length=4.0)
    assert r.p_bad_to_good == pytest.approx(0.25)
    stationary_bad = r.p_good_to_bad / (r.p_good_to_bad + r.p_bad_to_good)
    assert stationary_bad == pytest.approx(0.2)
