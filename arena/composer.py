"""Compose the field and up to four ERS-7 robots a team into one compiled MuJoCo model.

`compose(blue, red)` builds the field (`arena.field`), attaches `blue` + `red`
copies of `models/ers7/ers7.xml` with `mujoco.MjSpec.attach`, and returns a
`World`: the model, its spec, and the index tables other code needs (where each
robot's state, controls, sensors and camera live; where the ball is).

Names. Every robot's MJCF names get the prefix `robot_prefix(team, player)`,
e.g. joint `fl_knee` of blue player 2 is `blue/2/fl_knee`, its camera
`blue/2/head_camera`, its root body `blue/2/trunk`. Player 1 is the goalkeeper.
`robot_prefix` is the one place that rule lives; use it (or `RobotSlot.name`)
rather than formatting names by hand.

Contacts. MuJoCo lets geoms a and b touch when
`(contype_a & conaffinity_b) or (contype_b & conaffinity_a)`. Bits:
- bit 0 is the world: carpet, walls, goals, beacons and the ball have
  contype = 1, conaffinity = 0b1_1111_1111 (the world and all eight robots);
- robot slot i (0..7, `RobotSlot.index`: blue 1–4, then red 1–4) owns bit i+1:
  its collision geoms have contype = 1 << (i+1) and conaffinity = 1 | every
  *other* robot's bit.
So a robot touches the world, the ball and every other robot — teammate or
opponent — but never itself (its own bit is in neither mask of its geoms).
Visual geoms keep contype = conaffinity = 0. Bits are fixed per slot, whatever
the team sizes, so blue/2's bits are the same in every world.

Lean contacts (`compose(..., contacts="lean")`): `arena.physics_options`.

Team colour. Each robot has its own copy of the `team_marker` material
(`blue/2/team_marker`), set to `arena.colours.TEAM_COLOURS[team]`.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import types
from typing import Mapping, Sequence

import mujoco
import numpy as np

from arena import colours, field, stand_ins
from arena.physics_options import CONTACTS, LEAN_CONDIM, lean_contacts, set_physics_options  # noqa: F401 - part of this module's interface
from arena.body import HomePosture, home_posture  # noqa: F401 - also part of this module's interface
from arena.dimensions import (BALL_RADIUS, DEFAULT_FIELD, GOALKEEPER_PLAYER, PLAYERS_PER_TEAM, TEAMS, FieldDimensions,
                              Team, team_to_world)
from models.ers7 import ERS7
from models.robot import RobotModel


def robot_prefix(team: Team | str, player: int) -> str:
    """The MJCF name prefix of a robot: `robot_prefix("blue", 2) == "blue/2/"`.

    The one definition of the naming rule; everything else calls this.
    """
    if team not in TEAMS:
        raise ValueError(f"team must be one of {TEAMS}, got {team!r}")
    if isinstance(player, bool) or not isinstance(player, (int, np.integer)) or not 1 <= player <= PLAYERS_PER_TEAM:
        raise ValueError(f"player must be an integer in 1..{PLAYERS_PER_TEAM}, got {player!r}")
    return f"{team}/{int(player)}/"


@dataclasses.dataclass(frozen=True, order=True)
class RobotSlot:
    """One robot of a match: its `Team` (a team's name is taken too) and its player number (1 is the goalkeeper)."""

    team: Team
    player: int

    def __post_init__(self):
        robot_prefix(self.team, self.player)  # Validates both fields.
        object.__setattr__(self, "team", Team(self.team))

    @property
    def prefix(self) -> str:
        """The prefix of this robot's MJCF names, e.g. `"blue/2/"`."""
        return robot_prefix(self.team, self.player)

    def name(self, local: str) -> str:
        """The world's name for one of this robot's MJCF names: `slot.name("fl_knee") == "blue/2/fl_knee"`."""
        return self.prefix + local

    @property
    def index(self) -> int:
        """A number 0..7 fixed per slot (blue 1–4 are 0–3, red 1–4 are 4–7); it picks the contact bit."""
        return TEAMS.index(self.team) * PLAYERS_PER_TEAM + self.player - 1

    @property
    def is_goalkeeper(self) -> bool:
        return self.player == GOALKEEPER_PLAYER


def robot_collision_bits(slot: RobotSlot) -> tuple[int, int]:
    """(contype, conaffinity) of a robot's collision geoms; see the module docstring."""
    own = 1 << (slot.index + 1)
    all_robots = field.WORLD_CONAFFINITY & ~field.WORLD_CONTYPE
    return own, field.WORLD_CONTYPE | (all_robots & ~own)


# --- Kick-off ----------------------------------------------------------------

WorldPose = tuple[float, float, float]  # World x (m), y (m), heading (rad, 0 faces +x); team-frame poses: coordination.utilities.Pose.


def kickoff_poses(team: Team | str, n: int, dims: FieldDimensions = DEFAULT_FIELD) -> tuple[WorldPose, ...]:
    """World poses (x, y, heading) of players 1..n of `team` at kick-off.

    The goalkeeper (player 1) stands in its penalty area, on the line through the
    goal's centre; the others stand in their own half, outside the centre circle,
    all facing the opponent goal. Positions are fractions of the field's size, so
    they scale with `dims`.
    """
    if team not in TEAMS:
        raise ValueError(f"team must be one of {TEAMS}, got {team!r}")
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 0 <= n <= PLAYERS_PER_TEAM:
        raise ValueError(f"n must be an integer in 0..{PLAYERS_PER_TEAM}, got {n!r}")
    hl, hw = dims.half_length, dims.half_width
    team_frame = (
        (-hl + 0.4 * dims.penalty_area_depth, 0.0),  # Goalkeeper: in its area, before the goal's centre.
        (-dims.centre_circle_diameter / 2 - 0.25, 0.0),  # Just outside the centre circle, behind the spot.
        (-0.45 * hl, 0.45 * hw),
        (-0.45 * hl, -0.45 * hw),
    )
    poses = []
    for x, y in team_frame[:n]:
        wx, wy, heading = team_to_world(team, x, y, 0.0)
        poses.append((float(wx), float(wy), float(heading)))
    return tuple(poses)


def kickoff_placements(slots: Sequence[RobotSlot], dims: FieldDimensions = DEFAULT_FIELD) -> dict[RobotSlot, WorldPose]:
    """Each robot's kick-off pose: a team's robots, in `slots` order, take its `kickoff_poses` in turn.

    Blue's robots come first, then red's, each in `slots` order (the order a caller places them in).
    """
    placements: dict[RobotSlot, WorldPose] = {}
    for team in TEAMS:
        members = [s for s in slots if s.team == team]
        placements.update(zip(members, kickoff_poses(team, len(members), dims)))
    return placements


# --- The robot's own model ---------------------------------------------------

# `HomePosture` and `home_posture` (the `home` keyframe read from the robot's own compiled model) live in
# `arena.body`, beside its joint limits; imported here for the composed `World`.


def _robot_spec(slot: RobotSlot, robot: RobotModel = ERS7) -> mujoco.MjSpec:
    """A fresh spec of `robot` with `slot`'s team colour and contact bits, ready to attach."""
    spec = mujoco.MjSpec.from_file(str(robot.xml))
    spec.material(robot.team_marker_material).rgba = list(colours.TEAM_COLOURS[slot.team])
    contype, conaffinity = robot_collision_bits(slot)
    for geom in spec.geoms:
        if geom.contype or geom.conaffinity:  # Visual geoms (0, 0) stay out of contacts.
            geom.contype, geom.conaffinity = contype, conaffinity
    stand_ins.add_box_stand_ins(spec)  # What the head cameras draw of its round visuals (arena.stand_ins).
    # The robot's own keyframe would become a world keyframe with every other
    # robot at qpos0; placement goes through World.place_robot instead.
    for key in list(spec.keys):
        spec.delete(key)
    return spec


# --- The composed world ------------------------------------------------------

@dataclasses.dataclass(frozen=True, eq=False)
class RobotIndex:
    """Where one robot lives in the compiled model (indices into MjModel / MjData arrays).

    Attributes:
        slot: which robot.
        root_qpos: first of the 7 `qpos` of its free joint (x, y, z, quaternion w, x, y, z).
        root_qvel: first of the 6 `qvel` of its free joint (linear, then angular velocity).
        joint_qpos: `qpos` addresses of its actuated joints, in `RobotModel.joints` order.
        joint_qvel: `qvel` addresses of the same joints.
        joint_sensors: `sensordata` addresses of its joint encoders (`RobotModel.joint_sensors`), in
            the same order: what a brain reads of its joints.
        ctrl: the slice of `data.ctrl` of its actuators, in `RobotModel.actuators` order.
        actuator_ids: the actuator ids, in `RobotModel.actuators` order (ctrl's indices).
        sensors: its sensors' slices of `data.sensordata`, keyed by their unprefixed names.
        camera_id: its head camera.
        trunk_body_id: its root body.
        body_ids: every body of the robot.
        collision_geom_ids: its geoms that take part in contacts.
    """

    slot: RobotSlot
    root_qpos: int
    root_qvel: int
    joint_qpos: np.ndarray
    joint_qvel: np.ndarray
    joint_sensors: np.ndarray
    ctrl: slice
    actuator_ids: np.ndarray
    sensors: Mapping[str, slice]
    camera_id: int
    trunk_body_id: int
    body_ids: tuple[int, ...]
    collision_geom_ids: tuple[int, ...]

    def collision_discs(self, model: mujoco.MjModel, data: mujoco.MjData) -> list[tuple[float, float, float]]:
        """Ground-plane discs (x, y, radius), world frame, metres: one for the bounding sphere of each
        of its collision geoms, where `data`'s last kinematics pass put them. What a referee's placement
        keeps clear of (`switchsim.pitch.Pitch.occupied`) and how far a robot reaches
        (`World.footprint_radius`)."""
        ids = list(self.collision_geom_ids)
        return [(float(x), float(y), float(radius))
                for (x, y), radius in zip(data.geom_xpos[ids, :2], model.geom_rbound[ids])]

    def sensor(self, data: mujoco.MjData, name: str) -> np.ndarray:
        """The reading (a view into `data.sensordata`) of this robot's sensor `name` (unprefixed)."""
        if name not in self.sensors:
            raise ValueError(f"{self.slot.prefix} has no sensor {name!r}")
        return data.sensordata[self.sensors[name]]


@dataclasses.dataclass(frozen=True, eq=False)
class World:
    """A compiled field with its robots and ball, and where everything is in it.

    Make one with `compose()`. Attributes:
        model: the compiled model (timestep 2 ms, implicit-fast integrator).
        spec: the spec it was compiled from (keep it to recompile after edits).
        dims: the field's sizes.
        robots: the robots, blue players 1..n then red players 1..n.
        ball_qpos: first of the ball's 7 `qpos`; `ball_qvel`: first of its 6 `qvel`.
        ball_body_id, ball_geom_id: the ball's body and geom.
        home: the robots' standing posture (from the model's `home` keyframe).
        robot_model: what every robot in it is (`models.robot.RobotModel`; the ERS-7).
        ball_touch_sensors: `sensordata` addresses, one per robot in `robots` order, of the ball's
            contact sensors: how many contacts the ball has with that robot's body at each physics step
            (`ball_touch_sensors()`; read every step by the match's stepper).
    """

    model: mujoco.MjModel
    spec: mujoco.MjSpec
    dims: FieldDimensions
    robots: tuple[RobotSlot, ...]
    indices: Mapping[RobotSlot, RobotIndex]
    ball_qpos: int
    ball_qvel: int
    ball_body_id: int
    ball_geom_id: int
    home: HomePosture
    robot_model: RobotModel = ERS7
    ball_touch_sensors: np.ndarray = dataclasses.field(default_factory=lambda: _frozen([]))

    def robot(self, team: Team | str, player: int) -> RobotIndex:
        """The index tables of robot (`team`, `player`); ValueError when it is not in this world."""
        slot = RobotSlot(team, player)
        if slot not in self.indices:
            raise ValueError(f"robot {slot.prefix!r} is not in this world (robots: "
                             f"{[s.prefix for s in self.robots]})")
        return self.indices[slot]

    def place_robot(self, data: mujoco.MjData, slot: RobotSlot, pose: WorldPose, set_ctrl: bool = True) -> None:
        """Put a robot at `pose` (world x, y, heading), standing in its home posture, at rest.

        This is a referee's placement: it writes the robot's free joint, its joint
        angles and (with `set_ctrl`) its actuator targets, and zeroes its velocities.
        Call `mujoco.mj_forward` afterwards before reading positions.
        """
        index = self.robot(slot.team, slot.player)
        x, y, heading = (float(v) for v in pose)
        if not all(math.isfinite(v) for v in (x, y, heading)):
            raise ValueError(f"pose must be finite, got {pose!r}")
        q = index.root_qpos
        data.qpos[q:q + 3] = (x, y, self.home.height)
        data.qpos[q + 3:q + 7] = (math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2))
        data.qpos[index.joint_qpos] = self.home.joint_qpos
        data.qvel[index.root_qvel:index.root_qvel + 6] = 0.0
        data.qvel[index.joint_qvel] = 0.0
        if set_ctrl:
            data.ctrl[index.ctrl] = self.home.ctrl

    @functools.cached_property
    def footprint_radius(self) -> float:
        """Metres: how far a robot standing in its home posture reaches from its trunk centre in the
        ground plane (the farthest bounding sphere of its collision geoms; 0.166 m for the ERS-7).

        A referee's placement uses it to put a robot where it touches nothing
        (`switchsim.decisions.return_position`). Measured on the compiled model, robot 0 placed
        alone on a scratch copy of the data; 0 in a world without robots."""
        if not self.robots:
            return 0.0
        data = mujoco.MjData(self.model)
        slot = self.robots[0]
        self.place_robot(data, slot, (0.0, 0.0, 0.0))
        mujoco.mj_kinematics(self.model, data)
        index = self.indices[slot]
        cx, cy = (float(v) for v in data.xpos[index.trunk_body_id, :2])
        return max(math.hypot(x - cx, y - cy) + radius for x, y, radius in index.collision_discs(self.model, data))

    def place_ball(self, data: mujoco.MjData, x: float, y: float) -> None:
        """Put the ball at rest on the carpet at world (x, y)."""
        if not (math.isfinite(x) and math.isfinite(y)):
            raise ValueError(f"ball position must be finite, got ({x!r}, {y!r})")
        data.qpos[self.ball_qpos:self.ball_qpos + 7] = (x, y, BALL_RADIUS, 1.0, 0.0, 0.0, 0.0)
        data.qvel[self.ball_qvel:self.ball_qvel + 6] = 0.0

    def ball_position(self, data: mujoco.MjData) -> np.ndarray:
        """The ball centre's world position (a copy of its free joint's x, y, z)."""
        return data.qpos[self.ball_qpos:self.ball_qpos + 3].copy()

    def reset_to_kickoff(self, data: mujoco.MjData) -> None:
        """Reset `data` and stand every robot at its kick-off pose, the ball on the centre spot."""
        mujoco.mj_resetData(self.model, data)
        for slot, pose in kickoff_placements(self.robots, self.dims).items():
            self.place_robot(data, slot, pose)
        self.place_ball(data, 0.0, 0.0)
        mujoco.mj_forward(self.model, data)


