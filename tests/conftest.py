"""Shared fixtures: where the third-party test data lives.

The real data (MovingAI benchmarks, ROS map_server maps) is not part of the
project: tests read it from ``$CLEARNAV_SHARED_DATA`` or ``../shared/data`` next
to the checkout, and skip with a reason when it is absent.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import settings

# No deadline: the first example of a test pays numba's cache load.
settings.register_profile("clearnav", max_examples=150, deadline=None)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "clearnav"))

REPO_ROOT = Path(__file__).resolve().parents[1]


def shared_data_dir() -> Path | None:
    """The shared data folder, or None when this clone has none."""
    env = os.environ.get("CLEARNAV_SHARED_DATA")
    candidates = [Path(env)] if env else []
    candidates.append(REPO_ROOT.parent / "shared" / "data")
    for path in candidates:
        if path.is_dir():
            return path
    return None


@pytest.fixture(scope="session")
def shared_data() -> Path:
    """Path of the shared third-party data; skips the test when it is absent."""
    path = shared_data_dir()
    if path is None:
        pytest.skip(
            "third-party test data not found: set CLEARNAV_SHARED_DATA or place it at "
            "../shared/data next to the checkout"
        )
    return path


@pytest.fixture(scope="session")
def movingai_dir(shared_data: Path) -> Path:
    path = shared_data / "movingai"
    if not path.is_dir():
        pytest.skip(f"MovingAI data folder missing: {path}")
    return path


@pytest.fixture(scope="session")
def rosmaps_dir(shared_data: Path) -> Path:
    path = shared_data / "rosmaps"
    if not path.is_dir():
        pytest.skip(f"ROS map folder missing: {path}")
    return path
