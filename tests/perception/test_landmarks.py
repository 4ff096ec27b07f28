"""perception/landmarks.py and landmark_colours.py on rendered head-camera frames of the real field.

A robot stands at seeded places on the composed field (eight robots and the
ball about), its head aimed near a beacon or a goal; every percept must name
the landmark that is really there (bearing and distance against the true
geometry), none may come from a robot or the ball, and a landmark cut by the
picture's edge must not claim a distance.
"""

from __future__ import annotations

import math
import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from arena import composer  # noqa: E402
from controllers.head import HeadTracker  # noqa: E402
from controllers.walk import HEAD_LOWER, HEAD_UPPER  # noqa: E402
from perception.ball_estimate import camera_in_robot  # noqa: E402
from perception.colour_table import cells_of_yuv  # noqa: E402
from perception.landmark_colours import (CLASSES, LandmarkColours, default_landmark_colours,  # noqa: E402
                                         landmark_table_path)
from perception.landmarks import LandmarkConfig, LandmarkDetector, landmark_map  # noqa: E402
from render.camera_model import CameraModel, yuv_to_rgb  # noqa: E402
from render.head_cameras import HeadCameras  # noqa: E402

LMAP = landmark_map()
_LO, _HI = HEAD_LOWER, HEAD_UPPER  # Radians, read from the compiled MJCF.


@pytest.fixture(scope="module")
def field():
    world = composer.compose(blue=4, red=4)
    data = mujoco.MjData(world.model)
    world.reset_to_kickoff(data)
    slot = world.robots[1]
    index = world.indices[slot]
    name = world.model.camera(index.camera_id).name
    cameras = HeadCameras(world.model, [name])
    yield world, data, slot, index, name, cameras
    cameras.close()


def _shoot(field, pose, look, camera_model=None, jitter=(0.0, 0.0), yuv=False):
    """Render blue/2 standing at `pose` (world) with its head aimed at `look` (x, y, z); with `yuv`,
    the camera model's YUV (what a brain reads) instead of its RGB."""
    world, data, slot, index, name, cameras = field
    world.place_robot(data, slot, pose)
    head = index.joint_qpos[12:15]
    data.qpos[head] = np.clip(HeadTracker.aim(pose, look) + np.array([jitter[0], jitter[1], 0.0]), _LO, _HI)
    mujoco.mj_forward(world.model, data)
    image = cameras.render(data, name)
    if camera_model is not None:
        image = (camera_model.sense if yuv else camera_model.apply)(image, np.zeros(3))
    trunk = data.xpos[index.trunk_body_id]
    q = data.qpos[index.joint_qpos]
    camera = camera_in_robot(q[12], q[13], q[14], float(trunk[2]))
    m = data.xmat[index.trunk_body_id]
    return image, camera, (float(trunk[0]), float(trunk[1]), math.atan2(m[3], m[0]))


def _truth(name, robot):
    lx, ly = LMAP.position(name)
    dx, dy = lx - robot[0], ly - robot[1]
    return (math.atan2(dy, dx) - robot[2] + math.pi) % (2 * math.pi) - math.pi, math.hypot(dx, dy)


def test_landmarks_seen_on_rendered_frames_are_the_true_ones(field):
    detector = LandmarkDetector()
    camera_model = CameraModel(np.random.default_rng(3))
    rng = np.random.default_rng(14)
    targets = [(lm.x, lm.y, 0.3) for lm in LMAP.beacons] + [(-2.7, 0.0, 0.15), (2.7, 0.0, 0.15)]
    seen = {"beacon": 0, "goal": 0}
    ranged = 0
    for k in range(40):
        pose = (rng.uniform(-2.4, 2.4), rng.uniform(-1.5, 1.5), rng.uniform(-math.pi, math.pi))
        yuv, camera, robot = _shoot(field, pose, targets[k % len(targets)], camera_model,
                                    jitter=rng.normal(0.0, [0.05, 0.15]), yuv=True)
        found = detector.detect(None, camera, yuv=yuv)  # As a brain reads an ERS-7 frame: YUV, no RGB.
        # The same as reading its RGB (the occlusion test converts only the pixels it reads).
        assert found == detector.detect(yuv_to_rgb(yuv), camera, cells_of_yuv(yuv))
        for p in found:
            bearing, distance = _truth(p.name, robot)
            error = (p.bearing - bearing + math.pi) % (2 * math.pi) - math.pi
            # A misnamed landmark, or one made of a robot or the ball, would be far off.
            assert abs(error) < max(3 * p.bearing_sigma, math.radians(3)), (k, p, math.degrees(bearing))
            if p.distance is not None:
                ranged += 1
                assert abs(p.distance - distance) < max(3 * p.distance_sigma, 0.1), (k, p, distance)
            seen[p.name.split("_")[0]] += 1
    # The test sees a fair number of both kinds (it can fail by seeing nothing).
    assert seen["beacon"] >= 15 and seen["goal"] >= 10 and ranged >= 15, seen


