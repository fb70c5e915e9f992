"""Small validators shared by the parameter dataclasses and public functions.

Each raises :class:`~clearnav.errors.ParameterError` with a message naming the
field, the value and the rule.
"""

from __future__ import annotations

import math
from collections.abc import Collection
from typing import TypeVar

from clearnav.errors import ParameterError

T = TypeVar("T")


def finite(name: str, value: float) -> float:
    """Return ``value`` as float if it is a finite real number."""
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    if isinstance(value, bool) or not math.isfinite(out):
        raise ParameterError(f"{name} must be a finite number, got {value!r}")
    return out


def non_negative(name: str, value: float) -> float:
    """Return ``value`` if it is finite and >= 0."""
    out = finite(name, value)
    if out < 0.0:
        raise ParameterError(f"{name} must be >= 0, got {value!r}")
    return out


def positive(name: str, value: float) -> float:
    """Return ``value`` if it is finite and > 0."""
    out = finite(name, value)
    if out <= 0.0:
        raise ParameterError(f"{name} must be > 0, got {value!r}")
    return out


def positive_int(name: str, value: object, *, allow_none: bool = False) -> int | None:
    """Return ``value`` as int if it is an integer > 0 (or None when allowed)."""
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or value != int(value):
        raise ParameterError(f"{name} must be a positive integer, got {value!r}")
    if int(value) <= 0:
        raise ParameterError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def choice(name: str, value: T, allowed: Collection[T]) -> T:
    """Return ``value`` if it is one of ``allowed``."""
    if value not in allowed:
        options = ", ".join(repr(a) for a in allowed)
        raise ParameterError(f"{name} must be one of {options}; got {value!r}")
    return value


def count(name: str, value: object, *, minimum: int = 1) -> int:
    """Return ``value`` if it is an integer >= ``minimum`` (bools refused)."""
    if isinstance(value, bool) or not isinstance(value, int) or value < minimum:
        raise ParameterError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return value
