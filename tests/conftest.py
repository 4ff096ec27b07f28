"""Shared test setup: offscreen rendering through EGL unless the caller chose otherwise."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
