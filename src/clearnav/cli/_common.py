"""Pieces shared by the CLI commands: exit codes, error reporting, JSON output."""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path
from typing import Any

EXIT_OK = 0
EXIT_NO_PATH = 1
EXIT_BAD_INPUT = 2


class UsageError(Exception):
    """A command-line request that makes no sense (exit code 2)."""


def fail(message: str) -> int:
    """Print ``clearnav: error: message`` to stderr and return the bad-input code."""
    print(f"clearnav: error: {message}", file=sys.stderr)
    return EXIT_BAD_INPUT


def json_safe(value: Any) -> Any:
    """Replace non-finite floats by None so the output is strict JSON."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    return value


def print_json(obj: Any) -> None:
    print(json.dumps(json_safe(obj), allow_nan=False))


def output_file(flag: str, path: Path | None) -> Path | None:
    """Check an output file's folder before any work: it must exist and be writable.

    One rule for every output flag: the file or folder named is created, the folder
    it goes in must already exist (as with ``--plot DIR`` of the benches).
    """
    if path is None:
        return None
    if not path.parent.is_dir():
        raise UsageError(f"{flag} folder {str(path.parent)!r} does not exist")
    if not os.access(path.parent, os.W_OK):
        raise UsageError(f"{flag} folder {str(path.parent)!r} is not writable")
    return path


def plot_dir(path: Path | None) -> Path | None:
    """Create the ``--plot`` folder (its parent must exist) and check it; UsageError if unusable."""
    if path is None:
        return None
    if not path.parent.is_dir():
        raise UsageError(
            f"--plot: the folder {str(path.parent)!r} to create {path.name!r} in does not exist"
        )
    try:
        path.mkdir(exist_ok=True)
    except OSError as exc:
        raise UsageError(
            f"--plot: cannot create plot folder {str(path)!r}: {exc.strerror}"
        ) from None
    if not os.access(path, os.W_OK):
        raise UsageError(f"--plot: plot folder {str(path)!r} is not writable")
    return path
