"""The parameter schema: every knob described once, in its dataclass field.

Each concept has one frozen, keyword-only dataclass (the robot, the clearance
model, the penalty, the search, the simulation, each controller). A field is
declared with :func:`param`, which records its unit, help text, bounds, choices
and the public name it goes by on the command line, in YAML files and (later) as a
ROS 2 parameter. From that one description:

- :func:`check` validates and normalises an instance (called by ``__post_init__``),
  with a message that names the field, the value and the rule;
- :func:`from_mapping` builds an instance from a flat ``{name: value}`` mapping,
  refusing unknown keys (a ``--params`` YAML file, a ROS parameter set);
- :func:`specs` lists the fields for generators (the CLI flags, ROS declarations).

Nested parameter dataclasses (the robot's velocity limits) are flattened: their
fields take part under their own names.

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True, kw_only=True)
... class Demo:
...     radius_m: float = param(0.2, unit="m", help="robot radius", ge=0.0)
...     def __post_init__(self) -> None:
...         check(self)
>>> Demo(radius_m=-1)
Traceback (most recent call last):
...
clearnav.errors.ParameterError: radius_m must be >= 0, got -1
>>> from_mapping(Demo, {"radius_m": 0.3}, source="demo.yaml")
Demo(radius_m=0.3)
"""

from __future__ import annotations

import dataclasses
import math
import operator
import types
import typing
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any, Literal, TypeVar, Union, get_args, get_origin

from clearnav.errors import ParameterError

__all__ = ["ParamSpec", "check", "field_specs", "from_mapping", "param", "specs", "to_mapping"]

T = TypeVar("T")

# Floats far beyond any physical quantity overflow the search arithmetic (λ = 1e308
# turns every step cost into inf); every float parameter is bounded by this
# magnitude unless its own bounds are tighter.
FLOAT_LIMIT = 1e12

_KEY = "clearnav"