def _count(name: str, value) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or not 0 <= value <= PLAYERS_PER_TEAM:
        raise ValueError(f"{name} must be an integer in 0..{PLAYERS_PER_TEAM}, got {value!r}")
    return int(value)


def compose_spec(blue: int, red: int, dims: FieldDimensions = DEFAULT_FIELD,
                 robot: RobotModel = ERS7) -> tuple[mujoco.MjSpec, tuple[RobotSlot, ...]]:
    """The uncompiled spec of a field with `blue` + `red` robots, each standing at its kick-off spot.

    Use this to add things before compiling; `compose()` is this plus `compile()` and the index tables.
    """
    counts = {Team.BLUE: _count("blue", blue), Team.RED: _count("red", red)}
    spec = field.build_field_spec(dims)
    slots = []
    for team, n in counts.items():
        for player, (x, y, heading) in enumerate(kickoff_poses(team, n, dims), start=1):
            slot = RobotSlot(team, player)
            # The frame puts the robot's trunk (at its own MJCF position) at the kick-off spot,
            # so mj_resetData already leaves the robots apart.
            frame = spec.worldbody.add_frame(
                    pos=[x, y, 0.0], quat=[math.cos(heading / 2), 0.0, 0.0, math.sin(heading / 2)])
            spec.attach(_robot_spec(slot, robot), prefix=slot.prefix, frame=frame)
            slots.append(slot)
    return spec, tuple(slots)


