"""The ERS-7's body sensors as a brain reads them: joint encoders, the accelerometer, no gyro.

The ERS-7 had potentiometers on its joints, a 3-axis accelerometer in the
trunk, infrared distance sensors, touch sensors and paw switches; it had no
gyro. So, with `[match] body_sensors = "ers7"` (the default):

- joint readings are the joints' angles plus Gaussian encoder noise;
- the trunk's attitude comes from the accelerometer, whose reading (proper
  acceleration in the trunk frame: gravity's reaction plus the trunk's own
  acceleration) gets Gaussian noise; the robot's estimator low-passes it twice
  (first order): slowly for roll and pitch (`attitude_tau`: the trot's own
  accelerations must not look like tilt; they feed the camera's pose and the trunk
  height), faster for `trunk_quat` (`fall_tau`: a w-x-y-z quaternion with no yaw,
  which the get-up reads to notice a fall quickly);
- `yaw_rate` is None (no gyro: the walk's yaw loop is open, and the skills steer on the pose);
- the trunk's height above the carpet is computed from the joint readings and that
  attitude by the legs' forward kinematics (the lowest paw on the carpet), never read
  from the simulator.

`body_sensors = "ideal"` gives the exact values (joints, the trunk's true
roll/pitch/orientation and height, a gyro's yaw rate), for comparison.
Parameters and their sources: docs/camera_model.md, "Body sensors".
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from controllers import leg_kinematics
from models.ers7 import constants as ers7
from perception.ball_estimate import EstimateConfig

GRAVITY = 9.81  # m/s².
FREE_FALL = 0.3  # Readings below this many g carry no attitude (the trunk is falling freely).
# Radians: when the fast filter's attitude is this far from the slow one's, the trunk has turned over
# (a fall, a get-up): the slow filter restarts from the fast one instead of lagging for seconds. The
# fast filter stays within ~32° of the slow one during a trot (docs/camera_model.md, "Body sensors").
SNAP_ANGLE = math.radians(45.0)
# Radians: how far the estimated trunk pitch is off while the robot trots, rms: 2.88° for the
# estimator below (tau 1 s, restart), measured on 12 robot recordings of three 60-s matches
# (`python -m switchsim.bench.attitude_sweep --seeds 0 1 2 --seconds 60`, docs/camera_model.md,
# "Attitude estimator"). It is the trunk's real wobble at the gait's rate, which an accelerometer
# without a gyro cannot follow, and it tilts the camera's estimated pose by as much.
TROT_PITCH_ERROR = math.radians(2.88)


def ball_estimate_config(body_sensors: str, pose_noise_xy: float = 0.0, pose_noise_heading: float = 0.0):
    """The ball estimate's noise model (`perception.ball_estimate.EstimateConfig`) for a brain that reads
    its body through `body_sensors` ("ers7" or "ideal") and is given poses with that noise.

    Under "ers7" the camera's direction is uncertain by the trot's pitch error (`TROT_PITCH_ERROR`) on
    top of the joint readings' (`EstimateConfig.angle_sigma`): the estimate then weighs a far ball's
    ground ray (a 3° pitch error halves or doubles the range at 2 m) against its apparent size as they
    deserve, and its covariance is what the ball filter's gate needs. With the default's 0.3° alone
    the ground ray won at 1.5-2.5 m and the ball's range jumped between two modes with the gait
    (docs/camera_model.md, "The ball's range under the trot")."""
    base = EstimateConfig(localisation_sigma_xy=pose_noise_xy, localisation_sigma_theta=pose_noise_heading)
    if body_sensors != "ers7":
        return base
    return dataclasses.replace(base, angle_sigma=math.hypot(base.angle_sigma, TROT_PITCH_ERROR))


@dataclasses.dataclass(frozen=True)
class BodySensorParams:
    """Noise and filtering of the modelled body sensors (sources: docs/camera_model.md).

    Attributes:
      joint_sigma: encoder noise, radians (an assumption: about one step of a 10-bit reading of the
        potentiometer's travel).
      accel_sigma: accelerometer noise per axis and sample, m/s² (an assumption).
      attitude_tau: time constant of the low-pass filter behind roll, pitch and the trunk height,
        seconds (the estimator's, not the sensor's: chosen by the sweep in docs/camera_model.md,
        "Body sensors": shorter lets the trot's accelerations through as tilt, longer gains little).
      fall_tau: time constant of the filter behind `trunk_quat` (the get-up's fall test), seconds:
        long enough that no trot burst reads as a 60° tilt, short enough to notice a fall in ~0.2 s.
    """

    joint_sigma: float = math.radians(0.25)
    accel_sigma: float = 0.1
    attitude_tau: float = 1.0
    fall_tau: float = 0.2

    def __post_init__(self):
        for name in ("joint_sigma", "accel_sigma"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"BodySensorParams.{name} must be zero or positive, got {value!r}")
        for name in ("attitude_tau", "fall_tau"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"BodySensorParams.{name} must be positive, got {value!r}")


@dataclasses.dataclass
class BodyReading:
    """One robot's body-sensor readings at one brain step (the fields of `Observation` they fill)."""

    joints: np.ndarray
    trunk_roll: float
    trunk_pitch: float
    trunk_quat: np.ndarray
    trunk_height: float
    yaw_rate: float | None


def attitude_from_up(up: np.ndarray) -> tuple[float, float, np.ndarray]:
    """Roll, pitch (radians; roll positive left side up, pitch positive nose down) and a yaw-free
    w-x-y-z quaternion (trunk -> world) from the world's up direction in the trunk frame."""
    ux, uy, uz = (float(v) for v in up)
    roll, pitch = _roll_pitch(ux, uy, uz)
    return roll, pitch, np.array(_level_quat(roll, pitch))


def _roll_pitch(ux: float, uy: float, uz: float) -> tuple[float, float]:
    return math.atan2(uy, uz), math.atan2(-ux, math.hypot(uy, uz))


def _level_quat(roll: float, pitch: float) -> tuple[float, float, float, float]:
    """The quaternion of R = Ry(pitch) Rx(roll): qy * qx, in Python floats.

    The product keeps every term of the general quaternion product, zeros included, in its
    order, so the numbers are those of multiplying the two quaternions as arrays (a match's
    same-match fingerprints depend on it)."""
    w1, x1, y1, z1 = math.cos(pitch / 2), 0.0, math.sin(pitch / 2), 0.0
    w2, x2, y2, z2 = math.cos(roll / 2), math.sin(roll / 2), 0.0, 0.0
    return (w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2)


def _rotation(roll, pitch) -> np.ndarray:
    """Ry(pitch) Rx(roll): trunk -> a level frame with the trunk's heading; (..., 3, 3) for
    arrays of angles."""
    cr, sr, cp, sp = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch)
    shape = np.shape(cr)
    rx, ry = np.zeros(shape + (3, 3)), np.zeros(shape + (3, 3))
    rx[..., 0, 0] = 1.0
    rx[..., 1, 1], rx[..., 1, 2], rx[..., 2, 1], rx[..., 2, 2] = cr, -sr, sr, cr
    ry[..., 1, 1] = 1.0
    ry[..., 0, 0], ry[..., 0, 2], ry[..., 2, 0], ry[..., 2, 2] = cp, sp, -sp, cp
    return ry @ rx


def height_from_legs(joints: np.ndarray, roll, pitch):
    """The trunk centre's height above the carpet (metres) from the 12 leg joint readings and the
    attitude: the lowest paw sphere is taken to rest on the carpet. For several robots at once,
    joints (R, >=12) and roll, pitch (R,) give R heights."""
    joints = np.asarray(joints, dtype=float)
    paws = leg_kinematics.forward(leg_kinematics.ctrl_to_leg_angles(joints[..., :12]))
    level = paws @ np.swapaxes(_rotation(roll, pitch), -1, -2)  # (..., 4, 3): paw centres, level frame.
    height = -level[..., 2].min(axis=-1) + ers7.PAW_RADIUS
    return float(height) if height.ndim == 0 else height


class BodySensors:
    """The ERS-7 body-sensor model for a set of robots.

    `read_all` reads several robots in one vectorised pass (a match reads its whole team so,
    every brain period); `read` reads one. Both give the same numbers, in the same order of
    noise draws, as reading the robots one at a time.

    Args:
      n_robots: how many robots it reads.
      dt: seconds between readings (the brain period), for the low-pass filter.
      rng: the generator its noise comes from (one split of the match's generator).
      params: noise and filter settings.
    """

    def __init__(self, n_robots: int, dt: float, rng: np.random.Generator,
                 params: BodySensorParams | None = None):
        self.params = params or BodySensorParams()
        self.rng = rng
        # Per filter (attitude, fall): the gain of one reading and each robot's low-passed reading.
        self._alpha = tuple(1.0 - math.exp(-dt / tau) for tau in (self.params.attitude_tau, self.params.fall_tau))
        self._slow = np.zeros((n_robots, 3))
        self._fast = np.zeros((n_robots, 3))
        self._fresh = np.ones(n_robots, dtype=bool)  # No reading yet since power-up or `reset`.

    def read(self, i: int, joints: np.ndarray, accel: np.ndarray) -> BodyReading:
        """Robot i's readings from its true joint angles and its accelerometer's true reading
        (proper acceleration in the trunk frame, m/s²: +g along the trunk's up when at rest)."""
        return self.read_all(np.array([i]), np.asarray(joints, dtype=float)[None],
                             np.asarray(accel, dtype=float)[None])[0]

    def read_all(self, robots: np.ndarray, joints: np.ndarray, accel: np.ndarray) -> list[BodyReading]:
        """The readings of `robots` (indices, in the order their noise is drawn) from their true
        joint angles (R, J) and accelerometer readings (R, 3), as `read` robot after robot."""
        p = self.params
        robots = np.asarray(robots, dtype=np.intp)
        joints, accel = np.asarray(joints, dtype=float), np.asarray(accel, dtype=float)
        n_joints = joints.shape[-1]
        # One block of draws, row by row: robot 1's joints then its accelerometer, then robot 2's...
        # the order of drawing each robot's `normal(0, sigma, J)` and `normal(0, sigma, 3)` in turn.
        # `0.0 + sigma * z` is how `Generator.normal` scales a standard normal draw.
        z = self.rng.standard_normal((len(robots), n_joints + 3))
        noisy_joints = joints + (0.0 + p.joint_sigma * z[:, :n_joints])
        sample = accel + (0.0 + p.accel_sigma * z[:, n_joints:])
        slow, fast = self._slow[robots], self._fast[robots]
        fresh = self._fresh[robots]
        if fresh.any():  # At power-up the robot assumes it stands level.
            slow[fresh] = fast[fresh] = (0.0, 0.0, GRAVITY)
        # Near free fall (in the air, or a bounce) a reading carries no attitude: keep the last one.
        felt = np.sqrt(np.vecdot(sample, sample)) >= FREE_FALL * GRAVITY  # vecdot: as np.linalg.norm sums.
        slow = np.where(felt[:, None], slow + self._alpha[0] * (sample - slow), slow)
        fast = np.where(felt[:, None], fast + self._alpha[1] * (sample - fast), fast)
        up_slow = slow / np.sqrt(np.vecdot(slow, slow))[:, None]
        up_fast = fast / np.sqrt(np.vecdot(fast, fast))[:, None]
        turned = np.vecdot(up_slow, up_fast) < math.cos(SNAP_ANGLE)
        if turned.any():  # Turned over: the slow filter restarts from the fast one.
            slow = np.where(turned[:, None], fast, slow)
            up_slow = np.where(turned[:, None], up_fast, up_slow)
        self._slow[robots], self._fast[robots], self._fresh[robots] = slow, fast, False
        rolls, pitches, quats = [], [], []
        for (sx, sy, sz), (fx, fy, fz) in zip(up_slow.tolist(), up_fast.tolist()):
            roll, pitch = _roll_pitch(sx, sy, sz)
            rolls.append(roll)
            pitches.append(pitch)
            quats.append(_level_quat(*_roll_pitch(fx, fy, fz)))
        heights = height_from_legs(noisy_joints, np.array(rolls), np.array(pitches)).tolist()
        quats = np.array(quats)
        return [BodyReading(joints=noisy_joints[k], trunk_roll=rolls[k], trunk_pitch=pitches[k],
                            trunk_quat=quats[k], trunk_height=heights[k], yaw_rate=None)
                for k in range(len(robots))]

    def reset(self, i: int) -> None:
        """Forget robot i's filtered attitude (after a referee's placement, the robot was picked up)."""
        self._fresh[i] = True
