"""switchsim bench perception: still and moving trials on the same placements, the targets' verdicts."""

import argparse

from switchsim.bench import perception


def _args(**kw):
    parser = argparse.ArgumentParser()
    perception.add_arguments(parser)
    return parser.parse_args([f"--{k.replace('_', '-')}={v}" for k, v in kw.items()])


def test_moving_trials_blur_the_same_placements_and_print_every_verdict(capsys):
    assert perception.run(_args(samples=6, cost_repeats=2, match_seconds=0.5)) == 0
    out = capsys.readouterr().out
    for motion in ("still", "moving"):
        for model in ("ideal", "ers7"):
            assert f"[{motion} {model}] detection within 2 m" in out
    assert out.count("(target >= 90%: ") == 4 and out.count("(target <= 10%: ") == 4
    # The trot's pitch error, under the default noise model and an ERS-7 brain's, per motion and model.
    assert out.count("trunk pitch read ±2.88° off") == 4 and out.count("ers7 brain noise model") == 4
    moving = [line for line in out.splitlines() if line.startswith("[moving ers7] detector")]
    still = [line for line in out.splitlines() if line.startswith("[still ers7] detector")]
    assert "smear p50" in moving[0] and "smear" not in still[0]  # Only the moving trials blur.
    assert "camera model alone (ers7, sense), CPU (process_time) ms a frame" in out and "wall ms a frame" in out
    # Still and moving, the model with the detectors' conversion, from its YUV and through RGB.
    assert out.count("sense + convert_frame") == 2 and out.count("apply (RGB) + yuv_cells") == 2
    assert "[cost ers7] camera model, CPU ms a frame: still" in out and "moving" in out
    for model in ("ideal", "ers7"):  # The match frames' row, each camera model's own match.
        line = next(line for line in out.splitlines() if line.startswith(f"[match {model}] "))
        assert "false positives" in line and "misplaced detections" in line


def test_moving_trials_keep_the_placements_of_the_still_ones(capsys):
    """Under `ideal` nothing blurs, so with the same placements the still and moving tables agree."""
    perception.run(_args(samples=6, camera_models="ideal", match_seconds=0))
    out = capsys.readouterr().out.split("== moving")
    assert len(out) == 2
    def table(text):
        return [line for line in text.splitlines() if "–" in line and "|" in line]
    assert table(out[0]) and table(out[0]) == table(out[1])
