"""render/camera_model.py: the ERS-7 camera applied to rendered frames."""

from __future__ import annotations

import numpy as np
import pytest

from render.camera_model import CameraModel, CameraParams

H, W = 160, 208


def _grey(level: int = 128) -> np.ndarray:
    return np.full((H, W, 3), level, dtype=np.uint8)


def test_same_seed_same_frames_and_noise_changes_between_frames():
    a, b = CameraModel(np.random.default_rng(4)), CameraModel(np.random.default_rng(4))
    frames_a = [a.apply(_grey()) for _ in range(3)]
    frames_b = [b.apply(_grey()) for _ in range(3)]
    for fa, fb in zip(frames_a, frames_b):
        np.testing.assert_array_equal(fa, fb)
    assert not np.array_equal(frames_a[0], frames_a[1])  # Fresh noise each frame.
    centre = frames_a[0][60:100, 80:130].astype(float)
    assert 1.0 < centre.std() < 8.0  # Noise of a few levels, not a different picture.


def test_vignetting_darkens_the_corners_of_a_uniform_scene():
    model = CameraModel(np.random.default_rng(0), params=CameraParams(noise_sigma_yuv=(0.0, 0.0, 0.0)))
    out = model.apply(_grey(200)).astype(float).mean(axis=2)
    assert out[:10, :10].mean() < out[75:85, 99:109].mean() - 20


def test_a_turning_camera_smears_an_edge_and_a_still_one_does_not():
    params = CameraParams(noise_sigma_yuv=(0.0, 0.0, 0.0))
    image = _grey(30)
    image[:, W // 2:] = 220  # A vertical edge.
    still = CameraModel(np.random.default_rng(0), params=params).apply(image)
    turning = CameraModel(np.random.default_rng(0), params=params).apply(image, (0.0, 4.0, 0.0))
    row = 80
    def ramp(img):  # Steps of more than 5 levels between neighbours near the edge: its width in pixels.
        y = img[row, W // 2 - 15:W // 2 + 15, 1].astype(float)
        return int(np.sum(np.abs(np.diff(y)) > 5))
    shift = CameraModel(np.random.default_rng(0), params=params).blur_px((0.0, 4.0, 0.0))[0]
    assert shift == pytest.approx(params.focal_px * 4.0 * params.exposure_s)
    assert ramp(still) <= 1
    assert ramp(turning) >= int(shift) - 1


def test_bad_frames_and_parameters_are_refused():
    model = CameraModel(np.random.default_rng(0))
    with pytest.raises(ValueError, match="uint8"):
        model.apply(np.zeros((H, W, 3), dtype=np.float32))
    with pytest.raises(ValueError, match="exposure_s"):
        CameraParams(exposure_s=0.1)


def test_each_frame_takes_its_own_window_of_the_noise_pool():
    model = CameraModel(np.random.default_rng(1))
    frames = [model.apply(_grey()).astype(int) for _ in range(8)]
    for i in range(len(frames)):
        for j in range(i):
            assert not np.array_equal(frames[i], frames[j])
    assert model.frames == 8


@pytest.mark.parametrize("spin", [(0.0, 3.0, 0.0), (2.0, 2.0, 0.0), (1.0, -13.0, 0.0), (12.0, 9.0, 0.0)])
def test_a_smear_is_centred_on_the_point_it_blurs_and_as_long_as_the_turn(spin):
    """A bright dot on black, no vignetting or noise: the smear's centroid stays on the dot and its
    extent along the motion is the blur length (the cropped kernel keeps its centre)."""
    params = CameraParams(noise_sigma_yuv=(0.0, 0.0, 0.0), vignette_offsets=(0.0, 128.0, 128.0),
                          vignette_scale_px=1e6, saturation=1.0, white_balance_uv=(0.0, 0.0))
    model = CameraModel(np.random.default_rng(0), params=params)
    image = _grey(0)
    image[80, 104] = 255
    out = model.apply(image, spin)[..., 1].astype(float)
    rows, cols = np.nonzero(out)
    w = out[rows, cols]
    du, dv = model.blur_px(spin)
    assert np.average(cols, weights=w) == pytest.approx(104, abs=0.3)
    assert np.average(rows, weights=w) == pytest.approx(80, abs=0.3)
    assert abs(float(cols.max() - cols.min()) - abs(du)) <= 2.5
    assert abs(float(rows.max() - rows.min()) - abs(dv)) <= 2.5


def test_sense_gives_yuv_and_apply_the_same_frame_in_rgb():
    """`sense` is the sensor's native YUV, what the detectors read; `apply` is it converted for eyes."""
    import cv2

    from render.camera_model import yuv_to_rgb

    image = np.random.default_rng(5).integers(0, 256, (H, W, 3), dtype=np.uint8)
    for spin in [(0.0, 0.0, 0.0), (1.0, 3.0, 0.0)]:
        yuv = CameraModel(np.random.default_rng(2)).sense(image, spin)
        rgb = CameraModel(np.random.default_rng(2)).apply(image, spin)
        assert yuv.dtype == np.uint8 and yuv.shape == (H, W, 3)
        np.testing.assert_array_equal(rgb, yuv_to_rgb(yuv))
        np.testing.assert_array_equal(rgb, cv2.cvtColor(yuv, cv2.COLOR_YUV2RGB))


def test_with_its_steps_neutral_the_model_is_opencvs_rgb_to_yuv():
    """No saturation change, cast, fall-off or noise: `sense` is OpenCV's 8-bit RGB -> YUV to within
    its rounding (the model converts in float, OpenCV in fixed point), so the shipped conversion and
    the one folded into the model agree."""
    import cv2

    params = CameraParams(noise_sigma_yuv=(0.0, 0.0, 0.0), vignette_scale_px=1e9, chroma_extra=0.0,
                          saturation=1.0, white_balance_uv=(0.0, 0.0))
    image = np.random.default_rng(6).integers(0, 256, (H, W, 3), dtype=np.uint8)
    out = CameraModel(np.random.default_rng(0), params=params).sense(image).astype(int)
    ref = cv2.cvtColor(image, cv2.COLOR_RGB2YUV).astype(int)
    assert np.abs(out - ref).max() <= 1
    assert np.mean(out != ref) < 0.25  # OpenCV's fixed point rounds about 1 value in 9 the other way.