def compose(blue: int, red: int, dims: FieldDimensions = DEFAULT_FIELD, robot: RobotModel = ERS7,
            contacts: str = "full") -> World:
    """Compile a world with `blue` robots of team blue and `red` of team red (0–4 each), all of model `robot`,
    with `contacts` "full" (as the model is written) or "lean" (the module docstring).

    Robots are players 1..n of each team (player 1, the goalkeeper, first). The
    returned model's `qpos0` puts every robot at its kick-off spot with straight
    legs; call `World.reset_to_kickoff` for a standing start.
    """
    if contacts not in CONTACTS:
        raise ValueError(f"contacts must be one of {CONTACTS}, got {contacts!r}")
    spec, slots = compose_spec(blue, red, dims, robot)
    add_ball_touch_sensors(spec, slots, robot)
    model = spec.compile()
    if contacts == "lean":
        lean_contacts(model, robot)
    indices = {slot: _robot_index(model, slot, robot) for slot in slots}
    ball_joint = model.joint(field.BALL_JOINT)
    return World(
            model=model, spec=spec, dims=dims, robots=slots, indices=types.MappingProxyType(indices),
            ball_qpos=int(ball_joint.qposadr[0]), ball_qvel=int(ball_joint.dofadr[0]),
            ball_body_id=model.body(field.BALL_BODY).id, ball_geom_id=model.geom(field.BALL_GEOM).id,
            home=home_posture(robot), robot_model=robot,
            ball_touch_sensors=_frozen([int(model.sensor(ball_touch_sensor_name(s)).adr[0]) for s in slots]))


