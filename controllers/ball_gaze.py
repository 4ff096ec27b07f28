"""Where the head looks for the ball: a tracker that centres it, from the neck's kinematics.

`controllers.head.HeadTracker` aims as if the camera sat `CAMERA_HEIGHT` above the trunk's
centre. The ERS-7's camera is 0.15-0.17 m in front of it (neck and head, `models/ers7/constants.py`),
so a ball near the feet ends up low in the picture: at 0.25 m from the trunk's centre its centre
lies 54 px below the image's middle (of 80), cut by the border (measured with
`perception.ball_estimate.camera_in_robot`). Such a ball is still detected, but a frame that
misses it says little, so a robot cannot tell that the ball it was tracking has gone
(`perception.ball_estimate.expected_in_view`) and keeps it for seconds: the held robots'
handover waited for that (docs/coordination.md, "Diagnosis").

`CentringHeadTracker.aim` solves for the pan and tilt whose optical axis passes through the
point, by a few fixed-point steps of the head's forward kinematics (the nod held at zero, as the
plain tracker does).
"""

from __future__ import annotations

import math

import numpy as np

from arena.dimensions import wrap_angle
from controllers.head import HeadTracker, clip_head
from controllers.walk import HEAD_LOWER, HEAD_UPPER
from perception.ball_estimate import robot_frame_from_trunk
from perception.camera_geometry import head_camera_in_trunk

STAND_TRUNK_HEIGHT = 0.1226  # Metres: the trunk's height when standing (models/ers7/README.md, measured).
AIM_STEPS = 4  # Correction steps: 4 leave the point within a few pixels of the middle (measured, 0.22-3 m).
# The tilt's and the pan's limits as floats, for clipping between the steps (as `clip_head` does).
_TILT_LIMITS, _PAN_LIMITS = ((float(HEAD_LOWER[k]), float(HEAD_UPPER[k])) for k in (0, 1))


class CentringHeadTracker(HeadTracker):
    """`HeadTracker` that puts the tracked point in the middle of the picture.

    Args:
        trunk_height: metres, the trunk's height assumed for the kinematics until `set_trunk`.
        max_rate, control_dt: as `HeadTracker`.
        centre: False aims as the plain `HeadTracker` does (the `[coordination] centring_tracker`
            switch, to measure what the centring changes).

    The brain gives it the trunk's height and tilt as its body sensors read them (`set_trunk`), the
    same values its ball estimate uses: the ball it believes in is then put where that estimate
    would have seen it, in the middle, whatever the sensors' error.
    """

    def __init__(self, max_rate: float = 4.0, control_dt: float | None = None,
                 trunk_height: float = STAND_TRUNK_HEIGHT, centre: bool = True):
        if control_dt is None:
            super().__init__(max_rate=max_rate)
        else:
            super().__init__(max_rate=max_rate, control_dt=control_dt)
        self.trunk_height = trunk_height
        self.centre = bool(centre)
        self.trunk_roll = 0.0
        self.trunk_pitch = 0.0

    def set_trunk(self, height: float, roll: float, pitch: float) -> None:
        """The trunk's height (m) and roll and pitch (rad) for the next `aim`s."""
        self.trunk_height, self.trunk_roll, self.trunk_pitch = float(height), float(roll), float(pitch)

    def aim(self, pose: tuple[float, float, float], point: tuple[float, ...]) -> np.ndarray:
        """The (neck_tilt, head_pan, head_nod) whose optical axis passes through `point` (x, y[, z])."""
        if not self.centre:
            return HeadTracker.aim(pose, point)
        x, y, heading = pose
        dx, dy = point[0] - x, point[1] - y
        c, s = math.cos(heading), math.sin(heading)
        target = np.array([c * dx + s * dy, -s * dx + c * dy, point[2] if len(point) > 2 else 0.042])
        tilt, pan = (float(v) for v in HeadTracker.aim((0.0, 0.0, 0.0), tuple(target))[:2])
        # `perception.ball_estimate.camera_in_robot` with the trunk's part, which the steps share, made once.
        trunk = robot_frame_from_trunk(self.trunk_height, self.trunk_roll, self.trunk_pitch)
        for _ in range(AIM_STEPS):
            # The point in the camera's frame (x along the optical axis, y left, z up): turn the pan
            # and the tilt by the angles it lies off the axis.
            cx, cy, cz = trunk.compose(head_camera_in_trunk(tilt, pan, 0.0)).inverse().apply(target).tolist()
            depth = max(cx, 1e-3)
            pan += math.atan2(cy, depth)
            tilt += math.atan2(cz, math.hypot(depth, cy))
            # `clip_head` on two floats: max, then min, as np.maximum and np.minimum do.
            tilt = min(max(tilt, _TILT_LIMITS[0]), _TILT_LIMITS[1])
            pan = min(max(wrap_angle(pan), _PAN_LIMITS[0]), _PAN_LIMITS[1])
        return clip_head((tilt, pan, 0.0))
