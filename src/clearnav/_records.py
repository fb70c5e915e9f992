"""Result records as plain, JSON-ready dicts, built from their dataclass fields.

A record's fields are its schema: :func:`record` walks them in declaration order
and turns every value into plain Python (``dict``, ``list``, ``str``, ``int``,
``float``, ``bool``, ``None``), so a record's ``as_dict`` says only where its JSON
differs from its fields: a key renamed (``weight`` -> ``lambda``), a field
dropped, a computed key added, a key moved to the front.

Non-finite floats are left as they are; the CLI's JSON writer turns them into ``null``.
"""

from __future__ import annotations

import dataclasses
import enum
from collections.abc import Collection, Mapping, Sequence
from types import MappingProxyType

import numpy as np

__all__ = ["plain", "record"]

_NO_RENAME: Mapping[str, str] = MappingProxyType({})


def record(
    obj: object,
    *,
    rename: Mapping[str, str] = _NO_RENAME,
    drop: Collection[str] = (),
    extra: Mapping[str, object] | None = None,
    order: Sequence[str] = (),
) -> dict[str, object]:
    """The fields of a dataclass instance as a dict of plain values, in field order.

    Parameters
    ----------
    obj : dataclass instance
        The record.
    rename : mapping of str to str
        Output key of a field, by field name (the key stays in the field's place).
    drop : collection of str
        Fields left out.
    extra : mapping of str to object, optional
        Further keys, after the fields, in the mapping's order.
    order : sequence of str
        Output keys (after ``rename``, ``extra`` included) that come first, in this
        order; every other key keeps its place after them.

    Returns
    -------
    dict of str to object
        Every value through :func:`plain`.

    Raises
    ------
    TypeError
        ``obj`` is not a dataclass instance.
    ValueError
        ``rename`` or ``drop`` names a field ``obj`` does not have, two entries
        would share a key, or ``order`` names a missing key or a key twice.

    Examples
    --------
    >>> @dataclasses.dataclass
    ... class Row:
    ...     planner: str
    ...     weight: float | None
    ...     start: tuple[int, int]
    ...     time_ms: float
    >>> row = Row("astar", None, (0, 1), 0.5)
    >>> record(row, rename={"weight": "lambda"}, drop=("time_ms",))
    {'planner': 'astar', 'lambda': None, 'start': [0, 1]}
    >>> record(row, drop=("weight", "time_ms"), extra={"id": "r0"}, order=("id",))
    {'id': 'r0', 'planner': 'astar', 'start': [0, 1]}
    """
    if not dataclasses.is_dataclass(obj) or isinstance(obj, type):
        raise TypeError(f"record() needs a dataclass instance, got {type(obj).__name__}")
    kind = type(obj).__name__
    names = [f.name for f in dataclasses.fields(obj)]
    unknown = sorted((set(rename) | set(drop)) - set(names))
    if unknown:
        raise ValueError(f"{kind} has no field {', '.join(map(repr, unknown))}")
    pairs = [(rename.get(n, n), getattr(obj, n)) for n in names if n not in drop]
    pairs += (extra or {}).items()
    out: dict[str, object] = {}
    for key, value in pairs:
        if key in out:
            raise ValueError(f"{kind}: two entries share the key {key!r}")
        out[key] = plain(value)
    if len(set(order)) != len(order) or not set(order) <= out.keys():
        raise ValueError(
            f"{kind}: order must name distinct keys of the record {list(out)}, got {list(order)}"
        )
    head = {key: out.pop(key) for key in order}
    return {**head, **out}


def plain(value: object) -> object:
    """``value`` as plain Python, recursively.

    Enum members become their ``.value``; a nested dataclass its own ``as_dict()``
    when it has one, else its :func:`record`; numpy scalars Python scalars; numpy
    arrays, tuples and lists lists; mappings dicts. Anything else is returned as is.

    Examples
    --------
    >>> plain((np.int64(3), np.array([[0.5, 1.0]]), {"ok": np.bool_(True)}))
    [3, [[0.5, 1.0]], {'ok': True}]
    """
    if isinstance(value, enum.Enum):
        return plain(value.value)
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        as_dict = getattr(value, "as_dict", None)
        return as_dict() if callable(as_dict) else record(value)
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, Mapping):
        return {k: plain(v) for k, v in value.items()}
    return value
