"""`switchsim run --dump-camera DIR`: a sample of each robot's head-camera frames as PNG, detection drawn on.

One frame per robot every `every_s` game seconds, at most `max_frames` per
robot, named `DIR/<team>-<player>/t<seconds>.png`. The detected ball is a
green circle with a cross at its centre; no detection, no drawing.
"""

from __future__ import annotations

import pathlib

import cv2
import numpy as np


class CameraDump:
    def __init__(self, out_dir, robot_names: list[str], every_s: float = 1.0, max_frames: int = 120):
        self.root = pathlib.Path(out_dir)
        self.dirs = []
        for name in robot_names:
            d = self.root / name.replace("/", "-")
            d.mkdir(parents=True, exist_ok=True)
            self.dirs.append(d)
        self.every_s = every_s
        self.max_frames = max_frames
        self._next = [0.0] * len(robot_names)
        self.written = [0] * len(robot_names)

    def maybe_write(self, i: int, t: float, image: np.ndarray, detection) -> None:
        """Write robot i's frame at game time t if its next sample is due."""
        if t < self._next[i] - 1e-9 or self.written[i] >= self.max_frames:
            return
        self._next[i] += self.every_s
        bgr = cv2.cvtColor(image, cv2.COLOR_RGB2BGR)
        if detection is not None:
            centre = (int(round(detection.u)), int(round(detection.v)))
            cv2.circle(bgr, centre, max(1, int(round(detection.radius_px))), (0, 255, 0), 1)
            cv2.drawMarker(bgr, centre, (0, 255, 0), cv2.MARKER_CROSS, 6, 1)
        cv2.imwrite(str(self.dirs[i] / f"t{t:07.2f}.png"), bgr)
        self.written[i] += 1
