"""ROS map_server maps: pixel semantics, orientation, round trip, real maps, bad input."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from PIL import Image

from clearnav.errors import MapError, MapFormatError, ParameterError
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.maps import RosMapMetadata, read_rosmap, read_rosmap_values, write_rosmap
from tests.support.mapfiles import decode_pgm_independently, make_rosmap, write_pgm, write_yaml


def _row(tmp: Path, pixels: list[int], extra: str = "", **kw: object) -> list[int]:
    """Decode a one-row image and return its values left to right."""
    path = make_rosmap(tmp, np.array([pixels], dtype=np.uint8), extra=extra, **kw)  # type: ignore[arg-type]
    values, _ = read_rosmap_values(path)
    return [int(v) for v in values[0]]


# -- orientation ---------------------------------------------------------------------
def test_top_left_pixel_becomes_cell_0_top_row(tmp_path: Path) -> None:
    pixels = np.full((3, 4), 254, dtype=np.uint8)  # H = 3 rows, W = 4 columns
    pixels[0, 0] = 0  # the only black pixel: top-left of the image
    pixels[2, 3] = 205  # bottom-right pixel unknown
    path = make_rosmap(tmp_path, pixels, resolution="0.5", origin="[1.0, 2.0, 0.0]")
    grid = read_rosmap(path)
    assert grid.shape == (3, 4)
    assert np.argwhere(grid.occupied).tolist() == [[2, 0]]  # [y, x] = cell (0, H-1)
    assert np.argwhere(grid.unknown).tolist() == [[0, 3]]  # cell (W-1, 0)
    # The bottom-left pixel's outer corner is the origin; the black cell is at the top.
    assert grid.cell_to_world(0, 2) == (1.0 + 0.25, 2.0 + 2.5 * 0.5)
    assert grid.world_to_cell(1.1, 2.0 + 3 * 0.5 - 0.01) == (0, 2)
    assert grid.name == "m"


def test_values_are_flipped_rows_of_the_image(tmp_path: Path) -> None:
    pixels = np.array([[0, 254, 254], [254, 205, 254]], dtype=np.uint8)
    values, meta = read_rosmap_values(make_rosmap(tmp_path, pixels))
    assert values.dtype == np.int8
    assert values.tolist() == [[0, -1, 0], [100, 0, 0]]
    assert isinstance(meta, RosMapMetadata)
    assert meta.mode == "trinary" and meta.negate is False
    assert (meta.resolution_m, meta.origin_x_m, meta.origin_y_m) == (0.5, 1.0, 2.0)
    assert meta.image_path == tmp_path / "m.pgm"


# -- trinary ---------------------------------------------------------------------------
def test_trinary_default_thresholds_at_the_boundaries(tmp_path: Path) -> None:
    # occ = 1 - v/255; occupied if occ > 0.65 (v <= 89), free if occ < 0.196 (v >= 206);
    # 205 (the map_saver "unknown" grey, occ = 0.19608) stays unknown.
    assert _row(tmp_path, [0, 89, 90, 204, 205, 206, 255]) == [100, 100, -1, -1, -1, 0, 0]


def test_trinary_threshold_equality_is_strict_in_double_precision(tmp_path: Path) -> None:
    extra = "occupied_thresh: 0.6\nfree_thresh: 0.2\n"
    # 102: occ == 0.6 exactly -> not occupied. 204: 1 - 0.8 = 0.19999999999999996 < 0.2
    # in doubles, so map_server calls it free although the real value equals free_thresh.
    assert _row(tmp_path, [101, 102, 103, 203, 204, 205], extra) == [100, -1, -1, -1, 0, 0]


def test_negate_swaps_black_and_white(tmp_path: Path) -> None:
    assert _row(tmp_path, [0, 254, 255, 128], "negate: 1\n") == [0, 100, 100, -1]
    assert _row(tmp_path, [0, 255], "negate: true\n") == [0, 100]
    assert _row(tmp_path, [0, 255], "negate: false\n") == [100, 0]


def test_missing_optional_keys_use_map_server_defaults(tmp_path: Path) -> None:
    _, meta = read_rosmap_values(make_rosmap(tmp_path, np.zeros((1, 1), dtype=np.uint8)))
    assert (meta.negate, meta.occupied_thresh, meta.free_thresh, meta.mode) == (
        False,
        0.65,
        0.196,
        "trinary",
    )


def test_mode_name_is_case_insensitive(tmp_path: Path) -> None:
    assert _row(tmp_path, [0, 255], "mode: Trinary\n") == [100, 0]
    _, meta = read_rosmap_values(tmp_path / "m.yaml")
    assert meta.mode == "trinary"


# -- scale and raw -------------------------------------------------------------------
def test_scale_mode_maps_the_band_linearly(tmp_path: Path) -> None:
    extra = "mode: scale\noccupied_thresh: 0.8\nfree_thresh: 0.2\n"
    pixels = [0, 50, 51, 52, 128, 200, 204, 205, 255]
    expected = []
    for v in pixels:
        occ = 1.0 - v / 255.0
        if occ > 0.8:
            expected.append(100)
        elif occ < 0.2:
            expected.append(0)
        else:
            expected.append(round((occ - 0.2) / (0.8 - 0.2) * 100.0))  # half to even, as rint
    assert _row(tmp_path, pixels, extra) == expected
    # Hand-checked anchors: 51 -> occ 0.8 exactly, top of the band; 128 -> 49.67 -> 50.
    assert expected[2] == 100 and expected[4] == 50
    assert expected[6] == 0  # 204: occ rounds just below 0.2, so free (see trinary test)


def test_scale_mode_non_opaque_pixel_is_unknown(tmp_path: Path) -> None:
    rgba = np.array(
        [[[0, 0, 0, 255], [0, 0, 0, 254], [255, 255, 255, 0], [255, 255, 255, 255]]],
        dtype=np.uint8,
    )
    Image.fromarray(rgba, mode="RGBA").save(tmp_path / "a.png")
    write_yaml(
        tmp_path / "a.yaml",
        "image: a.png\nresolution: 1\norigin: [0, 0, 0]\nmode: scale\n"
        "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
    )
    values, _ = read_rosmap_values(tmp_path / "a.yaml")
    assert values[0].tolist() == [100, -1, -1, 0]


def test_trinary_mode_averages_alpha_in_like_nav2(tmp_path: Path) -> None:
    # Nav2 averages (R, G, B, A) in trinary mode when the image has an alpha channel.
    rgba = np.array(
        [[[50, 50, 50, 255], [0, 0, 0, 0], [255, 255, 255, 0], [254, 254, 254, 255]]],
        dtype=np.uint8,
    )
    Image.fromarray(rgba, mode="RGBA").save(tmp_path / "a.png")
    Image.fromarray(rgba[..., :3], mode="RGB").save(tmp_path / "b.png")
    for name in "ab":
        write_yaml(
            tmp_path / f"{name}.yaml",
            f"image: {name}.png\nresolution: 1\norigin: [0, 0, 0]\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n",
        )
    with_alpha, _ = read_rosmap_values(tmp_path / "a.yaml")
    without, _ = read_rosmap_values(tmp_path / "b.yaml")
    # 50 opaque: (150 + 255) / 4 = 101.25 -> occ 0.603, unknown; as RGB occ 0.804, occupied.
    # transparent black: shade 0 -> occupied; transparent white: (765 + 0) / 4 -> occ 0.25.
    assert with_alpha[0].tolist() == [-1, 100, -1, 0]
    assert without[0].tolist() == [100, 100, 0, 0]


def test_grey_alpha_image_counts_grey_three_times(tmp_path: Path) -> None:
    la = np.array([[[0, 255], [100, 0]]], dtype=np.uint8)
    Image.fromarray(la, mode="LA").save(tmp_path / "a.png")
    write_yaml(tmp_path / "a.yaml", "image: a.png\nresolution: 1\norigin: [0, 0, 0]\n")
    values, _ = read_rosmap_values(tmp_path / "a.yaml")
    # (0*3 + 255) / 4 = 63.75 -> occ 0.75 occupied; (300 + 0) / 4 = 75 -> occ 0.706 occupied.
    # Averaging (L + A) / 2 instead would give occ 0.5 and 0.80: unknown and occupied.
    assert values[0].tolist() == [100, 100]


def test_raw_mode_passes_0_to_100_through_and_ignores_negate(tmp_path: Path) -> None:
    pixels = [0, 1, 50, 99, 100, 101, 205, 255]
    assert _row(tmp_path, pixels, "mode: raw\n") == [0, 1, 50, 99, 100, -1, -1, -1]
    assert _row(tmp_path, pixels, "mode: raw\nnegate: 1\n") == [0, 1, 50, 99, 100, -1, -1, -1]


def test_read_rosmap_occupied_above_for_scale_costs(tmp_path: Path) -> None:
    path = make_rosmap(
        tmp_path, np.array([[0, 10, 50, 51, 255]], dtype=np.uint8), extra="mode: raw\n"
    )
    assert read_rosmap(path).occupied[0].tolist() == [False, False, False, True, False]
    assert read_rosmap(path, occupied_above=9).occupied[0].tolist() == [
        False,
        True,
        True,
        True,
        False,
    ]
    assert read_rosmap(path).unknown[0].tolist() == [False, False, False, False, True]
    with pytest.raises(ParameterError, match="occupied_above"):
        read_rosmap(path, occupied_above=100)
    with pytest.raises(ParameterError, match="occupied_above"):
        read_rosmap(path, occupied_above=1.5)  # type: ignore[arg-type]


# -- colour, 16-bit, odd maxval --------------------------------------------------------
def test_colour_pixels_are_averaged_not_luminance_weighted(tmp_path: Path) -> None:
    rgb = np.array(
        [[[0, 255, 0], [255, 0, 0], [0, 255, 255], [255, 255, 210], [60, 30, 0]]], dtype=np.uint8
    )
    Image.fromarray(rgb, mode="RGB").save(tmp_path / "c.png")
    write_yaml(tmp_path / "c.yaml", "image: c.png\nresolution: 1\norigin: [0, 0, 0]\n")
    values, _ = read_rosmap_values(tmp_path / "c.yaml")
    # Means 85 (occupied; luminance 150 would be unknown), 85, 170 (unknown), 240 (free), 30.
    assert values[0].tolist() == [100, 100, -1, 0, 100]


def test_palette_image_is_read_through_its_colours(tmp_path: Path) -> None:
    img = Image.fromarray(np.array([[0, 1, 2]], dtype=np.uint8), mode="P")
    img.putpalette([0, 0, 0, 205, 205, 205, 254, 254, 254] + [0] * (256 * 3 - 9))
    img.save(tmp_path / "p.png")
    write_yaml(tmp_path / "p.yaml", "image: p.png\nresolution: 1\norigin: [0, 0, 0]\n")
    values, _ = read_rosmap_values(tmp_path / "p.yaml")
    assert values[0].tolist() == [100, -1, 0]


def test_16_bit_pgm_uses_value_over_65535(tmp_path: Path) -> None:
    # occupied if v < 0.35 * 65535 = 22937.25, free if v > 0.804 * 65535 = 52690.14.
    pixels = np.array([[0, 22937, 22938, 32768, 52690, 52691, 65535]], dtype=np.uint16)
    values, _ = read_rosmap_values(make_rosmap(tmp_path, pixels))
    assert values[0].tolist() == [100, 100, -1, -1, -1, 0, 0]


def test_16_bit_png(tmp_path: Path) -> None:
    pixels = np.array([[0, 22938, 52691]], dtype=np.uint16)
    Image.fromarray(pixels).save(tmp_path / "w.png")
    write_yaml(tmp_path / "w.yaml", "image: w.png\nresolution: 1\norigin: [0, 0, 0]\n")
    values, _ = read_rosmap_values(tmp_path / "w.yaml")
    assert values[0].tolist() == [100, -1, 0]


def test_16_bit_raw_mode_rounds_to_255_levels(tmp_path: Path) -> None:
    # 25700 / 65535 * 255 = 100 exactly; 25829 -> 100.502 -> 101, out of range.
    pixels = np.array([[0, 257, 25700, 25829]], dtype=np.uint16)
    values, _ = read_rosmap_values(make_rosmap(tmp_path, pixels, extra="mode: raw\n"))
    assert values[0].tolist() == [0, 1, 100, -1]


def test_pgm_with_odd_maxval_divides_by_maxval(tmp_path: Path) -> None:
    # maxval 1000: occ = 1 - v/1000. 350 -> 0.65 exactly, not occupied; 804 -> 0.19599999...
    pixels = np.array([[349, 350, 803, 804, 1000]], dtype=np.uint16)
    values, _ = read_rosmap_values(make_rosmap(tmp_path, pixels, maxval=1000))
    assert values[0].tolist() == [100, -1, -1, 0, 0]


def test_ascii_pgm(tmp_path: Path) -> None:
    (tmp_path / "m.pgm").write_text("P2\n# ascii\n3 1\n255\n0 205 254\n")
    write_yaml(tmp_path / "m.yaml", "image: m.pgm\nresolution: 1\norigin: [0, 0, 0]\n")
    values, _ = read_rosmap_values(tmp_path / "m.yaml")
    assert values[0].tolist() == [100, -1, 0]


def test_absolute_image_path(tmp_path: Path) -> None:
    sub = tmp_path / "elsewhere"
    sub.mkdir()
    write_pgm(sub / "img.pgm", np.zeros((2, 2), dtype=np.uint8))
    path = write_yaml(
        tmp_path / "abs.yaml", f"image: {sub / 'img.pgm'}\nresolution: 1\norigin: [0, 0, 0]\n"
    )
    assert read_rosmap(path).occupied.all()


def test_image_path_relative_to_yaml_folder_not_cwd(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    sub = tmp_path / "maps"
    sub.mkdir()
    path = make_rosmap(sub, np.zeros((1, 2), dtype=np.uint8))
    monkeypatch.chdir(tmp_path)
    assert read_rosmap(Path("maps") / path.name).shape == (1, 2)


# -- write / round trip --------------------------------------------------------------
def _random_grid(seed: int, h: int, w: int) -> OccupancyGrid:
    rng = np.random.default_rng(seed)
    cells = rng.integers(0, 3, size=(h, w))
    return OccupancyGrid(
        cells == 1, resolution_m=0.05, origin_x_m=-10.0, origin_y_m=3.3, unknown=cells == 2
    )


@pytest.mark.parametrize("image_format", ["pgm", "png", "bmp", "PNG"])
def test_write_then_read_gives_the_identical_grid(tmp_path: Path, image_format: str) -> None:
    grid = _random_grid(1, 7, 11)
    yaml_path = write_rosmap(grid, tmp_path / "out.yaml", image_format=image_format)
    assert yaml_path == tmp_path / "out.yaml"
    assert (tmp_path / f"out.{image_format.lower()}").is_file()
    back = read_rosmap(yaml_path)
    assert np.array_equal(back.occupied, grid.occupied)
    assert np.array_equal(back.unknown, grid.unknown)
    assert (back.resolution_m, back.origin_x_m, back.origin_y_m) == (0.05, -10.0, 3.3)
    assert back.name == "out"


def test_written_files_look_like_map_saver_output(tmp_path: Path) -> None:
    occupied = np.zeros((2, 3), dtype=bool)
    unknown = np.zeros((2, 3), dtype=bool)
    occupied[1, 0] = True  # top row of the image, left
    unknown[0, 2] = True  # bottom row of the image, right
    grid = OccupancyGrid(occupied, resolution_m=0.1, unknown=unknown)
    write_rosmap(grid, tmp_path / "saved.yaml")
    pixels = decode_pgm_independently(tmp_path / "saved.pgm")
    assert pixels.tolist() == [[0, 254, 254], [254, 254, 205]]
    text = (tmp_path / "saved.yaml").read_text()
    assert "image: saved.pgm\n" in text
    assert "mode: trinary\n" in text
    assert "negate: 0\n" in text
    assert "occupied_thresh: 0.65\n" in text
    assert "free_thresh: 0.196\n" in text
    assert "origin: [0.0, 0.0, 0.0]\n" in text


def test_write_rejects_thresholds_that_lose_unknown_cells(tmp_path: Path) -> None:
    # Nav2's map_saver default free_thresh 0.25 reads its own grey 205 back as free.
    grid = _random_grid(2, 3, 3)
    with pytest.raises(ParameterError, match="205"):
        write_rosmap(grid, tmp_path / "x.yaml", free_thresh=0.25)
    with pytest.raises(ParameterError, match="free_thresh must be smaller"):
        write_rosmap(grid, tmp_path / "x.yaml", free_thresh=0.7)
    with pytest.raises(ParameterError, match="image_format"):
        write_rosmap(grid, tmp_path / "x.yaml", image_format="gif")
    with pytest.raises(ParameterError, match=r"\.yaml or \.yml"):
        write_rosmap(grid, tmp_path / "x.txt")


def test_write_keeps_awkward_floats_exact(tmp_path: Path) -> None:
    grid = OccupancyGrid(
        np.eye(2, dtype=bool), resolution_m=1e-5, origin_x_m=-47.85, origin_y_m=1 / 3
    )
    back = read_rosmap(write_rosmap(grid, tmp_path / "odd name.yaml"))
    assert (back.resolution_m, back.origin_x_m, back.origin_y_m) == (1e-5, -47.85, 1 / 3)
    assert back.name == "odd name"


@settings(
    max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(
    cells=st.integers(1, 12).flatmap(
        lambda h: st.integers(1, 12).flatmap(
            lambda w: st.lists(
                st.lists(st.sampled_from([0, 1, 2]), min_size=w, max_size=w),
                min_size=h,
                max_size=h,
            )
        )
    ),
    resolution=st.floats(1e-3, 10.0, allow_nan=False),
    ox=st.floats(-1e4, 1e4, allow_nan=False),
    oy=st.floats(-1e4, 1e4, allow_nan=False),
)
def test_round_trip_property(
    tmp_path: Path, cells: list[list[int]], resolution: float, ox: float, oy: float
) -> None:
    arr = np.array(cells)
    grid = OccupancyGrid(
        arr == 1, resolution_m=resolution, origin_x_m=ox, origin_y_m=oy, unknown=arr == 2
    )
    back = read_rosmap(write_rosmap(grid, tmp_path / "h.yaml"))
    assert np.array_equal(back.occupied, grid.occupied)
    assert np.array_equal(back.unknown, grid.unknown)
    assert (back.resolution_m, back.origin_x_m, back.origin_y_m) == (resolution, ox, oy)


# -- yaw -------------------------------------------------------------------------------
def test_non_zero_yaw_is_a_map_error_naming_the_file(tmp_path: Path) -> None:
    path = make_rosmap(tmp_path, np.zeros((1, 1), dtype=np.uint8), origin="[0, 0, 0.5]")
    _, meta = read_rosmap_values(path)  # the values themselves are fine
    assert meta.origin_yaw_rad == 0.5
    with pytest.raises(MapError, match="origin_yaw_rad must be 0") as info:
        read_rosmap(path)
    assert str(path) in str(info.value)
    assert not isinstance(info.value, MapFormatError)


# -- real maps -------------------------------------------------------------------------
ROS_MAPS = {
    # name: (width, height, resolution, origin x, origin y)
    "turtlebot3_world": (384, 384, 0.05, -10.0, -10.0),
    "willow-2010-02-18-0.10": (566, 608, 0.1, 0.0, 0.0),
    "collection1-cropped": (1026, 1169, 0.05, -47.85, -23.05),
}


@pytest.mark.parametrize("name", sorted(ROS_MAPS))
def test_real_ros_maps_load_as_an_independent_decoding_says(rosmaps_dir: Path, name: str) -> None:
    width, height, resolution, ox, oy = ROS_MAPS[name]
    grid = read_rosmap(rosmaps_dir / f"{name}.yaml")
    assert (grid.width, grid.height) == (width, height)
    assert (grid.resolution_m, grid.origin_x_m, grid.origin_y_m) == (resolution, ox, oy)
    # Independent decoding: p = (255 - v) / 255, thresholds from the YAML, rows flipped.
    raw = decode_pgm_independently(rosmaps_dir / f"{name}.pgm").astype(np.float64)
    p = (255.0 - raw) / 255.0
    occupied = (p > 0.65)[::-1]
    free = (p < 0.196)[::-1]
    assert np.array_equal(grid.occupied, occupied)
    assert np.array_equal(grid.free, free)
    assert np.array_equal(grid.unknown, ~(occupied | free))


def test_willow_walls_are_mostly_unknown(rosmaps_dir: Path) -> None:
    grid = read_rosmap(rosmaps_dir / "willow-2010-02-18-0.10.yaml")
    assert int(grid.occupied.sum()) == 544
    assert int(grid.unknown.sum()) == 234377
    assert int(grid.free.sum()) == 109207
    assert 544 + 234377 + 109207 == 566 * 608


def test_turtlebot3_values_are_the_three_saver_greys(rosmaps_dir: Path) -> None:
    raw = decode_pgm_independently(rosmaps_dir / "turtlebot3_world.pgm")
    assert set(np.unique(raw).tolist()) == {0, 205, 254}
    values, meta = read_rosmap_values(rosmaps_dir / "turtlebot3_world.yaml")
    assert set(np.unique(values).tolist()) == {-1, 0, 100}
    assert int((values == 100).sum()) == int((raw == 0).sum())
    assert meta.free_thresh == 0.196 and meta.occupied_thresh == 0.65
    assert math.isclose(meta.resolution_m * 384, 19.2)


# -- bad input -------------------------------------------------------------------------
GOOD = "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"


def _bad_yaml(tmp: Path, text: str) -> Path:
    write_pgm(tmp / "m.pgm", np.zeros((2, 2), dtype=np.uint8))
    return write_yaml(tmp / "m.yaml", text)


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("image: [unclosed\n", "malformed YAML"),
        ("- image\n- resolution\n", "must be a mapping"),
        ("just a string\n", "must be a mapping"),
        ("", "must be a mapping"),
        ("resolution: 0.5\norigin: [0, 0, 0]\n", "missing required key 'image'"),
        ("image: m.pgm\norigin: [0, 0, 0]\n", "missing required key 'resolution'"),
        ("image: m.pgm\nresolution: 0.5\n", "missing required key 'origin'"),
        ("image: 5\nresolution: 0.5\norigin: [0, 0, 0]\n", "key 'image' must be"),
        ("image: ''\nresolution: 0.5\norigin: [0, 0, 0]\n", "key 'image' must be"),
        ("image: m.pgm\nresolution: abc\norigin: [0, 0, 0]\n", "key 'resolution' must be a number"),
        (
            "image: m.pgm\nresolution: true\norigin: [0, 0, 0]\n",
            "key 'resolution' must be a number",
        ),
        ("image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\n", "key 'resolution' must be > 0"),
        ("image: m.pgm\nresolution: -0.1\norigin: [0, 0, 0]\n", "key 'resolution' must be > 0"),
        (
            "image: m.pgm\nresolution: .nan\norigin: [0, 0, 0]\n",
            "key 'resolution' must be a finite",
        ),
        (
            "image: m.pgm\nresolution: .inf\norigin: [0, 0, 0]\n",
            "key 'resolution' must be a finite",
        ),
        ("image: m.pgm\nresolution: 0.5\norigin: [0, 0]\n", "key 'origin' must be a list of 3"),
        (
            "image: m.pgm\nresolution: 0.5\norigin: [0, 0, 0, 0]\n",
            "key 'origin' must be a list of 3",
        ),
        ("image: m.pgm\nresolution: 0.5\norigin: [0, a, 0]\n", "key 'origin' must be a list of 3"),
        ("image: m.pgm\nresolution: 0.5\norigin: 0 0 0\n", "key 'origin' must be a list of 3"),
        (
            "image: m.pgm\nresolution: 0.5\norigin: [0, .nan, 0]\n",
            "key 'origin' must be a list of 3",
        ),
        (GOOD + "occupied_thresh: 1.5\n", "occupied_thresh must lie in [0, 1]"),
        (GOOD + "free_thresh: -0.1\n", "free_thresh must lie in [0, 1]"),
        (GOOD + "occupied_thresh: 0.3\nfree_thresh: 0.3\n", "free_thresh must be smaller"),
        (GOOD + "occupied_thresh: 0.2\nfree_thresh: 0.5\n", "free_thresh must be smaller"),
        (GOOD + "occupied_thresh: high\n", "key 'occupied_thresh' must be a number"),
        (GOOD + "mode: fancy\n", "key 'mode' must be one of"),
        (GOOD + "mode: 3\n", "key 'mode' must be one of"),
        (GOOD + "negate: 2\n", "key 'negate' must be 0 or 1"),
        (GOOD + "negate: 0.5\n", "key 'negate' must be 0 or 1"),
        (GOOD + "negate: maybe\n", "key 'negate' must be 0 or 1"),
    ],
)
def test_bad_yaml_is_a_map_format_error_naming_file_and_key(
    tmp_path: Path, text: str, fragment: str
) -> None:
    path = _bad_yaml(tmp_path, text)
    with pytest.raises(MapFormatError) as info:
        read_rosmap(path)
    assert fragment in str(info.value)
    assert str(path) in str(info.value)


def test_missing_yaml_file(tmp_path: Path) -> None:
    with pytest.raises(MapFormatError, match="does not exist"):
        read_rosmap(tmp_path / "nope.yaml")
    with pytest.raises(MapFormatError, match="does not exist"):
        read_rosmap(tmp_path)


def test_missing_image_file(tmp_path: Path) -> None:
    path = write_yaml(tmp_path / "m.yaml", "image: gone.pgm\nresolution: 1\norigin: [0, 0, 0]\n")
    with pytest.raises(MapFormatError, match=r"gone\.pgm does not exist"):
        read_rosmap(path)


@pytest.mark.parametrize(
    ("image_name", "content", "fragment"),
    [
        ("m.png", b"\x89PNG\r\n\x1a\nthis is not a png", "not a readable image"),
        ("m.png", b"", "not a readable image"),
        ("m.pgm", b"P5\n4 4\n255\n\x00\x00", "truncated PGM data"),
        ("m.pgm", b"P5\n4", "truncated PGM header"),
        ("m.pgm", b"P5\n4 x\n255\n", "as integers"),
        ("m.pgm", b"P5\n0 0\n255\n", "zero size"),
        ("m.pgm", b"P5\n2 1\n0\n\x00\x00", "maxval must be 1..65535"),
        ("m.pgm", b"P5\n2 1\n100\n\x00\xc8", "exceeds maxval"),
        ("m.pgm", b"P2\n2 2\n255\n1 2 3\n", "truncated PGM data"),
        ("m.pgm", b"P2\n2 1\n255\n1 x\n", "non-numeric"),
    ],
)
def test_corrupt_image_file(tmp_path: Path, image_name: str, content: bytes, fragment: str) -> None:
    (tmp_path / image_name).write_bytes(content)
    path = write_yaml(
        tmp_path / "m.yaml", f"image: {image_name}\nresolution: 1\norigin: [0, 0, 0]\n"
    )
    with pytest.raises(MapFormatError, match=fragment) as info:
        read_rosmap(path)
    assert image_name in str(info.value)


def test_image_that_is_a_directory(tmp_path: Path) -> None:
    (tmp_path / "img.png").mkdir()
    path = write_yaml(tmp_path / "m.yaml", "image: img.png\nresolution: 1\norigin: [0, 0, 0]\n")
    with pytest.raises(MapFormatError, match="not a file"):
        read_rosmap(path)
