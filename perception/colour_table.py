"""A colour table: which YUV colours are the ball's, learnt from labelled camera frames.

Pure numpy + OpenCV (no MuJoCo). As the league's teams built theirs by
hand-labelling images from the robot's own camera, this one is counted from
sample frames with a ground-truth mask of the ball's pixels
(`switchsim.calibrate` renders and labels them; nothing here reads the
model's material colours):

    table = ColourTable.build(samples)       # samples: (rgb, ball_mask, ignore_mask) triples
    table.save("ball.npz"); table = ColourTable.load("ball.npz")
    mask = table.classify(rgb)               # (H, W) uint8, 255 where the colour is the ball's
    cells = yuv_cells(rgb)                   # one conversion per frame, shared by every table:
    mask = table.classify_cells(cells)       # the same mask
    cells = cells_of_yuv(yuv)                # a YUV frame (the ERS-7 camera's native output): no conversion
    codes = colour_codes(yuv)                # the same frame as 16-bit codes: what a brain makes, once a
    mask = table.classify_cells(codes)       # frame (tables of at most 5 bits); the same mask, faster

The YUV cube (OpenCV's YUV, 8 bits a channel: the ERS-7 camera model's own
output, `render.camera_model.CameraModel.sense`, or OpenCV's RGB -> YUV of a
render) is quantised to
`bits` bits a channel (32³ cells at 5 bits). A cell is the ball's when, over
the samples, at least `min_count` ball pixels fell in it and at least
`min_ratio` of the pixels that fell in it were ball pixels. Cells never seen are
not the ball's.

The default tables, one per camera model, ship in `perception/tables/`
(`default_table(camera_model)`); `switchsim calibrate` rebuilds them.
"""

from __future__ import annotations

import dataclasses
import json
import pathlib
from typing import Iterable, NamedTuple

import cv2
import numpy as np

TABLES_DIR = pathlib.Path(__file__).resolve().parent / "tables"


class YuvCells(NamedTuple):
    """A frame converted once for every colour table (the ball's, the landmarks'): each pixel's
    quantised YUV cell, packed as one uint32 per pixel, Y' | U' << 8 | V' << 16 with each channel
    kept to `bits` bits ((H, W) uint32). `packed_lut` turns a table's lookup into one over this.

    The conversion and the quantisation are most of a table lookup's cost; a brain does them once
    per camera frame (`yuv_cells`) and hands the result to both detectors."""

    index: np.ndarray
    bits: int


def yuv_cells(rgb: np.ndarray, bits: int = 5) -> YuvCells:
    """The quantised YUV cells of an (H, W, 3) uint8 RGB frame (`YuvCells`), 3 to 8 bits a channel."""
    if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 RGB image, got shape {rgb.shape} dtype {rgb.dtype}")
    return cells_of_yuv(cv2.cvtColor(rgb, cv2.COLOR_RGB2YUV), bits)


def cells_of_yuv(yuv: np.ndarray, bits: int = 5) -> YuvCells:
    """The quantised cells (`YuvCells`) of an (H, W, 3) uint8 YUV frame (channels Y, U, V, as
    `render.camera_model.CameraModel.sense` gives them), 3 to 8 bits a channel."""
    if yuv.ndim != 3 or yuv.shape[2] != 3 or yuv.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 YUV image, got shape {yuv.shape} dtype {yuv.dtype}")
    if not (isinstance(bits, int) and 3 <= bits <= 8):
        raise ValueError(f"yuv_cells keeps 3 to 8 bits a channel, got {bits!r}")
    # Four bytes a pixel (the fourth, alpha, masked away) read as one little-endian uint32: the three
    # channels quantised by one shift and one mask, without per-channel arrays.
    yuva = cv2.cvtColor(yuv, cv2.COLOR_RGB2RGBA)  # Only adds the fourth byte: the channels stay as they are.
    index = yuva.view(np.uint32)[..., 0]
    if _BIG_ENDIAN:
        index = index.byteswap()
    index >>= 8 - bits
    index &= ((1 << bits) - 1) * 0x010101
    return YuvCells(index, bits)


_BIG_ENDIAN = not np.little_endian

CODE_BITS = 5  # Tables of at most this many bits a channel can be looked up through `ColourCodes`.


