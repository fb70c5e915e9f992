"""Zone files: YAML layers, GeoJSON, and Nav2 costmap-filter masks read exactly.

The mask tests write PGM images whose expected values follow from the map_server
rules by hand (each grey's occupancy against the thresholds, written out below),
not from clearnav's decoder. Every malformed file must raise MapFormatError whose
message names the file and the problem.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from clearnav.errors import MapFormatError
from clearnav.grid import OccupancyGrid
from clearnav.grid.zones import keepout_mask, path_enters_keepout, speed_cap_at, speed_limit_map
from clearnav.maps import CostmapFilterInfo, load_zones, read_costmap_filter, read_filter_info
from tests.support.mapfiles import make_rosmap, write_pgm, write_yaml

# -- Nav2 keep-out masks -------------------------------------------------------------
# Greys tried in every mode. With the default thresholds (occupied 0.65, free 0.196)
# and occ = 1 - g/255 (negate 0): g <= 89 is occupied (100); g = 90 gives
# occ = 0.647, which scale mode maps to rint(99.3) = 99, one short of lethal.
# With negate 1 (occ = g/255): g >= 166 is occupied; g = 165 gives 99 in scale mode.
# Raw mode reads the grey itself (0..100, else unknown) and ignores negate.
GREYS = np.array([0, 89, 90, 100, 150, 165, 166, 205, 206, 254, 255], dtype=np.uint8)
KEEPOUT_GREYS = {
    ("trinary", 0): {0, 89},
    ("scale", 0): {0, 89},
    ("trinary", 1): {166, 205, 206, 254, 255},
    ("scale", 1): {166, 205, 206, 254, 255},
    ("raw", 0): {100},
    ("raw", 1): {100},
}


def _image(seed: int, shape: tuple[int, int] = (7, 9)) -> np.ndarray:
    rng = np.random.default_rng(seed)
    img = rng.choice(GREYS, size=shape)
    img.flat[: len(GREYS)] = GREYS  # every grey at least once
    return img


@pytest.mark.parametrize(("mode", "negate"), sorted(KEEPOUT_GREYS))
def test_a_keepout_mask_is_read_cell_for_cell(tmp_path: Path, mode: str, negate: int) -> None:
    img = _image(len(mode) + negate)
    yaml_path = make_rosmap(tmp_path, img, extra=f"mode: {mode}\nnegate: {negate}\n")
    zones = read_costmap_filter(yaml_path)
    (mask,) = zones.masks
    # Image row 0 is the top of the map: grid row y = 0 is the image's last row.
    want = np.isin(img, sorted(KEEPOUT_GREYS[(mode, negate)]))[::-1]
    np.testing.assert_array_equal(mask.keepout, want)
    assert (mask.resolution_m, mask.origin_x_m, mask.origin_y_m) == (0.5, 1.0, 2.0)
    assert not mask.has_speed_caps
    # Laid on a grid of the mask's geometry: the same cells.
    same = OccupancyGrid(
        np.zeros(img.shape, dtype=bool), resolution_m=0.5, origin_x_m=1.0, origin_y_m=2.0
    )
    np.testing.assert_array_equal(keepout_mask(zones, same), want)
    # On a larger grid whose origin is 4 columns left and 2 rows below: shifted.
    big = OccupancyGrid(
        np.zeros((12, 15), dtype=bool), resolution_m=0.5, origin_x_m=-1.0, origin_y_m=1.0
    )
    shifted = np.zeros((12, 15), dtype=bool)
    shifted[2 : 2 + img.shape[0], 4 : 4 + img.shape[1]] = want
    np.testing.assert_array_equal(keepout_mask(zones, big), shifted)


def test_load_zones_reads_a_mask_yaml_as_keepout_by_default(tmp_path: Path) -> None:
    img = np.full((3, 4), 254, dtype=np.uint8)
    img[0, 3] = 0  # top-right pixel: cell (3, 2)
    zones = load_zones(make_rosmap(tmp_path, img, origin="[0.0, 0.0, 0.0]", resolution="1.0"))
    assert zones.masks[0].keepout[2, 3]
    assert zones.masks[0].keepout.sum() == 1
    assert path_enters_keepout(zones, [[0.5, 2.5], [3.5, 2.5]])
    assert not path_enters_keepout(zones, [[0.5, 2.0], [3.5, 2.0]])  # along its bottom edge


# -- Nav2 speed masks ----------------------------------------------------------------
def _raw_mask(tmp_path: Path, values: list[int]) -> Path:
    """A 1-row raw-mode mask: the pixels are the OccupancyGrid values (> 100 is unknown)."""
    img = np.array([values], dtype=np.uint8)
    return make_rosmap(
        tmp_path, img, extra="mode: raw\n", origin="[0.0, 0.0, 0.0]", resolution="1.0"
    )


def _caps_along_row(zones, n: int, *, max_speed_m_s: float | None = None) -> list[float]:  # type: ignore[no-untyped-def]
    return [speed_cap_at(zones, i + 0.5, 0.5, max_speed_m_s=max_speed_m_s) for i in range(n)]


def test_percent_speed_mask_with_base_100_and_multiplier_minus_1(tmp_path: Path) -> None:
    # Nav2's tutorial: limit = 100 - value percent. Value 0 is no limit, 100 gives 0 %,
    # which is NO_SPEED_LIMIT's value (no limit), and unknown (-1) is no limit here.
    values = [0, 1, 40, 70, 100, 200]
    info = CostmapFilterInfo(type=1, base=100.0, multiplier=-1.0)
    zones = read_costmap_filter(_raw_mask(tmp_path, values), info)
    (mask,) = zones.masks
    np.testing.assert_array_equal(
        mask.speed_cap_percent[0], [np.inf, 99.0, 60.0, 30.0, np.inf, np.inf]
    )
    assert np.all(np.isinf(mask.speed_cap_m_s))
    assert _caps_along_row(zones, 6, max_speed_m_s=0.5) == [
        math.inf,
        0.495,
        0.3,
        0.15,
        math.inf,
        math.inf,
    ]
    grid = OccupancyGrid(np.zeros((1, 6), dtype=bool))
    np.testing.assert_array_equal(
        speed_limit_map(zones, grid, max_speed_m_s=0.5)[0],
        [np.inf, 0.495, 0.3, 0.15, np.inf, np.inf],
    )


def test_absolute_speed_mask_uses_float32_coefficients(tmp_path: Path) -> None:
    values = [0, 30, 100]
    zones = read_costmap_filter(
        _raw_mask(tmp_path, values), CostmapFilterInfo(type=2, multiplier=0.01)
    )
    m32 = float(np.float32(0.01))  # CostmapFilterInfo carries base and multiplier as float32
    assert _caps_along_row(zones, 3) == [math.inf, 30 * m32, 100 * m32]
    assert speed_cap_at(zones, 1.5, 0.5) == pytest.approx(0.3, abs=1e-8)


def test_speed_limits_nav2_ignores_become_no_cap(tmp_path: Path) -> None:
    # m/s: base -0.1, multiplier 0.01 -> value 5 is -0.05 m/s (no limit), value 10 a
    # hair below 0 in float32 (no limit), 50 about 0.4 m/s.
    zones = read_costmap_filter(
        _raw_mask(tmp_path, [5, 10, 50]), CostmapFilterInfo(type=2, base=-0.1, multiplier=0.01)
    )
    caps = _caps_along_row(zones, 3)
    assert caps[:2] == [math.inf, math.inf]
    assert caps[2] == 50 * float(np.float32(0.01)) + float(np.float32(-0.1))
    # percent: base 50, multiplier 1 -> value 60 is 110 % (no limit), 50 is 100 %.
    other = tmp_path / "other"
    other.mkdir()
    zones = read_costmap_filter(_raw_mask(other, [60, 50]), CostmapFilterInfo(type=1, base=50.0))
    assert _caps_along_row(zones, 2, max_speed_m_s=0.8) == [math.inf, 0.8]


def test_the_tutorial_speed_mask_in_scale_mode(tmp_path: Path) -> None:
    # Nav2 tutorial: scale mode, free_thresh 0, occupied_thresh 1; a 40 % grey (shade
    # 0.6, pixel 153) is value 40 -> 60 % of the maximum speed; white is value 0.
    img = np.array([[153, 255, 0]], dtype=np.uint8)
    mask_yaml = make_rosmap(
        tmp_path, img, origin="[0.0, 0.0, 0.0]", resolution="1.0",
        extra="mode: scale\noccupied_thresh: 1.0\nfree_thresh: 0.0\n",
    )  # fmt: skip
    info = write_yaml(
        tmp_path / "speed_params.yaml",
        "costmap_filter_info_server:\n  ros__parameters:\n    use_sim_time: true\n    type: 1\n"
        "    filter_info_topic: /costmap_filter_info\n    mask_topic: /speed_filter_mask\n"
        "    base: 100.0\n    multiplier: -1.0\n"
        "filter_mask_server:\n  ros__parameters:\n    frame_id: map\n"
        "    topic_name: /speed_filter_mask\n    yaml_filename: m.yaml\n",
    )
    zones = load_zones(mask_yaml, filter_info=info)
    assert _caps_along_row(zones, 3, max_speed_m_s=1.0) == [0.6, math.inf, math.inf]


@pytest.mark.parametrize(
    ("text", "want"),
    [
        ("type: 2\nbase: 0.5\n", CostmapFilterInfo(type=2, base=0.5)),
        ("multiplier: 1.0\n", CostmapFilterInfo()),
        (
            "/**:\n  costmap_filter_info_server:\n    ros__parameters:\n      type: 1\n",
            CostmapFilterInfo(type=1),
        ),
        (
            "keepout_filter_info:\n  ros__parameters:\n    type: 0\n    mask_topic: /m\n",
            CostmapFilterInfo(type=0),
        ),
    ],
)
def test_filter_info_files(tmp_path: Path, text: str, want: CostmapFilterInfo) -> None:
    assert read_filter_info(write_yaml(tmp_path / "info.yaml", text)) == want


# -- YAML and GeoJSON polygon layers --------------------------------------------------
LAYER = """\
frame: map
keepout:
  - name: dock
    polygon: [[0.0, 0.0], [4.0, 0.0], [4.0, 4.0], [0.0, 4.0]]
    holes:
      - [[1.0, 1.0], [3.0, 1.0], [3.0, 3.0], [1.0, 3.0]]
