"""controllers/observation.py: a camera frame in the space its camera gave it, the other on demand."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from controllers.observation import CameraFrame


def _frame(pixels, space):
    return CameraFrame(pixels=pixels, t=0.0, pose=None, joints=np.zeros(15), trunk_height=0.2,
                       trunk_roll=0.0, trunk_pitch=0.0, space=space)


def test_a_yuv_frame_gives_rgb_on_demand_once_and_an_rgb_frame_gives_yuv():
    pixels = np.random.default_rng(0).integers(0, 256, (16, 20, 3), dtype=np.uint8)
    yuv = _frame(pixels, "yuv")
    assert yuv.yuv is pixels
    np.testing.assert_array_equal(yuv.image, cv2.cvtColor(pixels, cv2.COLOR_YUV2RGB))
    assert yuv.image is yuv.image  # Converted once.
    rgb = _frame(pixels, "rgb")
    assert rgb.image is pixels
    np.testing.assert_array_equal(rgb.yuv, cv2.cvtColor(pixels, cv2.COLOR_RGB2YUV))


def test_setting_the_image_replaces_the_frame_with_that_rgb():
    pixels = np.zeros((4, 4, 3), dtype=np.uint8)
    frame = _frame(pixels, "yuv")
    _ = frame.image
    other = np.full((4, 4, 3), 200, dtype=np.uint8)
    frame.image = other
    assert frame.space == "rgb" and frame.image is other
    np.testing.assert_array_equal(frame.yuv, cv2.cvtColor(other, cv2.COLOR_RGB2YUV))


def test_an_unknown_space_is_refused():
    with pytest.raises(ValueError, match="'hsv'"):
        _frame(np.zeros((4, 4, 3), dtype=np.uint8), "hsv")
