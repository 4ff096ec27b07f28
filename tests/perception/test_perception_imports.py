"""`perception` imports no MuJoCo (docs/architecture.md, "The parts"): it must run where no simulator is installed."""

import subprocess
import sys


def test_perception_does_not_import_mujoco():
    code = ("import sys; import perception, perception.detector, perception.camera_geometry, "
            "perception.ball_estimate, perception.ball_filter; "
            "bad = [m for m in sys.modules if m.split('.')[0] == 'mujoco']; "
            "assert not bad, bad")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