speed:
  - name: aisle
    polygon: [[5, 0], [7, 0], [7, 4], [5, 4]]
    max_speed_m_s: 0.3
  - polygon: [[6, 0], [8, 0], [8, 4], [6, 4]]
    speed_percent: 20
"""


def test_a_yaml_layer(tmp_path: Path) -> None:
    zones = load_zones(write_yaml(tmp_path / "zones.yaml", LAYER))
    assert zones.name == "zones"
    (dock,) = zones.keepout
    assert dock.name == "dock" and dock.polygon.area_m2 == 12.0
    grid = OccupancyGrid(np.zeros((4, 8), dtype=bool))
    keep = keepout_mask(zones, grid)
    want = np.zeros((4, 8), dtype=bool)
    want[:, :4] = True
    want[1:3, 1:3] = False  # the hole
    np.testing.assert_array_equal(keep, want)
    caps = speed_limit_map(zones, grid, max_speed_m_s=1.0)
    np.testing.assert_array_equal(caps[0], [np.inf] * 5 + [0.3, 0.2, 0.2])
    assert speed_cap_at(zones, 6.0, 2.0, max_speed_m_s=1.0) == 0.2  # on the edge of both


GEOJSON = """\
{"type": "FeatureCollection",
 "features": [
  {"type": "Feature", "id": "dock",
   "properties": {"type": "keepout", "colour": "red"},
   "geometry": {"type": "Polygon", "coordinates": [
     [[0, 0, 0], [4, 0, 0], [4, 4, 0], [0, 4, 0], [0, 0, 0]],
     [[1, 1], [1, 3], [3, 3], [3, 1], [1, 1]]]}},
  {"type": "Feature",
   "properties": {"type": "speed", "name": "slow", "speed_percent": 50, "max_speed_m_s": 0.4},
   "geometry": {"type": "MultiPolygon", "coordinates": [
     [[[5, 0], [6, 0], [6, 1], [5, 1], [5, 0]]],
     [[[7, 2], [8, 2], [8, 3], [7, 3], [7, 2]]]]}}
 ]}
