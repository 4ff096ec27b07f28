"""perception/colour_table.py: a colour table counted from labelled frames."""

from __future__ import annotations

import numpy as np
import pytest

from perception.colour_table import ColourTable, TableRule, default_table
from perception.detector import BallDetector

ORANGE, GREEN = (230, 110, 20), (40, 140, 50)


def _scene(rng, centre=(60, 80), radius=12):
    image = np.empty((120, 160, 3), dtype=np.uint8)
    image[:] = GREEN
    rows, cols = np.mgrid[0:120, 0:160]
    disc = np.hypot(cols - centre[1], rows - centre[0]) < radius
    image[disc] = ORANGE
    noisy = np.clip(image + rng.normal(0, 3, image.shape), 0, 255).astype(np.uint8)
    return noisy, disc


def test_a_table_counted_from_labelled_frames_finds_the_ball_and_not_the_carpet(tmp_path):
    rng = np.random.default_rng(0)
    samples = [(*_scene(rng), None) for _ in range(5)]
    table = ColourTable.build(samples, meta={"what": "test"})
    image, disc = _scene(rng, centre=(40, 100))
    mask = table.classify(image) > 0
    assert mask[disc].mean() > 0.95 and mask[~disc].mean() < 0.001
    table.save(tmp_path / "t.npz")
    again = ColourTable.load(tmp_path / "t.npz")
    assert again == table and again.meta["what"] == "test"
    found = BallDetector(table=again).detect(image)
    assert found is not None and abs(found.u - 100) < 1 and abs(found.v - 40) < 1


def test_unseen_colours_are_not_the_ball_and_rules_are_checked(tmp_path):
    rng = np.random.default_rng(1)
    table = ColourTable.build([(*_scene(rng), None)])
    blue = np.full((10, 10, 3), (20, 40, 220), dtype=np.uint8)
    assert not table.classify(blue).any()
    with pytest.raises(ValueError, match="bits"):
        TableRule(bits=9)
    (tmp_path / "bad.npz").write_bytes(b"not a table")
    with pytest.raises(ValueError, match="bad.npz"):
        ColourTable.load(tmp_path / "bad.npz")


def test_the_shipped_tables_load_and_differ_by_camera_model():
    ers7, ideal = default_table("ers7"), default_table("ideal")
    assert ers7.meta["camera_model"] == "ers7" and ideal.meta["camera_model"] == "ideal"
    assert ers7.ball.any() and ideal.ball.any() and ers7 != ideal
    with pytest.raises(ValueError, match="camera model"):
        default_table("nope")


def test_shared_yuv_cells_give_the_same_masks_as_converting_each_time():
    """The brain converts a frame once (`yuv_cells`) for the ball's and the landmarks' tables."""
    from perception.colour_table import default_table, yuv_cells
    from perception.landmark_colours import default_landmark_colours

    rng = np.random.default_rng(3)
    # Random pixels: some fall in every class (checked below), most in none.
    rgb = rng.integers(0, 256, (64, 64, 3), dtype=np.uint8)
    ball, marks = default_table("ers7"), default_landmark_colours("ers7")
    cells = yuv_cells(rgb, ball.bits)
    # The reference: the dense cell index of `_cell_index`, looked up in the tables' own cubes.
    from perception.colour_table import _cell_index

    dense = _cell_index(rgb, 8 - ball.bits, ball.bits)
    assert np.array_equal(ball.classify_cells(cells), np.where(ball.ball.ravel()[dense], 255, 0))
    assert np.array_equal(marks.classify_cells(cells), marks._lut[dense])
    assert np.array_equal(ball.classify(rgb), ball.classify_cells(cells))
    assert (ball.classify_cells(cells) > 0).sum() > 10
    assert set(np.unique(marks.classify_cells(cells))) == {0, 1, 2, 3}
    with pytest.raises(ValueError, match="4 bits"):
        ball.classify_cells(yuv_cells(rgb, 4))


