"""Hypothesis strategies shared by the test modules, kept in one place."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from numpy.typing import NDArray

# Densities that must always be tried: no obstacle, a single sparse obstacle
# field, and a fully blocked map.
_DENSITIES = st.one_of(
    st.sampled_from([0.0, 1.0, 0.01, 0.5]), st.floats(min_value=0.0, max_value=1.0)
)


@st.composite
def blocked_grids(draw: st.DrawFn, *, max_side: int = 40, min_side: int = 1) -> NDArray[np.bool_]:
    """(H, W) bool blocked masks, 1 <= H, W <= max_side, at a random obstacle density."""
    h = draw(st.integers(min_value=min_side, max_value=max_side))
    w = draw(st.integers(min_value=min_side, max_value=max_side))
    density = draw(_DENSITIES)
    seed = draw(st.integers(min_value=0, max_value=2**32 - 1))
    rng = np.random.default_rng(seed)
    if density >= 1.0:
        return np.ones((h, w), dtype=bool)
    return rng.random((h, w)) < density


@st.composite
def grids_with_endpoints(
    draw: st.DrawFn, *, max_side: int = 14, max_density: float = 0.45
) -> tuple[np.ndarray, tuple[int, int], tuple[int, int]]:
    """A (H, W) bool grid (True = blocked) with a free start and a free goal."""
    h = draw(st.integers(1, max_side))
    w = draw(st.integers(1, max_side))
    density = draw(st.floats(0.0, max_density))
    seed = draw(st.integers(0, 2**32 - 1))
    grid = np.random.default_rng(seed).random((h, w)) < density
    cells = [(x, y) for y in range(h) for x in range(w)]
    start = draw(st.sampled_from(cells))
    goal = draw(st.sampled_from(cells))
    grid[start[1], start[0]] = False
    grid[goal[1], goal[0]] = False
    return grid, start, goal


bool_grids = hnp.arrays(
    dtype=np.bool_,
    shape=hnp.array_shapes(min_dims=2, max_dims=2, min_side=1, max_side=24),
)