"""


def test_geojson_with_holes_and_multipolygons(tmp_path: Path) -> None:
    zones = load_zones(write_yaml(tmp_path / "zones.geojson", GEOJSON))
    (dock,) = zones.keepout
    assert dock.name == "dock" and len(dock.polygon.holes) == 1
    assert len(zones.speed) == 2 and {z.name for z in zones.speed} == {"slow"}
    assert not path_enters_keepout(zones, [[2.0, 2.0], [2.9, 2.9]])  # inside the hole
    assert path_enters_keepout(zones, [[2.0, 2.0], [2.0, 5.0]])
    assert speed_cap_at(zones, 7.5, 2.5, max_speed_m_s=1.0) == 0.4
    assert speed_cap_at(zones, 5.5, 0.5, max_speed_m_s=0.6) == 0.3
    assert speed_cap_at(zones, 6.5, 0.5, max_speed_m_s=0.6) == math.inf


# -- malformed files ------------------------------------------------------------------
BAD_LAYERS = [
    ("", "mapping"),
    ("- 1\n- 2\n", "mapping"),
    ("keepout: [\n", "malformed YAML"),
    ("frame: odom\nkeepout: []\n", "'frame' must be 'map'"),
    ("zones: []\n", "unknown key"),
    ("keepout: []\nspeed: []\n", "holds no zones"),
    ("keepout: {a: 1}\n", "'keepout' must be a list"),
    ("keepout:\n  - [0, 0]\n", r"keepout\[0\] must be a mapping"),
    ("keepout:\n  - name: a\n", r"keepout\[0\] is missing the required key 'polygon'"),
    ("keepout:\n  - polygon: []\n", r"keepout\[0\].polygon must be a non-empty list"),
    ("keepout:\n  - polygon: [[0, 0], [1, 0]]\n", "at least 3"),
    ("keepout:\n  - polygon: [[0, 0], [1, 0], ['1', 1]]\n", r"polygon\[2\] must be a list of 2"),
    ("keepout:\n  - polygon: [[0, 0], [1, 0], [1, .nan]]\n", "NaN or infinite"),
    ("keepout:\n  - polygon: [[0, 0], [1, 0], [1, true]]\n", "numbers"),
    ("keepout:\n  - polygon: [[0, 0], [1, 0, 2], [1, 1]]\n", "list of 2 numbers"),
    ("keepout:\n  - polygon: [[0, 0], [3, 3], [3, 0], [0, 2]]\n", "not simple"),
    ("keepout:\n  - polygon: [[0, 0], [1, 0], [1, 1]]\n    max_speed_m_s: 1\n", "unknown key"),
    ("keepout:\n  - polygon: [[0, 0], [1, 0], [1, 1]]\n    holes: 3\n", "holes must be a list"),
    ("keepout:\n  - polygon: [[0, 0], [1, 0], [1, 1]]\n    name: 3\n", "name must be a string"),
    ("speed:\n  - polygon: [[0, 0], [1, 0], [1, 1]]\n", "max_speed_m_s or speed_percent"),
    ("speed:\n  - polygon: [[0, 0], [1, 0], [1, 1]]\n    max_speed_m_s: -1\n", "must be > 0"),
    (
        "speed:\n  - polygon: [[0, 0], [1, 0], [1, 1]]\n    max_speed_m_s: fast\n",
        "must be a number",
    ),
    ("speed:\n  - polygon: [[0, 0], [1, 0], [1, 1]]\n    speed_percent: 150\n", "<= 100"),
    ("speed:\n  - polygon: [[0, 0], [1, 0], [1, 1]]\n    max_speed: 1\n", "unknown key"),
]


@pytest.mark.parametrize(("text", "match"), BAD_LAYERS)
def test_malformed_yaml_layers(tmp_path: Path, text: str, match: str) -> None:
    path = write_yaml(tmp_path / "bad.yaml", text)
    with pytest.raises(MapFormatError, match=match) as err:
        load_zones(path)
    assert str(path) in str(err.value)


_POLY = '{"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}'
BAD_GEOJSON = [
    ("{", "malformed JSON"),
    ("[]", "FeatureCollection"),
    (_POLY, "FeatureCollection"),
    ('{"type": "FeatureCollection"}', "'features' must be a list"),
    ('{"type": "FeatureCollection", "features": []}', "holds no zones"),
    ('{"type": "FeatureCollection", "features": [1]}', r"features\[0\] must be a GeoJSON Feature"),
    ('{"type": "Feature", "geometry": ' + _POLY + "}", "properties must be an object"),
    (
        '{"type": "Feature", "properties": {"type": "wall"}, "geometry": ' + _POLY + "}",
        "'keepout' or 'speed'",
    ),
    (
        '{"type": "Feature", "properties": {"type": "keepout"}, "geometry": null}',
        "Polygon or MultiPolygon",
    ),
    (
        '{"type": "Feature", "properties": {"type": "keepout"}, '
        '"geometry": {"type": "Point", "coordinates": [0, 0]}}',
        "got 'Point'",
    ),
    (
        '{"type": "Feature", "properties": {"type": "keepout"}, '
        '"geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, NaN]]]}}',
        "malformed JSON",
    ),
    (
        '{"type": "Feature", "properties": {"type": "keepout"}, '
        '"geometry": {"type": "Polygon", "coordinates": []}}',
        "non-empty list of rings",
    ),
    (
        '{"type": "Feature", "properties": {"type": "keepout"}, '
        '"geometry": {"type": "MultiPolygon", "coordinates": []}}',
        "non-empty list of polygons",
    ),
    (
        '{"type": "Feature", "properties": {"type": "keepout"}, "geometry": {"type": "Polygon", '
        '"coordinates": [[[0, 0], [4, 0], [4, 4], [0, 0]], [[5, 5], [6, 5], [6, 6], [5, 5]]]}}',
        "inside the outer ring",
    ),
    (
        '{"type": "Feature", "properties": {"type": "keepout", "speed_percent": 5}, "geometry": '
        + _POLY
        + "}",
        "takes no speed_percent",
    ),
    (
        '{"type": "Feature", "properties": {"type": "speed"}, "geometry": ' + _POLY + "}",
        "max_speed_m_s or",
    ),
    (
        '{"type": "Feature", "properties": {"type": "speed", "speed_percent": 0}, "geometry": '
        + _POLY
        + "}",
        "must be > 0",
    ),
    (
        '{"type": "Feature", "frame": "odom", "properties": {"type": "keepout"}, "geometry": '
        + _POLY
        + "}",
        "'frame' must be 'map'",
    ),
]


@pytest.mark.parametrize(("text", "match"), BAD_GEOJSON)
def test_malformed_geojson(tmp_path: Path, text: str, match: str) -> None:
    path = write_yaml(tmp_path / "bad.geojson", text)
    with pytest.raises(MapFormatError, match=match) as err:
        load_zones(path)
    assert str(path) in str(err.value)


def test_missing_files_and_unknown_types(tmp_path: Path) -> None:
    for name, match in (("none.yaml", "does not exist"), ("none.geojson", "does not exist")):
        with pytest.raises(MapFormatError, match=match):
            load_zones(tmp_path / name)
    path = write_yaml(tmp_path / "zones.txt", "keepout: []\n")
    with pytest.raises(MapFormatError, match=r"unknown type '\.txt'"):
        load_zones(path)
    layer = write_yaml(tmp_path / "zones.yaml", LAYER)
    with pytest.raises(MapFormatError, match="Nav2 masks only"):
        load_zones(layer, filter_info=CostmapFilterInfo())
    undecodable = tmp_path / "latin.yaml"
    undecodable.write_bytes(b"keepout: \xff\n")
    with pytest.raises(MapFormatError, match="cannot be read"):
        load_zones(undecodable)


def test_malformed_masks(tmp_path: Path) -> None:
    img = np.full((2, 2), 254, dtype=np.uint8)
    yaml_path = make_rosmap(tmp_path, img, origin="[0.0, 0.0, 0.5]")
    with pytest.raises(MapFormatError, match="yaw 0") as err:
        read_costmap_filter(yaml_path)
    assert str(yaml_path) in str(err.value)
    missing = write_yaml(
        tmp_path / "missing.yaml", "image: nowhere.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
    )
    with pytest.raises(MapFormatError, match=r"nowhere\.pgm"):
        load_zones(missing)
    truncated = tmp_path / "short.pgm"
    truncated.write_bytes(b"P5\n4 4\n255\n\x00\x00")
    short = write_yaml(
        tmp_path / "short.yaml", "image: short.pgm\nresolution: 0.5\norigin: [0, 0, 0]\n"
    )
    with pytest.raises(MapFormatError, match="truncated"):
        load_zones(short)
    no_res = write_yaml(tmp_path / "nores.yaml", "image: m.pgm\norigin: [0, 0, 0]\n")
    write_pgm(tmp_path / "m.pgm", img)
    with pytest.raises(MapFormatError, match="resolution"):
        load_zones(no_res)


BAD_INFO = [
    ("type: 3\n", "binary filter"),
    ("type: 7\n", "got 7"),
    ("type: speed\n", "integer"),
    ("type: 0\nbase: 1.0\n", "base must be 0"),
    ("type: 2\nmultiplier: .nan\n", "finite"),
    ("type: 2\nbase: fast\n", "must be a number"),
    ("filter_mask_server:\n  ros__parameters:\n    frame_id: map\n", "no costmap filter info"),
    ("[1, 2]\n", "no costmap filter info"),
    (": :\n", "malformed YAML"),
]


@pytest.mark.parametrize(("text", "match"), BAD_INFO)
def test_malformed_filter_info(tmp_path: Path, text: str, match: str) -> None:
    info = write_yaml(tmp_path / "info.yaml", text)
    img = np.full((2, 2), 254, dtype=np.uint8)
    mask = make_rosmap(tmp_path, img)
    with pytest.raises(MapFormatError, match=match) as err:
        read_costmap_filter(mask, info)
    assert str(info) in str(err.value)


def test_missing_filter_info_file(tmp_path: Path) -> None:
    mask = make_rosmap(tmp_path, np.full((2, 2), 254, dtype=np.uint8))
    with pytest.raises(MapFormatError, match="does not exist"):
        read_costmap_filter(mask, tmp_path / "nope.yaml")
