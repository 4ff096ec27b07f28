"""What a brain is given at each brain step (every 32 ms by default), and what it gives back.

A brain sees only what a real ERS-7 would have: its own camera image (or, at
the cheaper perception levels, a ball percept standing in for it), its own
pose with noise (none under camera localisation: it estimates it itself,
docs/localisation.md), its joint encoders and accelerometer (`switchsim.body_sensors`;
exact values and a gyro only under `[match] body_sensors = "ideal"`), and the
radio messages it received. Never the simulator's ball.
"""

from __future__ import annotations

import dataclasses

import numpy as np


@dataclasses.dataclass
class BallPercept:
    """A ball measurement handed to the brain instead of an image (`oracle` and `global` levels).

    Attributes:
      xy: the ball's centre in the team frame, metres.
      confidence: 0–1.
    """

    xy: tuple[float, float]
    confidence: float = 1.0


@dataclasses.dataclass
class CameraFrame:
    """A head-camera image with what the robot knew at the instant it was taken.

    The ball's position is computed from the head's pose at capture time, so a
    frame that arrives late (the camera pipeline's latency) is still read right.

    Attributes:
      pixels: (H, W, 3) uint8, row 0 at the top, in `space`.
      t: capture time, game seconds.
      pose: own (x, y, heading) in the team frame then, with noise; None under camera
        localisation (the brain knows where it thought it was then).
      joints: the 15 joint readings then, radians.
      trunk_height, trunk_roll, trunk_pitch: as in `Observation`, then.
      space: "rgb" (a render as it is, `camera_model = "ideal"`) or "yuv" (the ERS-7 camera
        model's native output, `render.camera_model.CameraModel.sense`).

    `image` is the frame in RGB and `yuv` in YUV, each converted once on first use when the
    frame is in the other space: the detectors read `yuv`, so an ERS-7 frame is never turned
    into RGB unless something looks at it (`--dump-camera`, an environment's image).
    """

    pixels: np.ndarray
    t: float
    pose: tuple[float, float, float] | None
    joints: np.ndarray
    trunk_height: float
    trunk_roll: float
    trunk_pitch: float
    space: str = "rgb"

    def __post_init__(self):
        if self.space not in ("rgb", "yuv"):
            raise ValueError(f"CameraFrame.space must be 'rgb' or 'yuv', got {self.space!r}")
        self._converted: np.ndarray | None = None  # The other space's image, once made.

    @property
    def image(self) -> np.ndarray:
        """The frame as (H, W, 3) uint8 RGB."""
        return self.pixels if self.space == "rgb" else self._other()

    @image.setter
    def image(self, rgb: np.ndarray) -> None:
        self.pixels, self.space, self._converted = rgb, "rgb", None

    @property
    def yuv(self) -> np.ndarray:
        """The frame as (H, W, 3) uint8 YUV (OpenCV's: Y, U, V), what the colour tables read."""
        return self.pixels if self.space == "yuv" else self._other()

    def _other(self) -> np.ndarray:
        if self._converted is None:
            import cv2  # Here, not at the top: observations are built where OpenCV is not otherwise needed.

            code = cv2.COLOR_YUV2RGB if self.space == "yuv" else cv2.COLOR_RGB2YUV
            self._converted = cv2.cvtColor(self.pixels, code)
        return self._converted


@dataclasses.dataclass
class Observation:
    """One brain step's inputs to a brain.

    Attributes:
      t: game time, seconds.
      pose: own (x, y, heading) in the team frame: under `localisation = "noisy"` the truth with
        white noise, under "truth" exact, under "camera" None from the sensing — the brain
        writes its own estimate here (`Brain.think`) for whoever reads the observation after it.
      trunk_height: trunk centre above the carpet, metres (from the legs' kinematics).
      trunk_roll, trunk_pitch: trunk attitude from the accelerometer, radians (roll positive: left
        side up; pitch positive: nose down).
      trunk_quat: the trunk's orientation estimate (w, x, y, z), world frame; from the
        accelerometer it has no yaw.
      yaw_rate: a gyro's yaw rate, rad/s; None when the robot has no gyro (the ERS-7 had none).
      joints: the 15 actuated joints' encoder readings, radians, in `models.ers7.constants.JOINTS` order.
      frame: a new head-camera frame (`CameraFrame`), or None when none arrived
        this tick (and always None below the `camera` level).
      ball_percept: at the `oracle`/`global` levels, the ball when perceived this
        tick; None otherwise.
      messages: radio messages received since the last tick, decoded
        (`coordination.messages.CoordinationMessage`; the radio drops and counts corrupt ones).
      penalised: the referee has taken this robot off the field.
      placed: where the referee stood this robot since the last period, (x, y, heading) team frame,
        at a pose the rules name (kick-off, penalty, return); None otherwise. Not given for a kidnap.
    """

    t: float
    pose: tuple[float, float, float] | None
    trunk_height: float
    trunk_roll: float
    trunk_pitch: float
    trunk_quat: np.ndarray
    yaw_rate: float | None
    joints: np.ndarray
    frame: CameraFrame | None = None
    ball_percept: BallPercept | None = None
    messages: list = dataclasses.field(default_factory=list)
    penalised: bool = False
    placed: tuple[float, float, float] | None = None


@dataclasses.dataclass
class Action:
    """A brain's outputs for one step.

    Attributes:
      ctrl: the position-servo targets for the coming motion frames, radians,
        shape (motion_frames, 15): one row per 8 ms control tick, actuator order.
      message: the `CoordinationMessage` to broadcast now, or None.
      role: the role this robot believes it holds (`coordination.roles.Role`), or None.
      target: the pose its role asks for (team frame), or None.
      ball: its current ball estimate (team frame) or None when lost.
      fallen: it knows it is down (trunk tilted past 60°).
      motion: from `Brain.think` only: the walk's plan (`controllers.walk.MotionPlan`)
        whose joint targets are still to be computed (then `ctrl` is None).
      pose: the pose it believes it has (team frame), as it used it this period.
      pose_std: under camera localisation, its estimate's (position m, heading rad) standard
        deviations; None at the other levels.
    """

    ctrl: np.ndarray | None
    message: object = None
    role: object = None
    target: tuple[float, float, float] | None = None
    ball: tuple[float, float] | None = None
    fallen: bool = False
    motion: object = None
    pose: tuple[float, float, float] | None = None
    pose_std: tuple[float, float] | None = None
