"""Leaf types of the parameter sets (vehicle and drive), their checks and their one-line errors.

A parameter set is a tree of mappings whose leaves are ``{value, unit, source}``
(:class:`Quantity`) or, for a word or a flag, ``{value, source}`` (:class:`Setting`). A schema
declares each leaf by its physical kind, ``mass: Mass``: the unit must be exactly the SI text
of the kind (``kg``) and the value in its range (positive). Every kind is defined once, here,
for both :mod:`tramdyn.vehicle.parameters` and :mod:`tramdyn.drive.parameters`; a new kind is
one line, ``leaf(unit, range)``.

A failed check raises a pydantic error of type ``ERROR_TYPE`` (made by :func:`bad`) that
:func:`input_error` turns, with the rest of pydantic's errors (unknown key, missing key, not a
mapping), into one :class:`~tramdyn.errors.InputError` naming the dotted key
(``bodies.bogie.mass``), the value given and what is allowed.
"""

from __future__ import annotations

import difflib
import math
import re
import types
import typing
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import (
    AfterValidator,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    ValidationError,
    field_validator,
)
from pydantic_core import PydanticCustomError

from tramdyn.errors import InputError

#: pydantic error type of the checks of this module (see :func:`bad`)
ERROR_TYPE = "tramdyn_input"
#: a source key, and how a source text starts when it cites one
SOURCE_KEY = re.compile(r"[A-Za-z0-9_\-]+")


def bad(allowed: str, given: object, part: str = "", key: str = "") -> PydanticCustomError:
    """A validation error that :func:`input_error` turns into an InputError.

    ``part`` is appended to the error's location (``unit``, a source key); ``key`` (dotted) is
    appended instead by model-level validators, whose location is their model.
    """
    context = {"allowed": allowed, "given": given, "part": part, "key": key}
    return PydanticCustomError(ERROR_TYPE, "{allowed}", context)


def _source_text(source: Any) -> str:
    if not isinstance(source, str) or not source.strip():
        raise bad(
            "a non-empty text: a key of sources (plus page or table) or 'assumption: ...'",
            source,
        )
    return " ".join(source.split())


# ----------------------------------------------------------------------------------------------
# leaves
# ----------------------------------------------------------------------------------------------
class Quantity(BaseModel):
    """One parameter: an SI value, its unit and where the value comes from."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    value: float
    unit: str
    source: Annotated[str, BeforeValidator(_source_text)]

    @field_validator("value", mode="before")
    @classmethod
    def _number(cls, value: Any) -> float:
        # PyYAML reads 1e8 (no dot, no sign in the exponent) as a string: accept numeric text
        if isinstance(value, bool) or not isinstance(value, int | float | str):
            raise bad("a number", value)
        try:
            number = float(value)
        except ValueError:
            raise bad("a number", value) from None
        if not math.isfinite(number):
            raise bad("a finite number", value)
        return number

    @field_validator("unit", mode="before")
    @classmethod
    def _unit_text(cls, unit: Any) -> str:
        if not isinstance(unit, str):
            raise bad("a unit text such as 'kg' or 'N/m'", unit)
        return unit


class Setting(BaseModel):
    """A non-numeric parameter: a word or a flag, and where the choice comes from."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    value: Any
    source: Annotated[str, BeforeValidator(_source_text)]


@dataclass(frozen=True)
class Range:
    """What values a kind of leaf allows."""

    text: str
    accepts: Callable[[float], bool]


POSITIVE = Range("positive", lambda v: v > 0.0)
NOT_NEGATIVE = Range("zero or positive", lambda v: v >= 0.0)
ANY = Range("a finite number", lambda v: True)
FRICTION = Range("a friction coefficient above 0 and at most 1", lambda v: 0.0 < v <= 1.0)
POISSON = Range("a Poisson ratio above 0 and below 0.5", lambda v: 0.0 < v < 0.5)
DAMPING_RATIO = Range("a damping ratio from 0 to 1", lambda v: 0.0 <= v <= 1.0)
INCLINATION = Range(
    "a rail inclination tangent from 0 to 0.1 (0.025 = 1:40)", lambda v: 0.0 <= v <= 0.1
)
WHOLE_NUMBER = Range(
    "a whole number of at least 1", lambda v: v >= 1 and float(v).is_integer()
)


@dataclass(frozen=True)
class UnitTag:
    """Marks a leaf field with its SI unit (read by :func:`expected_units`)."""

    unit: str


def leaf(unit: str, allowed: Range) -> Any:
    """A Quantity field whose unit must be ``unit`` and whose value must be in ``allowed``."""

    def check(quantity: Quantity) -> Quantity:
        if quantity.unit != unit:
            raise bad(repr(unit), quantity.unit, part="unit")
        if not allowed.accepts(quantity.value):
            raise bad(allowed.text, quantity.value)
        return quantity

    return Annotated[Quantity, AfterValidator(check), UnitTag(unit)]


