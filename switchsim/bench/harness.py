"""A test and bench harness: one ERS-7 alone in MuJoCo, sensors in, walk/get-up targets out.

Used by the tests in `tests/controllers/` and by `switchsim bench gait` to try
the walk, the get-up and the skills on one robot without a match; a match
runs its robots through `controllers.brain.Brain` and `switchsim.match`,
with the same pieces (`OmniWalk`, `GetUp`). The robot is moved only through `MjData.ctrl`
(the position actuators); nothing here sets forces or positions of the trunk
after `reset`.

Physics at the model's timestep (2 ms), or `physics.timestep` when a
`PhysicsConfig` is given; control every `RobotSim.substeps` steps (125 Hz).
"""

from __future__ import annotations

import argparse
import math

import mujoco
import numpy as np

from arena import composer
from controllers.attitude import roll_pitch, yaw_angle
from controllers.getup import GetUp
from controllers.walk import OmniWalk, STOP, WalkCommand
from models.ers7 import constants as c
from switchsim.body_sensors import BodySensors
from switchsim import arg_types
from switchsim.config import Config, MatchConfig, PhysicsConfig, control_every, physics_options

# Physics steps per control tick with the default 2-ms step, as in a match: 4 × 2 ms = 8 ms
# (125 Hz; `[match] control_hz`, `[physics] timestep`). A RobotSim's own is `substeps`.
CONTROL_SUBSTEPS = Config().control_every


def apply_physics(model: mujoco.MjModel, physics: PhysicsConfig) -> mujoco.MjModel:
    """Give a compiled single-robot model a match's `[physics]` settings (step, solver, lean contacts)."""
    composer.set_physics_options(model, **physics_options(physics))
    if physics.contacts == "lean":
        composer.lean_contacts(model)
    return model


def add_physics_arguments(parser: argparse.ArgumentParser, config_help: str) -> None:
    """The benches' `--config FILE` (its help says what the bench takes from the file) and
    `--timestep SECONDS` (overriding the file's step); `config_from_args` reads them."""
    parser.add_argument("--config", metavar="FILE", type=arg_types.in_file, default=None, help=config_help)
    parser.add_argument("--timestep", type=arg_types.positive_float, default=None, metavar="SECONDS",
                        help="physics step, overriding the file's: 0.002, 0.004 or 0.008")


def config_from_args(args: argparse.Namespace) -> Config:
    """The configuration `--config` and `--timestep` ask for: the file's (every key at its default
    without one), with the step replaced. A bad file or step raises `ConfigError` (exit 2 from the CLI)."""
    from switchsim import config as cfg

    config = cfg.load(args.config) if getattr(args, "config", None) else cfg.Config()
    if getattr(args, "timestep", None) is not None:
        config = config.replace(physics={"timestep": args.timestep})
    return config


def physics_from_args(args: argparse.Namespace) -> PhysicsConfig | None:
    """The `[physics]` settings `--config` / `--timestep` ask for, or None when neither was given
    (a bench then uses its model as it is)."""
    if getattr(args, "config", None) is None and getattr(args, "timestep", None) is None:
        return None
    return config_from_args(args).physics


