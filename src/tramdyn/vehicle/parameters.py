"""Vehicle parameter sets: YAML files with a unit and a source for every value, and their loader.

A parameter set (``src/tramdyn/params/<name>.yaml``, layout in docs/vehicle_parameters.md) is a
tree whose leaves are ``{value, unit, source}``. :func:`load_vehicle` reads a packaged set by
name (``"tram35"``, ``"module-a"``) or any YAML file by path, checks it and returns frozen
pydantic models; ``.value`` of a leaf is the SI float the model uses.

Checks: every key known (an unknown key is refused with the closest known one), every unit
exactly the SI string of its key, every value finite and in range (masses, inertias, lengths
and spring stiffnesses positive, damping and payload not negative, ...), every source naming a
document of ``sources:`` or saying ``assumption: <reasoning>``, and a layout of modules ``A``
(carbody on a bogie) and ``B`` (carbody suspended between two A) that starts and ends with A
and never has two B side by side. A bad file gives one :class:`~tramdyn.errors.InputError`
naming the dotted key (``bodies.bogie.mass``), the value and what is allowed.

Static loads (:meth:`VehicleParameters.bogie_loads`, :meth:`~VehicleParameters.axle_loads`)
follow the module structure: each A carbody rests on its own bogie, each B carbody half on each
neighbouring A; a bogie's two axles share its load equally (carbody load at the bogie centre).
"""

from __future__ import annotations

import difflib
import math
import os
import re
import types
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

import yaml
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    ValidationError,
    ValidationInfo,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from tramdyn.errors import InputError

__all__ = [
    "DEFAULT_VEHICLE",
    "GRAVITY",
    "LOAD_CASES",
    "Quantity",
    "VehicleParameters",
    "load_vehicle",
    "parameter_table",
    "vehicle_from_mapping",
    "vehicle_names",
]

#: [m/s^2] standard gravity, used for weights and axle loads
GRAVITY = 9.80665
#: the reference tram (issue 5 contract)
DEFAULT_VEHICLE = "tram35"
#: load cases every parameter set defines
LOAD_CASES = ("tare", "full")

_PARAMS_PACKAGE = "tramdyn"
_PARAMS_FOLDER = "params"
_YAML_SUFFIXES = (".yaml", ".yml")
_PROFILE_SUFFIXES = (".prr", ".prw", ".csv")
_ERROR_TYPE = "tramdyn_input"


# ----------------------------------------------------------------------------------------------
# leaves
# ----------------------------------------------------------------------------------------------
def _bad(allowed: str, given: object, part: str = "", key: str = "") -> PydanticCustomError:
    """A validation error that :func:`_input_error` turns into an InputError.

    ``part`` is appended to the error's location (``unit``, ``source``); ``key`` (dotted) is
    appended instead by model-level validators, whose location is their model.
    """
    context = {"allowed": allowed, "given": given, "part": part, "key": key}
    return PydanticCustomError(_ERROR_TYPE, "{allowed}", context)