class ColourCodes(NamedTuple):
    """A frame converted once for every colour table of at most `CODE_BITS` bits a channel: each
    pixel's Y >> 3, U >> 2 and V >> 3 packed into 16 bits as Y' << 11 | U' << 5 | V' ((H, W) uint16),
    OpenCV's RGB -> BGR565 packing applied to the YUV channels (`colour_codes`). A table's lookup over
    them (`code_lut`) is one 65 536-entry `cv2.LUT`.

    The same masks as `YuvCells` (U keeps one bit more than a 5-bit table reads, which its lookup
    drops), at about a third of the cost: one packing call instead of three passes over uint32, and a
    lookup OpenCV vectorises instead of numpy's gather (docs/localisation.md, "Cost, fifth round";
    tests/perception/test_colour_table.py checks every one of the 2^24 colours)."""

    codes: np.ndarray


def colour_codes(yuv: np.ndarray) -> ColourCodes:
    """The 16-bit colour codes (`ColourCodes`) of an (H, W, 3) uint8 YUV frame (channels Y, U, V, as
    `render.camera_model.CameraModel.sense` gives them)."""
    if yuv.ndim != 3 or yuv.shape[2] != 3 or yuv.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 YUV image, got shape {yuv.shape} dtype {yuv.dtype}")
    # The conversion only truncates and packs: R (here Y) >> 3 into bits 11-15, G (U) >> 2 into 5-10,
    # B (V) >> 3 into 0-4, stored as one native ushort per pixel (two bytes, read back as uint16).
    packed = cv2.cvtColor(yuv, cv2.COLOR_RGB2BGR565)
    return ColourCodes(packed.view(np.uint16).reshape(yuv.shape[:2]))


def convert_frame(yuv: np.ndarray, bits: int) -> "ColourCodes | YuvCells":
    """A YUV frame converted once, as a brain converts it for a `bits`-bit ball table: `colour_codes`
    for a table of at most `CODE_BITS` bits, `cells_of_yuv` with those bits otherwise. Every table the
    brain reads (the ball's, the landmarks') classifies the result; the benchmarks call this too, so they
    time and score what a brain does."""
    return colour_codes(yuv) if bits <= CODE_BITS else cells_of_yuv(yuv, bits)


def code_lut(dense: np.ndarray, bits: int) -> np.ndarray:
    """A 65 536-entry uint8 lookup over `ColourCodes.codes` from one over the dense cell index
    Y' << 2b | U' << b | V' of a `bits`-bit table (bits <= `CODE_BITS`)."""
    if not (isinstance(bits, int) and 3 <= bits <= CODE_BITS):
        raise ValueError(f"colour codes serve tables of 3 to {CODE_BITS} bits a channel, got {bits!r}")
    code = np.arange(1 << 16, dtype=np.int64)
    y, u, v = code >> 11, (code >> 5) & 63, code & 31
    y, u, v = y >> (5 - bits), u >> (6 - bits), v >> (5 - bits)
    return np.ascontiguousarray(dense[(y << (2 * bits)) | (u << bits) | v], dtype=np.uint8)


def _lut16_works() -> bool:
    """Whether this OpenCV looks 16-bit images up in a 65 536-entry table (OpenCV 5 does, 4.x not)."""
    try:
        return int(cv2.LUT(np.full((1, 1), 65535, np.uint16), np.arange(1 << 16, dtype=np.uint16).astype(np.uint8)
                           )[0, 0]) == 255
    except cv2.error:
        return False


_LUT16 = _lut16_works()


def lookup_codes(lut: np.ndarray, codes: ColourCodes) -> np.ndarray:
    """`lut` (from `code_lut`) at every pixel of `codes`: (H, W) uint8. One `cv2.LUT` where OpenCV
    takes 16-bit images, else numpy's gather (the same values)."""
    if _LUT16:
        return cv2.LUT(codes.codes, lut)
    return np.take(lut, codes.codes)


def packed_lut(dense: np.ndarray, bits: int) -> np.ndarray:
    """A lookup over `YuvCells.index` from one over the dense cell index Y' << 2b | U' << b | V'."""
    packed = np.arange(1 << (16 + bits), dtype=np.int64)
    m = (1 << bits) - 1
    y, u, v = packed & m, (packed >> 8) & m, (packed >> 16) & m
    valid = (packed & ~(m * 0x010101)) == 0
    return np.where(valid, dense[(y << (2 * bits)) | (u << bits) | v], 0).astype(dense.dtype)


