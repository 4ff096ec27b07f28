"""The whole chain on rendered frames: head camera image → detector → estimate → filter.

Two worlds: a small scene built here from the head geometry in
`models/ers7/constants.py` (with the arena's colours as distractors, and shiny
materials to stress the detector with highlights), and the real field with
robots from `arena.composer`. The ball stands at known places; errors must stay
within the DESIGN's targets (§6), and a robot whose ball is hidden must never
report one.
"""

from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from arena import colours  # noqa: E402
from arena.dimensions import BALL_RADIUS  # noqa: E402
from models.ers7 import constants as ers7  # noqa: E402
from perception import (BallDetector, BallFilter, BallState, DEFAULT_INTRINSICS, Pose, camera_in_robot,  # noqa: E402
                        estimate_ball, head_camera_in_trunk, split_trunk_pose)
from perception.camera_geometry import camera_frame_from_mujoco  # noqa: E402
from render.head_cameras import HeadCameras  # noqa: E402

TRUNK_HEIGHT = 0.125  # Metres: the test robot's trunk centre above the carpet.
K = DEFAULT_INTRINSICS


def _rgba(c) -> str:
    return " ".join(f"{v:g}" for v in c)


def _vec(v) -> str:
    return " ".join(f"{x:g}" for x in v)


def head_scene_xml(specular: float = 0.5) -> str:
    """A trunk with the ERS-7 head chain and camera, a ball, and the arena's other colours around."""
    distractors = [
        # (type, pos, size, colour): a goal, beacons, team markers, lines, a white robot-sized box.
        ("box", (2.2, 0.9, 0.15), (0.15, 0.4, 0.15), colours.GOAL_YELLOW),
        ("box", (-2.2, -0.9, 0.15), (0.15, 0.4, 0.15), colours.GOAL_SKY_BLUE),
        ("cylinder", (1.0, -1.6, 0.25), (0.05, 0.05), colours.BEACON_PINK),
        ("cylinder", (1.0, -1.6, 0.15), (0.05, 0.05), colours.GOAL_YELLOW),
        ("cylinder", (1.0, -1.6, 0.05), (0.05, 0.05), colours.BEACON_WHITE),
        ("cylinder", (-1.0, 1.6, 0.25), (0.05, 0.05), colours.BEACON_PINK),
        ("cylinder", (-1.0, 1.6, 0.15), (0.05, 0.05), colours.GOAL_SKY_BLUE),
        ("box", (0.9, 0.6, 0.13), (0.06, 0.002, 0.025), colours.TEAM_COLOURS["red"]),
        ("box", (0.9, -0.5, 0.13), (0.06, 0.002, 0.025), colours.TEAM_COLOURS["blue"]),
        ("box", (1.6, 0.0, 0.001), (0.0125, 1.8, 0.001), colours.LINE_WHITE),
        ("box", (-0.7, 0.3, 0.06), (0.115, 0.05, 0.055), colours.ROBOT_WHITE),
    ]
    geoms = "\n".join(
        f'<geom type="{t}" pos="{_vec(p)}" size="{_vec(s)}" rgba="{_rgba(c)}" material="shiny" contype="0" '
        f'conaffinity="0"/>' for t, p, s, c in distractors)
    return f"""
<mujoco>
  <compiler angle="radian"/>
  <statistic center="0 0 0" extent="4"/>
  <visual>
    <quality shadowsize="0" offsamples="0" numslices="12" numstacks="6"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.45 0.45 0.45" specular="0.2 0.2 0.2"/>
  </visual>
  <asset><material name="shiny" specular="{specular}" shininess="0.5"/></asset>
  <worldbody>
    <light directional="true" pos="0 0 5" dir="0.3 0.2 -1" diffuse="0.6 0.6 0.6" specular="0.3 0.3 0.3"/>
    <geom type="plane" size="3 2 0.1" rgba="{_rgba(colours.CARPET_GREEN)}"/>
    {geoms}
    <body name="ball" pos="1 0 {BALL_RADIUS}">
      <freejoint name="ball"/>
      <geom name="ball" type="sphere" size="{BALL_RADIUS}" rgba="{_rgba(colours.BALL_ORANGE)}" material="shiny"/>
    </body>
    <body name="trunk" pos="0 0 {TRUNK_HEIGHT}">
      <freejoint name="root"/>
      <geom type="box" size="0.115 0.05 0.055" rgba="{_rgba(colours.ROBOT_WHITE)}" contype="0" conaffinity="0"/>
      <body name="neck" pos="{_vec(ers7.NECK_TILT_POSITION)}">
        <joint name="neck_tilt" axis="{_vec(ers7.NECK_TILT_AXIS)}"/>
        <inertial pos="0 0 0" mass="0.01" diaginertia="1e-5 1e-5 1e-5"/>
        <body name="head" pos="0 0 {ers7.NECK_LENGTH}">
          <joint name="head_pan" axis="{_vec(ers7.HEAD_PAN_AXIS)}"/>
          <joint name="head_nod" axis="{_vec(ers7.HEAD_NOD_AXIS)}"/>
          <inertial pos="0 0 0" mass="0.01" diaginertia="1e-5 1e-5 1e-5"/>
          <camera name="head_camera" pos="{_vec(ers7.CAMERA_OFFSET)}" xyaxes="0 -1 0 0 0 1"
                  fovy="{ers7.CAMERA_FOVY_DEG}"/>
        </body>
      </body>
    </body>
  </worldbody>
</mujoco>"""