class Quantity(BaseModel):
    """One parameter: an SI value, its unit and where the value comes from."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    value: float
    unit: str
    source: str

    @field_validator("value", mode="before")
    @classmethod
    def _number(cls, value: Any) -> float:
        # PyYAML reads 1e8 (no dot, no sign in the exponent) as a string: accept numeric text
        if isinstance(value, bool) or not isinstance(value, int | float | str):
            raise _bad("a number", value)
        try:
            number = float(value)
        except ValueError:
            raise _bad("a number", value) from None
        if not math.isfinite(number):
            raise _bad("a finite number", value)
        return number

    @field_validator("unit", mode="before")
    @classmethod
    def _unit_text(cls, unit: Any) -> str:
        if not isinstance(unit, str):
            raise _bad("a unit text such as 'kg' or 'N/m'", unit)
        return unit

    @field_validator("source", mode="before")
    @classmethod
    def _source_text(cls, source: Any) -> str:
        if not isinstance(source, str) or not source.strip():
            raise _bad(
                "a non-empty text: a key of sources (plus page or table) or 'assumption: ...'",
                source,
            )
        return " ".join(source.split())


@dataclass(frozen=True)
class _Range:
    """What values a kind of leaf allows."""

    text: str
    accepts: Callable[[float], bool]


_POSITIVE = _Range("positive", lambda v: v > 0.0)
_NOT_NEGATIVE = _Range("zero or positive", lambda v: v >= 0.0)
_ANY = _Range("a finite number", lambda v: True)
_FRICTION = _Range("a friction coefficient above 0 and at most 1", lambda v: 0.0 < v <= 1.0)
_POISSON = _Range("a Poisson ratio above 0 and below 0.5", lambda v: 0.0 < v < 0.5)
_DAMPING_RATIO = _Range("a damping ratio from 0 to 1", lambda v: 0.0 <= v <= 1.0)
_INCLINATION = _Range(
    "a rail inclination tangent from 0 to 0.1 (0.025 = 1:40)", lambda v: 0.0 <= v <= 0.1
)


def _leaf(unit: str, allowed: _Range) -> Any:
    """A Quantity field whose unit must be ``unit`` and whose value must be in ``allowed``."""

    def check(quantity: Quantity) -> Quantity:
        if quantity.unit != unit:
            raise _bad(repr(unit), quantity.unit, part="unit")
        if not allowed.accepts(quantity.value):
            raise _bad(allowed.text, quantity.value)
        return quantity

    return Annotated[Quantity, AfterValidator(check), _UnitTag(unit)]


@dataclass(frozen=True)
class _UnitTag:
    """Marks a leaf field with its SI unit (read by :func:`_expected_units`)."""

    unit: str


Mass = _leaf("kg", _POSITIVE)
Payload = _leaf("kg", _NOT_NEGATIVE)
Inertia = _leaf("kg m^2", _POSITIVE)
Length = _leaf("m", _POSITIVE)
Offset = _leaf("m", _ANY)
Inclination = _leaf("-", _INCLINATION)
FrictionCoefficient = _leaf("-", _FRICTION)
ShearModulus = _leaf("Pa", _POSITIVE)
PoissonRatio = _leaf("-", _POISSON)
DampingRatio = _leaf("-", _DAMPING_RATIO)
Stiffness = _leaf("N/m", _POSITIVE)
Damping = _leaf("N s/m", _NOT_NEGATIVE)
RotationalStiffness = _leaf("N m/rad", _NOT_NEGATIVE)
RotationalDamping = _leaf("N m s/rad", _NOT_NEGATIVE)
Force = _leaf("N", _NOT_NEGATIVE)
SpeedCoefficient = _leaf("N s/m", _NOT_NEGATIVE)
DragCoefficient = _leaf("N s^2/m^2", _NOT_NEGATIVE)


class _Node(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


# ----------------------------------------------------------------------------------------------
# the tree (mirrors the YAML files; see docs/vehicle_parameters.md)
# ----------------------------------------------------------------------------------------------
class Profiles(_Node):
    """Names for :func:`tramdyn.profiles.library.load_profile` (or profile file paths)."""

    wheel: str
    rail: str

    @field_validator("wheel", "rail", mode="before")
    @classmethod
    def _profile(cls, spec: Any, info: ValidationInfo) -> str:
        from tramdyn.profiles.library import profile_names

        kind = "wheel" if info.field_name == "wheel" else "rail"
        names = profile_names(kind)
        if isinstance(spec, str) and spec in names:
            return spec
        allowed = f"a built-in {kind} profile ({', '.join(names)}) or an existing profile file"
        if not isinstance(spec, str) or Path(spec).suffix.lower() not in _PROFILE_SUFFIXES:
            raise _bad(allowed, spec)
        base = (info.context or {}).get("base_folder")
        path = Path(spec).expanduser()
        if not path.is_absolute() and base is not None:
            path = Path(base) / path
        if not path.is_file():
            raise _bad(allowed, spec)
        return str(path.resolve())


class Contact(_Node):
    """Wheel-rail set-up (as :class:`tramdyn.profiles.library.WheelRailSetup`) and materials."""

    gauge: Length
    gauge_height: Length
    flange_back: Length
    inclination: Inclination
    nominal_radius: Length
    friction: FrictionCoefficient
    shear_modulus: ShearModulus
    poisson: PoissonRatio
    #: of each patch's linearised Hertz spring (tramdyn.contact.normal.damped_normal_force)
    damping_ratio: DampingRatio

    @model_validator(mode="after")
    def _wheels_fit(self) -> Contact:
        if not self.flange_back.value < self.gauge.value:
            raise _bad(
                f"smaller than the gauge ({self.gauge.value} m)", self.flange_back.value,
                key="flange_back",
            )
        return self


class Carbody(_Node):
    """One carbody: tare mass (payload in :class:`LoadCase`), inertias about its centre."""

    mass: Mass
    roll_inertia: Inertia
    pitch_inertia: Inertia
    yaw_inertia: Inertia
    cg_height: Length
    length: Length


class Bogie(_Node):
    """Bogie frame (without axles and wheels)."""

    mass: Mass
    roll_inertia: Inertia
    pitch_inertia: Inertia
    yaw_inertia: Inertia
    cg_height: Length


class Axle(_Node):
    """Axle body: IRW axle bridge or solid axle, with the wheels' non-rotating parts."""

    mass: Mass
    roll_inertia: Inertia
    yaw_inertia: Inertia