def ball_touch_sensor_name(slot: RobotSlot) -> str:
    """The name of the ball's contact sensor for `slot`'s robot."""
    return "ball_touch_" + slot.prefix.rstrip("/_")


def add_ball_touch_sensors(spec: mujoco.MjSpec, slots: Sequence[RobotSlot], robot: RobotModel = ERS7) -> None:
    """One MuJoCo contact sensor per robot: the number of contacts between the ball's geom and any geom
    of that robot's body tree, at each physics step. A touch as short as one step is seen (the rollout
    returns every step's `sensordata`); the sensor is computed at the position stage, after collision,
    and changes no dynamics."""
    found = 1  # `data="found"`: bit 0 of the contact sensor's data spec (MuJoCo's mjtConDataField).
    for slot in slots:
        spec.add_sensor(name=ball_touch_sensor_name(slot), type=mujoco.mjtSensor.mjSENS_CONTACT,
                        objtype=mujoco.mjtObj.mjOBJ_GEOM, objname=field.BALL_GEOM,
                        reftype=mujoco.mjtObj.mjOBJ_XBODY, refname=slot.name(robot.root_body),
                        intprm=[found, 0, 1])  # One value: no reduction, num = 1.


def _frozen(values: Sequence[int]) -> np.ndarray:
    array = np.asarray(values, dtype=np.int64)
    array.setflags(write=False)
    return array


