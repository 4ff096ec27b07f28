"""`switchsim bench localisation` prints a target it could not measure as n/a, not as missed."""

from switchsim.bench import localisation as bench


def test_a_target_with_nothing_measured_is_neither_met_nor_missed():
    assert bench._verdict(True) == "met"
    assert bench._verdict(False) == "NOT met"
    # `--kidnap-every` longer than the match: no referee placement, so no recovery time to judge.
    assert bench._verdict(None) == "n/a"


def test_landmark_variety_is_an_option_that_refuses_a_negative_value(capsys):
    import argparse

    import pytest

    parser = argparse.ArgumentParser()
    bench.add_arguments(parser)
    assert parser.parse_args([]).landmark_variety is None  # The config's own (off by default).
    assert parser.parse_args(["--landmark-variety", "4"]).landmark_variety == 4.0
    with pytest.raises(SystemExit) as e:
        parser.parse_args(["--landmark-variety", "-1"])
    assert e.value.code == 2 and "-1" in capsys.readouterr().err
