"""bench perception's match frames: which frames count as the ball in view, out of view, or neither."""

import math

import numpy as np

from arena.dimensions import BALL_RADIUS
from perception.detector import Detection
from switchsim.bench import perception_match as pm

# A MuJoCo camera (x right, y up, looking along -z) at the origin, looking along world +x.
CAM_MAT = np.column_stack([(0.0, -1.0, 0.0), (0.0, 0.0, 1.0), (-1.0, 0.0, 0.0)])
CAM_POS = np.zeros(3)


def test_a_ball_straight_ahead_is_in_view_unless_hidden():
    ball = np.array([1.0, 0.0, 0.0])
    view, uv, r = pm.classify_view(CAM_POS, CAM_MAT, ball, hidden=False)
    assert view == pm.IN_VIEW and r > 1.0
    assert abs(uv[0] - 103.5) < 1.0 and abs(uv[1] - 79.5) < 1.0  # The picture's centre.
    assert pm.classify_view(CAM_POS, CAM_MAT, ball, hidden=True)[0] == pm.OTHER


def test_a_ball_behind_the_camera_or_far_to_the_side_is_out_of_view():
    assert pm.classify_view(CAM_POS, CAM_MAT, np.array([-1.0, 0.0, 0.0]), False)[0] == pm.OUT_OF_VIEW
    assert pm.classify_view(CAM_POS, CAM_MAT, np.array([1.0, 2.0, 0.0]), False)[0] == pm.OUT_OF_VIEW


def test_a_near_ball_whose_centre_is_outside_but_whose_disc_reaches_in_is_not_out_of_view():
    """The case an earlier count took for false positives: the ball under the chin."""
    d = 0.1
    below = d * math.tan(math.radians(26.0))  # Centre ~14 px below the picture's bottom edge (22.6° half view).
    view, uv, r = pm.classify_view(CAM_POS, CAM_MAT, np.array([d, 0.0, -below]), False)
    assert uv[1] > 160 + 10 and r > 40  # Centre outside the picture, disc far into it.
    assert view == pm.OTHER


def test_misplaced_detections():
    ball = np.array([1.0, 0.0, 0.0])
    view, uv, r = pm.classify_view(CAM_POS, CAM_MAT, ball, False)
    frame = pm.MatchFrame(0.0, "blue/1", np.zeros((160, 208, 3), np.uint8), view, 1.0, uv, r, 1.0 - BALL_RADIUS)
    on = Detection(uv[0] + 1.0, uv[1], r, 30, 1.0, False)
    off = Detection(uv[0] + 3 * r + 10.0, uv[1], r, 30, 1.0, False)
    assert not pm.misplaced(frame, on) and pm.misplaced(frame, off)
