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

import os
from collections.abc import Mapping
from functools import cache
from pathlib import Path
from typing import Any, Literal

from pydantic import ValidationError, ValidationInfo, field_validator, model_validator

from tramdyn.errors import InputError
from tramdyn.params.reading import (
    YAML_SUFFIXES,
    packaged_names,
    packaged_text,
    read_text,
    yaml_mapping,
)
from tramdyn.params.types import (
    MISSING,
    Damping,
    DampingRatio,
    DocumentedSet,
    DragCoefficient,
    Force,
    FrictionCoefficient,
    Inclination,
    Inertia,
    Length,
    Mass,
    Node,
    Offset,
    Payload,
    PoissonRatio,
    Quantity,
    RotationalDamping,
    RotationalStiffness,
    ShearModulus,
    SpeedCoefficient,
    Stiffness,
    bad,
    did_you_mean,
    expected_units,
    input_error,
    parameter_table,
)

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

_PROFILE_SUFFIXES = (".prr", ".prw", ".csv")


# ----------------------------------------------------------------------------------------------
# the tree (mirrors the YAML files; see docs/vehicle_parameters.md)
# ----------------------------------------------------------------------------------------------
class Profiles(Node):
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
            raise bad(allowed, spec)
        base = (info.context or {}).get("base_folder")
        path = Path(spec).expanduser()
        if not path.is_absolute() and base is not None:
            path = Path(base) / path
        if not path.is_file():
            raise bad(allowed, spec)
        return str(path.resolve())


class Contact(Node):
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
            raise bad(
                f"smaller than the gauge ({self.gauge.value} m)", self.flange_back.value,
                key="flange_back",
            )
        return self


class Carbody(Node):
    """One carbody: tare mass (payload in :class:`LoadCase`), inertias about its centre."""

    mass: Mass
    roll_inertia: Inertia
    pitch_inertia: Inertia
    yaw_inertia: Inertia
    cg_height: Length
    length: Length


class Bogie(Node):
    """Bogie frame (without axles and wheels)."""

    mass: Mass
    roll_inertia: Inertia
    pitch_inertia: Inertia
    yaw_inertia: Inertia
    cg_height: Length


class Axle(Node):
    """Axle body: IRW axle bridge or solid axle, with the wheels' non-rotating parts."""

    mass: Mass
    roll_inertia: Inertia
    yaw_inertia: Inertia


class Wheel(Node):
    """One wheel: its mass with the rotor of its hub motor, its own spin inertia without the
    rotor (the drive set's ``motor.rotor_inertia`` adds to it), and its diametral inertia
    (wheel and rotor, about a diameter through their centre of mass)."""

    mass: Mass
    spin_inertia: Inertia
    diametral_inertia: Inertia


class Bodies(Node):
    carbody_a: Carbody
    carbody_b: Carbody | None = None  #: required when the layout has a module B
    #: the first and the last carbody of the layout (the end modules A, with cab and end
    #: structures); without it they are carbody_a like the middle modules A
    carbody_end: Carbody | None = None
    bogie: Bogie
    axle: Axle
    wheel: Wheel


class Geometry(Node):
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


class SpringDamper(Node):
    """Linear spring-damper in three directions (one element, one side)."""

    kx: Stiffness
    ky: Stiffness
    kz: Stiffness
    cx: Damping
    cy: Damping
    cz: Damping


class AntiRollBar(Node):
    roll_stiffness: RotationalStiffness


class Damper(Node):
    damping: Damping


class TractionRod(Node):
    stiffness: Stiffness
    damping: Damping


class BumpStop(Node):
    """Lateral bump stop bogie-carbody: free play each side, then linear."""

    clearance: Length
    stiffness: Stiffness


class Articulation(Node):
    """Joint between neighbouring carbodies, modelled as a stiff elastic bushing."""

    translational_stiffness: Stiffness
    translational_damping: Damping
    roll_stiffness: RotationalStiffness
    pitch_stiffness: RotationalStiffness
    yaw_stiffness: RotationalStiffness
    roll_damping: RotationalDamping
    pitch_damping: RotationalDamping
    yaw_damping: RotationalDamping


class Suspension(Node):
    primary: SpringDamper
    secondary: SpringDamper
    anti_roll_bar: AntiRollBar
    lateral_damper: Damper
    yaw_damper: Damper
    traction_rod: TractionRod
    bump_stop: BumpStop
    articulation: Articulation


class LoadCase(Node):
    """Payload per carbody, added to the carbody's tare mass."""

    payload_a: Payload
    payload_b: Payload | None = None  #: required when the layout has a module B
    payload_end: Payload | None = None  #: of the end modules; required with carbody_end


class Loads(Node):
    tare: LoadCase
    full: LoadCase


class RunningResistance(Node):
    """Davis running resistance R = a + b V + c V^2 [N]."""

    a: Force
    b: SpeedCoefficient
    c: DragCoefficient


