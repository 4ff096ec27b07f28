"""What the ERS-7's CMOS camera makes of a perfect render: motion blur, colour response, vignetting, noise.

Pure numpy + OpenCV (no MuJoCo), applied to each rendered head-camera frame
before a brain sees it (`switchsim.sensing`), so the detector, `--dump-camera`
and `bench perception` all read the same picture:

    camera = CameraModel(rng)                                # rng: its own split of the match's generator
    yuv = camera.sense(rgb, angular_velocity=(wx, wy, wz))    # rad/s, MuJoCo camera frame; the native YUV
    image = camera.apply(rgb, angular_velocity=(wx, wy, wz))  # the same in RGB, for eyes and files

The steps, in the order light meets the sensor (every parameter, its source or
the assumption behind it: docs/camera_model.md):
1. motion blur: the picture smears over the exposure by the camera's rotation
   (image shift = focal length × angular rate × exposure time), a line kernel;
2. colour response, in YUV (the ERS-7's native format): chroma scaled by a
   saturation factor and shifted by a white-balance offset;
3. vignetting, per channel, as an ERS-7 league team measured and corrected it:
   value = offset + (value - offset) / (1 + r²)^1.5, r = distance from the
   channel's centre / 200 px (the chroma by a factor 0.98 less, and V's
   centre sits 5 px left);
4. sensor noise: Gaussian, per pixel and channel, in YUV.

The output is 8-bit YUV, the sensor's native format and what the detectors
read (`perception.colour_table.cells_of_yuv`); `apply` converts it to RGB for
whatever shows it.

`CameraModel.cost_seconds` / `frames` give its measured cost per frame.
`IDEAL` (no model) leaves images as rendered.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time

import cv2
import numpy as np

from models.ers7 import constants as ers7

_NOISE_POOL_FRAMES = 16  # Frames' worth of pre-drawn noise (see `CameraModel.__init__`).
_MIN_BLUR_PX = 0.5  # Below this smear length the kernel would change nothing visible.
_MAX_BLUR_PX = 25.0  # Kernel size cap (pixels); a faster smear is clipped (a head spinning at > 25 rad/s).


@dataclasses.dataclass(frozen=True)
class CameraParams:
    """The ERS-7 camera model's parameters (sources: docs/camera_model.md).

    Attributes:
      exposure_s: exposure time, seconds (shutter "fast"; an assumption: no published figure found).
      focal_px: focal length in pixels for blur (`models.ers7.constants.camera_focal_length_px`).
      saturation: chroma gain (U, V scaled about 128); an assumption.
      white_balance_uv: chroma offsets (U, V) added after the gain, levels; an assumption.
      vignette_offsets: the (Y, U, V) values the picture falls off toward in the corners (the team's
        indoor-mode/fast-shutter row).
      vignette_centres: (column, row) of each channel's centre of fall-off, pixels.
      vignette_scale_px: the radius unit of the fall-off, pixels.
      chroma_extra: the chroma's extra fall-off term d = 1 - chroma_extra / (150 - r).
      noise_sigma_yuv: standard deviation of the per-pixel noise in Y, U, V, levels; an assumption.
    """

    exposure_s: float = 0.005
    focal_px: float = ers7.camera_focal_length_px()
    saturation: float = 0.85
    white_balance_uv: tuple[float, float] = (-4.0, 4.0)
    vignette_offsets: tuple[float, float, float] = (40.0, 120.0, 160.0)
    vignette_centres: tuple[tuple[float, float], ...] = ((108.0, 80.0), (108.0, 80.0), (103.0, 80.0))
    vignette_scale_px: float = 200.0
    chroma_extra: float = 3.0
    noise_sigma_yuv: tuple[float, float, float] = (2.5, 2.0, 2.0)

    def __post_init__(self):
        def check(name: str, ok: bool, what: str) -> None:
            if not ok:
                raise ValueError(f"CameraParams.{name} must be {what}, got {getattr(self, name)!r}")

        check("exposure_s", math.isfinite(self.exposure_s) and 0.0 <= self.exposure_s <= 1 / 30, "in [0, 1/30] s")
        check("focal_px", math.isfinite(self.focal_px) and self.focal_px > 0, "positive")
        check("saturation", math.isfinite(self.saturation) and 0.0 < self.saturation <= 2.0, "in (0, 2]")
        check("vignette_scale_px", self.vignette_scale_px > 0, "positive")
        check("noise_sigma_yuv", len(self.noise_sigma_yuv) == 3 and all(s >= 0 for s in self.noise_sigma_yuv),
              "three non-negative numbers")


class CameraModel:
    """The ERS-7 camera applied to rendered RGB frames of one size.

    Args:
      rng: the generator its noise comes from (one split of the match's generator: deterministic).
      width, height: the frames' size in pixels.
      params: the model's parameters.

    Not thread-safe (it draws from `rng`); call `apply` from one thread, in a fixed order.
    """

    def __init__(self, rng: np.random.Generator, width: int = ers7.CAMERA_WIDTH,
                 height: int = ers7.CAMERA_HEIGHT, params: CameraParams | None = None):
        self.params = p = params or CameraParams()
        self.rng = rng
        self.width, self.height = width, height
        self.cost_seconds = 0.0  # Wall time spent in `apply`.
        self.frames = 0
        self.blurred_frames = 0  # Frames smeared by at least half a pixel.
        self.blur_px_max = 0.0  # The longest smear so far, pixels.
        # The sensor's native format is YUV (`sense`). RGB -> YUV is affine: OpenCV's conversion (its
        # coefficients read off `cv2.cvtColor` itself, `_rgb_to_yuv_matrix`) as one 3x4 matrix on the
        # float frame (`cv2.transform`), without the 8-bit rounding in between.
        # Colour response and vignetting are one affine map per pixel and channel, value * cg + cb
        # followed by off + (value' - off) * fall. It is the same as gain * (value - centre) + off,
        # with gain = cg * fall per pixel and centre = (off - cb) / cg a constant per channel: the
        # centre is folded into the conversion's offsets, so after it one multiplication by the gain
        # and one addition of the noise (which carries the offsets) remain.
        cols, rows = np.meshgrid(np.arange(width, dtype=np.float64), np.arange(height, dtype=np.float64))
        gain = np.empty((height, width, 3))
        chroma_gain = np.array([1.0, p.saturation, p.saturation])
        chroma_bias = np.array([0.0, 128.0 * (1 - p.saturation) + p.white_balance_uv[0],
                                128.0 * (1 - p.saturation) + p.white_balance_uv[1]])
        offsets = np.asarray(p.vignette_offsets, dtype=np.float64)
        for ch in range(3):
            cx, cy = p.vignette_centres[ch]
            r = np.hypot(cols - cx, rows - cy) / p.vignette_scale_px
            coef = (r * r + 1.0) ** 1.5
            if ch > 0:
                coef = coef * (1.0 - p.chroma_extra / (150.0 - r))
            fall = 1.0 / coef  # The team's correction multiplies by coef; the camera divided by it.
            gain[..., ch] = chroma_gain[ch] * fall
        self._gain = gain.astype(np.float32)
        centre = (offsets - chroma_bias) / chroma_gain
        to_yuv = _rgb_to_yuv_matrix()
        to_yuv[:, 3] -= centre
        self._to_yuv = to_yuv.astype(np.float32)
        # Noise: a pool of `_NOISE_POOL_FRAMES` frames' worth of Gaussian values (with the channels'
        # offsets added) is drawn once from the camera's generator; each frame takes a window of it
        # that starts at a pixel drawn from the same generator (`sense`). No two frames share their
        # noise unless their starts coincide (one time in ~530 000); a window moved by k pixels
        # holds the same values at other pixels, which a colour detector cannot tell from fresh
        # ones. Drawing 100 000 fresh normals a frame costs about 2 ms on the project's 2-core machine
        # (numpy's `standard_normal`, float32), four times the rest of the model.
        self._frame_values = height * width * 3
        sigma = np.asarray(p.noise_sigma_yuv, dtype=np.float32)
        noise = rng.standard_normal((_NOISE_POOL_FRAMES, height, width, 3), dtype=np.float32) * sigma
        self._pool = (noise + offsets.astype(np.float32)).reshape(-1)
        self._starts = (self._pool.size - self._frame_values) // 3 + 1  # Window starts, in pixels.
        self._rgb = np.empty((height, width, 3), dtype=np.float32)
        self._light = np.empty((height, width, 3), dtype=np.float32)
        self._smeared = np.empty((height, width, 3), dtype=np.float32)

    def blur_px(self, angular_velocity) -> tuple[float, float]:
        """The smear (du, dv) in pixels over one exposure for a camera turning at `angular_velocity`.

        `angular_velocity`: (wx, wy, wz) rad/s in MuJoCo's camera frame (x right, y up, looking
        along -z). Turning about y moves the picture sideways, about x up and down; a roll about the
        optical axis is left out (the head hardly rolls).
        """
        wx, wy, _ = (float(w) for w in angular_velocity)
        f, t = self.params.focal_px, self.params.exposure_s
        # Turning left (+wy) moves the scene right in the picture (+u); nodding up (+wx) moves it down (+v).
        return f * wy * t, f * wx * t

    def sense(self, rgb: np.ndarray, angular_velocity=(0.0, 0.0, 0.0)) -> np.ndarray:
        """The frame as the ERS-7's camera gives it, in its native YUV: a new (H, W, 3) uint8 array
        (OpenCV's YUV: channel 0 Y, 1 U, 2 V, chroma about 128), what the detectors read
        (`perception.colour_table.cells_of_yuv`)."""
        t0 = time.perf_counter()
        if rgb.shape != (self.height, self.width, 3) or rgb.dtype != np.uint8:
            raise ValueError(f"expected a ({self.height}, {self.width}, 3) uint8 RGB frame, "
                             f"got shape {rgb.shape} dtype {rgb.dtype}")
        du, dv = self.blur_px(angular_velocity)
        length = math.hypot(du, dv)
        self.blurred_frames += length >= _MIN_BLUR_PX
        self.blur_px_max = max(self.blur_px_max, length)
        np.copyto(self._rgb, rgb)
        light = cv2.transform(self._rgb, self._to_yuv, dst=self._light)  # YUV minus the centres, float.
        if length >= _MIN_BLUR_PX:  # Blurring after the affine conversion is the same picture as before it.
            light = _motion_blur(light, du, dv, self._smeared)
        cv2.multiply(light, self._gain, dst=light)
        start = 3 * int(self.rng.integers(self._starts))
        noise = self._pool[start:start + self._frame_values].reshape(self.height, self.width, 3)
        # Adding into an 8-bit result rounds and saturates at 0 and 255, as the sensor's converter does.
        out = cv2.add(light, noise, dtype=cv2.CV_8U)
        self.cost_seconds += time.perf_counter() - t0
        self.frames += 1
        return out

    def apply(self, rgb: np.ndarray, angular_velocity=(0.0, 0.0, 0.0)) -> np.ndarray:
        """The same frame (`sense`) in RGB, for eyes and files (`--dump-camera`, viewers): a new
        (H, W, 3) uint8 array. YUV -> RGB rounds and clips, so detectors read `sense`'s YUV instead."""
        return yuv_to_rgb(self.sense(rgb, angular_velocity))


def yuv_to_rgb(yuv: np.ndarray) -> np.ndarray:
    """An (H, W, 3) uint8 YUV frame (`CameraModel.sense`) in RGB (OpenCV's conversion)."""
    return cv2.cvtColor(yuv, cv2.COLOR_YUV2RGB)


def _rgb_to_yuv_matrix() -> np.ndarray:
    """OpenCV's 8-bit RGB -> YUV as a 3x4 affine matrix (float64): its coefficients read off its own
    float conversion of the unit colours, its offsets off its 8-bit conversion of black (0, 128, 128)."""
    units = np.array([[[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0, 0]]], dtype=np.float32)
    f = cv2.cvtColor(units, cv2.COLOR_RGB2YUV)[0].astype(np.float64)
    black = cv2.cvtColor(np.zeros((1, 1, 3), dtype=np.uint8), cv2.COLOR_RGB2YUV)[0, 0].astype(np.float64)
    matrix = np.empty((3, 4))
    matrix[:, :3] = (f[:3] - f[3]).T  # Column j: what a unit of input channel j adds to Y, U, V.
    matrix[:, 3] = black
    return matrix


def _motion_blur(image: np.ndarray, du: float, dv: float, dst: np.ndarray | None = None) -> np.ndarray:
    """`image` (float32) smeared along (du, dv) pixels (a normalised line kernel), into `dst` (or a new
    array), or `image` itself when too short."""
    length = math.hypot(du, dv)
    if length < _MIN_BLUR_PX:
        return image
    if length > _MAX_BLUR_PX:
        du, dv = du * _MAX_BLUR_PX / length, dv * _MAX_BLUR_PX / length
    # Kernels on a quarter-pixel grid, built once each: building one costs more than applying it.
    kernel = _line_kernel(round(du * _KERNEL_STEPS), round(dv * _KERNEL_STEPS))
    return cv2.filter2D(image, -1, kernel, dst=dst, borderType=cv2.BORDER_REPLICATE)


_KERNEL_STEPS = 4  # Kernel grid: 1/4 pixel.


@functools.lru_cache(maxsize=4096)
def _line_kernel(du_steps: int, dv_steps: int) -> np.ndarray:
    """A normalised line kernel along (du, dv) = steps / `_KERNEL_STEPS` pixels, centred."""
    du, dv = du_steps / _KERNEL_STEPS, dv_steps / _KERNEL_STEPS
    length = math.hypot(du, dv)
    size = 2 * int(math.ceil(length / 2)) + 1
    kernel = np.zeros((size, size), dtype=np.float32)
    c = size // 2
    steps = max(2, int(math.ceil(length * 2)) + 1)
    for s in np.linspace(-0.5, 0.5, steps):  # Sub-pixel samples along the smear, bilinear into the kernel.
        x, y = c + s * du, c + s * dv
        x0, y0 = int(math.floor(x)), int(math.floor(y))
        fx, fy = x - x0, y - y0
        for yy, xx, w in ((y0, x0, (1 - fx) * (1 - fy)), (y0, x0 + 1, fx * (1 - fy)),
                          (y0 + 1, x0, (1 - fx) * fy), (y0 + 1, x0 + 1, fx * fy)):
            if 0 <= yy < size and 0 <= xx < size:
                kernel[yy, xx] += w
    kernel /= kernel.sum()
    # Cropped to the rows and columns that hold weight, kept centred (the line is symmetric about the
    # centre): OpenCV filters a kernel of 130 cells or more by DFT, ~40 times slower here, and most
    # smears are nearly horizontal or vertical, so their crop stays small.
    rows, cols = np.nonzero(kernel)
    ry, rx = int(np.abs(rows - c).max()), int(np.abs(cols - c).max())
    kernel = np.ascontiguousarray(kernel[c - ry:c + ry + 1, c - rx:c + rx + 1])
    kernel.setflags(write=False)
    return kernel
