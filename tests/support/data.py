"""Where the third-party test data lives.

The real data (MovingAI benchmarks, ROS map_server maps) is not part of the
project: tests read it from ``$CLEARNAV_SHARED_DATA`` or ``../shared/data`` next
to the checkout.
"""

from __future__ import annotations

import os
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]


def shared_data_dir() -> Path | None:
    """The shared data folder, or None when this clone has none."""
    env = os.environ.get("CLEARNAV_SHARED_DATA")
    candidates = [Path(env)] if env else []
    candidates.append(REPO_ROOT.parent / "shared" / "data")
    for path in candidates:
        if path.is_dir():
            return path
    return None
