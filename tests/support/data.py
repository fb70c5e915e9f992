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
    """The shared data folder, or None when this clone has none.

    ``$CLEARNAV_SHARED_DATA``, when set, must name a folder: a typo there would
    otherwise skip every real-data test without a word, so it is an error.
    """
    env = os.environ.get("CLEARNAV_SHARED_DATA")
    if env:
        path = Path(env)
        if not path.is_dir():
            raise FileNotFoundError(
                f"CLEARNAV_SHARED_DATA={env!r} is not a folder; unset it to use "
                "../shared/data next to the checkout, or point it at the data"
            )
        return path
    default = REPO_ROOT.parent / "shared" / "data"
    return default if default.is_dir() else None