def test_shipped_tables_share_one_cache_and_name_a_missing_file(tmp_path):
    from perception.colour_table import load_shipped
    from perception.landmark_colours import default_landmark_colours

    assert default_table("ers7") is default_table("ers7")
    assert default_landmark_colours("ers7") is default_landmark_colours("ers7")
    with pytest.raises(ValueError, match="no thing .*missing.npz.*make it"):
        load_shipped(tmp_path / "missing.npz", ColourTable.load, "thing", "make it")
    with pytest.raises(ValueError, match="camera model 'nope'"):
        default_landmark_colours("nope")


def test_cells_of_a_yuv_frame_are_those_of_its_rgb():
    """`cells_of_yuv` reads a YUV frame (the camera model's output) as `yuv_cells` reads its RGB, and a
    table counted from YUV samples is the one counted from the same frames in RGB."""
    import cv2

    from perception.colour_table import cells_of_yuv, yuv_cells

    rng = np.random.default_rng(8)
    rgb = rng.integers(0, 256, (48, 40, 3), dtype=np.uint8)
    yuv = cv2.cvtColor(rgb, cv2.COLOR_RGB2YUV)
    for bits in (4, 5, 8):
        assert np.array_equal(cells_of_yuv(yuv, bits).index, yuv_cells(rgb, bits).index)
    samples = [_scene(rng) for _ in range(3)]
    as_rgb = ColourTable.build([(image, mask, None) for image, mask in samples])
    as_yuv = ColourTable.build([(cv2.cvtColor(image, cv2.COLOR_RGB2YUV), mask, None) for image, mask in samples],
                               space="yuv")
    assert as_rgb == as_yuv and as_rgb.ball.any()
    with pytest.raises(ValueError, match="YUV"):
        cells_of_yuv(yuv.astype(np.float32))
    with pytest.raises(ValueError, match="'rgb' or 'yuv'"):
        ColourTable.build([(rgb, np.zeros(rgb.shape[:2], bool), None)], space="hsv")


def test_a_detector_given_cells_needs_no_rgb_and_finds_the_same_ball():
    """A brain hands the detector an ERS-7 frame's YUV cells and no RGB image (there is none)."""
    import cv2

    from perception.colour_table import cells_of_yuv

    rng = np.random.default_rng(4)
    image, disc = _scene(rng)
    detector = BallDetector(table=ColourTable.build([(image, disc, None)]))
    cells = cells_of_yuv(cv2.cvtColor(image, cv2.COLOR_RGB2YUV), detector.table.bits)
    with_rgb, without = detector.detect(image), detector.detect(None, cells)
    assert with_rgb is not None and without == with_rgb
    with pytest.raises(ValueError, match="got nothing"):
        detector.detect(None)


def test_both_kinds_of_table_file_round_trip_and_a_file_of_the_other_kind_is_refused(tmp_path):
    """`ColourTable` and `LandmarkColours` share one file format (`save_cubes` / `load_cubes`)."""
    from perception.landmark_colours import LandmarkColours, default_landmark_colours

    marks = default_landmark_colours("ers7")
    marks.save(tmp_path / "marks.npz")
    again = LandmarkColours.load(tmp_path / "marks.npz")
    assert again == marks and again.meta == marks.meta
    ball = default_table("ers7")
    ball.save(tmp_path / "ball.npz")
    assert ColourTable.load(tmp_path / "ball.npz") == ball
    with pytest.raises(ValueError, match="cannot read colour table .*marks.npz"):
        ColourTable.load(tmp_path / "marks.npz")
    with pytest.raises(ValueError, match="cannot read landmark colour tables .*ball.npz"):
        LandmarkColours.load(tmp_path / "ball.npz")