def test_no_landmark_from_robots_or_the_ball(field):
    """Looking down at robots and the ball at close range (both teams' colours in view): nothing."""
    world, data, slot, index, name, cameras = field
    detector = LandmarkDetector()
    blue3, red2 = world.robots[2], [s for s in world.robots if s.team == "red"][1]
    world.place_robot(data, blue3, (0.45, 0.1, math.pi))
    world.place_robot(data, red2, (0.5, -0.25, math.pi / 2))
    world.place_ball(data, 0.3, -0.05)
    checked = 0
    for pan in (-0.4, 0.0, 0.4):
        image, camera, _ = _shoot(field, (0.0, 0.0, 0.0), (0.45, 0.0, 0.0), CameraModel(np.random.default_rng(2)),
                                  jitter=(0.0, pan))
        # The picture does show robots (white) and the ball (orange)...
        assert (image.min(axis=2) > 180).sum() > 200
        assert detector.detect(image, camera) == []
        checked += 1
    # ...and the robots and ball carry no landmark colour at all.
    labels = default_landmark_colours().classify(image)
    assert int((labels > 0).sum()) <= 3
    world.reset_to_kickoff(data)
    assert checked == 3


def test_a_beacon_cut_by_the_picture_edge_gives_no_distance(field):
    detector = LandmarkDetector()
    beacon = LMAP.beacons[0]
    cut = 0
    # Half the horizontal field of view is 28.4°: these put the beacon's axis near the side edges.
    camera_model = CameraModel(np.random.default_rng(1))
    for offset in np.radians([26.6, 27.2, 27.8, -26.6, -27.2, -27.8]):
        image, camera, robot = _shoot(field, (-0.5, 0.4, math.pi / 2 + 0.6), (beacon.x, beacon.y, 0.3),
                                      camera_model, jitter=(0.0, -offset))
        for p in detector.detect(image, camera):
            if p.name == beacon.name and p.cut:
                cut += 1
                assert p.distance is None and p.bearing_sigma > LandmarkConfig().bearing_sigma
                bearing, _ = _truth(p.name, robot)
                assert abs(p.bearing - bearing) < math.radians(5)
    assert cut >= 3


def test_shipped_landmark_tables_load_and_classes_are_disjoint():
    colours = default_landmark_colours("ers7")
    assert set(colours.tables) == set(CLASSES)
    assert all(colours.tables[c].ball.sum() > 10 for c in CLASSES)
    total = sum(colours.tables[c].ball.astype(int) for c in CLASSES)
    assert total.max() == 1
    with pytest.raises(ValueError, match="cannot read"):
        LandmarkColours.load(landmark_table_path("nonexistent"))


def test_landmark_config_is_validated():
    with pytest.raises(ValueError, match="band_ratio"):
        LandmarkConfig(band_ratio=1.5)
    with pytest.raises(ValueError, match="bearing_sigma"):
        LandmarkConfig(bearing_sigma=0.0)


def test_row_band_shortcut_gives_the_same_rows_as_every_row():
    """`_rows` decides "the whole picture" from its two end rows (by signs or squares with a margin);
    over random head poses, near-horizon ones included, it must give the rows every row's test gives."""
    from perception.ball_estimate import camera_in_robot as pose_of

    detector = LandmarkDetector()
    rng = np.random.default_rng(5)
    height = detector.intrinsics.height
    t = -(np.arange(height) - detector.intrinsics.cy) / detector.intrinsics.focal_px
    whole = 0
    for _ in range(3000):
        tilt, pan, nod = rng.uniform(-1.4, 0.6), rng.uniform(-1.6, 1.6), rng.uniform(-0.4, 0.9)
        camera = pose_of(tilt, pan, nod, rng.uniform(0.05, 0.2), rng.normal(0, 0.2), rng.normal(0, 0.3))
        rows = detector._rows(camera, height)
        assert rows == detector._rows_all(camera, t)
        whole += rows == (0, height)
    assert 300 < whole < 2900  # Both kinds of answer were exercised.