class HeadScene:
    """The small scene: place the robot, its head and the ball; render; know the truth."""

    def __init__(self, specular: float = 0.5):
        self.model = mujoco.MjModel.from_xml_string(head_scene_xml(specular))
        self.data = mujoco.MjData(self.model)
        self.cameras = HeadCameras(self.model)
        self.cam = self.model.camera("head_camera").id
        self.trunk = self.model.body("trunk").id
        self._root = self.model.joint("root").qposadr[0]
        self._ball = self.model.joint("ball").qposadr[0]
        self._head = [self.model.joint(j).qposadr[0] for j in ers7.HEAD_JOINTS]

    def set(self, robot=(0.0, 0.0, 0.0), head=(0.0, 0.0, 0.0), ball=(1.0, 0.0), pitch: float = 0.0) -> None:
        x, y, theta = robot
        q = self.data.qpos
        q[self._root:self._root + 3] = (x, y, TRUNK_HEIGHT)
        quat = np.zeros(4)
        mujoco.mju_euler2Quat(quat, np.array([0.0, pitch, theta]), "XYZ")
        q[self._root + 3:self._root + 7] = quat
        q[self._head] = head
        q[self._ball:self._ball + 7] = (*ball, BALL_RADIUS, 1, 0, 0, 0)
        mujoco.mj_forward(self.model, self.data)

    def hide_ball(self) -> None:
        self.data.qpos[self._ball + 2] = -1.0  # Under the carpet: a blindfolded robot.
        mujoco.mj_forward(self.model, self.data)

    def image(self) -> np.ndarray:
        return self.cameras.render(self.data, "head_camera")

    def trunk_pose(self) -> Pose:
        return Pose(self.data.xpos[self.trunk].copy(), self.data.xmat[self.trunk].reshape(3, 3).copy())

    def ball_pixel(self, ball_xyz) -> tuple[float, float] | None:
        rotation = camera_frame_from_mujoco(self.data.cam_xmat[self.cam])
        return K.project(rotation.T @ (np.asarray(ball_xyz) - self.data.cam_xpos[self.cam]))


@pytest.fixture(scope="module")
def scene():
    s = HeadScene()
    yield s
    s.cameras.close()


@pytest.fixture(scope="module")
def detector():
    return BallDetector()


def _in_view(uv, margin: float) -> bool:
    return uv is not None and margin <= uv[0] <= K.width - 1 - margin and margin <= uv[1] <= K.height - 1 - margin


def _bearing_error(a: float, b: float) -> float:
    return math.degrees(abs((a - b + math.pi) % (2 * math.pi) - math.pi))


def _sample_views(scene: HeadScene, rng, n: int, max_distance: float):
    """Random robot poses, head angles and ball places with the ball well inside the image."""
    views = []
    while len(views) < n:
        robot = (rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-math.pi, math.pi))
        distance = rng.uniform(0.25, max_distance)
        bearing = rng.uniform(-1.3, 1.3)
        ball = (robot[0] + distance * math.cos(robot[2] + bearing), robot[1] + distance * math.sin(robot[2] + bearing))
        if abs(ball[0]) > 2.0 or abs(ball[1]) > 1.4:
            continue
        head = (-rng.uniform(0.0, 0.7), bearing + rng.uniform(-0.35, 0.35), rng.uniform(-0.2, 0.4))
        pitch = rng.uniform(-0.05, 0.05)
        scene.set(robot, head, ball, pitch)
        if _in_view(scene.ball_pixel((*ball, BALL_RADIUS)), margin=10):
            views.append((robot, head, ball, pitch))
    return views


