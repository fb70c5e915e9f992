"""Plain images (map_server defaults, vertical flip) and .npy arrays (no flip)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from clearnav.errors import MapFormatError, ParameterError
from clearnav.grid.occupancy import OccupancyGrid
from clearnav.maps import read_image_map, read_npy_map, write_npy_map
from tests.support.mapfiles import write_pgm


def _asymmetric_pixels() -> np.ndarray:
    pixels = np.full((4, 5), 255, dtype=np.uint8)
    pixels[0, 0] = 0  # top-left black
    pixels[3, 4] = 128  # bottom-right mid grey
    return pixels


@pytest.mark.parametrize("suffix", [".png", ".pgm", ".bmp"])
def test_image_top_left_pixel_is_cell_0_top_row(tmp_path: Path, suffix: str) -> None:
    path = tmp_path / f"asym{suffix}"
    Image.fromarray(_asymmetric_pixels()).save(path)
    grid = read_image_map(path, resolution_m=0.25, origin_x_m=-1.0, origin_y_m=2.0)
    assert grid.shape == (4, 5)
    assert np.argwhere(grid.occupied).tolist() == [[3, 0]]  # cell (0, H-1)
    assert np.argwhere(grid.unknown).tolist() == [[0, 4]]  # cell (W-1, 0)
    assert grid.cell_to_world(0, 3) == (-1.0 + 0.125, 2.0 + 3.5 * 0.25)
    assert grid.name == "asym"


def test_image_uses_map_server_default_thresholds(tmp_path: Path) -> None:
    path = write_pgm(tmp_path / "t.pgm", np.array([[89, 90, 205, 206]], dtype=np.uint8))
    grid = read_image_map(path)
    assert grid.occupied[0].tolist() == [True, False, False, False]
    assert grid.unknown[0].tolist() == [False, True, True, False]
    assert (grid.resolution_m, grid.origin_x_m, grid.origin_y_m) == (1.0, 0.0, 0.0)


def test_jpeg_blocks(tmp_path: Path) -> None:
    pixels = np.full((16, 16), 255, dtype=np.uint8)
    pixels[:8, :8] = 0  # top-left quadrant black
    Image.fromarray(pixels).save(tmp_path / "q.jpg", quality=95)
    grid = read_image_map(tmp_path / "q.jpg")
    assert grid.occupied[8:, :8].all()  # top of the image = high y
    assert not grid.occupied[:8].any() and not grid.occupied[:, 8:].any()


def test_colour_image_is_averaged(tmp_path: Path) -> None:
    rgb = np.zeros((1, 2, 3), dtype=np.uint8)
    rgb[0, 0] = (0, 255, 0)  # mean 85: occupied (luminance 150 would be unknown)
    rgb[0, 1] = (255, 255, 210)  # mean 240: free
    Image.fromarray(rgb).save(tmp_path / "c.png")
    grid = read_image_map(tmp_path / "c.png")
    assert grid.occupied[0].tolist() == [True, False]
    assert not grid.unknown.any()


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"resolution_m": 0.0}, "resolution_m must be > 0"),
        ({"resolution_m": float("nan")}, "resolution_m must be a finite"),
        ({"origin_x_m": float("inf")}, "origin_x_m must be a finite"),
        ({"origin_y_m": "a"}, "origin_y_m must be a number"),
    ],
)
def test_image_bad_parameters(tmp_path: Path, kwargs: dict[str, object], fragment: str) -> None:
    path = write_pgm(tmp_path / "t.pgm", np.zeros((1, 1), dtype=np.uint8))
    with pytest.raises(ParameterError, match=fragment):
        read_image_map(path, **kwargs)  # type: ignore[arg-type]


def test_image_missing_or_corrupt(tmp_path: Path) -> None:
    with pytest.raises(MapFormatError, match="does not exist"):
        read_image_map(tmp_path / "none.png")
    (tmp_path / "bad.png").write_bytes(b"not an image at all")
    with pytest.raises(MapFormatError, match="not a readable image"):
        read_image_map(tmp_path / "bad.png")


# -- .npy --------------------------------------------------------------------------------
@pytest.mark.parametrize("dtype", [np.bool_, np.int8, np.uint8, np.int64, np.float32])
def test_npy_is_indexed_y_x_without_flip(tmp_path: Path, dtype: type) -> None:
    arr = np.zeros((2, 3), dtype=dtype)
    arr[0, 2] = 1  # row y = 0, column x = 2
    np.save(tmp_path / "a.npy", arr)
    grid = read_npy_map(tmp_path / "a.npy", resolution_m=0.5)
    assert np.argwhere(grid.occupied).tolist() == [[0, 2]]
    assert grid.resolution_m == 0.5 and grid.name == "a"


def test_npy_round_trip_writes_unknown_as_occupied(tmp_path: Path) -> None:
    grid = OccupancyGrid(
        np.array([[1, 0, 0]], dtype=bool), unknown=np.array([[0, 1, 0]], dtype=bool)
    )
    path = write_npy_map(grid, tmp_path / "w")
    assert path == tmp_path / "w.npy"
    assert read_npy_map(path).occupied.tolist() == [[True, True, False]]
    assert write_npy_map(grid, tmp_path / "x.npy") == tmp_path / "x.npy"


@pytest.mark.parametrize(
    ("array", "fragment"),
    [
        (np.array([[1, None]], dtype=object), "object arrays are not accepted"),
        (np.zeros(4, dtype=bool), "must be 2-D"),
        (np.zeros((2, 2, 2), dtype=bool), "must be 2-D"),
        (np.zeros((0, 3), dtype=bool), "array is empty"),
        (np.array([[0.0, np.nan]]), "NaN or infinite"),
        (np.array([[0.0, np.inf]]), "NaN or infinite"),
        (np.array([[0, 2]]), "must be 0 (free) or 1 (occupied), got 2 at [y=0, x=1]"),
        (np.array([[0.5, 1.0]]), "got 0.5"),
        (np.array([["a", "b"]]), "dtype <U1 is not accepted"),
    ],
)
def test_npy_bad_arrays(tmp_path: Path, array: np.ndarray, fragment: str) -> None:
    path = tmp_path / "bad.npy"
    np.save(path, array, allow_pickle=True)
    with pytest.raises(MapFormatError) as info:
        read_npy_map(path)
    assert fragment in str(info.value)
    assert str(path) in str(info.value)


def test_npy_missing_or_corrupt(tmp_path: Path) -> None:
    with pytest.raises(MapFormatError, match="does not exist"):
        read_npy_map(tmp_path / "none.npy")
    (tmp_path / "bad.npy").write_bytes(b"\x93NUMPY garbage")
    with pytest.raises(MapFormatError, match=r"not a readable \.npy array"):
        read_npy_map(tmp_path / "bad.npy")
    with pytest.raises(ParameterError, match="resolution_m"):
        read_npy_map(tmp_path / "bad.npy", resolution_m=-1.0)