class RobotSim:
    """One robot (the free body `trunk`) in a MuJoCo model, driven by an `OmniWalk` and a `GetUp`.

    Args:
        model: a model containing the ERS-7 (names as in `models.ers7.constants`,
            no prefix); `models/ers7/scene.xml` when None.
        walk: the walk; a default `OmniWalk` when None.
        yaw_loop, balance: feed the gyro's yaw rate / the trunk's roll and pitch to the walk.
        physics: a match's `[physics]` settings, applied to the model (None: the model as it is).
        body_sensors: when given, the get-up reads the trunk's attitude from this model of the
            ERS-7's accelerometer (`switchsim.body_sensors`, as a brain does in a match) instead
            of the simulator's true orientation.
    """

    def __init__(self, model: mujoco.MjModel | None = None, walk: OmniWalk | None = None,
                 yaw_loop: bool = True, balance: bool = False, physics: PhysicsConfig | None = None,
                 body_sensors: BodySensors | None = None):
        self.model = model if model is not None else mujoco.MjModel.from_xml_path(str(c.SCENE_XML))
        if physics is not None:
            apply_physics(self.model, physics)
        # Physics steps per control tick: the control period stays 1 / control_hz whatever the step.
        self.substeps = control_every(MatchConfig().control_hz, self.model.opt.timestep)
        self.data = mujoco.MjData(self.model)
        self.walk = walk or OmniWalk(control_dt=self.substeps * self.model.opt.timestep)
        self.getup = GetUp(self.walk.stand_targets(), control_dt=self.walk.control_dt)
        self.yaw_loop = yaw_loop
        self.balance = balance
        self._act = np.array([self.model.actuator(name).id for name in c.ACTUATORS])
        self._gyro = self.model.sensor(c.TRUNK_GYRO_SENSOR)
        self._quat = self.model.sensor(c.TRUNK_QUAT_SENSOR)
        self._accel = self.model.sensor(c.TRUNK_ACCEL_SENSOR)
        self._joint_qpos = np.array([self.model.jnt_qposadr[self.model.joint(j).id] for j in c.JOINTS])
        self.body_sensors = body_sensors
        self._root_qpos = self.model.jnt_qposadr[self.model.joint(c.FREE_JOINT).id]
        self.reset()

    def reset(self, pose: tuple[float, float, float] = (0.0, 0.0, 0.0), settle: float = 0.3,
              before_settle=None) -> None:
        """Put the robot in the `home` keyframe at world (x, y, heading) and let it settle.

        `before_settle(model, data)`, if given, runs after the keyframe reset and
        before the settling steps (to place other bodies, e.g. a ball).
        """
        m, d = self.model, self.data
        key = m.key(c.HOME_KEYFRAME).id
        mujoco.mj_resetDataKeyframe(m, d, key)
        a = self._root_qpos
        d.qpos[a] = pose[0]
        d.qpos[a + 1] = pose[1]
        d.qpos[a + 3:a + 7] = (math.cos(pose[2] / 2), 0.0, 0.0, math.sin(pose[2] / 2))
        self.walk.reset()
        self.getup.reset()
        if self.body_sensors is not None:
            self.body_sensors.reset(0)
        self.ctrl = self.walk.stand_targets()
        d.ctrl[self._act] = self.ctrl
        if before_settle is not None:
            before_settle(m, d)
        mujoco.mj_forward(m, d)
        self.run(STOP, settle)

    @property
    def quat(self) -> np.ndarray:
        adr = self._quat.adr[0]
        return self.data.sensordata[adr:adr + 4].copy()

    def sensed_quat(self) -> np.ndarray:
        """The trunk's attitude as the get-up reads it: true, or from the modelled accelerometer."""
        if self.body_sensors is None:
            return self.quat
        adr = self._accel.adr[0]
        reading = self.body_sensors.read(0, self.data.qpos[self._joint_qpos], self.data.sensordata[adr:adr + 3])
        return reading.trunk_quat

    @property
    def pose(self) -> tuple[float, float, float]:
        """World (x, y, heading) of the trunk (ground truth)."""
        a = self._root_qpos
        q = self.data.qpos[a + 3:a + 7]
        return float(self.data.qpos[a]), float(self.data.qpos[a + 1]), yaw_angle(q)

    @property
    def time(self) -> float:
        return float(self.data.time)

    def tick(self, command: WalkCommand = STOP, head: np.ndarray | None = None) -> np.ndarray:
        """One control tick: choose targets (get-up if down, else the walk), then step the physics."""
        quat = self.quat
        targets = self.getup.step(self.sensed_quat(), self.ctrl)
        if targets is None:
            roll, pitch = roll_pitch(quat)
            gz = float(self.data.sensordata[self._gyro.adr[0] + 2])
            targets = self.walk.step(command, head=head,
                                     roll=roll if self.balance else 0.0,
                                     pitch=pitch if self.balance else 0.0,
                                     yaw_rate=gz if self.yaw_loop else None)
        elif self.getup.just_fell:
            self.walk.reset()
        self.ctrl = targets
        self.data.ctrl[self._act] = targets
        for _ in range(self.substeps):
            mujoco.mj_step(self.model, self.data)
        return targets

    def run(self, command: WalkCommand, seconds: float) -> None:
        """Hold one command for `seconds` of simulated time."""
        for _ in range(int(round(seconds / (self.substeps * self.model.opt.timestep)))):
            self.tick(command)