def carbody_keys(layout, has_end: bool) -> tuple[str, ...]:
    """The ``bodies`` key of each module of ``layout`` (front first): ``carbody_end`` for the
    first and the last module when ``has_end`` (a one-module layout is its own end), else
    ``carbody_a`` for a module A and ``carbody_b`` for a module B."""
    modules = [str(m).upper() for m in layout]
    keys = ["carbody_a" if m == "A" else "carbody_b" for m in modules]
    if has_end and keys:
        keys[0] = keys[-1] = "carbody_end"
    return tuple(keys)


class VehicleParameters(DocumentedSet):
    """A checked vehicle parameter set (SI values in the ``.value`` of every leaf)."""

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
            raise bad(allowed, layout)
        text = "".join(m if isinstance(m, str) else "?" for m in modules)
        if (
            not modules
            or any(m not in ("A", "B") for m in modules)
            or modules[0] != "A"
            or modules[-1] != "A"
            or "BB" in text
        ):
            raise bad(allowed, layout)
        return tuple(modules)

    @model_validator(mode="after")
    def _consistent(self) -> VehicleParameters:
        if "B" in self.layout:
            if self.bodies.carbody_b is None:
                raise bad("given when the layout has modules B", MISSING,
                          key="bodies.carbody_b")
            for case in LOAD_CASES:
                if getattr(self.loads, case).payload_b is None:
                    raise bad("given when the layout has modules B", MISSING,
                              key=f"loads.{case}.payload_b")
        has_end = self.bodies.carbody_end is not None
        for case in LOAD_CASES:
            given = getattr(self.loads, case).payload_end is not None
            if given != has_end:
                raise bad("given when bodies.carbody_end is given, and only then",
                          MISSING if has_end else getattr(self.loads, case).payload_end,
                          key=f"loads.{case}.payload_end")
        half_length = self.bodies.carbody_a.length.value / 2.0
        name = "carbody_a"
        if has_end and self.bodies.carbody_end.length.value < self.bodies.carbody_a.length.value:
            half_length, name = self.bodies.carbody_end.length.value / 2.0, "carbody_end"
        if abs(self.geometry.bogie_offset.value) >= half_length:
            raise bad(f"within +-{half_length} m (half the {name} length)",
                      self.geometry.bogie_offset.value, key="geometry.bogie_offset")
        self.check_sources()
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

    # -- access (leaves(), values(): DocumentedSet's) -----------------------------------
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
                raise InputError(key, value, "a parameter key" + did_you_mean(key, known))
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


def _check_load(load: str) -> str:
    if load not in LOAD_CASES:
        raise InputError("vehicle.load", load, " or ".join(LOAD_CASES))
    return load


# ----------------------------------------------------------------------------------------------
# reading
# ----------------------------------------------------------------------------------------------
def vehicle_names() -> list[str]:
    """Names of the packaged parameter sets (``tram35`` first, the default)."""
    # drive-*.yaml are the drive parameter sets (tramdyn.drive.parameters), not vehicles
    return packaged_names(lambda file: not file.startswith("drive-"), DEFAULT_VEHICLE)


def load_vehicle(name_or_path: str | os.PathLike[str] = DEFAULT_VEHICLE) -> VehicleParameters:
    """Read and check a packaged parameter set by name, or a YAML file by path."""
    spec = os.fspath(name_or_path)
    names = vehicle_names()
    if spec in names:
        return _load_packaged(spec)
    if not _looks_like_path(spec):
        raise InputError(
            "vehicle.name", spec,
            f"one of {', '.join(names)} or a path to a YAML file" + did_you_mean(spec, names),
        )
    path = Path(spec).expanduser()
    text = read_text(path, spec, "vehicle file")
    return vehicle_from_mapping(yaml_mapping(text, spec, "vehicle file"), base_folder=path.parent)


@cache
def _load_packaged(name: str) -> VehicleParameters:
    data = yaml_mapping(packaged_text(name), f"{name} (packaged)", "vehicle file")
    return vehicle_from_mapping(data, base_folder=None)


def _looks_like_path(spec: str) -> bool:
    return (
        Path(spec).suffix.lower() in YAML_SUFFIXES
        or os.sep in spec
        or (os.altsep is not None and os.altsep in spec)
        or Path(spec).expanduser().is_file()
    )


def vehicle_from_mapping(
    data: Mapping[str, Any], base_folder: str | os.PathLike[str] | None = None
) -> VehicleParameters:
    """Check a parameter tree (as read from YAML); relative profile paths from ``base_folder``."""
    try:
        return VehicleParameters.model_validate(
            dict(data), context={"base_folder": base_folder}
        )
    except ValidationError as exc:
        raise input_error(exc, VehicleParameters, "vehicle") from None


def _expected_units() -> dict[str, str]:
    """The SI unit of every leaf key of the schema (``bodies.bogie.mass`` -> ``kg``)."""
    return expected_units(VehicleParameters)


if __name__ == "__main__":  # regenerate the tables of docs/vehicle_parameters.md
    import sys

    for _name in sys.argv[1:] or vehicle_names():
        print(f"### {_name}\n")
        print(parameter_table(load_vehicle(_name)))
