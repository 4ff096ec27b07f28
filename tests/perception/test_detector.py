"""The ball detector on synthetic images: known circles, distractor colours, balls cut by the edge."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from arena import colours
from perception.detector import BallDetector, DetectorConfig

W, H = 208, 160


def _rgb8(rgba, shade: float = 1.0, ambient: float = 0.0) -> tuple[int, int, int]:
    """A colour as MuJoCo lights it: scaled by diffuse shading, plus white ambient, clipped."""
    return tuple(int(min(255, round(255 * (c * shade + ambient)))) for c in rgba[:3])


CARPET = _rgb8(colours.CARPET_GREEN, 0.8, 0.05)
ORANGE = _rgb8(colours.BALL_ORANGE)
# Lit the way the field's lights can: full sun, shaded side, ambient-washed, and a white highlight.
ORANGE_SHADES = [_rgb8(colours.BALL_ORANGE, s, a) for s, a in ((1.0, 0.0), (0.35, 0.0), (0.5, 0.1), (0.2, 0.05),
                                                              (0.9, 0.2))]
DISTRACTORS = {
    "goal_yellow": colours.GOAL_YELLOW,
    "goal_sky_blue": colours.GOAL_SKY_BLUE,
    "beacon_pink": colours.BEACON_PINK,
    "team_red": colours.TEAM_COLOURS["red"],
    "team_blue": colours.TEAM_COLOURS["blue"],
    "line_white": colours.LINE_WHITE,
    "wall_grey": colours.WALL_GREY,
    "robot_white": colours.ROBOT_WHITE,
    "robot_grey": colours.ROBOT_GREY,
    "carpet": colours.CARPET_GREEN,
}


def field_image() -> np.ndarray:
    image = np.empty((H, W, 3), dtype=np.uint8)
    image[:] = CARPET
    image[:40] = 0  # Black sky above the horizon, as the head cameras render it (no skybox).
    return image


def draw_disc(image: np.ndarray, cx: float, cy: float, r: float, colour) -> np.ndarray:
    """Paint the pixels whose centres (index coordinates) lie within r of (cx, cy), as a rasteriser would."""
    yy, xx = np.mgrid[0:image.shape[0], 0:image.shape[1]]
    image[(xx - cx) ** 2 + (yy - cy) ** 2 <= r * r] = colour
    return image


def draw_shaded_ball(image: np.ndarray, cx: float, cy: float, r: float) -> np.ndarray:
    """A ball lit from the upper left: shading from the normal's angle, plus ambient."""
    yy, xx = np.mgrid[0:image.shape[0], 0:image.shape[1]]
    dx, dy = (xx - cx) / r, (yy - cy) / r
    inside = dx * dx + dy * dy <= 1.0
    nz = np.sqrt(np.clip(1.0 - dx * dx - dy * dy, 0.0, 1.0))
    light = np.array([-0.4, -0.5, 0.77])
    shade = np.clip(dx * light[0] + dy * light[1] + nz * light[2], 0.0, 1.0) * 0.6 + 0.35
    rgb = np.clip(np.array(colours.BALL_ORANGE[:3])[None, :] * shade[inside][:, None] * 255, 0, 255)
    image[inside] = rgb.astype(np.uint8)
    return image


@pytest.fixture(scope="module")
def detector() -> BallDetector:
    return BallDetector()


def test_empty_field_has_no_ball(detector):
    assert detector.detect(field_image()) is None
    assert detector.detect_all(field_image()) == []


@pytest.mark.parametrize("r", [2.5, 3.0, 4.0, 6.0, 10.0, 25.0, 50.0])
def test_known_circle_centre_and_radius(detector, r):
    rng = np.random.default_rng(int(r * 10))
    for _ in range(5):
        cx, cy = rng.uniform(r + 2, W - r - 2), rng.uniform(r + 2, H - r - 2)
        d = detector.detect(draw_disc(field_image(), cx, cy, r, ORANGE))
        assert d is not None
        assert not d.touches_edge
        assert abs(d.u - cx) < 0.35 and abs(d.v - cy) < 0.35
        assert abs(d.radius_px - r) < 0.2 + 0.02 * r
        assert 0.0 < d.confidence <= 1.0
        assert d.pixels == int(np.count_nonzero(detector.mask(draw_disc(field_image(), cx, cy, r, ORANGE))))


@settings(max_examples=60, deadline=None)
@given(cx=st.floats(10, W - 10), cy=st.floats(10, H - 10), r=st.floats(2.5, 8.0),
       shade=st.sampled_from(ORANGE_SHADES))
def test_any_small_ball_in_any_light_is_found(cx, cy, r, shade):
    d = BallDetector().detect(draw_disc(field_image(), cx, cy, r, shade))
    assert d is not None
    assert np.hypot(d.u - cx, d.v - cy) < 0.6
    assert abs(d.radius_px - r) < 0.5


