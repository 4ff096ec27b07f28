"""The package's promises: no MuJoCo, a complete public API."""

import pathlib
import subprocess
import sys

import coordination

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_importing_coordination_does_not_import_mujoco():
    code = "import sys, coordination, coordination.world_model, coordination.radio; print('mujoco' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_public_names_resolve():
    for name in coordination.__all__:
        assert getattr(coordination, name) is not None