@dataclass(frozen=True)
class ParamSpec:
    """How one field is named, documented and bounded.

    Attributes
    ----------
    name : str
        The Python field name (``radius_m``).
    public : str
        The name on the command line (``--robot-radius`` is ``robot_radius``), in
        YAML and JSON: usually the field name; ``lambda`` for ``weight``.
    kind : {"float", "int", "bool", "str"}
        The value type; ``nullable`` adds None ("automatic", "no limit").
    unit : str
        "m", "cells", "s", "m/s", "rad", ... ("" for pure numbers and choices).
    """

    name: str
    public: str
    kind: Literal["float", "int", "bool", "str"]
    default: Any
    unit: str
    help: str
    ge: float | None
    gt: float | None
    le: float | None
    lt: float | None
    choices: tuple[Any, ...] | None
    nullable: bool
    none_means: str
    metavar: str | None

    @property
    def flag(self) -> str:
        """The long command-line flag, ``--robot-radius``."""
        return "--" + self.public.replace("_", "-")

    def describe(self) -> str:
        """Help text with the unit, the bounds and the default, for ``--help``.

        >>> ParamSpec(name="dt_s", public="dt", kind="float", default=0.05, unit="s",
        ...           help="simulation step", ge=None, gt=0.0, le=10.0, lt=None, choices=None,
        ...           nullable=False, none_means="", metavar=None).describe()
        'simulation step [s] (in (0, 10]); default: 0.05'
        """
        text = self.help
        if self.unit:
            text += f" [{self.unit}]"
        rule = self.rule()
        if rule:
            text += f" ({rule})"
        if self.default is None:
            default = self.none_means or "none"
        elif self.kind == "bool":
            default = "on" if self.default else "off"
        elif self.kind == "float":
            default = f"{self.default:g}"
        else:
            default = str(self.default)
        return f"{text}; default: {default}"

    def rule(self) -> str:
        """The range rule as text, e.g. ``>= 0``, ``in (0, 1]``."""
        lo = (
            ("[", self.ge)
            if self.ge is not None
            else ("(", self.gt)
            if self.gt is not None
            else None
        )
        hi = (
            ("]", self.le)
            if self.le is not None
            else (")", self.lt)
            if self.lt is not None
            else None
        )
        if lo and hi:
            return f"in {lo[0]}{lo[1]:g}, {hi[1]:g}{hi[0]}"
        if lo:
            return f"{'>=' if lo[0] == '[' else '>'} {lo[1]:g}"
        if hi:
            return f"{'<=' if hi[0] == ']' else '<'} {hi[1]:g}"
        return ""

    @property
    def label(self) -> str:
        """How messages name the field: ``dt_s``, or ``lambda (weight)`` when the names differ."""
        return self.name if self.public == self.name else f"{self.public} ({self.name})"

    def validate(self, value: Any) -> Any:
        """The value normalised to the field's type, or ParameterError naming the rule."""
        name = self.label
        if value is None:
            if self.nullable:
                return None
            raise ParameterError(f"{name} must be set, got None")
        if self.kind == "bool":
            if not isinstance(value, bool):
                raise ParameterError(f"{name} must be true or false, got {value!r}")
            return value
        if self.kind == "str":
            if self.choices is not None and value not in self.choices:
                options = ", ".join(repr(c) for c in self.choices)
                raise ParameterError(f"{name} must be one of {options}; got {value!r}")
            return value
        if self.kind == "int":
            if isinstance(value, bool):
                raise ParameterError(f"{name} must be an integer, got {value!r}")
            try:
                out: float = operator.index(value)
            except TypeError:
                if isinstance(value, float) and math.isfinite(value) and value == int(value):
                    out = int(value)
                else:
                    raise ParameterError(f"{name} must be an integer, got {value!r}") from None
        else:
            if isinstance(value, bool):
                raise ParameterError(f"{name} must be a number, got {value!r}")
            if not isinstance(value, int | float):
                try:
                    value = float(value)
                except (TypeError, ValueError):
                    raise ParameterError(f"{name} must be a number, got {value!r}") from None
            out = float(value)
            if not math.isfinite(out):
                raise ParameterError(f"{name} must be a finite number, got {value!r}")
        if self.choices is not None and out not in self.choices:
            options = ", ".join(repr(c) for c in self.choices)
            raise ParameterError(f"{name} must be one of {options}; got {value!r}")
        bad = (
            (self.ge is not None and out < self.ge)
            or (self.gt is not None and out <= self.gt)
            or (self.le is not None and out > self.le)
            or (self.lt is not None and out >= self.lt)
        )
        if bad:
            raise ParameterError(f"{name} must be {self.rule()}, got {value!r}")
        if self.kind == "float" and abs(out) > FLOAT_LIMIT:
            raise ParameterError(
                f"{name} = {value!r} is beyond ±{FLOAT_LIMIT:g}, where the search and "
                "simulation arithmetic in float64 stops being exact enough"
            )
        return out


def param(
    default: Any,
    *,
    help: str,
    unit: str = "",
    ge: float | None = None,
    gt: float | None = None,
    le: float | None = None,
    lt: float | None = None,
    choices: tuple[Any, ...] | None = None,
    public: str | None = None,
    none_means: str = "",
    metavar: str | None = None,
) -> Any:
    """A dataclass field with its schema; ``default`` is the one place it is written."""
    meta = {"help": help, "unit": unit, "ge": ge, "gt": gt, "le": le, "lt": lt,
            "choices": choices, "public": public, "none_means": none_means,
            "metavar": metavar}  # fmt: skip
    return dataclasses.field(default=default, metadata={_KEY: meta})


def _kind(tp: Any) -> tuple[str, bool, tuple[Any, ...] | None]:
    """(kind, nullable, literal choices) of a resolved annotation."""
    nullable = False
    origin = get_origin(tp)
    if origin in (Union, types.UnionType):
        args = [a for a in get_args(tp) if a is not type(None)]
        nullable = len(args) < len(get_args(tp))
        if len(args) != 1:
            raise TypeError(f"unsupported parameter annotation {tp!r}")
        tp = args[0]
        origin = get_origin(tp)
    if origin is Literal:
        choices = get_args(tp)
        kind = (
            "int" if all(isinstance(c, int) and not isinstance(c, bool) for c in choices) else "str"
        )
        return kind, nullable, choices
    names = {float: "float", int: "int", bool: "bool", str: "str"}
    if tp not in names:
        raise TypeError(f"unsupported parameter annotation {tp!r}")
    return names[tp], nullable, None