def _every_colour(slab: int):
    """The 2^24 8-bit colours as (1024, 1024, 3) uint8 images, 16 slabs of 2^20 (the first channel
    fastest): every value of every channel meets every value of the others once."""
    code = np.arange(slab << 20, (slab + 1) << 20, dtype=np.uint32)
    return np.stack([code & 255, (code >> 8) & 255, code >> 16], axis=-1).astype(np.uint8).reshape(1024, 1024, 3)


def test_colour_codes_classify_every_colour_as_the_yuv_cells_do():
    """The brain's shared conversion (`colour_codes` + a 16-bit lookup) gives, for every one of the
    2^24 colours, the same ball mask and the same landmark labels as `cells_of_yuv` + the tables'
    gather: the shipped tables of both camera models, and random tables of 3 and 4 bits."""
    from perception import colour_table as ct
    from perception.landmark_colours import default_landmark_colours

    rng = np.random.default_rng(5)
    tables = [default_table("ers7"), default_table("ideal"),
              ColourTable(rng.random((8, 8, 8)) < 0.3, 3), ColourTable(rng.random((16, 16, 16)) < 0.3, 4)]
    marks = [default_landmark_colours("ers7"), default_landmark_colours("ideal")]
    for slab in range(16):
        yuv = _every_colour(slab)
        codes, cells = ct.colour_codes(yuv), ct.cells_of_yuv(yuv, 5)
        assert codes.codes.dtype == np.uint16 and codes.codes.shape == yuv.shape[:2]
        for table in tables[:2] + marks:
            assert np.array_equal(table.classify_cells(codes), table.classify_cells(cells))
        if slab in (0, 9):  # Fewer bits: the same truncation, checked on two slabs.
            for table in tables[2:]:
                assert np.array_equal(table.classify_cells(codes), table.classify_cells(ct.cells_of_yuv(yuv, table.bits)))
    # A part of a frame (the landmark detector's band of rows) looks up the same.
    yuv = _every_colour(3)
    band = ct.ColourCodes(ct.colour_codes(yuv).codes[100:300])
    assert np.array_equal(marks[0].classify_cells(band), marks[0].classify_cells(ct.cells_of_yuv(yuv[100:300])))


def test_the_16_bit_lookup_and_numpys_gather_agree_and_bad_input_is_named():
    """Where OpenCV cannot look 16-bit images up (before OpenCV 5), numpy's gather gives the same."""
    from perception import colour_table as ct

    table = default_table("ers7")
    codes = ct.colour_codes(_every_colour(7))
    lut = ct.code_lut(table._lut, table.bits)
    assert lut.shape == (1 << 16,) and lut.dtype == np.uint8
    assert np.array_equal(ct.lookup_codes(lut, codes), np.take(lut, codes.codes))
    with pytest.raises(ValueError, match="3 to 5 bits"):
        ct.code_lut(np.zeros(1 << 18, np.uint8), 6)
    with pytest.raises(ValueError, match="3 to 5 bits"):
        ColourTable(np.zeros((64, 64, 64), bool), 6).classify_cells(codes)
    with pytest.raises(ValueError, match="YUV"):
        ct.colour_codes(np.zeros((4, 4), np.uint8))


def test_convert_frame_picks_the_brains_conversion_by_the_tables_bits():
    """`convert_frame` (what a brain and the benchmarks call) gives colour codes for tables of at most
    `CODE_BITS` bits and YUV cells of the table's own bits above, and both classify as the table's
    own path does."""
    from perception import colour_table as ct

    yuv = np.random.default_rng(2).integers(0, 256, (40, 52, 3), dtype=np.uint8)
    assert isinstance(ct.convert_frame(yuv, ct.CODE_BITS), ct.ColourCodes)
    wide = ct.convert_frame(yuv, 6)
    assert isinstance(wide, ct.YuvCells) and wide.bits == 6
    table = default_table("ers7")
    assert np.array_equal(table.classify_cells(ct.convert_frame(yuv, table.bits)),
                          table.classify_cells(ct.cells_of_yuv(yuv, table.bits)))
