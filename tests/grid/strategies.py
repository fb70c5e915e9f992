"""Hypothesis strategies for grid tests, kept in one place."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st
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