def test_chain_errors_within_the_targets(scene, detector):
    """DESIGN §6: detection ≥ 95 % within 2 m, median distance error ≤ 10 % within 1.5 m, median bearing ≤ 2°.

    Here, with exact joint readings and trunk pose, the chain must do far better.
    """
    rng = np.random.default_rng(2024)
    distance_errors, bearing_errors, found = [], [], 0
    views = _sample_views(scene, rng, 40, max_distance=2.0)
    for robot, head, ball, pitch in views:
        scene.set(robot, head, ball, pitch)
        detection = detector.detect(scene.image())
        if detection is None:
            continue
        found += 1
        # What the robot knows: its joint readings, its pose, its trunk height and tilt.
        robot_pose, trunk_in_robot = split_trunk_pose(scene.trunk_pose())
        camera = trunk_in_robot.compose(head_camera_in_trunk(*head))
        est = estimate_ball(detection, camera, robot_pose)
        true_rel = np.subtract(ball, robot[:2])
        true_distance = float(np.linalg.norm(true_rel))
        true_bearing = math.atan2(true_rel[1], true_rel[0]) - robot[2]
        np.testing.assert_allclose(est.field_xy, ball, atol=0.05 * true_distance + 0.01)
        if true_distance <= 1.5:
            distance_errors.append(abs(est.distance - true_distance) / true_distance)
        bearing_errors.append(_bearing_error(est.bearing, true_bearing))
    assert found / len(views) >= 0.95
    assert np.median(distance_errors) <= 0.05
    assert max(distance_errors) <= 0.10
    assert np.median(bearing_errors) <= 1.0
    assert max(bearing_errors) <= 2.0


@pytest.mark.parametrize("ball, head", [((0.30, 0.0), (-0.7, 0.0, -0.2)), ((0.8, 0.3), (-0.2, 0.35, 0.0)),
                                        ((1.5, -0.4), (-0.1, -0.26, 0.0)), ((2.5, 0.2), (0.0, 0.08, 0.0))])
def test_ball_at_known_places(scene, detector, ball, head):
    scene.set((0.0, 0.0, 0.0), head, ball)
    detection = detector.detect(scene.image())
    assert detection is not None
    est = estimate_ball(detection, camera_in_robot(*head, TRUNK_HEIGHT))
    true_distance = math.hypot(*ball)
    assert est.distance == pytest.approx(true_distance, rel=0.05)
    assert _bearing_error(est.bearing, math.atan2(ball[1], ball[0])) < 1.0
    np.testing.assert_allclose(est.robot_xy, ball, atol=0.05 * true_distance)


def test_ball_cut_by_the_image_edge(scene, detector):
    """Head turned so the ball sits at the image's side: still found, flagged, and placed roughly right."""
    ball = (0.6, 0.0)
    for pan in np.linspace(0.0, 0.8, 33):
        scene.set((0.0, 0.0, 0.0), (-0.45, float(pan), 0.0), ball)
        uv = scene.ball_pixel((*ball, BALL_RADIUS))
        if uv is not None and uv[0] > K.width - 3:
            break
    else:
        pytest.fail("could not put the ball's centre at the image edge")
    head = (-0.45, float(pan), 0.0)
    detection = detector.detect(scene.image())
    assert detection is not None and detection.touches_edge
    est = estimate_ball(detection, camera_in_robot(*head, TRUNK_HEIGHT))
    np.testing.assert_allclose(est.robot_xy, ball, atol=0.06)