class Wheel(_Node):
    """One wheel: its mass with the rotor of its hub motor, its own spin inertia without the
    rotor (the drive set's ``motor.rotor_inertia`` adds to it), and its diametral inertia
    (wheel and rotor, about a diameter through their centre of mass)."""

    mass: Mass
    spin_inertia: Inertia
    diametral_inertia: Inertia


class Bodies(_Node):
    carbody_a: Carbody
    carbody_b: Carbody | None = None  #: required when the layout has a module B
    #: the first and the last carbody of the layout (the end modules A, with cab and end
    #: structures); without it they are carbody_a like the middle modules A
    carbody_end: Carbody | None = None
    bogie: Bogie
    axle: Axle
    wheel: Wheel


class Geometry(_Node):
    wheelbase: Length
    bogie_offset: Offset  #: x of the bogie centre from the carbody_a centre, + forward
    #: lateral distance from the axle centre to each wheel's centre of mass
    wheel_semi_spacing: Length
    primary_semi_spacing: Length
    secondary_semi_spacing: Length
    #: the two secondary springs of a side stand at ±this along the bogie (carbody pitch)
    secondary_longitudinal_semi_spacing: Length
    secondary_height: Length
    articulation_height: Length
    yaw_damper_semi_spacing: Length


class SpringDamper(_Node):
    """Linear spring-damper in three directions (one element, one side)."""

    kx: Stiffness
    ky: Stiffness
    kz: Stiffness
    cx: Damping
    cy: Damping
    cz: Damping


class AntiRollBar(_Node):
    roll_stiffness: RotationalStiffness


class Damper(_Node):
    damping: Damping


class TractionRod(_Node):
    stiffness: Stiffness
    damping: Damping


class BumpStop(_Node):
    """Lateral bump stop bogie-carbody: free play each side, then linear."""

    clearance: Length
    stiffness: Stiffness


class Articulation(_Node):
    """Joint between neighbouring carbodies, modelled as a stiff elastic bushing."""

    translational_stiffness: Stiffness
    translational_damping: Damping
    roll_stiffness: RotationalStiffness
    pitch_stiffness: RotationalStiffness
    yaw_stiffness: RotationalStiffness
    roll_damping: RotationalDamping
    pitch_damping: RotationalDamping
    yaw_damping: RotationalDamping


class Suspension(_Node):
    primary: SpringDamper
    secondary: SpringDamper
    anti_roll_bar: AntiRollBar
    lateral_damper: Damper
    yaw_damper: Damper
    traction_rod: TractionRod
    bump_stop: BumpStop
    articulation: Articulation


class LoadCase(_Node):
    """Payload per carbody, added to the carbody's tare mass."""

    payload_a: Payload
    payload_b: Payload | None = None  #: required when the layout has a module B
    payload_end: Payload | None = None  #: of the end modules; required with carbody_end


class Loads(_Node):
    tare: LoadCase
    full: LoadCase


class RunningResistance(_Node):
    """Davis running resistance R = a + b V + c V^2 [N]."""

    a: Force
    b: SpeedCoefficient
    c: DragCoefficient


_SOURCE_KEY = re.compile(r"[A-Za-z0-9_\-]+")