def _goal_colour_yuv(field, goal_x: float) -> np.ndarray:
    """The median YUV of the goal-coloured pixels of a rendered frame of the goal at `goal_x`: the
    colour the painted shapes below are drawn in."""
    from perception.landmark_colours import SKY_BLUE, YELLOW

    yuv, _, _ = _shoot(field, (goal_x * 0.5, 0.0, 0.0 if goal_x > 0 else math.pi), (goal_x, 0.0, 0.15),
                       CameraModel(np.random.default_rng(6)), yuv=True)
    labels = default_landmark_colours().classify(yuv_to_rgb(yuv))
    mask = labels == (YELLOW if goal_x > 0 else SKY_BLUE)
    assert mask.sum() > 100
    return np.median(yuv[mask], axis=0).astype(np.uint8)


def _carpet_frame(field):
    """A frame of bare carpet, the head looking down ahead, and its camera pose."""
    yuv, camera, _ = _shoot(field, (0.0, -1.0, -math.pi / 2), (0.0, -1.6, 0.0),
                            CameraModel(np.random.default_rng(7)), yuv=True)
    assert LandmarkDetector().detect(None, camera, yuv=yuv) == []
    return yuv, camera


def test_a_thin_curve_of_goal_colour_is_no_goal(field):
    """The rim of the orange ball close up can take a goal's colour in a line a pixel thick (seen in
    matches, docs/localisation.md "Landmark misreads"): it must not be read as a goal's posts."""
    colour = _goal_colour_yuv(field, 2.7)
    yuv, camera = _carpet_frame(field)
    cv2 = pytest.importorskip("cv2")
    painted = yuv.copy()
    cv2.ellipse(painted, (104, 150), (70, 40), 0, 180, 360, tuple(int(c) for c in colour), 1)
    assert LandmarkDetector().detect(None, camera, yuv=painted) == []
    # The same colour as a solid face below the horizon is a goal: what the first test keeps.
    solid = yuv.copy()
    solid[110:140, 60:150] = colour
    assert [p.name.split("_")[0] for p in LandmarkDetector().detect(None, camera, yuv=solid)] == ["goal"] * 2


@pytest.mark.parametrize("below", ["white", "pink"])
def test_a_beacons_band_without_its_partner_is_no_goal(field, below):
    """A beacon's goal-coloured band close up, its pink band out of the picture's top (or paired with
    nothing), stands on the beacon's white base (or next to a pink band): not a goal's post."""
    colour = _goal_colour_yuv(field, 2.7)
    yuv, camera = _carpet_frame(field)
    painted = yuv.copy()
    painted[60:100, 80:110] = colour  # Below the horizon (the head looks down): a goal's place.
    found = LandmarkDetector().detect(None, camera, yuv=painted)
    assert [p.name.split("_")[0] for p in found] == ["goal"] * 2  # Alone on the carpet it is a goal.
    if below == "white":
        painted[100:160, 80:110] = (235, 128, 128)  # The base: white (YUV).
    else:
        pink = np.median(_pink_yuv(field), axis=0).astype(np.uint8)
        painted[100:104, 90:100] = pink  # A pink blob stacked on it, too narrow to pair as a beacon.
    assert LandmarkDetector().detect(None, camera, yuv=painted) == [], below


def _pink_yuv(field) -> np.ndarray:
    from perception.landmark_colours import PINK

    beacon = LMAP.beacons[0]
    yuv, _, _ = _shoot(field, (beacon.x * 0.6, 0.0, math.atan2(beacon.y, beacon.x * 0.4)),
                       (beacon.x, beacon.y, 0.3), CameraModel(np.random.default_rng(8)), yuv=True)
    labels = default_landmark_colours().classify(yuv_to_rgb(yuv))
    assert (labels == PINK).sum() > 20
    return yuv[labels == PINK]