def choice(words: tuple[str, ...]) -> Any:
    """A Setting field whose value must be one of ``words``."""

    def check(setting: Setting) -> Setting:
        if not isinstance(setting.value, str) or setting.value not in words:
            raise bad(" or ".join(repr(w) for w in words), setting.value)
        return setting

    return Annotated[Setting, AfterValidator(check)]


def flag() -> Any:
    """A Setting field whose value must be true or false."""

    def check(setting: Setting) -> Setting:
        if not isinstance(setting.value, bool):
            raise bad("true or false", setting.value)
        return setting

    return Annotated[Setting, AfterValidator(check)]


# The kinds of leaf, by physical quantity (unit, then the values allowed). Shared by the vehicle
# and the drive sets: a kind means the same in both.
# -- mechanics
Mass = leaf("kg", POSITIVE)
Payload = leaf("kg", NOT_NEGATIVE)
Inertia = leaf("kg m^2", POSITIVE)
Length = leaf("m", POSITIVE)
Offset = leaf("m", ANY)
Speed = leaf("m/s", POSITIVE)
Force = leaf("N", NOT_NEGATIVE)
Torque = leaf("N m", POSITIVE)
Stiffness = leaf("N/m", POSITIVE)
Damping = leaf("N s/m", NOT_NEGATIVE)
RotationalStiffness = leaf("N m/rad", NOT_NEGATIVE)
RotationalDamping = leaf("N m s/rad", NOT_NEGATIVE)
#: N m per rad/s^2: a gain on an angular acceleration, i.e. a (virtual) rotational inertia
InertiaGain = leaf("N m s^2/rad", NOT_NEGATIVE)
AngularSpeed = leaf("rad/s", POSITIVE)
SpeedCoefficient = leaf("N s/m", NOT_NEGATIVE)
DragCoefficient = leaf("N s^2/m^2", NOT_NEGATIVE)
# -- wheel-rail contact
Inclination = leaf("-", INCLINATION)
FrictionCoefficient = leaf("-", FRICTION)
ShearModulus = leaf("Pa", POSITIVE)
PoissonRatio = leaf("-", POISSON)
DampingRatio = leaf("-", DAMPING_RATIO)
# -- electrical machine and control
Resistance = leaf("ohm", POSITIVE)
Inductance = leaf("H", POSITIVE)
MagnetFlux = leaf("Wb", POSITIVE)
PolePairs = leaf("-", WHOLE_NUMBER)
Power = leaf("W", POSITIVE)
Current = leaf("A", POSITIVE)
Voltage = leaf("V", POSITIVE)
PositiveFactor = leaf("-", POSITIVE)
TimePositive = leaf("s", POSITIVE)
TimeNotNegative = leaf("s", NOT_NEGATIVE)
Rate = leaf("1/s", POSITIVE)
RateNotNegative = leaf("1/s", NOT_NEGATIVE)


# ----------------------------------------------------------------------------------------------
# nodes of the tree
# ----------------------------------------------------------------------------------------------
class Node(BaseModel):
    """A mapping of the tree: known keys only, frozen once checked."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class DocumentedSet(Node):
    """A parameter set's head: name, description and the documents its sources cite (the
    first keys of every set)."""

    name: str
    description: str
    sources: dict[str, str]

    @field_validator("name", "description", mode="before")
    @classmethod
    def _text(cls, text: Any) -> str:
        if not isinstance(text, str) or not text.strip():
            raise bad("a non-empty text", text)
        return " ".join(text.split())

    @field_validator("sources", mode="before")
    @classmethod
    def _sources(cls, sources: Any) -> dict[str, str]:
        if not isinstance(sources, Mapping):
            raise bad("a mapping of source keys to document references", sources)
        for key, text in sources.items():
            if not isinstance(key, str) or not SOURCE_KEY.fullmatch(key):
                raise bad("a key of letters, digits, '_' or '-'", key, part=str(key))
            if not isinstance(text, str) or not text.strip():
                raise bad("a non-empty document reference", text, part=str(key))
        return {key: " ".join(text.split()) for key, text in sources.items()}

    def leaves(self) -> dict[str, Quantity | Setting]:
        """Every parameter by dotted key (``bodies.bogie.mass``), in file order."""
        return collect_leaves(self)

    def values(self) -> dict[str, Any]:
        """Every parameter's value (SI for the quantities) by dotted key."""
        return {key: parameter.value for key, parameter in self.leaves().items()}

    def check_sources(self) -> None:
        """Every leaf's source cites a key of ``sources`` or says ``assumption: ...``."""
        for key, parameter in self.leaves().items():
            check_source(key, parameter.source, self.sources)