class _DocumentedSet(_Node):
    """A parameter set's head: name, description and the documents its sources cite
    (shared by the vehicle and the drive sets)."""

    @field_validator("name", "description", mode="before", check_fields=False)
    @classmethod
    def _text(cls, text: Any) -> str:
        if not isinstance(text, str) or not text.strip():
            raise _bad("a non-empty text", text)
        return " ".join(text.split())

    @field_validator("sources", mode="before", check_fields=False)
    @classmethod
    def _sources(cls, sources: Any) -> dict[str, str]:
        if not isinstance(sources, Mapping):
            raise _bad("a mapping of source keys to document references", sources)
        for key, text in sources.items():
            if not isinstance(key, str) or not _SOURCE_KEY.fullmatch(key):
                raise _bad("a key of letters, digits, '_' or '-'", key, part=str(key))
            if not isinstance(text, str) or not text.strip():
                raise _bad("a non-empty document reference", text, part=str(key))
        return {key: " ".join(text.split()) for key, text in sources.items()}


def carbody_keys(layout, has_end: bool) -> tuple[str, ...]:
    """The ``bodies`` key of each module of ``layout`` (front first): ``carbody_end`` for the
    first and the last module when ``has_end`` (a one-module layout is its own end), else
    ``carbody_a`` for a module A and ``carbody_b`` for a module B."""
    modules = [str(m).upper() for m in layout]
    keys = ["carbody_a" if m == "A" else "carbody_b" for m in modules]
    if has_end and keys:
        keys[0] = keys[-1] = "carbody_end"
    return tuple(keys)