_CACHE: dict[type, tuple[tuple[dataclasses.Field[Any], ParamSpec | type], ...]] = {}


def field_specs(cls: type) -> tuple[tuple[dataclasses.Field[Any], ParamSpec | type], ...]:
    """Each field of ``cls`` with its spec, or with its nested parameter dataclass."""
    if cls in _CACHE:
        return _CACHE[cls]
    hints = typing.get_type_hints(cls)
    out: list[tuple[dataclasses.Field[Any], ParamSpec | type]] = []
    for f in dataclasses.fields(cls):
        tp = hints[f.name]
        if dataclasses.is_dataclass(tp):
            out.append((f, typing.cast(type, tp)))
            continue
        meta = f.metadata.get(_KEY)
        if meta is None:
            raise TypeError(f"{cls.__name__}.{f.name} is not declared with clearnav.params.param")
        kind, nullable, literal = _kind(tp)
        default = f.default
        out.append(
            (
                f,
                ParamSpec(
                    name=f.name,
                    public=meta["public"] or f.name,
                    kind=kind,  # type: ignore[arg-type]  # _kind returns one of the four
                    default=default,
                    unit=meta["unit"],
                    help=meta["help"],
                    ge=meta["ge"],
                    gt=meta["gt"],
                    le=meta["le"],
                    lt=meta["lt"],
                    choices=meta["choices"] if meta["choices"] is not None else literal,
                    nullable=nullable,
                    none_means=meta["none_means"],
                    metavar=meta["metavar"],
                ),
            )
        )
    _CACHE[cls] = tuple(out)
    return _CACHE[cls]


def specs(cls: type) -> Iterator[ParamSpec]:
    """Every leaf parameter of ``cls``, nested dataclasses flattened, in field order."""
    for _f, spec in field_specs(cls):
        if isinstance(spec, ParamSpec):
            yield spec
        else:
            yield from specs(spec)


def check(obj: Any) -> None:
    """Validate and normalise every field of a frozen parameter dataclass in place."""
    for f, spec in field_specs(type(obj)):
        value = getattr(obj, f.name)
        if isinstance(spec, ParamSpec):
            object.__setattr__(obj, f.name, spec.validate(value))
        elif not isinstance(value, spec):
            raise ParameterError(f"{f.name} must be a {spec.__name__}, got {value!r}")


def from_mapping(cls: type[T], values: Mapping[str, Any], *, source: str = "parameters") -> T:
    """An instance of ``cls`` from a flat mapping of public names; unknown keys refused."""
    known = {s.public for s in specs(cls)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise ParameterError(
            f"{source}: unknown parameter {', '.join(map(repr, unknown))}; valid ones are "
            f"{', '.join(sorted(known))}"
        )
    return _build(cls, values, source)


def _build(cls: type[T], values: Mapping[str, Any], source: str) -> T:
    kwargs: dict[str, Any] = {}
    for f, spec in field_specs(cls):
        if isinstance(spec, ParamSpec):
            if spec.public in values:
                kwargs[f.name] = values[spec.public]
        else:
            kwargs[f.name] = _build(spec, values, source)
    try:
        return cls(**kwargs)
    except ParameterError as exc:
        raise ParameterError(f"{source}: {exc}" if source else str(exc)) from None


def to_mapping(obj: Any) -> dict[str, Any]:
    """The flat ``{public name: value}`` mapping of an instance (inverse of from_mapping)."""
    out: dict[str, Any] = {}
    for f, spec in field_specs(type(obj)):
        value = getattr(obj, f.name)
        if isinstance(spec, ParamSpec):
            out[spec.public] = value
        else:
            out.update(to_mapping(value))
    return out
