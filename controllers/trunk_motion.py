"""Does the trunk move when the legs walk? A brain's test, from its accelerometer, for its odometry.

The walk's odometry (`localisation.odometry`) integrates the walk's command: it cannot tell a robot
that walks from one whose legs step while its trunk is held (the paper's robots in boxes, §5.2, or
a robot caught on something). A held ERS-7 then believes it walks off at the command's speed
(0.28 m/s goalward in a held run), its particle filter follows, and its ball and utilities are
computed from a pose a metre or more off (docs/coordination.md, "Fifth round").

A trot rocks the trunk: the accelerometer's fast attitude (`Observation.trunk_quat`, the body
sensors' 0.2-s filter) tilts by 3.3-4.0° rms from one brain period to the next in a walking
robot, and by 1.9-2.5° rms for the trunk's true attitude (`body_sensors = "ideal"`); a held trunk's
reading changes by its noise only, 0.12-0.13° rms (the ERS-7 accelerometer model; 0 with ideal
sensors). Measured in 8-s camera matches, seed 0, every field player: open play walking, and held
walking robots (docs/coordination.md, "Fifth round"). `TrunkMotion` keeps the mean square of
that change over `tau` and calls a robot that has walked for `grace_s` with less than
`threshold_deg` rms "held": its odometry is left out. The threshold lies a factor of about 4 from
either side.

Only the trunk's up direction is used (from the quaternion's third column), so a turn about the
vertical, which the yaw-free ERS-7 estimate does not carry anyway, plays no part.
"""

from __future__ import annotations

import math


class TrunkMotion:
    """Whether a walking robot's trunk moves, from successive fast attitudes (see the module docstring).

    Args:
      think_dt: seconds between two `update` calls (the brain period).
      tau: seconds over which the mean square of the tilt's change is kept.
      threshold_deg: rms change per period (degrees) below which a walking trunk counts as held.
      grace_s: seconds of walking before the test may say "held" (the mean square still holds the
        standing robot's calm when a walk starts).
    """

    def __init__(self, think_dt: float, tau: float = 0.5, threshold_deg: float = 0.5, grace_s: float = 0.3):
        for name, value in (("think_dt", think_dt), ("tau", tau), ("threshold_deg", threshold_deg)):
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"TrunkMotion {name} must be positive, got {value!r}")
        if not (math.isfinite(grace_s) and grace_s >= 0):
            raise ValueError(f"TrunkMotion grace_s must be zero or positive, got {grace_s!r}")
        self._alpha = 1.0 - math.exp(-think_dt / tau)
        self._threshold = math.radians(threshold_deg) ** 2
        self._grace = grace_s
        self._dt = think_dt
        self._up: tuple[float, float, float] | None = None
        self.mean_square = 0.0  # rad² per period², of the trunk's up direction's change.
        self._walked_s = 0.0
        self.held = False  # The last `update`'s verdict.

    def update(self, trunk_quat, walking: bool) -> bool:
        """Take this period's attitude (w, x, y, z) and whether the robot walked over the period;
        returns whether it walked with its trunk held (its odometry should be left out)."""
        w, x, y, z = (float(v) for v in trunk_quat)
        up = (2.0 * (x * z + w * y), 2.0 * (y * z - w * x), 1.0 - 2.0 * (x * x + y * y))
        if self._up is not None:
            dot = up[0] * self._up[0] + up[1] * self._up[1] + up[2] * self._up[2]
            norm = math.sqrt((up[0] ** 2 + up[1] ** 2 + up[2] ** 2) * (self._up[0] ** 2 + self._up[1] ** 2
                                                                        + self._up[2] ** 2))
            angle = math.acos(max(-1.0, min(1.0, dot / norm))) if norm > 0 else 0.0
            self.mean_square += self._alpha * (angle * angle - self.mean_square)
        self._up = up
        self._walked_s = self._walked_s + self._dt if walking else 0.0
        self.held = walking and self._walked_s >= self._grace - 1e-9 and self.mean_square < self._threshold
        return self.held

    def reset(self) -> None:
        """Forget the attitudes (the robot was picked up and put down)."""
        self._up = None
        self.mean_square = 0.0
        self._walked_s = 0.0
        self.held = False