@dataclasses.dataclass(frozen=True)
class TableRule:
    """How counts become a table. min_count: least ball pixels in a cell; min_ratio: least share
    of ball pixels among a cell's pixels; bits: bits kept per YUV channel."""

    bits: int = 5
    min_count: int = 3
    min_ratio: float = 0.6

    def __post_init__(self):
        if not (isinstance(self.bits, int) and 3 <= self.bits <= 8):
            raise ValueError(f"TableRule.bits must be an int from 3 to 8, got {self.bits!r}")
        if not (isinstance(self.min_count, int) and self.min_count >= 1):
            raise ValueError(f"TableRule.min_count must be an int >= 1, got {self.min_count!r}")
        if not (0.0 < self.min_ratio <= 1.0):
            raise ValueError(f"TableRule.min_ratio must be in (0, 1], got {self.min_ratio!r}")


class ColourTable:
    """A ball / not-ball lookup over the quantised YUV cube.

    Attributes:
      ball: (2**bits,)*3 bool array indexed [Y, U, V] >> (8 - bits).
      bits: bits per channel.
      meta: how it was made (frames, seed, camera model...), free-form JSON-able dict.
    """

    def __init__(self, ball: np.ndarray, bits: int, meta: dict | None = None):
        side = 1 << bits
        ball = np.asarray(ball, dtype=bool)
        if ball.shape != (side, side, side):
            raise ValueError(f"a {bits}-bit colour table must be {side}³ cells, got shape {ball.shape}")
        self.ball, self.bits, self.meta = ball, bits, dict(meta or {})
        self._lut = np.where(ball.ravel(), 255, 0).astype(np.uint8)
        self._shift = 8 - bits
        self._packed: np.ndarray | None = None  # The lookup over `YuvCells.index`, made on first use.
        self._coded: np.ndarray | None = None  # The lookup over `ColourCodes.codes`, made on first use.

    # --- building --------------------------------------------------------------------------------

    @staticmethod
    def counts(samples: Iterable[tuple[np.ndarray, np.ndarray, np.ndarray | None]], bits: int = 5,
               space: str = "rgb") -> tuple[np.ndarray, np.ndarray]:
        """(ball counts, other counts) per cell, flat (2**(3·bits),) int64, over the samples.

        Each sample: an (H, W, 3) uint8 frame (RGB, or YUV with `space="yuv"`: the camera model's
        output), an (H, W) bool mask of the ball's pixels, and an (H, W) bool mask of pixels to leave
        out (a band around the ball's outline, where a pixel mixes ball and background), or None.
        """
        cells = 1 << (3 * bits)
        ball = np.zeros(cells, dtype=np.int64)
        other = np.zeros(cells, dtype=np.int64)
        for rgb, ball_mask, ignore in samples:
            index = _cell_index(rgb, 8 - bits, bits, space)
            keep = np.ones(index.shape, dtype=bool) if ignore is None else ~ignore
            ball += np.bincount(index[keep & ball_mask], minlength=cells)
            other += np.bincount(index[keep & ~ball_mask], minlength=cells)
        return ball, other

    @classmethod
    def from_counts(cls, ball: np.ndarray, other: np.ndarray, rule: TableRule | None = None,
                    meta: dict | None = None) -> "ColourTable":
        rule = rule or TableRule()
        total = ball + other
        is_ball = (ball >= rule.min_count) & (ball >= rule.min_ratio * np.maximum(total, 1))
        side = 1 << rule.bits
        meta = {**(meta or {}), "rule": dataclasses.asdict(rule)}
        return cls(is_ball.reshape(side, side, side), rule.bits, meta)

    @classmethod
    def build(cls, samples, rule: TableRule | None = None, meta: dict | None = None,
              space: str = "rgb") -> "ColourTable":
        """A table counted from labelled samples (see `counts`)."""
        rule = rule or TableRule()
        ball, other = cls.counts(samples, rule.bits, space)
        return cls.from_counts(ball, other, rule, meta)

    # --- use -------------------------------------------------------------------------------------

    def classify(self, rgb: np.ndarray) -> np.ndarray:
        """The (H, W) uint8 mask (255 = the ball's colour) of an (H, W, 3) uint8 RGB image."""
        if self.bits > 5:
            return self._lut[_cell_index(rgb, self._shift, self.bits)]
        return self.classify_cells(yuv_cells(rgb, self.bits))

    def classify_cells(self, cells: "YuvCells | ColourCodes") -> np.ndarray:
        """The same mask from a frame already converted (`yuv_cells` with this table's bits, or
        `colour_codes` for a table of at most `CODE_BITS` bits)."""
        if isinstance(cells, ColourCodes):
            if self._coded is None:
                self._coded = code_lut(self._lut, self.bits)  # Raises for a table of more bits.
            return lookup_codes(self._coded, cells)
        if cells.bits != self.bits:
            raise ValueError(f"YUV cells of {cells.bits} bits a channel given to a {self.bits}-bit colour table")
        if self._packed is None:
            self._packed = packed_lut(self._lut, self.bits)
        return np.take(self._packed, cells.index)

    # --- files -----------------------------------------------------------------------------------

    def save(self, path) -> None:
        """Write the table as a compressed .npz (a few kilobytes)."""
        save_cubes(path, self.bits, {"ball": self.ball}, self.meta)

    @classmethod
    def load(cls, path) -> "ColourTable":
        """Read a table written by `save`; a missing or malformed file raises ValueError naming it."""
        bits, cubes, meta = load_cubes(path, ["ball"], "colour table")
        return cls(cubes["ball"], bits, meta)

    def __eq__(self, other) -> bool:
        return isinstance(other, ColourTable) and self.bits == other.bits and np.array_equal(self.ball, other.ball)