def test_shaded_ball(detector):
    d = detector.detect(draw_shaded_ball(field_image(), 90.0, 100.0, 15.0))
    assert d is not None
    assert abs(d.radius_px - 15.0) < 0.6
    assert np.hypot(d.u - 90.0, d.v - 100.0) < 0.5


@pytest.mark.parametrize("name", sorted(DISTRACTORS))
@pytest.mark.parametrize("shade, ambient", [(1.0, 0.0), (0.5, 0.1), (0.25, 0.05), (0.9, 0.3)])
def test_distractor_colours_are_not_the_ball(detector, name, shade, ambient):
    image = field_image()
    colour = _rgb8(DISTRACTORS[name], shade, ambient)
    draw_disc(image, 60.0, 100.0, 12.0, colour)  # A round blob: shape alone would not reject it.
    image[50:90, 120:180] = colour  # And a big patch (a goal, a beacon's band).
    assert detector.detect(image) is None, f"{name} at {colour} read as the ball"


def test_all_distractors_together_beside_a_ball(detector):
    image = field_image()
    for i, rgba in enumerate(DISTRACTORS.values()):
        draw_disc(image, 15 + 19 * i, 60.0, 8.0, _rgb8(rgba, 0.8, 0.05))
    draw_disc(image, 100.0, 120.0, 6.0, ORANGE)
    found = detector.detect_all(image)
    assert len(found) == 1
    assert abs(found[0].u - 100.0) < 0.3 and abs(found[0].v - 120.0) < 0.3


@pytest.mark.parametrize("side", ["left", "right", "top", "bottom"])
@pytest.mark.parametrize("inside", [0.9, 0.5, 0.1, -0.3])
def test_partial_ball_at_the_edge(detector, side, inside):
    """A ball cut by the image edge: radius from the visible outline, not the (smaller) area."""
    r = 20.0
    offset = inside * r  # How far the centre lies inside the edge (negative: outside the image).
    cx, cy = {"left": (offset, 80.0), "right": (W - 1 - offset, 80.0),
              "top": (100.0, offset), "bottom": (100.0, H - 1 - offset)}[side]
    d = detector.detect(draw_disc(field_image(), cx, cy, r, ORANGE))
    assert d is not None
    assert d.touches_edge
    assert abs(d.radius_px - r) < 0.06 * r
    assert np.hypot(d.u - cx, d.v - cy) < 0.08 * r
    full = detector.detect(draw_disc(field_image(), 100.0, 80.0, r, ORANGE))
    assert d.confidence < full.confidence


def test_corner_ball(detector):
    d = detector.detect(draw_disc(field_image(), 3.0, H - 4.0, 12.0, ORANGE))
    assert d is not None and d.touches_edge
    assert abs(d.radius_px - 12.0) < 1.0


def test_tiny_blobs_are_noise(detector):
    image = field_image()
    image[100:102, 50:52] = ORANGE  # 4 pixels.
    image[30, 150] = ORANGE
    assert detector.detect(image) is None


@pytest.mark.parametrize("box", [(100, 104, 20, 120), (60, 100, 60, 100), (10, 14, 0, W)])
def test_non_round_orange_shapes_are_rejected(detector, box):
    """A thin strip, a square and a strip across the whole image are not balls."""
    y0, y1, x0, x1 = box
    image = field_image()
    image[y0:y1, x0:x1] = ORANGE
    assert detector.detect(image) is None


def test_best_blob_wins(detector):
    image = draw_disc(field_image(), 50.0, 100.0, 4.0, ORANGE)
    draw_disc(image, 150.0, 100.0, 9.0, ORANGE)
    found = detector.detect_all(image)
    assert len(found) == 2
    assert abs(found[0].u - 150.0) < 0.3
    assert detector.detect(image) == found[0]


def test_rejects_bad_images(detector):
    with pytest.raises(ValueError, match="uint8"):
        detector.detect(np.zeros((H, W, 3), dtype=np.float32))
    with pytest.raises(ValueError):
        detector.detect(np.zeros((H, W), dtype=np.uint8))


@pytest.mark.parametrize("kwargs", [dict(hue_min=-1), dict(hue_min=20, hue_max=10), dict(sat_min=300),
                                    dict(min_pixels=0), dict(min_fill=0.9, max_fill=0.8), dict(min_aspect=1.5),
                                    dict(max_edge_residual=0.0), dict(val_min=2.5)])
def test_config_is_validated(kwargs):
    with pytest.raises(ValueError, match="DetectorConfig"):
        DetectorConfig(**kwargs)


def test_default_hue_window_holds_the_ball_and_excludes_neighbours():
    import colorsys
    c = DetectorConfig()
    hue = lambda rgba: colorsys.rgb_to_hsv(*rgba[:3])[0] * 180
    assert c.hue_min < hue(colours.BALL_ORANGE) < c.hue_max
    assert hue(colours.GOAL_YELLOW) > c.hue_max + 3
    assert not (c.hue_min - 3 < hue(colours.TEAM_COLOURS["red"]) < c.hue_max + 3)
    assert not (c.hue_min - 3 < hue(colours.BEACON_PINK) < c.hue_max + 3)