def collect_leaves(node: BaseModel, prefix: str = "") -> dict[str, Quantity | Setting]:
    """The leaves below ``node`` by dotted key, in field order."""
    out: dict[str, Quantity | Setting] = {}
    for name in type(node).model_fields:
        child = getattr(node, name)
        key = f"{prefix}{name}"
        if isinstance(child, Quantity | Setting):
            out[key] = child
        elif isinstance(child, BaseModel):
            out.update(collect_leaves(child, key + "."))
    return out


def check_source(key: str, source: str, sources: Mapping[str, str]) -> None:
    """Refuse a source that neither starts with a key of ``sources`` nor gives a reasoning."""
    if source.startswith("assumption:"):
        if source[len("assumption:"):].strip():
            return
    else:
        match = SOURCE_KEY.match(source)
        if match and match.group(0) in sources:
            return
    known = ", ".join(sources) or "(none)"
    raise bad(
        f"'assumption: <reasoning>' or start with a key of sources ({known})", source,
        key=f"{key}.source",
    )


def expected_units(root: type[BaseModel]) -> dict[str, str]:
    """The SI unit of every leaf key of the schema ``root`` (``bodies.bogie.mass`` -> ``kg``)."""
    out: dict[str, str] = {}

    def walk(model: type[BaseModel], prefix: str) -> None:
        for name, field in model.model_fields.items():
            tags = [m for m in field.metadata if isinstance(m, UnitTag)]
            for arg in typing.get_args(field.annotation):  # Optional[Annotated[...]]
                tags += [m for m in typing.get_args(arg)[1:] if isinstance(m, UnitTag)]
            if tags:
                out[prefix + name] = tags[0].unit
                continue
            child = _model_of(field.annotation)
            if child is not None:
                walk(child, f"{prefix}{name}.")

    walk(root, "")
    return out


# ----------------------------------------------------------------------------------------------
# one-line errors
# ----------------------------------------------------------------------------------------------
class _Missing:
    def __str__(self) -> str:
        return "(missing)"


#: the value an error shows for a key that is not given
MISSING = _Missing()


def input_error(exc: ValidationError, root: type[BaseModel], name: str) -> InputError:
    """The first problem of a pydantic ValidationError of the schema ``root`` as an InputError
    with a dotted key (``name``, e.g. "vehicle", for a problem of the whole tree)."""
    errors = exc.errors(include_url=False)
    # a mistyped key gives both "unknown key" and "missing key": report the unknown one
    error = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    loc = [str(part) for part in error["loc"]]
    context = error.get("ctx") or {}
    kind = error["type"]
    if kind == ERROR_TYPE:
        if context.get("key"):
            loc = loc + [context["key"]]
        elif context.get("part"):
            loc = loc + [context["part"]]
        elif loc and loc[-1] == "value":
            loc = loc[:-1]  # a bad value names its parameter: bodies.bogie.mass
        return InputError(".".join(loc) or name, context.get("given"), context["allowed"])
    field = ".".join(loc) or name
    if kind == "extra_forbidden":
        known = _known_keys(root, loc[:-1])
        hint = did_you_mean(loc[-1], known) or f" ({', '.join(known)})"
        return InputError(field, error["input"], "a known key" + hint)
    if kind == "missing":
        return InputError(field, MISSING, "given (a required key)")
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        known = _known_keys(root, loc)
        return InputError(field, error["input"], f"a mapping with the keys {', '.join(known)}")
    if kind == "literal_error":
        return InputError(field, error["input"], f"one of {context.get('expected', '')}")
    return InputError(field, error.get("input"), error["msg"][0].lower() + error["msg"][1:])


def did_you_mean(word: str, known: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest of ``known``, or nothing."""
    close = difflib.get_close_matches(word, list(known), n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _known_keys(root: type[BaseModel], loc: list[str]) -> list[str]:
    """The field names of the model at ``loc`` (a path of field names from ``root``)."""
    model: type[BaseModel] | None = root
    for part in loc:
        field = model.model_fields.get(part) if model else None
        model = _model_of(field.annotation) if field else None
        if model is None:
            return []
    return list(model.model_fields) if model else []


def _model_of(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    if typing.get_origin(annotation) in (typing.Union, types.UnionType, Annotated):
        for arg in typing.get_args(annotation):
            model = _model_of(arg)
            if model is not None:
                return model
    return None


# ----------------------------------------------------------------------------------------------
# documentation
# ----------------------------------------------------------------------------------------------
def parameter_table(parameters: DocumentedSet) -> str:
    """A markdown table of every parameter: key, value, unit, source (for the docs)."""
    lines = ["| key | value | unit | source |", "|---|---|---|---|"]
    for key, parameter in parameters.leaves().items():
        source = parameter.source.replace("|", "/")
        if isinstance(parameter, Quantity):
            lines.append(f"| `{key}` | {parameter.value:.6g} | {parameter.unit} | {source} |")
        else:
            lines.append(f"| `{key}` | {parameter.value} | | {source} |")
    return "\n".join(lines) + "\n"
