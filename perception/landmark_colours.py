"""Colour classes of the landmarks: beacon pink, goal sky-blue, goal yellow, learnt from labelled frames.

Pure numpy + OpenCV (no MuJoCo). The same method as the ball's table
(`perception.colour_table`): one `ColourTable` per class, each counted from
head-camera frames whose pixels were labelled by what they show
(`switchsim calibrate --target landmarks` labels them with MuJoCo's
segmentation render of the same camera; nothing here reads the model's
material colours). The classes are merged into one lookup from the quantised
YUV cell to a class number, so classifying a frame costs one colour
conversion and one table lookup:

    colours = LandmarkColours.build(samples)     # samples: (rgb, {class: mask}, ignore) triples
    labels = colours.classify(rgb)               # (H, W) uint8: 0 none, else CLASSES.index(name) + 1

Each class's table keeps its cells only where that class made at least
`TableRule.min_ratio` (> 0.5) of the pixels seen there, so no cell belongs to
two classes. Shipped: `perception/tables/landmarks-<camera model>.npz`
(`default_landmark_colours`).
"""

from __future__ import annotations

import pathlib

import numpy as np

from perception.colour_table import (TABLES_DIR, ColourCodes, ColourTable, TableRule, YuvCells,
                                    _cell_index, code_lut, load_cubes, load_shipped, lookup_codes, packed_lut,
                                    save_cubes, yuv_cells)

CLASSES = ("beacon_pink", "goal_sky_blue", "goal_yellow")  # Class k is label k + 1 in `classify`.
PINK, SKY_BLUE, YELLOW = 1, 2, 3  # Label values.


class LandmarkColours:
    """Several colour classes over one quantised YUV cube.

    Attributes:
      tables: {class name: ColourTable}, every class of `CLASSES`.
      meta: how they were made (frames, seed, camera model, pixel counts).
    """

    def __init__(self, tables: dict[str, ColourTable], meta: dict | None = None):
        missing = [c for c in CLASSES if c not in tables]
        if missing:
            raise ValueError(f"landmark colour tables lack the classes {missing}")
        bits = {t.bits for t in tables.values()}
        if len(bits) != 1:
            raise ValueError(f"landmark colour tables must share one quantisation, got bits {sorted(bits)}")
        self.tables, self.meta = dict(tables), dict(meta or {})
        self.bits = bits.pop()
        if self.bits > 5:
            raise ValueError(f"landmark colour tables hold at most 5 bits a channel, got {self.bits}")
        lut = np.zeros(1 << (3 * self.bits), dtype=np.uint8)
        for label, name in enumerate(CLASSES, start=1):
            cells = tables[name].ball.ravel()
            if np.any(lut[cells] != 0):
                raise ValueError(f"landmark colour class {name!r} shares cells with another class")
            lut[cells] = label
        self._lut = lut
        self._packed = packed_lut(lut, self.bits)  # The same lookup over `YuvCells.index`.
        self._coded = code_lut(lut, self.bits)  # And over `ColourCodes` (at most 5 bits: above).

    @classmethod
    def build(cls, samples, rule: TableRule | None = None, meta: dict | None = None,
              space: str = "rgb") -> "LandmarkColours":
        """Tables counted from samples (an (H, W, 3) uint8 frame, RGB or with `space="yuv"` YUV (the
        camera model's output), {class: (H, W) bool mask}, ignore mask or None).

        A pixel of one class counts as "other" for every other class."""
        rule = rule or TableRule()
        cells = 1 << (3 * rule.bits)
        counts = {name: np.zeros(cells, dtype=np.int64) for name in CLASSES}
        total = np.zeros(cells, dtype=np.int64)
        frames = 0
        for image, masks, ignore in samples:
            frames += 1
            index = _cell_index(image, 8 - rule.bits, rule.bits, space)
            keep = np.ones(index.shape, dtype=bool) if ignore is None else ~ignore
            total += np.bincount(index[keep], minlength=cells)
            for name in CLASSES:
                mask = masks.get(name)
                if mask is not None:
                    counts[name] += np.bincount(index[keep & mask], minlength=cells)
        meta = {**(meta or {}), "frames_counted": frames,
                "pixels": {name: int(c.sum()) for name, c in counts.items()}}
        tables = {name: ColourTable.from_counts(c, total - c, rule, {"class": name})
                  for name, c in counts.items()}
        return cls(tables, meta)

    def classify(self, rgb: np.ndarray) -> np.ndarray:
        """(H, W) uint8 labels of an (H, W, 3) uint8 RGB image: 0 none, `PINK`, `SKY_BLUE`, `YELLOW`."""
        return self.classify_cells(yuv_cells(rgb, self.bits))

    def classify_cells(self, cells: "YuvCells | ColourCodes") -> np.ndarray:
        """The same labels from a frame already converted (`perception.colour_table.yuv_cells` with
        these tables' bits, or `colour_codes`): the brain converts each frame once for the ball's
        table and these."""
        if isinstance(cells, ColourCodes):
            return lookup_codes(self._coded, cells)
        if cells.bits != self.bits:
            raise ValueError(f"YUV cells of {cells.bits} bits a channel given to {self.bits}-bit landmark tables")
        return np.take(self._packed, cells.index)

    def save(self, path) -> None:
        """One compressed .npz with every class's packed table."""
        save_cubes(path, self.bits, {f"table_{name}": t.ball for name, t in self.tables.items()}, self.meta)

    @classmethod
    def load(cls, path) -> "LandmarkColours":
        """Read what `save` wrote; a missing or malformed file raises ValueError naming it."""
        bits, cubes, meta = load_cubes(path, [f"table_{name}" for name in CLASSES], "landmark colour tables")
        return cls({name: ColourTable(cubes[f"table_{name}"], bits, {"class": name}) for name in CLASSES}, meta)

    def __eq__(self, other) -> bool:
        return isinstance(other, LandmarkColours) and all(self.tables[c] == other.tables[c] for c in CLASSES)


def landmark_table_path(camera_model: str) -> pathlib.Path:
    """The shipped landmark tables' file for a camera model ("ers7" or "ideal")."""
    return TABLES_DIR / f"landmarks-{camera_model}.npz"


def default_landmark_colours(camera_model: str = "ers7") -> LandmarkColours:
    """The shipped tables calibrated on frames of `camera_model` (loaded once, shared: read-only)."""
    path = landmark_table_path(camera_model)
    return load_shipped(path, LandmarkColours.load, f"landmark colour tables for camera model {camera_model!r}",
                        f"switchsim calibrate --target landmarks --camera-model {camera_model} --out {path}")