def _cell_index(image: np.ndarray, shift: int, bits: int, space: str = "rgb") -> np.ndarray:
    """The dense cell index Y' << 2b | U' << b | V' of an (H, W, 3) uint8 frame in `space` ("rgb" or "yuv")."""
    if space not in ("rgb", "yuv"):
        raise ValueError(f"a frame's colour space is 'rgb' or 'yuv', got {space!r}")
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 {space.upper()} image, got shape {image.shape} "
                         f"dtype {image.dtype}")
    yuv = (cv2.cvtColor(image, cv2.COLOR_RGB2YUV) if space == "rgb" else image) >> shift
    index = yuv[..., 0].astype(np.intp) << (2 * bits)
    index |= yuv[..., 1].astype(np.intp) << bits
    index |= yuv[..., 2]
    return index


def save_cubes(path, bits: int, cubes: dict[str, np.ndarray], meta: dict) -> None:
    """Write bool cubes of one `bits` (each packed 8 cells a byte, under its key) and `meta` (JSON)
    as one compressed .npz: the file format of `ColourTable.save` and `LandmarkColours.save`."""
    arrays = {key: np.packbits(np.asarray(cube, dtype=bool).ravel()) for key, cube in cubes.items()}
    np.savez_compressed(pathlib.Path(path), bits=np.int64(bits), meta=np.array(json.dumps(meta, sort_keys=True)),
                        **arrays)


def load_cubes(path, keys: Iterable[str], what: str) -> tuple[int, dict[str, np.ndarray], dict]:
    """(bits, {key: (2**bits,)*3 bool cube}, meta) of a file `save_cubes` wrote; a missing or malformed
    file raises ValueError naming `what` and the path."""
    path = pathlib.Path(path)
    try:
        with np.load(path, allow_pickle=False) as f:
            bits = int(f["bits"])
            side = 1 << bits
            cubes = {key: np.unpackbits(f[key])[:side ** 3].astype(bool).reshape(side, side, side) for key in keys}
            meta = json.loads(str(f["meta"]))
    except (OSError, KeyError, ValueError) as e:
        raise ValueError(f"cannot read {what} {str(path)!r}: {e}") from None
    return bits, cubes, meta


def table_path(camera_model: str) -> pathlib.Path:
    """The shipped default table's file for a camera model ("ers7" or "ideal")."""
    return TABLES_DIR / f"ball-{camera_model}.npz"


_SHIPPED: dict[str, object] = {}


def load_shipped(path: pathlib.Path, load, what: str, rebuild: str):
    """A shipped table file (`TABLES_DIR`), loaded once by `load(path)` and shared: read-only.

    The one cache of the ball's table (`default_table`) and the landmarks' tables
    (`perception.landmark_colours.default_landmark_colours`). A missing file raises ValueError naming
    `what` is missing, the path, and the command that makes it (`rebuild`)."""
    key = str(path)
    if key not in _SHIPPED:
        if not path.exists():
            raise ValueError(f"no {what} ({path}); run `{rebuild}`")
        _SHIPPED[key] = load(path)
    return _SHIPPED[key]


def default_table(camera_model: str = "ers7") -> ColourTable:
    """The shipped table calibrated on frames of `camera_model` (loaded once, shared: read-only)."""
    path = table_path(camera_model)
    return load_shipped(path, ColourTable.load, f"default colour table for camera model {camera_model!r}",
                        f"switchsim calibrate --camera-model {camera_model} --out {path}")