def test_blindfolded_robot_never_sees_a_ball(scene, detector):
    """Ball hidden: the robot looks at every distractor (goals, beacons, markers, lines) in turn; no detection."""
    rng = np.random.default_rng(9)
    targets = [(2.2, 0.9), (-2.2, -0.9), (1.0, -1.6), (-1.0, 1.6), (0.9, 0.6), (0.9, -0.5), (1.6, 0.0), (-0.7, 0.3)]
    frames, busy = 0, 0
    for tx, ty in targets:
        for _ in range(6):
            x, y = rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)
            heading = math.atan2(ty - y, tx - x) + rng.uniform(-0.3, 0.3)
            head = (-rng.uniform(0.0, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(-0.1, 0.35))
            scene.set((x, y, heading), head)
            scene.hide_ball()
            image = scene.image()
            assert detector.detect(image) is None
            assert not detector.mask(image).any()
            frames += 1
            # Count the frames where something other than carpet and sky is in sight.
            greenish = (image[..., 1] >= image[..., 0]) & (image[..., 1] >= image[..., 2])
            carpet_or_sky = greenish | (image.max(axis=2) < 30)
            busy += np.count_nonzero(~carpet_or_sky) > 100
    print(f"{busy} of {frames} frames with distractors in sight")
    assert busy >= frames // 2


def test_filter_over_rendered_frames(scene, detector):
    """Seen for a second: VISIBLE at the right place; then hidden: RECENT, ageing; later LOST."""
    head, ball = (-0.3, 0.1, 0.0), (1.0, 0.2)
    camera = camera_in_robot(*head, TRUNK_HEIGHT)
    ball_filter = BallFilter()
    t, frame = 0.0, 1 / 30
    for _ in range(30):
        scene.set((0.0, 0.0, 0.0), head, ball)
        detection = detector.detect(scene.image())
        belief = ball_filter.update(t, estimate_ball(detection, camera) if detection else None)
        t += frame
    assert belief.state is BallState.VISIBLE
    np.testing.assert_allclose(belief.position, ball, atol=0.03)
    scene.hide_ball()
    for _ in range(30):
        detection = detector.detect(scene.image())
        assert detection is None
        belief = ball_filter.update(t, None)
        t += frame
    assert belief.state is BallState.RECENT and belief.age == pytest.approx(1.0, abs=0.05)
    np.testing.assert_allclose(belief.position, ball, atol=0.05)
    assert ball_filter.update(t + 5.0, None).state is BallState.LOST


def test_without_highlights_too(detector):
    """The arena's materials have no specular highlight; the detector works on either."""
    matte = HeadScene(specular=0.0)
    try:
        matte.set((0.0, 0.0, 0.0), (-0.3, 0.0, 0.0), (1.0, 0.0))
        detection = detector.detect(matte.image())
        assert detection is not None
        assert estimate_ball(detection, camera_in_robot(-0.3, 0.0, 0.0, TRUNK_HEIGHT)).distance == \
            pytest.approx(1.0, rel=0.05)
    finally:
        matte.cameras.close()


# --- The real field ----------------------------------------------------------

@pytest.fixture(scope="module")
def field():
    from arena.composer import compose

    world = compose(4, 4)
    data = mujoco.MjData(world.model)
    cameras = HeadCameras(world.model)
    yield world, data, cameras
    cameras.close()


def _head_readings(index, data) -> list[float]:
    return [float(index.sensor(data, f"{j}_pos")[0]) for j in ers7.HEAD_JOINTS]


def test_field_chain_from_joint_sensors(field, detector):
    """On the composed field: the ball at known places, seen by blue/2 from its sensors and its true pose."""
    world, data, cameras = field
    slot = next(s for s in world.robots if s.team == "blue" and s.player == 2)
    index = world.robot("blue", 2)
    camera_name = slot.name(ers7.HEAD_CAMERA)
    errors = []
    for (rx, ry, rth), (bx, by), head in [((-1.0, 0.0, 0.0), (-0.2, 0.1), (-0.3, 0.1, 0.0)),
                                         ((0.5, 0.5, math.pi / 2), (0.6, 1.5), (-0.2, -0.1, 0.0)),
                                         ((1.0, -0.8, math.pi), (0.3, -0.6), (-0.4, -0.25, 0.1)),
                                         ((-2.0, 1.0, -0.5), (-0.9, 0.5), (-0.1, 0.0, 0.0))]:
        world.reset_to_kickoff(data)
        world.place_robot(data, slot, (rx, ry, rth))
        data.qpos[index.joint_qpos[-3:]] = head  # HEAD_JOINTS are the last three of JOINTS.
        world.place_ball(data, bx, by)
        mujoco.mj_forward(world.model, data)
        detection = detector.detect(cameras.render(data, camera_name))
        assert detection is not None, f"ball at {(bx, by)} not seen"
        trunk = Pose(data.xpos[index.trunk_body_id].copy(), data.xmat[index.trunk_body_id].reshape(3, 3).copy())
        robot_pose, trunk_in_robot = split_trunk_pose(trunk)
        camera = trunk_in_robot.compose(head_camera_in_trunk(*_head_readings(index, data)))
        est = estimate_ball(detection, camera, robot_pose)
        true_distance = math.hypot(bx - rx, by - ry)
        errors.append(abs(est.distance - true_distance) / true_distance)
        np.testing.assert_allclose(est.field_xy, (bx, by), atol=0.05 * true_distance)
    assert max(errors) < 0.05


def test_field_blindfolded_robots_never_see_a_ball(field, detector):
    """Eight robots, goals, beacons and markers in view, the ball hidden: no robot ever reports a ball."""
    world, data, cameras = field
    rng = np.random.default_rng(13)
    detections = 0
    for _ in range(8):
        world.reset_to_kickoff(data)
        for slot in world.robots:
            index = world.robot(slot.team, slot.player)
            world.place_robot(data, slot, (rng.uniform(-2.6, 2.6), rng.uniform(-1.7, 1.7), rng.uniform(-3.1, 3.1)))
            data.qpos[index.joint_qpos[-3:]] = (-rng.uniform(0, 1.0), rng.uniform(-1.5, 1.5), rng.uniform(-0.2, 0.7))
        data.qpos[world.ball_qpos + 2] = -1.0  # Under the carpet.
        mujoco.mj_forward(world.model, data)
        for image in cameras.render_all(data).values():
            detections += detector.detect(image) is not None
    assert detections == 0
