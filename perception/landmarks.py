"""Landmarks in the head camera: the four two-coloured beacons and the goals' posts.

Pure numpy + OpenCV (no MuJoCo). One call per camera frame:

    finder = LandmarkDetector()                                # colours: perception.landmark_colours
    percepts = finder.detect(rgb, camera)                      # camera: camera_in_robot(...) at capture
    for p in percepts: p.name, p.bearing, p.bearing_sigma, p.distance, p.distance_sigma

Each percept is relative to the robot frame of `perception.ball_estimate`
(origin on the ground below the trunk centre, x forward, y left): a bearing
(radians, counter-clockwise from the robot's heading) and, where it can be
measured, the horizontal distance to the landmark's axis (metres), each with a
standard deviation.

Steps. The frame's pixels are classified into beacon pink, goal sky-blue and
goal yellow by colour tables calibrated on labelled frames
(`switchsim calibrate --target landmarks`), then connected into blobs.

* Beacon: a pink blob and a goal-coloured blob stacked one on the other, of
  similar width and overlapping columns. The goal colour says which end of the
  field it stands at (sky-blue: −x, yellow: +x), which band is on top which
  side (pink on top: +y; `arena.field`). Its distance comes from the two
  bands' known height (`BEACON_BAND_HEIGHT` × 2) seen as the difference of the
  tangents of the elevation angles of their top and bottom edges, which needs
  no camera height: d = h / (tan e_top − tan e_bottom). No distance (bearing
  only) when the pair touches the top or bottom of the picture, or when one
  band is much shorter than the other (partly hidden, by a robot say); a pair
  cut by the left or right edge gets a wider bearing.
* Goal: the goal-coloured pixels left over, a blob whose lowest row lies below
  the horizon (a goal stands on the carpet; a beacon band floats at 0.2–0.4 m).
  Seen from the field the goal's two posts are its outermost columns; each
  post not cut by the picture's edge and standing about as tall as the goal's
  tallest column is a percept, with a distance from its known height
  (post + crossbar, 0.33 m) that is less sure than a beacon's.

Nothing else is reported: robots (white, grey, dark team colours), the orange
ball, lines and walls do not fall into these colour classes (the tables are
counted against them), and a lone pink or coloured blob that is no beacon
pair and no goal is dropped.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import cv2
import numpy as np

from arena.dimensions import (BEACON_BAND_HEIGHT, BEACON_RADIUS, DEFAULT_FIELD, GOAL_CROSSBAR_THICKNESS,
                              GOAL_POST_RADIUS, FieldDimensions)
from perception.camera_geometry import DEFAULT_INTRINSICS, Intrinsics, Pose
from perception.colour_table import ColourCodes, YuvCells, colour_codes
from perception.landmark_map import Landmark, LandmarkMap, landmark_map  # noqa: F401 - re-exported
from perception.landmark_colours import PINK, SKY_BLUE, YELLOW, LandmarkColours, default_landmark_colours

_GOAL_OF_LABEL = {SKY_BLUE: "blue", YELLOW: "red"}  # Goal colour -> the team defending that goal.


class LandmarkPercept(NamedTuple):
    """One landmark seen in one frame, in the robot frame at the frame's capture.

    Attributes:
      name: the landmark (`landmark_map` names).
      bearing: radians, counter-clockwise from the robot's heading.
      bearing_sigma: its standard deviation, radians.
      distance: horizontal distance from the robot frame's origin to the landmark's axis, metres;
        None when it could not be measured (cut by the picture's edge, partly hidden).
      distance_sigma: its standard deviation, metres (None with `distance`).
      u, v: the blob's centre, pixel-index coordinates.
      cut: touches the picture's edge.
    """

    name: str
    bearing: float
    bearing_sigma: float
    distance: float | None
    distance_sigma: float | None
    u: float
    v: float
    cut: bool


@dataclasses.dataclass(frozen=True)
class LandmarkConfig:
    """Thresholds of the landmark detector.

    Attributes:
      min_pixels: least pixels of a beacon band's blob.
      min_goal_pixels: least pixels of a goal's blob.
      min_overlap: least shared columns of a beacon's two bands, as a share of the narrower.
      max_gap_px: most rows between a beacon's two bands (blur and mixed pixels).
      band_ratio: least height ratio of the shorter band to the longer for a distance.
      post_ratio: least height of a post's column, as a share of the goal's tallest, to report it.
      horizon_margin: a goal's lowest row must look down at least this much, radians.
      bearing_sigma: bearing standard deviation of a whole landmark, radians (pixel quantisation,
        joint-encoder noise over the head chain, blur).
      cut_bearing_sigma: bearing standard deviation of one cut by the picture's side.
      beacon_range_rel, post_range_rel: relative standard deviations of the distances on top of the
        pixel quantisation term.
      edge_px: standard deviation of an edge's row, pixels.
      min_elevation, max_elevation: only picture rows that look between these angles (radians,
        from the horizontal, at the middle column, widened by `elevation_margin` for the camera's
        roll) can show a landmark: a goal's foot seen from 0.3 m, a beacon's top from 0.4 m. The
        rest of the frame is not classified (when the head looks down at the ball, most of it).
      occluder_share: a goal post whose outside neighbour columns are at least this share
        robot-white is hidden behind a robot: not reported.
      base_skip_px, base_rows_px, base_white_share: a goal-coloured blob whose `base_rows_px` rows
        from `base_skip_px` below its bottom on (in its middle three fifths of columns) are at least
        `base_white_share` white stands on a beacon's white base: a beacon's band, no goal.
      goal_fill: least share of its bounding box a goal's blob fills (a goal is solid faces; a thin
        curve of goal-like pixels, such as the rim of the orange ball, is not).
    """

    min_pixels: int = 4
    min_goal_pixels: int = 25
    min_overlap: float = 0.5
    max_gap_px: int = 3
    band_ratio: float = 0.6
    post_ratio: float = 0.7
    horizon_margin: float = 0.01
    bearing_sigma: float = 0.035
    cut_bearing_sigma: float = 0.08
    beacon_range_rel: float = 0.06
    post_range_rel: float = 0.15
    edge_px: float = 0.8
    min_elevation: float = math.radians(-40.0)
    max_elevation: float = math.radians(35.0)
    elevation_margin: float = math.radians(8.0)
    occluder_share: float = 0.3
    base_skip_px: int = 2
    base_rows_px: int = 3
    base_white_share: float = 0.8
    goal_fill: float = 0.3

    def __post_init__(self):
        for name in ("min_pixels", "min_goal_pixels", "max_gap_px", "base_skip_px", "base_rows_px"):
            value = getattr(self, name)
            if not (isinstance(value, int) and value >= 0):
                raise ValueError(f"LandmarkConfig.{name} must be an int >= 0, got {value!r}")
        for name in ("min_overlap", "band_ratio", "post_ratio", "base_white_share", "goal_fill"):
            value = getattr(self, name)
            if not (0.0 <= value <= 1.0):
                raise ValueError(f"LandmarkConfig.{name} must be in [0, 1], got {value!r}")
        for name in ("bearing_sigma", "cut_bearing_sigma", "beacon_range_rel", "post_range_rel", "edge_px"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"LandmarkConfig.{name} must be positive, got {value!r}")


class _Blob(NamedTuple):
    label: int
    x: int  # Bounding box, pixel indices.
    y: int
    w: int
    h: int
    pixels: int
    index: int  # Component index in its label image.


_SURE = 1e-9  # Relative margin of `_surely_at_least`: rounding is ~1e-16 relative.


def _surely_at_least(a: float, c: float, h2: float) -> bool:
    """Whether a >= c * sqrt(h2) holds however the sides are rounded (h2 >= 0): by signs, else by
    squares with a relative margin `_SURE`. False when it fails or is too close to call."""
    if a >= 0.0:
        return c <= 0.0 or a * a >= c * c * h2 * (1.0 + _SURE)
    return c < 0.0 and a * a <= c * c * h2 * (1.0 - _SURE)


class LandmarkDetector:
    """Finds beacons and goal posts in an RGB head-camera frame (see the module docstring).

    Args:
      colours: the colour classes (`perception.landmark_colours.default_landmark_colours(camera_model)`).
      config: thresholds.
      dims: the field (landmark places).
      intrinsics: the camera.
    """

    def __init__(self, colours: LandmarkColours | None = None, config: LandmarkConfig | None = None,
                 dims: FieldDimensions = DEFAULT_FIELD, intrinsics: Intrinsics = DEFAULT_INTRINSICS):
        self.colours = colours if colours is not None else default_landmark_colours()
        self.config = config or LandmarkConfig()
        self.intrinsics = intrinsics
        self.map = landmark_map(dims)
        self.post_height = dims.goal_height + GOAL_CROSSBAR_THICKNESS
        f = intrinsics.focal_px
        self._f = f
        c = self.config
        self._tan_low = math.tan(max(c.min_elevation - c.elevation_margin, -math.pi / 2 + 1e-6))
        self._tan_high = math.tan(min(c.max_elevation + c.elevation_margin, math.pi / 2 - 1e-6))
        self._row_t: dict[int, np.ndarray] = {}
        self._row_t_ends: dict[int, tuple[float, float]] = {}  # The top and bottom rows' t, by height.
        self._cx, self._cy = intrinsics.cx, intrinsics.cy
        self._rotation: list = []
        self._rotation_of: Pose | None = None  # The camera whose rotation `_rotation` holds, as lists.

    def detect(self, rgb: np.ndarray | None, camera: Pose, cells: YuvCells | ColourCodes | None = None,
               yuv: np.ndarray | None = None) -> list[LandmarkPercept]:
        """Every beacon and goal post seen in `rgb`, taken from `camera` (its pose in the robot frame).

        `cells`: the same frame already converted for the colour tables
        (`perception.colour_table.colour_codes`, what a brain shares with the ball detector, or
        `yuv_cells` / `cells_of_yuv`), or None to convert here. `yuv`: the frame in YUV instead of
        `rgb` (an ERS-7 camera frame: the camera model's native output), which is then never converted
        whole: only the few pixels beside a goal post that the occlusion test reads are turned into RGB."""
        if rgb is None and yuv is None:
            raise ValueError("LandmarkDetector.detect needs the frame: an RGB image or its YUV")
        image, space = (rgb, "rgb") if rgb is not None else (yuv, "yuv")
        coded = isinstance(cells, ColourCodes)
        usable = cells is not None and (coded or cells.bits == self.colours.bits)
        if not usable and space == "yuv":
            cells, coded, usable = colour_codes(yuv), True, True
        height, width = image.shape[:2]
        v0, v1 = self._rows(camera, height)
        if v1 <= v0:
            return []
        # Only rows v0:v1 are classified; blobs keep whole-frame coordinates (the band's offset added).
        if coded:
            band = self.colours.classify_cells(ColourCodes(cells.codes[v0:v1]))
        elif usable:
            band = self.colours.classify_cells(YuvCells(cells.index[v0:v1], cells.bits))
        else:
            band = self.colours.classify(rgb[v0:v1])
        blobs, components = self._blobs(band, v0)
        if not blobs:
            return []
        out: list[LandmarkPercept] = []
        used: set[tuple[int, int]] = set()
        pinks = [b for b in blobs if b.label == PINK]
        coloured = [b for b in blobs if b.label != PINK]
        for p in pinks:
            best = None
            for g in coloured:
                if (g.label, g.index) in used:
                    continue
                score = self._pair_score(p, g)
                if score is not None and (best is None or score > best[0]):
                    best = (score, g)
            if best is not None:
                g = best[1]
                used.add((g.label, g.index))
                out.append(self._beacon(p, g, camera, width, height))
        for label in (SKY_BLUE, YELLOW):
            rest = [b for b in coloured if b.label == label and (b.label, b.index) not in used]
            if rest:
                out.extend(self._goal(rest, components[label], camera, width, height, image, space, pinks))
        return out

    def _rows(self, camera: Pose, height: int) -> tuple[int, int]:
        """The rows [v0, v1) whose middle-column ray looks between the elevation limits."""
        t = self._row_t.get(height)
        if t is None:
            k = self.intrinsics
            t = self._row_t[height] = -(np.arange(height) - k.cy) / k.focal_px  # The ray (1, 0, t), camera frame.
            self._row_t_ends[height] = (float(t[0]), float(t[-1]))
        # Usually the whole picture (the head looks ahead): when the top and the bottom row are both
        # surely kept, so is the answer (0, height), whatever lies between. `_rows_all` decides
        # every other case, and the same rows in any case (tests/perception/test_landmarks.py).
        (r00, _, r02), (r10, _, r12), (r20, _, r22) = camera.rotation.tolist()
        if all(self._surely_kept(r00 + r02 * tv, r10 + r12 * tv, r20 + r22 * tv) for tv in self._row_t_ends[height]):
            return 0, height
        return self._rows_all(camera, t)

    def _surely_kept(self, x: float, y: float, z: float) -> bool:
        """Whether `_rows_all` surely keeps the row whose ray is (x, y, z) (robot frame, the same floats
        it computes): tan_low * h <= z <= tan_high * h with h = hypot(x, y), decided by signs or by
        squares with a 1e-9 relative margin, far wider than any rounding; False when too close to call."""
        h2 = x * x + y * y
        return _surely_at_least(z, self._tan_low, h2) and _surely_at_least(-z, -self._tan_high, h2)

    def _rows_all(self, camera: Pose, t: np.ndarray) -> tuple[int, int]:
        """`_rows` by every row's ray (`t`: the rows' (1, 0, t) in the camera frame)."""
        r = camera.rotation
        # The rays' (x, y, z) in the robot frame, all three rows in one product and one sum:
        # r[i, 0] + r[i, 2] * t.
        rays = r[:, 2:3] * t
        rays += r[:, 0:1]
        horizontal = np.hypot(rays[0], rays[1])
        z = rays[2]
        # min <= elevation <= max, as tangents (the horizontal part is never negative).
        keep = ((z >= self._tan_low * horizontal) & (z <= self._tan_high * horizontal)).nonzero()[0]
        if not len(keep):
            return 0, 0
        return int(keep[0]), int(keep[-1]) + 1

    # --- blobs ----------------------------------------------------------------------------------

    def _blobs(self, labels: np.ndarray, row0: int = 0) -> tuple[list[_Blob], dict[int, tuple]]:
        """Blobs of each class in `labels` (rows from `row0` of the frame on), frame coordinates."""
        blobs, components = [], {}
        # Only the box around every classified pixel is searched (usually a small part of the frame).
        bx, by, bw, bh = cv2.boundingRect(labels)
        by0 = by
        by += row0
        if bw == 0 or bh == 0:
            return blobs, components
        crop = labels[by0:by0 + bh, bx:bx + bw]
        # Each class's pixel count (a histogram: exact integers, without bincount's copy to intp).
        counts = cv2.calcHist([crop], [0], None, [YELLOW + 1], [0, YELLOW + 1]).ravel().tolist()
        least = self.config.min_pixels
        for label in (PINK, SKY_BLUE, YELLOW):
            total = int(counts[label])
            if total < least or total == 0:
                continue
            mask = (crop == label).view(np.uint8)
            x0, y0, w0, h0 = cv2.boundingRect(mask)
            # The label image alone: OpenCV's statistics cost it ~10 ns a pixel, 3-4x the labelling
            # (connectedComponents gives the same labels as connectedComponentsWithStats).
            count, comp = cv2.connectedComponents(mask[y0:y0 + h0, x0:x0 + w0], connectivity=8)
            x0, y0 = x0 + bx, y0 + by
            components[label] = (comp, x0, y0)
            if count == 2:  # One blob (most frames): the mask's box and all the class's pixels are its.
                blobs.append(_Blob(label, x0, y0, w0, h0, total, 1))
                continue
            areas = np.bincount(comp.ravel(), minlength=count).tolist()
            for k in range(1, count):
                if areas[k] >= least:
                    x, y, w, h = cv2.boundingRect((comp == k).view(np.uint8))
                    blobs.append(_Blob(label, x + x0, y + y0, w, h, areas[k], k))
        return blobs, components

    def _pair_score(self, p: _Blob, g: _Blob) -> float | None:
        """How well a pink and a goal-coloured blob make one beacon (None: they do not)."""
        c = self.config
        overlap = min(p.x + p.w, g.x + g.w) - max(p.x, g.x)
        if overlap < c.min_overlap * min(p.w, g.w):
            return None
        if not (0.4 <= p.w / g.w <= 2.5):
            return None
        gap = max(g.y - (p.y + p.h), p.y - (g.y + g.h))
        if gap > c.max_gap_px:
            return None
        return overlap - gap

    # --- geometry -------------------------------------------------------------------------------

    def _ray(self, camera: Pose, u: float, v: float) -> tuple[float, float, float]:
        """The unit ray through pixel (u, v) in the robot frame (`Intrinsics.pixel_to_ray` turned by
        the camera's rotation), in plain floats: a few small numpy calls a percept cost more than
        the arithmetic (docs/localisation.md, cost)."""
        rot = self._rotation if self._rotation_of is camera else self._use(camera)
        f = self._f
        y, z = -(u - self._cx) / f, -(v - self._cy) / f
        n = math.sqrt(1.0 + y * y + z * z)
        x, y, z = 1.0 / n, y / n, z / n
        return (rot[0][0] * x + rot[0][1] * y + rot[0][2] * z, rot[1][0] * x + rot[1][1] * y + rot[1][2] * z,
                rot[2][0] * x + rot[2][1] * y + rot[2][2] * z)

    def _use(self, camera: Pose) -> list:
        self._rotation, self._rotation_of = camera.rotation.tolist(), camera
        return self._rotation

    def _place(self, camera: Pose, u: float, v_top: float, v_bottom: float, height: float, radius: float):
        """(bearing, horizontal distance to the axis) of an upright object of `height` whose visible
        top and bottom edges are at rows v_top, v_bottom of column u (distance None if degenerate)."""
        top, bottom = self._ray(camera, u, v_top), self._ray(camera, u, v_bottom)
        mid = (top[0] + bottom[0], top[1] + bottom[1], top[2] + bottom[2])
        horizontal = math.hypot(mid[0], mid[1])
        tan_top = top[2] / max(math.hypot(top[0], top[1]), 1e-9)
        tan_bottom = bottom[2] / max(math.hypot(bottom[0], bottom[1]), 1e-9)
        spread = tan_top - tan_bottom
        if horizontal < 1e-9:
            return None, None
        if spread <= 1e-6:
            return None, None
        d_cam = height / spread + radius  # The edges lie on the near surface; the axis is `radius` behind.
        px, py = camera.position[0] + d_cam * mid[0] / horizontal, camera.position[1] + d_cam * mid[1] / horizontal
        return math.atan2(py, px), math.hypot(px, py)

    def _bearing(self, camera: Pose, u: float, v: float) -> float:
        ray = self._ray(camera, u, v)
        # Seen from the trunk, not the camera: the landmarks are metres away, the camera ~0.1 m
        # off the trunk's centre, so a far-point bearing from the camera is close enough.
        return math.atan2(ray[1], ray[0])

    def _occluded(self, image: np.ndarray, space: str, column: int, side: str, top: int, bottom: int) -> bool:
        """Whether the columns just outside a goal's edge are mostly robot-white (upper part: the
        carpet's lines run by the post's foot). `image` is in `space` ("rgb" or "yuv"); the test reads RGB."""
        lo, hi = (max(column - 3, 0), column) if side == "left" else (column + 1, min(column + 4, image.shape[1]))
        if hi <= lo:
            return False
        rows = slice(top, max(top + 1, top + int(0.6 * (bottom - top + 1))))
        return self._white_share(image, space, rows, slice(lo, hi)) >= self.config.occluder_share

    def _beacon_part(self, b: _Blob, pinks: list[_Blob], image: np.ndarray, space: str) -> bool:
        """Whether goal-coloured blob `b` is a beacon's band: a pink blob stacked on it (sharing
        columns, within `max_gap_px` rows above or below), or the rows just below it, in its middle
        columns, mostly white (a beacon's base; a goal's foot meets the carpet, its white goal line
        a row or two deep at most)."""
        c = self.config
        for p in pinks:
            overlap = min(p.x + p.w, b.x + b.w) - max(p.x, b.x)
            gap = max(b.y - (p.y + p.h), p.y - (b.y + b.h))
            if overlap >= c.min_overlap * min(p.w, b.w) and gap <= c.max_gap_px:
                return True
        top = b.y + b.h + c.base_skip_px  # Past the blurred edge and a goal line's rows.
        lo, hi = b.x + b.w // 5, b.x + b.w - b.w // 5
        if top + c.base_rows_px > image.shape[0] or hi <= lo:
            return False
        # At most 16 columns of the middle three fifths: a base is one colour across, and the test
        # reads each pixel in Python (a goal's blob is up to the picture's width).
        columns = slice(lo, hi, max(1, (hi - lo) // 16))
        return self._white_share(image, space, slice(top, top + c.base_rows_px), columns) >= c.base_white_share

    def _white_share(self, image: np.ndarray, space: str, rows: slice, columns: slice) -> float:
        """The share of robot- or beacon-white pixels in image[rows, columns] (`image` in `space`, "rgb" or
        "yuv"; the test reads RGB): every channel above 150 and within 45 of each other."""
        patch = image[rows, columns]
        if space == "yuv":  # The same pixels as the whole frame's conversion would give: it is per pixel.
            patch = cv2.cvtColor(np.ascontiguousarray(patch), cv2.COLOR_YUV2RGB)
        # The patch is a few dozen pixels, which plain Python counts faster than numpy's reductions
        # over the channel axis.
        pixels = patch.reshape(-1, 3).tolist()
        white = 0
        for r, g, b in pixels:
            low = min(r, g, b)
            if low > 150 and max(r, g, b) - low < 45:
                white += 1
        return white / max(len(pixels), 1)

    def _sigma_distance(self, distance: float, extent_px: float, rel: float) -> float:
        quantisation = distance * math.sqrt(2.0) * self.config.edge_px / max(extent_px, 1.0)
        return math.hypot(quantisation, rel * distance)

    def _beacon(self, p: _Blob, g: _Blob, camera: Pose, width: int, height: int) -> LandmarkPercept:
        c = self.config
        pink_on_top = p.y < g.y
        top, bottom = (p, g) if pink_on_top else (g, p)
        defender = _GOAL_OF_LABEL[g.label]
        name = f"beacon_{defender}_{'left' if pink_on_top else 'right'}"
        x0, x1 = max(p.x, g.x), min(p.x + p.w, g.x + g.w)
        u = (x0 + x1 - 1) / 2
        v_top, v_bottom = top.y - 0.5, bottom.y + bottom.h - 0.5  # Outer edges of the edge pixels.
        cut_side = min(p.x, g.x) == 0 or max(p.x + p.w, g.x + g.w) == width
        cut_vertical = top.y == 0 or bottom.y + bottom.h == height
        hidden = min(p.h, g.h) < c.band_ratio * max(p.h, g.h)
        bearing_sigma = c.cut_bearing_sigma if cut_side else c.bearing_sigma
        distance = sigma = None
        if not (cut_side or cut_vertical or hidden):
            bearing, distance = self._place(camera, u, v_top, v_bottom, 2 * BEACON_BAND_HEIGHT, BEACON_RADIUS)
            if distance is not None:
                sigma = self._sigma_distance(distance, v_bottom - v_top, c.beacon_range_rel)
            else:
                bearing = self._bearing(camera, u, (v_top + v_bottom) / 2)
        else:
            bearing = self._bearing(camera, u, (v_top + v_bottom) / 2)
        return LandmarkPercept(name, bearing, bearing_sigma, distance, sigma, float(u),
                               float((v_top + v_bottom) / 2), cut_side or cut_vertical)

    def _goal(self, blobs: list[_Blob], component, camera: Pose, width: int, height: int,
              image: np.ndarray, space: str, pinks: list[_Blob]) -> list[LandmarkPercept]:
        c = self.config
        blobs = [b for b in blobs if b.pixels >= c.min_goal_pixels]
        if not blobs:
            return []
        comp, cx0, cy0 = component
        label = blobs[0].label
        defender = _GOAL_OF_LABEL[label]
        # A goal stands on the carpet: its lowest row looks below the horizon. A beacon's band of the
        # goal's colour left unpaired (its pink out of the picture, or too small) can look below the
        # horizon too when the camera is near it and below its top: it is told apart by what is next
        # to it, a pink band above or below or the beacon's white base below.
        keep = []
        for b in blobs:
            if b.pixels < c.goal_fill * b.w * b.h:
                continue  # A thin curve, not a goal's solid face: the ball's rim in a mixed colour, say.
            ray = self._ray(camera, b.x + (b.w - 1) / 2, b.y + b.h - 0.5)
            if (ray[2] / max(math.hypot(ray[0], ray[1]), 1e-9) < -math.tan(c.horizon_margin)
                    and not self._beacon_part(b, pinks, image, space)):
                keep.append(b)
        if not keep:
            return []
        # One goal of each colour: its parts (split by a robot in front) together, in their box.
        bx0, by0 = min(b.x for b in keep), min(b.y for b in keep)
        bx1, by1 = max(b.x + b.w for b in keep), max(b.y + b.h for b in keep)
        region = comp[by0 - cy0:by1 - cy0, bx0 - cx0:bx1 - cx0]
        if len(keep) > 1:
            member = np.zeros(int(region.max()) + 1, dtype=bool)
            member[[b.index for b in keep if b.index < len(member)]] = True
            box = member[region]
        else:
            box = region == keep[0].index
        left, right = bx0, bx1 - 1
        box = box.view(np.uint8)  # 0/1 for OpenCV: column sums and row extents, each in one call.
        tallest = float(cv2.reduce(box, 0, cv2.REDUCE_SUM, dtype=cv2.CV_32S).max())
        out = []
        for column, edge_cut, image_side in ((left, left == 0, "left"), (right, right == width - 1, "right")):
            if edge_cut:
                continue
            # The post's two outermost columns (the goal's pixels lie only inside its box).
            span = slice(0, 2) if image_side == "left" else slice(max(box.shape[1] - 2, 0), box.shape[1])
            _, first, _, tall = cv2.boundingRect(box[:, span])  # The rows holding the post's pixels.
            if tall == 0 or tall < c.post_ratio * tallest:
                continue  # Shorter than the goal: a part hidden behind something, not the post.
            first += by0
            last = first + tall - 1
            v_top, v_bottom = first - 0.5, last + 0.5
            if self._occluded(image, space, column, image_side, first, last):
                continue  # A robot stands beside the goal's edge: that edge may be the robot's, not the post.
            touches = first == 0 or last == height - 1
            # Facing the -x goal from the field, the robot's left is world -y; facing +x, +y.
            world_side = {("blue", "left"): "right", ("blue", "right"): "left",
                          ("red", "left"): "left", ("red", "right"): "right"}[(defender, image_side)]
            name = f"goal_{defender}_post_{world_side}"
            u = float(column)
            distance = sigma = None
            bearing = None
            if not touches:
                bearing, distance = self._place(camera, u, v_top, v_bottom, self.post_height, GOAL_POST_RADIUS)
            if distance is None:
                bearing = self._bearing(camera, u, (v_top + v_bottom) / 2)
            else:
                sigma = self._sigma_distance(distance, v_bottom - v_top, c.post_range_rel)
            out.append(LandmarkPercept(name, bearing, c.bearing_sigma, distance, sigma, u,
                                       float((v_top + v_bottom) / 2), bool(touches)))
        return out
