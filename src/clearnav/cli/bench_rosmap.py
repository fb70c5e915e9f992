"""``clearnav bench rosmap``: being written (placeholder so the command group imports)."""

from __future__ import annotations

from typing import Any


def register(sub: Any) -> None:
    del sub  # registered once the command exists
