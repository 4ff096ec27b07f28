"""From the simulator's state to what each brain may see (an `Observation`).

This is the boundary where truth becomes perception: own pose as
`[match] localisation` says (`camera`: none at all — the brain localises
itself from its frames and odometry, and is told only of the referee's
placements, at the poses the rules name; `noisy`: the truth plus white noise;
`truth`: exact); the body sensors are modelled (`switchsim.body_sensors`:
noisy encoders, attitude from the accelerometer, no gyro, trunk height from the
legs, under `[match] body_sensors = "ers7"`); the head camera is rendered when a frame is due
(`camera` level) — by default on a worker thread while the physics runs, so a
frame reaches its brain one brain period (32 ms) after it was taken, stamped
with the capture time and the robot's pose and joints then, as a real camera
frame is; at the `oracle` level the true ball is handed over only when
it lies inside the camera's view cone, with noise; at the `global` level every
robot gets the true ball (a perfect shared world model, no images). Each
rendered frame goes through the camera model (`render.camera_model`, under
`[match] camera_model = "ers7"`: blur from the camera's rotation at capture,
colour response, vignetting, noise) before anyone sees it, `--dump-camera`
included. All randomness comes from the match's one generator: the pose noise
draws from it directly, the camera and body-sensor models each from their own
child of it (`Generator.spawn`, which does not advance it).
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

from arena.dimensions import FieldDimensions, world_to_team
from controllers.attitude import FALL_TILT, roll_pitch_in_heading_frame, tilt_from_z
from controllers.observation import BallPercept, CameraFrame, Observation
from models.ers7 import ERS7
from models.robot import RobotModel
from switchsim.body_sensors import BodySensors
from switchsim.config import control_every
from switchsim.stats import robot_name

ORACLE_NOISE_FRACTION = 0.05  # Oracle ball noise: standard deviation per metre of distance.
ORACLE_MAX_RANGE = 4.0  # Metres: beyond this an oracle camera would not resolve the ball.


class Sensing:
    """Builds every robot's observation at each brain step (every `motion_frames` control ticks).

    Args:
      model: the compiled world.
      robots: the robots' handles (`switchsim.robots.RobotHandle`).
      match: the match configuration (perception level, rates, noise).
      dims: the field.
      rng: the match's random generator.
      dump_camera: folder for sample head-camera frames, or None.
      robot: the robots' model (`models.robot.RobotModel`): their camera and IMU sensors.
    """

    def __init__(self, model, robots, match, dims: FieldDimensions, rng: np.random.Generator,
                 dump_camera=None, robot: RobotModel = ERS7):
        self.model = model
        self._gyro = robot.gyro_sensor
        self._accel = robot.accel_sensor
        camera_rng, body_rng = rng.spawn(2)  # Children: the parent's own draws stay as they were.
        dt = model.opt.timestep  # The match's physics.timestep.
        brain_dt = match.motion_frames * control_every(match.control_hz, dt) * dt
        self.body = BodySensors(len(robots), brain_dt, body_rng) if match.body_sensors == "ers7" else None
        self.camera_model = None  # render.camera_model.CameraModel under camera_model = "ers7".
        self.robots = robots
        # Index arrays into the data, robot by robot, for reading the whole team at once.
        self._robot_order = np.arange(len(robots))
        self._trunk_ids = np.array([r.trunk_body_id for r in robots], dtype=np.intp)
        self._joint_sensors = np.array([r.joint_sensors for r in robots], dtype=np.intp)
        addresses = np.arange(model.nsensordata)
        self._accel_sensors = np.array([addresses[r.sensors[self._accel]] for r in robots], dtype=np.intp)
        self.level = match.perception
        self.match = match
        self.dims = dims
        self.rng = rng
        self.camera_period = 1.0 / match.camera_hz
        self._next_frame = 0.0
        self.last_fallen = [False] * len(robots)
        self.last_frames: list[CameraFrame | None] = [None] * len(robots)
        self.frames_rendered = 0
        self.render_seconds = 0.0  # Wall time the caller spent rendering or waiting for the camera thread.
        # The true ball (world x, y) when the frames handed over this tick were taken: scoring only.
        self.frame_ball_truth: np.ndarray | None = None
        self._pending: tuple | None = None  # Capture-time facts, ball and camera spin of the frame in flight.
        self._ball = model.body("ball").id
        self._cameras = None
        self._fovy = math.radians(robot.camera_fovy_deg) / 2
        self._fovx = math.atan(math.tan(self._fovy) * robot.camera_width / robot.camera_height)
        self.dump = None
        self.localisation = match.localisation_level
        # Announced placements (robot index -> world pose), written by `switchsim.pitch.Pitch`.
        self.placements: dict[int, tuple[float, float, float]] = {}
        if self.level == "camera":
            self._camera_names = [model.camera(r.camera_id).name for r in robots]
            if match.camera_model == "ers7":
                from render.camera_model import CameraModel

                self.camera_model = CameraModel(camera_rng, robot.camera_width, robot.camera_height)
            if match.camera_thread:
                from render.camera_thread import CameraThread

                self._cameras = CameraThread(model, self._camera_names, robot.camera_width, robot.camera_height)
            else:
                from render.head_cameras import HeadCameras

                self._cameras = HeadCameras(model, self._camera_names, robot.camera_width, robot.camera_height,
                                            fps=match.camera_hz)
            if dump_camera is not None:
                from switchsim.camera_dump import CameraDump

                self.dump = CameraDump(dump_camera, [robot_name(r) for r in robots])

    def true_pose(self, data: mujoco.MjData, i: int) -> tuple[float, float, float]:
        """Robot i's true planar pose (x, y, heading), world frame."""
        r = self.robots[i]
        x, y = data.xpos[r.trunk_body_id, 0], data.xpos[r.trunk_body_id, 1]
        m = data.xmat[r.trunk_body_id]
        return float(x), float(y), float(math.atan2(m[3], m[0]))

    def sense(self, data: mujoco.MjData, t: float, brains) -> list[Observation]:
        frame_due = self._cameras is not None and t >= self._next_frame - 1e-9
        if frame_due:
            self._next_frame += self.camera_period
        ball_world = data.xpos[self._ball]
        # Every robot's trunk pose and body sensors in one read of the data's arrays (the same
        # numbers as robot by robot: `true_pose`, `_body`).
        trunk = self._trunk_ids
        xy = data.xpos[trunk, :2].tolist()
        xmat = data.xmat[trunk]
        zz = xmat[:, 8].tolist()
        headings = [math.atan2(m3, m0) for m3, m0 in xmat[:, [3, 0]].tolist()]
        bodies = self._bodies(data, xmat, headings)
        out = []
        for i, r in enumerate(self.robots):
            self.last_fallen[i] = tilt_from_z(zz[i]) > FALL_TILT
            (x, y), heading = xy[i], headings[i]
            pose = self._pose(r.slot.team, x, y, heading)
            obs = Observation(t=t, pose=pose, **bodies[i])
            placed = self.placements.pop(i, None)
            if placed is not None:
                obs.placed = world_to_team(r.slot.team, *placed)
            if self.level == "camera":
                pass  # Frames are attached below, once every robot's capture-time facts are known.
            elif self.level == "oracle":
                obs.ball_percept = self._oracle(data, r, ball_world)
            else:
                obs.ball_percept = BallPercept(world_to_team(r.slot.team, float(ball_world[0]), float(ball_world[1])))
            out.append(obs)
        if self.level == "camera":
            self._camera_frames(data, t, out, frame_due)
        return out

    def _pose(self, team: str, x: float, y: float, heading: float):
        """The pose handed to the brain: None under camera localisation (the brain estimates it)."""
        if self.localisation == "camera":
            return None
        if self.localisation == "truth":
            return world_to_team(team, x, y, heading)
        nx = self.rng.normal(0.0, self.match.pose_noise_xy, 2) if self.match.pose_noise_xy > 0 else (0, 0)
        nh = self.rng.normal(0.0, self.match.pose_noise_heading) if self.match.pose_noise_heading > 0 else 0
        return world_to_team(team, x + nx[0], y + nx[1], heading + nh)

    def _bodies(self, data: mujoco.MjData, xmat: np.ndarray, headings: list[float]) -> list[dict]:
        """Every robot's body-sensor fields of its `Observation`: modelled (ers7) or exact (ideal).

        The encoders (MJCF jointpos sensors) are computed with the rest of the sensors and the body
        poses at the last physics step's start, so joints, accelerometer and attitude are of one instant."""
        joints = data.sensordata[self._joint_sensors]  # (robots, joints): a copy.
        if self.body is not None:
            readings = self.body.read_all(self._robot_order, joints, data.sensordata[self._accel_sensors])
            return [dict(trunk_height=b.trunk_height, trunk_roll=b.trunk_roll, trunk_pitch=b.trunk_pitch,
                         trunk_quat=b.trunk_quat, yaw_rate=b.yaw_rate, joints=b.joints) for b in readings]
        out = []
        for i, r in enumerate(self.robots):
            m = xmat[i]
            # The trunk's z axis in the world is xmat's third column.
            roll, pitch = roll_pitch_in_heading_frame(m[2], m[5], m[8], headings[i])
            out.append(dict(trunk_height=float(data.xpos[r.trunk_body_id, 2]), trunk_roll=roll, trunk_pitch=pitch,
                            trunk_quat=data.xquat[r.trunk_body_id].copy(),
                            yaw_rate=float(r.sensor(data, self._gyro)[2]), joints=joints[i]))
        return out

    def _camera_spin(self, data: mujoco.MjData) -> list[np.ndarray]:
        """Each head camera's angular velocity (rad/s, camera frame) now: the motion blur's cause."""
        if self.camera_model is None:
            return [np.zeros(3)] * len(self.robots)
        out = []
        velocity = np.zeros(6)
        for r in self.robots:
            mujoco.mj_objectVelocity(self.model, data, mujoco.mjtObj.mjOBJ_CAMERA, r.camera_id, velocity, 1)
            out.append(velocity[:3].copy())
        return out

    def _camera_frames(self, data: mujoco.MjData, t: float, obs: list[Observation], frame_due: bool) -> None:
        """Attach camera frames: the one in flight (threaded) or one rendered now (synchronous)."""
        t0 = _now()
        self.frame_ball_truth = None
        threaded = self.match.camera_thread
        if threaded and self._pending is not None:
            facts, ball, spin = self._pending
            images = self._cameras.collect()
            self._pending = None
            self._attach(obs, images, facts, ball, spin)
        if frame_due:
            facts = [dict(t=o.t, pose=o.pose, joints=o.joints, trunk_height=o.trunk_height,
                          trunk_roll=o.trunk_roll, trunk_pitch=o.trunk_pitch) for o in obs]
            ball = data.xpos[self._ball, :2].copy()
            spin = self._camera_spin(data)
            if threaded:
                self._cameras.submit(data.qpos)
                self._pending = (facts, ball, spin)
            else:
                self._attach(obs, self._cameras.render_all(data), facts, ball, spin)
        self.render_seconds += _now() - t0

    def _attach(self, obs: list[Observation], images: dict, facts: list[dict], ball: np.ndarray,
                spin: list[np.ndarray]) -> None:
        for i, o in enumerate(obs):
            image, space = images[self._camera_names[i]], "rgb"
            if self.camera_model is not None:  # In robot order: the noise draws are the same every run.
                image, space = self.camera_model.sense(image, spin[i]), "yuv"  # The sensor's native YUV.
            o.frame = CameraFrame(pixels=image, space=space, **facts[i])
            self.last_frames[i] = o.frame
        self.frames_rendered += len(obs)
        self.frame_ball_truth = ball

    def _oracle(self, data, r, ball_world) -> BallPercept | None:
        """The true ball, with distance-proportional noise, when it is inside the camera's view cone."""
        cam_pos = data.cam_xpos[r.camera_id]
        cam_mat = data.cam_xmat[r.camera_id].reshape(3, 3)
        rel = cam_mat.T @ (ball_world - cam_pos)  # Camera frame: looks along -z, y up.
        depth = -rel[2]
        if depth <= 0.05 or depth > ORACLE_MAX_RANGE:
            return None
        if abs(math.atan2(rel[0], depth)) > self._fovx or abs(math.atan2(rel[1], depth)) > self._fovy:
            return None
        dist = float(np.linalg.norm(ball_world[:2] - cam_pos[:2]))
        noise = self.rng.normal(0.0, ORACLE_NOISE_FRACTION * max(dist, 0.2), 2)
        x, y = ball_world[0] + noise[0], ball_world[1] + noise[1]
        return BallPercept(world_to_team(r.slot.team, float(x), float(y)), confidence=1.0)

    def close(self) -> None:
        if self._cameras is not None:
            self._cameras.close()


def _now() -> float:
    import time

    return time.perf_counter()
