"""Command-line flags generated from the parameter schema, and ``--params FILE.yaml``.

No command writes a default, a unit or a range of its own: each flag comes from
a field of a parameter dataclass (:mod:`clearnav.params`). A value is taken, in
order of precedence, from the flag given on the command line, from the
``--params`` file (a flat mapping whose keys are the long flag names with ``_``
for ``-``), or from the field's default.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterable
from pathlib import Path
from typing import Any, TypeVar

import yaml

from clearnav.cli._common import UsageError
from clearnav.errors import ParameterError
from clearnav.params import ParamSpec, from_mapping, specs

__all__ = [
    "add_params_file",
    "add_schema_flags",
    "explicit",
    "given_value",
    "mark_parser",
    "resolve",
]

T = TypeVar("T")

_FILE_KEY = "_params_file_values"
_KNOWN_KEY = "_schema_names"


def _number(spec: ParamSpec) -> Any:
    def parse(text: str) -> Any:
        try:
            return int(text) if spec.kind == "int" else float(text)
        except ValueError:
            kind = "an integer" if spec.kind == "int" else "a number"
            raise argparse.ArgumentTypeError(f"{spec.flag} takes {kind}, got {text!r}") from None

    parse.__name__ = spec.kind
    return parse


class Formatter(argparse.HelpFormatter):
    """argparse's formatter, except that a flag marked by :func:`verbatim_metavar` shows
    its metavar as written (``--start X Y [YAW]``, not ``X Y [YAW] [X Y [YAW] ...]``,
    which reads as several starts)."""

    def _format_args(self, action: argparse.Action, default_metavar: str) -> str:
        if getattr(action, _VERBATIM, False) and isinstance(action.metavar, str):
            return action.metavar
        return super()._format_args(action, default_metavar)


_VERBATIM = "_clearnav_verbatim_metavar"


def verbatim_metavar(action: argparse.Action) -> argparse.Action:
    """Mark ``action`` so that :class:`Formatter` prints its metavar unchanged."""
    setattr(action, _VERBATIM, True)
    return action


def _metavar(spec: ParamSpec) -> str:
    """The placeholder of a number flag: its unit (``M/S``, ``S``), else ``N`` or ``X``."""
    if spec.unit:
        return spec.unit.upper().replace("²", "2")
    return "N" if spec.kind == "int" else "X"


def add_schema_flags(
    parser: argparse.ArgumentParser,
    classes: Iterable[type],
    *,
    title: str | None = None,
    skip: Iterable[str] = (),
    group: Any = None,
) -> None:
    """One flag per leaf field of ``classes`` (nested dataclasses flattened).

    The flags go into ``group`` (an argument group of ``parser``) when given, else
    into a new group titled ``title``, else into the parser itself.
    """
    if group is None:
        group = parser.add_argument_group(title) if title else parser
    skipped = set(skip)
    names: set[str] = getattr(parser, _KNOWN_KEY, set())
    for cls in classes:
        for spec in specs(cls):
            if spec.public in skipped or spec.public in names:
                continue
            names.add(spec.public)
            kwargs: dict[str, Any] = {"dest": spec.public, "default": None,
                                      "help": spec.describe().replace("%", "%%")}  # fmt: skip
            if spec.kind == "bool":
                kwargs["action"] = argparse.BooleanOptionalAction
            else:
                if spec.kind in ("int", "float"):
                    kwargs["type"] = _number(spec)
                if spec.choices is not None:
                    kwargs["choices"] = spec.choices
                if spec.metavar:
                    kwargs["metavar"] = spec.metavar
                elif spec.choices is None:
                    kwargs["metavar"] = _metavar(spec)
            group.add_argument(spec.flag, **kwargs)
    parser._schema_names = names  # type: ignore[attr-defined]  # read back by add_params_file


def add_params_file(parser: argparse.ArgumentParser) -> None:
    """The ``--params FILE.yaml`` flag (after the schema flags)."""
    parser.add_argument(
        "--params",
        type=Path,
        default=None,
        metavar="FILE.yaml",
        help="parameters from a YAML mapping of flag names with _ for - (lambda: 4, "
        "robot_radius: 0.3); flags given on the command line win",
    )


def _file_values(args: argparse.Namespace) -> dict[str, Any]:
    cached: dict[str, Any] | None = getattr(args, _FILE_KEY, None)
    if cached is not None:
        return cached
    path: Path | None = getattr(args, "params", None)
    values: dict[str, Any] = {}
    if path is not None:
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise UsageError(f"--params: cannot read {str(path)!r}: {exc.strerror}") from None
        try:
            loaded = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise UsageError(f"--params: {str(path)!r} is not valid YAML: {exc}") from None
        if loaded is None:
            loaded = {}
        if not isinstance(loaded, dict) or not all(isinstance(k, str) for k in loaded):
            raise UsageError(
                f"--params: {str(path)!r} must hold a flat mapping of parameter names to "
                f"values, got {type(loaded).__name__}"
            )
        known: set[str] = getattr(args, _KNOWN_KEY, set())
        unknown = sorted(set(loaded) - known)
        if unknown:
            raise UsageError(
                f"--params: {str(path)!r}: unknown parameter {', '.join(map(repr, unknown))} "
                f"for this command; valid ones are {', '.join(sorted(known))}"
            )
        values = loaded
    setattr(args, _FILE_KEY, values)
    return values


def given_value(args: argparse.Namespace, name: str) -> Any:
    """The value of one public name from its flag or the ``--params`` file (None if neither)."""
    value = getattr(args, name, None)
    return _file_values(args).get(name) if value is None else value


def explicit(args: argparse.Namespace) -> set[str]:
    """Public names set on the command line or in the ``--params`` file."""
    known: set[str] = getattr(args, _KNOWN_KEY, set())
    given = {n for n in known if getattr(args, n, None) is not None}
    return given | set(_file_values(args))


def resolve(args: argparse.Namespace, cls: type[T], **overrides: Any) -> T:
    """An instance of ``cls`` from the flags, the ``--params`` file and the defaults.

    ``overrides`` (public names) replace values the command fixes itself. A bad value
    is reported under the name the user gave it: its flag, or its key in the file.
    """
    values: dict[str, Any] = {}
    where: dict[str, str] = {}
    file_values = _file_values(args)
    for spec in specs(cls):
        flag_value = getattr(args, spec.public, None)
        if flag_value is not None:
            values[spec.public] = flag_value
            where[spec.label] = spec.flag
        elif spec.public in file_values:
            values[spec.public] = file_values[spec.public]
            where[spec.label] = f"{spec.public} (in --params {args.params})"
    values.update(overrides)
    try:
        return from_mapping(cls, values, source="")
    except ParameterError as exc:
        message = str(exc).removeprefix(": ")
        for label, name in where.items():
            if message.startswith(label + " "):
                message = name + message[len(label) :]
                break
        raise UsageError(message) from None


def mark_parser(parser: argparse.ArgumentParser) -> None:
    """Record the schema names on the parsed namespace (via set_defaults)."""
    parser.set_defaults(**{_KNOWN_KEY: getattr(parser, _KNOWN_KEY, set())})
