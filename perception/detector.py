"""The orange-ball colour-blob detector (docs/architecture.md, "The perception pipeline").

Pure numpy + OpenCV: no MuJoCo. One call per camera frame:

    detector = BallDetector()
    detection = detector.detect(rgb)       # rgb: (H, W, 3) uint8, row 0 at the top
    if detection is not None:
        detection.u, detection.v, detection.radius_px, detection.confidence

Steps: a colour mask — a colour table learnt from labelled camera frames
(`perception.colour_table`, what a brain uses), or, with no table, an HSV
threshold around the ball's material hue (kept for synthetic test images) —
connected components on the
mask (only inside the bounding box of the orange pixels, which keeps an empty
frame at ~0.1 ms), rejection of blobs that are too small or too far from round,
and the best remaining blob. The ball's hue (~27°) lies between the red team
marker (~357°), the pink beacons (~325°) and the yellow goal (~53°); MuJoCo's
lighting scales a colour and adds white (ambient, specular), which keeps its
hue, so a hue window is tolerant of shading. Saturation at 255 in highlights
pushes orange toward yellow, hence the window reaches further up than down.

Pixel coordinates are pixel indices (see `camera_geometry`): a blob's centre is
the mean of its pixels' (column, row) indices.
"""

from __future__ import annotations

import colorsys
import dataclasses
import math
from typing import NamedTuple

import cv2
import numpy as np

from arena import colours


def _opencv_hue(rgba: tuple[float, ...]) -> float:
    """Hue of a colour in OpenCV's 8-bit units (degrees / 2, 0–180)."""
    hue, _, _ = colorsys.rgb_to_hsv(*rgba[:3])
    return hue * 180.0


_BALL_HUE = _opencv_hue(colours.BALL_ORANGE)  # ~13.5 (27°).
# Window around it, OpenCV hue units: below, toward red; above, toward yellow
# (highlights clip red at 255 and shift the hue up by up to ~5 units).
_HUE_BELOW = 6.0
_HUE_ABOVE = 9.0


@dataclasses.dataclass(frozen=True)
class DetectorConfig:
    """Thresholds of the ball detector. Colour bounds are in OpenCV's 8-bit HSV.

    Attributes:
        hue_min, hue_max: hue window (0–180, OpenCV units = degrees / 2), inclusive.
            Defaults: the hue of `arena.colours.BALL_ORANGE` −6 / +9.
        sat_min: least saturation (0–255); highlights desaturate, carpet and
            lines are far below the ball's ~240.
        val_min: least brightness (0–255); the ball's shaded side stays above it.
        min_pixels: blobs with fewer pixels are noise (a ball 4 m away still
            has ~13 px at 208×160).
        shape_min_pixels: blobs at least this large must also pass the fill test
            (rasterised small discs have arbitrary fill ratios).
        min_aspect: least min(w, h) / max(w, h) of a blob's box that does not
            touch the image edge (a sphere off-axis is a mild ellipse).
        min_fill, max_fill: allowed pixels / (w · h) of such a box (a disc: π/4).
        max_edge_residual: for a blob cut by the image edge, the largest RMS
            distance of its boundary from the fitted circle, as a fraction of the radius.
        confident_pixels: a round blob this large gets the full size confidence.
    """

    hue_min: float = _BALL_HUE - _HUE_BELOW
    hue_max: float = _BALL_HUE + _HUE_ABOVE
    sat_min: int = 100
    val_min: int = 40
    min_pixels: int = 6
    shape_min_pixels: int = 30
    min_aspect: float = 0.5
    min_fill: float = 0.5
    max_fill: float = 0.95
    max_edge_residual: float = 0.15
    confident_pixels: int = 40

    def __post_init__(self):
        def check(name: str, ok: bool, what: str) -> None:
            if not ok:
                raise ValueError(f"DetectorConfig.{name} must be {what}, got {getattr(self, name)!r}")

        check("hue_min", 0 <= self.hue_min <= 180, "in [0, 180]")
        check("hue_max", self.hue_min < self.hue_max <= 180, "in (hue_min, 180]")
        check("sat_min", isinstance(self.sat_min, int) and 0 <= self.sat_min <= 255, "an int in [0, 255]")
        check("val_min", isinstance(self.val_min, int) and 0 <= self.val_min <= 255, "an int in [0, 255]")
        check("min_pixels", isinstance(self.min_pixels, int) and self.min_pixels >= 1, "an int >= 1")
        check("shape_min_pixels", isinstance(self.shape_min_pixels, int) and self.shape_min_pixels >= 1,
              "an int >= 1")
        check("min_aspect", 0.0 <= self.min_aspect <= 1.0, "in [0, 1]")
        check("min_fill", 0.0 <= self.min_fill <= 1.0, "in [0, 1]")
        check("max_fill", self.min_fill < self.max_fill <= 1.0, "in (min_fill, 1]")
        check("max_edge_residual", self.max_edge_residual > 0.0, "positive")
        check("confident_pixels", isinstance(self.confident_pixels, int) and self.confident_pixels >= 1,
              "an int >= 1")


