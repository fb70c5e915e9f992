"""Small writers for hand-made map files used by the clearnav.maps tests."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray


def write_pgm(path: Path, pixels: NDArray[Any], *, maxval: int | None = None) -> Path:
    """Write a binary ``P5`` PGM, row 0 = top of the image, exactly as given."""
    arr = np.asarray(pixels)
    if maxval is None:
        maxval = 255 if arr.dtype == np.uint8 else 65535
    dtype = np.dtype(np.uint8) if maxval < 256 else np.dtype(">u2")
    header = f"P5\n# hand-made\n{arr.shape[1]} {arr.shape[0]}\n{maxval}\n".encode()
    path.write_bytes(header + arr.astype(dtype).tobytes())
    return path


def write_yaml(path: Path, text: str) -> Path:
    path.write_text(text, encoding="utf-8")
    return path


def make_rosmap(
    tmp: Path,
    pixels: NDArray[Any],
    *,
    name: str = "m",
    extra: str = "",
    resolution: str = "0.5",
    origin: str = "[1.0, 2.0, 0.0]",
    maxval: int | None = None,
) -> Path:
    """A PGM + YAML pair in ``tmp``; ``extra`` adds YAML lines (mode, negate...)."""
    write_pgm(tmp / f"{name}.pgm", pixels, maxval=maxval)
    return write_yaml(
        tmp / f"{name}.yaml",
        f"image: {name}.pgm\nresolution: {resolution}\norigin: {origin}\n{extra}",
    )


def decode_pgm_independently(path: Path) -> NDArray[np.uint8]:
    """Raw 8-bit P5 pixels via a regex on the header (no clearnav code involved)."""
    data = path.read_bytes()
    match = re.match(rb"P5\s+(?:#[^\n]*\n\s*)*(\d+)\s+(\d+)\s+(\d+)\s", data)
    assert match is not None
    width, height, maxval = (int(g) for g in match.groups())
    assert maxval == 255
    pixels = np.frombuffer(data, dtype=np.uint8, count=width * height, offset=match.end())
    return pixels.reshape(height, width)
