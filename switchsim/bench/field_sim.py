"""One ERS-7 on the match's own field: the composed world (`arena.composer.compose`), its ball and goals.

For benchmarks that try a skill or a kick on one robot in the world a match
plays in — the same carpet, ball (mass, friction, rolling resistance), goals
and contact settings, not copies of their values — `switchsim bench kick` and
`bench gait`'s striker trials. The robot is blue player 1, attacking +x (team
frame = world frame). It moves only through its position actuators; the only
placements are `reset`'s (the robot standing, the ball at rest), as a
referee's.

Physics at the world's timestep (2 ms, or a match's `[physics]` settings when given), control every `substeps`
steps (8 ms), as in a match.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from arena import composer
from arena.goals import goal_scored
from controllers.attitude import roll_pitch, yaw_angle
from controllers.getup import GetUp
from controllers.walk import OmniWalk, STOP, WalkCommand
from models.ers7 import constants as c
from switchsim.bench.harness import apply_physics
from switchsim.config import MatchConfig, control_every

TEAM, PLAYER = "blue", 1


class FieldSim:
    """Blue player 1 alone (or with still robots, `extra`) on the match's field, with the ball.

    Args:
        extra_blue, extra_red: further robots composed into the world (they stand
            where `reset` puts them, holding their standing pose): obstacles.
        physics: a match's `[physics]` settings (a `switchsim.config.PhysicsConfig`; None: the model's own).
    """

    def __init__(self, extra_blue: int = 0, extra_red: int = 0, physics=None):
        self.world = composer.compose(1 + extra_blue, extra_red)
        self.model = self.world.model
        if physics is not None:
            apply_physics(self.model, physics)
        # Physics steps per control tick: the control period stays 1 / control_hz whatever the step.
        self.substeps = control_every(MatchConfig().control_hz, self.model.opt.timestep)
        self.data = mujoco.MjData(self.model)
        self.dims = self.world.dims
        self.index = self.world.robot(TEAM, PLAYER)
        self.slot = self.index.slot
        self.walk = OmniWalk(control_dt=self.substeps * self.model.opt.timestep)
        self.getup = GetUp(self.walk.stand_targets(), control_dt=self.walk.control_dt)
        self.ctrl = self.walk.stand_targets()
        self._others = [s for s in self.world.robots if s != self.slot]
        # The ball's contact sensor for this robot, read at every physics step (`touching_ball`).
        self._touch_sensor = int(self.world.ball_touch_sensors[self.world.robots.index(self.slot)])
        self._touched = False

    @property
    def control_dt(self) -> float:
        return self.walk.control_dt

    def reset(self, pose: tuple[float, float, float], ball: tuple[float, float] | None,
              others: list[tuple[float, float, float]] = (), settle: float = 0.3) -> None:
        """Stand the robot at world `pose`, the ball at rest at `ball` (None: far off the carpet's play),
        other robots at `others`; let everything settle for `settle` seconds."""
        mujoco.mj_resetData(self.model, self.data)
        self.world.place_robot(self.data, self.slot, pose)
        far = [(self.dims.carpet_length / 2 - 0.3 - 0.4 * k, self.dims.carpet_width / 2 - 0.2, 0.0)
               for k in range(len(self._others))]
        for slot, where in zip(self._others, list(others) + far[len(others):]):
            self.world.place_robot(self.data, slot, where)
        bx, by = ball if ball is not None else (-self.dims.half_length + 0.3, self.dims.half_width - 0.3)
        self.world.place_ball(self.data, bx, by)
        self.walk.reset()
        self.getup.reset()
        self.ctrl = self.walk.stand_targets()
        mujoco.mj_forward(self.model, self.data)
        self.run(STOP, settle)

    # --- Readings (ground truth: a benchmark's stand-in for perception) ---------------------------

    @property
    def quat(self) -> np.ndarray:
        return self.index.sensor(self.data, c.TRUNK_QUAT_SENSOR).copy()

    @property
    def pose(self) -> tuple[float, float, float]:
        a = self.index.root_qpos
        q = self.data.qpos[a + 3:a + 7]
        return float(self.data.qpos[a]), float(self.data.qpos[a + 1]), yaw_angle(q)

    @property
    def time(self) -> float:
        return float(self.data.time)

    @property
    def ball(self) -> np.ndarray:
        """The ball centre's world (x, y, z)."""
        return self.world.ball_position(self.data)

    @property
    def ball_velocity(self) -> np.ndarray:
        """The ball's world linear velocity (vx, vy, vz)."""
        v = self.world.ball_qvel
        return self.data.qvel[v:v + 3].copy()

    def ball_in_robot_frame(self) -> tuple[float, float]:
        x, y, th = self.pose
        b = self.ball
        dx, dy = b[0] - x, b[1] - y
        return math.cos(th) * dx + math.sin(th) * dy, -math.sin(th) * dx + math.cos(th) * dy

    def goal(self) -> str | None:
        """The team that scores with the ball where it is now (the referee's own test)."""
        return goal_scored(self.ball, self.dims)

    def touching_ball(self) -> bool:
        """Whether any of the robot's collision geoms touched the ball at any physics step of the last
        control tick (the ball's contact sensor, every step: a one-step bounce counts, as in a match's
        `switchsim.contacts.BallTouches`)."""
        return self._touched

    # --- Driving ----------------------------------------------------------------------------------

    def play(self, targets: np.ndarray) -> None:
        """One control tick with these 15 joint targets (a kick's frame)."""
        self.ctrl = np.asarray(targets, dtype=float)
        self.data.ctrl[self.index.ctrl] = self.ctrl
        touched, sensordata = False, self.data.sensordata
        for _ in range(self.substeps):
            mujoco.mj_step(self.model, self.data)
            touched = touched or sensordata[self._touch_sensor] > 0
        self._touched = bool(touched)

    def tick(self, command: WalkCommand = STOP, head: np.ndarray | None = None) -> np.ndarray:
        """One control tick of the walk (or the get-up while the robot is down)."""
        quat = self.quat
        targets = self.getup.step(quat, self.ctrl)
        if targets is None:
            gz = float(self.index.sensor(self.data, c.TRUNK_GYRO_SENSOR)[2])
            targets = self.walk.step(command, head=head, yaw_rate=gz)
        elif self.getup.just_fell:
            self.walk.reset()
        self.play(targets)
        return targets

    def run(self, command: WalkCommand, seconds: float) -> None:
        for _ in range(int(round(seconds / self.control_dt))):
            self.tick(command)

    @property
    def upright(self) -> bool:
        return not self.getup.down and roll_pitch(self.quat) is not None