class VehicleParameters(_DocumentedSet):
    """A checked vehicle parameter set (SI values in the ``.value`` of every leaf)."""

    name: str
    description: str
    sources: dict[str, str]
    layout: tuple[Literal["A", "B"], ...]
    axles: Literal["solid", "irw"]
    profiles: Profiles
    contact: Contact
    bodies: Bodies
    geometry: Geometry
    suspension: Suspension
    loads: Loads
    running_resistance: RunningResistance

    # -- checks ----------------------------------------------------------------------------
    @field_validator("layout", mode="before")
    @classmethod
    def _layout(cls, layout: Any) -> tuple[str, ...]:
        allowed = (
            "a list of modules A and B (e.g. [A, B, A]) that starts and ends with A and never "
            "has two B side by side"
        )
        if isinstance(layout, str):
            modules = list(layout)  # compact form "ABABABA"
        elif isinstance(layout, list | tuple):
            modules = list(layout)
        else:
            raise _bad(allowed, layout)
        text = "".join(m if isinstance(m, str) else "?" for m in modules)
        if (
            not modules
            or any(m not in ("A", "B") for m in modules)
            or modules[0] != "A"
            or modules[-1] != "A"
            or "BB" in text
        ):
            raise _bad(allowed, layout)
        return tuple(modules)

    @model_validator(mode="after")
    def _consistent(self) -> VehicleParameters:
        if "B" in self.layout:
            if self.bodies.carbody_b is None:
                raise _bad("given when the layout has modules B", _MISSING,
                           key="bodies.carbody_b")
            for case in LOAD_CASES:
                if getattr(self.loads, case).payload_b is None:
                    raise _bad("given when the layout has modules B", _MISSING,
                               key=f"loads.{case}.payload_b")
        has_end = self.bodies.carbody_end is not None
        for case in LOAD_CASES:
            given = getattr(self.loads, case).payload_end is not None
            if given != has_end:
                raise _bad("given when bodies.carbody_end is given, and only then",
                           _MISSING if has_end else getattr(self.loads, case).payload_end,
                           key=f"loads.{case}.payload_end")
        half_length = self.bodies.carbody_a.length.value / 2.0
        name = "carbody_a"
        if has_end and self.bodies.carbody_end.length.value < self.bodies.carbody_a.length.value:
            half_length, name = self.bodies.carbody_end.length.value / 2.0, "carbody_end"
        if abs(self.geometry.bogie_offset.value) >= half_length:
            raise _bad(f"within +-{half_length} m (half the {name} length)",
                       self.geometry.bogie_offset.value, key="geometry.bogie_offset")
        for key, quantity in self.leaves().items():
            _check_source(key, quantity.source, self.sources)
        return self

    # -- structure -------------------------------------------------------------------------
    @property
    def n_carbodies(self) -> int:
        return len(self.layout)

    @property
    def n_bogies(self) -> int:
        return self.layout.count("A")

    @property
    def n_axles(self) -> int:
        return 2 * self.n_bogies

    @property
    def n_wheels(self) -> int:
        return 4 * self.n_bogies

    @property
    def length(self) -> float:
        """[m] sum of the carbody lengths (each includes its share of the joints)."""
        return sum(body.length.value for body in self.carbodies())

    @property
    def carbody_keys(self) -> tuple[str, ...]:
        """The ``bodies`` key of each carbody in layout order: ``carbody_end`` for the first
        and the last when the set has it, else ``carbody_a`` / ``carbody_b``."""
        return carbody_keys(self.layout, self.bodies.carbody_end is not None)

    def carbodies(self) -> tuple[Carbody, ...]:
        """The carbody parameters in layout order, front first."""
        bodies = tuple(getattr(self.bodies, key) for key in self.carbody_keys)
        assert all(body is not None for body in bodies)  # guaranteed by _consistent
        return bodies

    @property
    def running_gear_mass(self) -> float:
        """[kg] one bogie with its two axles and four wheels."""
        b = self.bodies
        return b.bogie.mass.value + 2.0 * b.axle.mass.value + 4.0 * b.wheel.mass.value

    # -- masses and static loads -----------------------------------------------------------
    def payloads(self, load: str) -> tuple[float, ...]:
        """[kg] payload of each carbody in layout order for ``load`` (tare | full)."""
        case = getattr(self.loads, _check_load(load))
        return tuple(
            getattr(case, key.replace("carbody_", "payload_")).value for key in self.carbody_keys
        )

    def carbody_masses(self, load: str) -> tuple[float, ...]:
        """[kg] carbody mass plus payload, each carbody in layout order."""
        payloads = self.payloads(load)
        return tuple(body.mass.value + p for body, p in zip(self.carbodies(), payloads,
                                                                strict=True))

    def total_mass(self, load: str) -> float:
        """[kg] whole vehicle for ``load``: carbodies, payload, bogies, axles, wheels."""
        return sum(self.carbody_masses(load)) + self.n_bogies * self.running_gear_mass

    def bogie_loads(self, load: str) -> tuple[float, ...]:
        """[N] static weight each bogie puts on the rails, front bogie first.

        An A carbody rests on its own bogie, a B carbody half on each neighbouring A.
        """
        masses = self.carbody_masses(load)
        loads = []
        for i, kind in enumerate(self.layout):
            if kind != "A":
                continue
            mass = masses[i] + self.running_gear_mass
            for j in (i - 1, i + 1):
                if 0 <= j < self.n_carbodies and self.layout[j] == "B":
                    mass += 0.5 * masses[j]
            loads.append(mass * GRAVITY)
        return tuple(loads)

    def axle_loads(self, load: str) -> tuple[float, ...]:
        """[N] static load of each axle (B1A1, B1A2, B2A1, ...): half its bogie's load."""
        return tuple(q for bogie in self.bogie_loads(load) for q in (0.5 * bogie, 0.5 * bogie))

    def mean_axle_load(self, load: str) -> float:
        """[N] vehicle weight over the number of axles."""
        return self.total_mass(load) * GRAVITY / self.n_axles

    # -- access ----------------------------------------------------------------------------
    def leaves(self) -> dict[str, Quantity]:
        """Every parameter by dotted key (``bodies.bogie.mass``), in file order."""
        out: dict[str, Quantity] = {}
        _collect(self, "", out)
        return out

    def values(self) -> dict[str, float]:
        """Every parameter's SI value by dotted key."""
        return {key: q.value for key, q in self.leaves().items()}

    def with_values(self, overrides: Mapping[str, Any]) -> VehicleParameters:
        """A checked copy with some leaf values replaced (dotted keys, SI values).

        Keys are those of :meth:`leaves` (quantities: the unit stays, the source says the value
        was overridden) or the set's plain settings ``profiles.wheel``, ``profiles.rail`` and
        ``axles`` (profile names or files, ``solid`` / ``irw``). Unknown keys and bad values
        raise InputError naming the key.
        """
        leaves = self.leaves()
        settings = ("profiles.wheel", "profiles.rail", "axles")
        data = self.model_dump(mode="python", exclude_none=True)
        for key, value in overrides.items():
            if key not in leaves and key not in settings:
                known = [*leaves, *settings]
                raise InputError(key, value, "a parameter key" + _did_you_mean(key, known))
            node = data
            *parents, last = key.split(".")
            for part in parents:
                node = node[part]
            if key in settings:
                node[last] = value
                continue
            node[last] = {
                "value": value,
                "unit": leaves[key].unit,
                "source": f"assumption: overridden by the user (file value {leaves[key].value})",
            }
        return vehicle_from_mapping(data)

    def wheel_rail_setup(self):
        """The contact set-up as :class:`tramdyn.profiles.library.WheelRailSetup`."""
        from tramdyn.profiles.library import WheelRailSetup

        c = self.contact
        return WheelRailSetup(
            gauge=c.gauge.value, gauge_height=c.gauge_height.value,
            flange_back_distance=c.flange_back.value, inclination=c.inclination.value,
            nominal_radius=c.nominal_radius.value,
        )