def _robot_index(model: mujoco.MjModel, slot: RobotSlot, robot: RobotModel = ERS7) -> RobotIndex:
    root = model.joint(slot.name(robot.free_joint))
    joints = [model.joint(slot.name(j)) for j in robot.joints]
    actuator_ids = [model.actuator(slot.name(a)).id for a in robot.actuators]
    first = actuator_ids[0]
    if actuator_ids != list(range(first, first + len(actuator_ids))):
        raise RuntimeError(f"{slot.prefix} actuators are not contiguous in {robot.name}'s actuator order: "
                           f"{actuator_ids}")
    sensors = {}
    for i in range(model.nsensor):
        name = model.sensor(i).name
        if name.startswith(slot.prefix):
            adr, dim = int(model.sensor_adr[i]), int(model.sensor_dim[i])
            sensors[name[len(slot.prefix):]] = slice(adr, adr + dim)
    encoders = []
    for joint, name in zip(joints, robot.joint_sensors):
        sensor = model.sensor(slot.name(name))
        if (sensor.type[0] != mujoco.mjtSensor.mjSENS_JOINTPOS or sensor.objid[0] != joint.id
                or sensor.dim[0] != 1):
            raise ValueError(f"{robot.name}: sensor {name!r} is not the jointpos sensor of joint "
                             f"{joint.name[len(slot.prefix):]!r}")
        encoders.append(int(sensor.adr[0]))
    trunk = model.body(slot.name(robot.root_body)).id
    bodies = tuple(int(b) for b in np.flatnonzero(model.body_rootid == trunk))
    geoms = tuple(int(g) for g in np.flatnonzero(np.isin(model.geom_bodyid, bodies) & (model.geom_contype != 0)))
    return RobotIndex(
            slot=slot, root_qpos=int(root.qposadr[0]), root_qvel=int(root.dofadr[0]),
            joint_qpos=_frozen([j.qposadr[0] for j in joints]), joint_qvel=_frozen([j.dofadr[0] for j in joints]),
            joint_sensors=_frozen(encoders),
            ctrl=slice(first, first + len(actuator_ids)), actuator_ids=_frozen(actuator_ids),
            sensors=types.MappingProxyType(sensors), camera_id=model.camera(slot.name(robot.camera)).id,
            trunk_body_id=trunk, body_ids=bodies, collision_geom_ids=geoms)