class Detection(NamedTuple):
    """One ball seen in an image.

    Attributes:
        u, v: centre in pixel-index coordinates (column, row; row 0 at the top).
            For a ball cut by the image edge, the centre of the fitted circle
            (it may lie outside the image).
        radius_px: apparent radius in pixels (from the area when the whole ball
            is visible, from a circle fitted to its boundary when it is cut).
        pixels: the blob's pixel count.
        confidence: in (0, 1]: larger and rounder blobs score higher; cut ones lower.
        touches_edge: whether the blob touches the image border (its size is then less sure).
    """

    u: float
    v: float
    radius_px: float
    pixels: int
    confidence: float
    touches_edge: bool


_DISC_FILL = math.pi / 4  # Pixels / bounding box of a disc.
_EDGE_CONFIDENCE = 0.7  # A cut ball's size, hence its distance, is less sure.


class BallDetector:
    """Finds the orange ball in an RGB image.

    Args:
        config: thresholds; `DetectorConfig()` suits the arena's colours under MuJoCo lighting.
        table: a `perception.colour_table.ColourTable` that says which colours are the ball's
            (calibrated from camera frames); None uses the HSV window of `config`.

    `detect(rgb)` returns the best `Detection` or None; `detect_all(rgb)` every
    accepted blob, best first. Images must be (H, W, 3) uint8 RGB with row 0 at
    the top (what `render.head_cameras.HeadCameras.render` returns).
    """

    def __init__(self, config: DetectorConfig | None = None, table=None):
        self.config = config or DetectorConfig()
        self.table = table
        c = self.config
        # cv2.inRange takes integer bounds; rounding inward keeps the window as configured.
        self._lower = np.array([math.ceil(c.hue_min), c.sat_min, c.val_min], dtype=np.uint8)
        self._upper = np.array([math.floor(c.hue_max), 255, 255], dtype=np.uint8)

    def mask(self, rgb: np.ndarray | None, cells=None) -> np.ndarray:
        """The (H, W) uint8 mask (255 = ball colour) of an RGB image. `cells`: the same frame already
        converted for the colour table (`perception.colour_table.colour_codes`, `yuv_cells` or
        `cells_of_yuv`), or None to convert here; with a table and `cells`, `rgb` may be None (an ERS-7
        frame is never RGB)."""
        if self.table is not None and cells is not None:
            return self.table.classify_cells(cells)
        if rgb is None or rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
            what = "nothing" if rgb is None else f"shape {rgb.shape} dtype {rgb.dtype}"
            raise ValueError(f"expected an (H, W, 3) uint8 RGB image, got {what}")
        if self.table is not None:
            return self.table.classify(rgb)
        hsv = cv2.cvtColor(rgb, cv2.COLOR_RGB2HSV)
        return cv2.inRange(hsv, self._lower, self._upper)

    def detect(self, rgb: np.ndarray | None, cells=None) -> Detection | None:
        """The most ball-like blob in `rgb`, or None when there is none (`cells`: see `mask`)."""
        found = self.detect_all(rgb, cells)
        return found[0] if found else None

    def detect_all(self, rgb: np.ndarray | None, cells=None) -> list[Detection]:
        """Every blob that passes the size and shape tests, best (pixels × confidence) first."""
        mask = self.mask(rgb, cells)
        height, width = mask.shape
        if cv2.countNonZero(mask) < self.config.min_pixels:
            return []
        # Label only the box around the orange pixels: usually a few hundred pixels, not 33 000.
        x0, y0, w0, h0 = cv2.boundingRect(mask)
        roi = mask[y0:y0 + h0, x0:x0 + w0]
        count, labels, stats, centroids = cv2.connectedComponentsWithStats(roi, connectivity=8)
        found = []
        for label in range(1, count):
            x, y, w, h, pixels = (int(s) for s in stats[label])
            if pixels < self.config.min_pixels:
                continue
            gx, gy = x + x0, y + y0
            touches = gx == 0 or gy == 0 or gx + w == width or gy + h == height
            if touches:
                detection = self._edge_blob(labels, label, x, y, w, h, x0, y0, pixels, width, height)
            else:
                cu, cv = centroids[label]
                detection = self._interior_blob(cu + x0, cv + y0, w, h, pixels)
            if detection is not None:
                found.append(detection)
        found.sort(key=lambda d: -d.pixels * d.confidence)
        return found

    def _size_confidence(self, pixels: int) -> float:
        return min(1.0, math.sqrt(pixels / self.config.confident_pixels))

    def _interior_blob(self, u: float, v: float, w: int, h: int, pixels: int) -> Detection | None:
        c = self.config
        aspect = min(w, h) / max(w, h)
        if aspect < c.min_aspect:
            return None
        fill = pixels / (w * h)
        shape_score = aspect
        if pixels >= c.shape_min_pixels:
            if not (c.min_fill <= fill <= c.max_fill):
                return None
            shape_score *= max(0.0, 1.0 - abs(fill - _DISC_FILL) / _DISC_FILL)
        radius = math.sqrt(pixels / math.pi)
        confidence = self._size_confidence(pixels) * shape_score
        return Detection(float(u), float(v), radius, pixels, max(confidence, 1e-3), False)

    def _edge_blob(self, labels: np.ndarray, label: int, x: int, y: int, w: int, h: int,
                   x0: int, y0: int, pixels: int, width: int, height: int) -> Detection | None:
        c = self.config
        blob = (labels[y:y + h, x:x + w] == label).astype(np.uint8)
        contours, _ = cv2.findContours(blob, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
        points = np.concatenate([cnt.reshape(-1, 2) for cnt in contours]).astype(float)
        points += (x + x0, y + y0)
        # Boundary pixels on the image border belong to the cut, not to the ball's outline.
        keep = ((points[:, 0] > 0) & (points[:, 0] < width - 1)
                & (points[:, 1] > 0) & (points[:, 1] < height - 1))
        outline = points[keep]
        fit = _fit_circle(outline) if len(outline) >= 5 else None
        if fit is None:
            if pixels < c.shape_min_pixels:
                # Too small to fit: take the extent along the cut (at most a diameter).
                radius = max(w, h) / 2
                u, v = x + x0 + (w - 1) / 2, y + y0 + (h - 1) / 2
                confidence = self._size_confidence(pixels) * _EDGE_CONFIDENCE * 0.5
                return Detection(float(u), float(v), float(radius), pixels, confidence, True)
            return None
        u, v, radius, residual = fit
        # Boundary pixels' centres lie about half a pixel inside the true outline.
        radius += 0.5
        if residual / radius > c.max_edge_residual:
            return None
        # The fitted circle must roughly contain the blob: not far larger than it
        # (a thin orange strip fits a huge circle).
        if radius > 0.75 * max(w, h) + 2.0 and radius > 2.0 * min(w, h) + 2.0:
            return None
        shape_score = max(0.0, 1.0 - residual / (radius * c.max_edge_residual) * 0.5)
        confidence = self._size_confidence(pixels) * shape_score * _EDGE_CONFIDENCE
        return Detection(float(u), float(v), float(radius), pixels, max(confidence, 1e-3), True)


def _fit_circle(points: np.ndarray) -> tuple[float, float, float, float] | None:
    """Least-squares (Kåsa) circle through (N, 2) points: (cx, cy, r, rms residual), or None if degenerate."""
    x, y = points[:, 0], points[:, 1]
    mx, my = x.mean(), y.mean()
    xs, ys = x - mx, y - my  # Centring keeps the normal equations well conditioned.
    a = np.column_stack([xs, ys, np.ones_like(xs)])
    b = xs * xs + ys * ys
    try:
        sol, *_ = np.linalg.lstsq(a, b, rcond=None)
    except np.linalg.LinAlgError:
        return None
    cx, cy = sol[0] / 2, sol[1] / 2
    r2 = sol[2] + cx * cx + cy * cy
    if not (r2 > 0 and math.isfinite(r2)):
        return None
    r = math.sqrt(r2)
    residual = float(np.sqrt(np.mean((np.hypot(xs - cx, ys - cy) - r) ** 2)))
    return float(cx + mx), float(cy + my), r, residual