def _collect(node: BaseModel, prefix: str, out: dict[str, Quantity]) -> None:
    for name in type(node).model_fields:
        child = getattr(node, name)
        key = f"{prefix}{name}"
        if isinstance(child, Quantity):
            out[key] = child
        elif isinstance(child, BaseModel):
            _collect(child, key + ".", out)


def _check_source(key: str, source: str, sources: Mapping[str, str]) -> None:
    if source.startswith("assumption:"):
        if source[len("assumption:"):].strip():
            return
    else:
        match = _SOURCE_KEY.match(source)
        if match and match.group(0) in sources:
            return
    known = ", ".join(sources) or "(none)"
    raise _bad(
        f"'assumption: <reasoning>' or start with a key of sources ({known})", source,
        key=f"{key}.source",
    )


def _check_load(load: str) -> str:
    if load not in LOAD_CASES:
        raise InputError("vehicle.load", load, " or ".join(LOAD_CASES))
    return load


# ----------------------------------------------------------------------------------------------
# reading
# ----------------------------------------------------------------------------------------------
def vehicle_names() -> list[str]:
    """Names of the packaged parameter sets (``tram35`` first, the default)."""
    names = sorted(
        Path(entry.name).stem
        for entry in _params_folder().iterdir()
        # drive-*.yaml are the drive parameter sets (tramdyn.drive.parameters), not vehicles
        if entry.name.endswith(_YAML_SUFFIXES) and not entry.name.startswith("drive-")
    )
    return sorted(names, key=lambda n: n != DEFAULT_VEHICLE)


def _params_folder():
    return resources.files(_PARAMS_PACKAGE) / _PARAMS_FOLDER


def load_vehicle(name_or_path: str | os.PathLike[str] = DEFAULT_VEHICLE) -> VehicleParameters:
    """Read and check a packaged parameter set by name, or a YAML file by path."""
    spec = os.fspath(name_or_path)
    names = vehicle_names()
    if spec in names:
        return _load_packaged(spec)
    if not _looks_like_path(spec):
        raise InputError(
            "vehicle.name", spec,
            f"one of {', '.join(names)} or a path to a YAML file" + _did_you_mean(spec, names),
        )
    path = Path(spec).expanduser()
    if not path.is_file():
        raise InputError("vehicle file", spec, "an existing file")
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError("vehicle file", spec, f"a readable UTF-8 text file ({exc})") from None
    return _from_text(text, origin=spec, base_folder=path.parent)


@cache
def _load_packaged(name: str) -> VehicleParameters:
    entry = next(
        e for e in _params_folder().iterdir()
        if e.name in (name + s for s in _YAML_SUFFIXES)
    )
    return _from_text(entry.read_text(encoding="utf-8"), origin=f"{name} (packaged)",
                      base_folder=None)


def _looks_like_path(spec: str) -> bool:
    return (
        Path(spec).suffix.lower() in _YAML_SUFFIXES
        or os.sep in spec
        or (os.altsep is not None and os.altsep in spec)
        or Path(spec).expanduser().is_file()
    )


def _from_text(text: str, origin: str, base_folder: Path | None) -> VehicleParameters:
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise InputError("vehicle file", origin, f"valid YAML ({_yaml_problem(exc)})") from None
    if not isinstance(data, dict):
        raise InputError(
            "vehicle file", origin,
            f"a YAML mapping of parameter names to values (it holds {_kind(data)})",
        )
    return vehicle_from_mapping(data, base_folder=base_folder)


def _yaml_problem(exc: yaml.YAMLError) -> str:
    problem = getattr(exc, "problem", None) or str(exc)
    mark = getattr(exc, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return " ".join(problem.split()) + where


def _kind(data: object) -> str:
    if data is None:
        return "nothing"
    return {list: "a list", str: "a text"}.get(type(data), f"a {type(data).__name__}")


def vehicle_from_mapping(
    data: Mapping[str, Any], base_folder: str | os.PathLike[str] | None = None
) -> VehicleParameters:
    """Check a parameter tree (as read from YAML); relative profile paths from ``base_folder``."""
    try:
        return VehicleParameters.model_validate(
            dict(data), context={"base_folder": base_folder}
        )
    except ValidationError as exc:
        raise _input_error(exc) from None


# ----------------------------------------------------------------------------------------------
# one-line errors
# ----------------------------------------------------------------------------------------------
def _input_error(exc: ValidationError) -> InputError:
    """The first problem of a pydantic ValidationError as an InputError with a dotted key."""
    errors = exc.errors(include_url=False)
    # a mistyped key gives both "unknown key" and "missing key": report the unknown one
    error = next((e for e in errors if e["type"] == "extra_forbidden"), errors[0])
    loc = [str(part) for part in error["loc"]]
    context = error.get("ctx") or {}
    kind = error["type"]
    if kind == _ERROR_TYPE:
        if context.get("key"):
            loc = loc + [context["key"]]
        elif context.get("part"):
            loc = loc + [context["part"]]
        elif loc and loc[-1] == "value":
            loc = loc[:-1]  # a bad value names its parameter: bodies.bogie.mass
        return InputError(".".join(loc) or "vehicle", context.get("given"), context["allowed"])
    field = ".".join(loc) or "vehicle"
    if kind == "extra_forbidden":
        known = _known_keys(loc[:-1])
        hint = _did_you_mean(loc[-1], known) or f" ({', '.join(known)})"
        return InputError(field, error["input"], "a known key" + hint)
    if kind == "missing":
        return InputError(field, _MISSING, "given (a required key)")
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        known = _known_keys(loc)
        return InputError(field, error["input"], f"a mapping with the keys {', '.join(known)}")
    if kind == "literal_error":
        return InputError(field, error["input"], f"one of {context.get('expected', '')}")
    return InputError(field, error.get("input"), error["msg"][0].lower() + error["msg"][1:])


class _Missing:
    def __str__(self) -> str:
        return "(missing)"


_MISSING = _Missing()


def _did_you_mean(word: str, known: typing.Iterable[str]) -> str:
    close = difflib.get_close_matches(word, list(known), n=1, cutoff=0.5)
    return f" (did you mean '{close[0]}'?)" if close else ""


def _known_keys(loc: list[str]) -> list[str]:
    """The field names of the model at ``loc`` (a path of field names from the root)."""
    model: type[BaseModel] | None = VehicleParameters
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


def _expected_units() -> dict[str, str]:
    """The SI unit of every leaf key of the schema (``bodies.bogie.mass`` -> ``kg``)."""
    out: dict[str, str] = {}

    def walk(model: type[BaseModel], prefix: str) -> None:
        for name, field in model.model_fields.items():
            tags = [m for m in field.metadata if isinstance(m, _UnitTag)]
            for arg in typing.get_args(field.annotation):  # Optional[Annotated[...]]
                tags += [m for m in typing.get_args(arg)[1:] if isinstance(m, _UnitTag)]
            if tags:
                out[prefix + name] = tags[0].unit
                continue
            child = _model_of(field.annotation)
            if child is not None:
                walk(child, f"{prefix}{name}.")

    walk(VehicleParameters, "")
    return out


# ----------------------------------------------------------------------------------------------
# documentation
# ----------------------------------------------------------------------------------------------
def parameter_table(vehicle: VehicleParameters) -> str:
    """A markdown table of every parameter: key, value, unit, source (for the docs)."""
    lines = ["| key | value | unit | source |", "|---|---|---|---|"]
    for key, q in vehicle.leaves().items():
        source = q.source.replace("|", "/")
        lines.append(f"| `{key}` | {q.value:.6g} | {q.unit} | {source} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":  # regenerate the tables of docs/vehicle_parameters.md
    import sys

    for _name in sys.argv[1:] or vehicle_names():
        print(f"### {_name}\n")
        print(parameter_table(load_vehicle(_name)))
