"""Scenario files: what to run (vehicle, track, speed, drive, solver), validated with pydantic.

A scenario is YAML; built-in presets live in ``tramdyn/scenarios/presets/``. Users change one key
with ``--set dotted.key=value`` (the value is parsed as YAML) without copying a file. Every
error names the dotted key, the value and what is allowed, on one line.
"""

from __future__ import annotations

import copy
import difflib
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from tramdyn.errors import InputError
from tramdyn.params.reading import safe_load

PRESET_DIR = Path(__file__).resolve().parent / "presets"


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", validate_assignment=True)


#: what ``vehicle.layout`` allows (the rule is the vehicle parameters' own layout check)
LAYOUT_ALLOWED = (
    "modules A and B as text, front to rear (e.g. A, ABA, ABABABA), starting and ending with A "
    "and never two B side by side; null: the parameter set's own layout"
)


class VehicleChoice(_Model):
    name: str = Field("tram35", description="parameter set: tram35, module-a or a YAML file")
    load: Literal["tare", "full"] = "full"
    layout: str | None = Field(
        None,
        description="modules replacing the parameter set's (A: carbody on a bogie, B: carbody "
        "hung between two A), e.g. ABA; null: the set's own",
    )
    #: replaced values of the parameter set, dotted keys of its tree, e.g.
    #: {suspension.primary.kx: 1.5e6, contact.gauge: 1.445, profiles.wheel: tram-wheel-worn}
    overrides: dict[str, Any] = Field(default_factory=dict)

    @field_validator("layout", mode="before")
    @classmethod
    def _layout(cls, layout: Any) -> str | None:
        if layout is None:
            return None
        from tramdyn.vehicle.parameters import VehicleParameters

        try:  # the same rule as the ``layout`` of a parameter file
            modules = VehicleParameters._layout(layout)
        except ValueError:  # PydanticCustomError is a ValueError
            raise ValueError(LAYOUT_ALLOWED) from None
        return "".join(modules)


class CurveSpec(_Model):
    radius: float = Field(100.0, ge=10.0, le=1e5, description="[m]")
    length: float = Field(200.0, gt=0.0, le=1e5, description="length of the circular arc [m]")
    direction: Literal["left", "right"] = "left"
    cant: float = Field(0.0, ge=0.0, le=0.2, description="superelevation of the outer rail [m]")
    transition: float = Field(
        0.0, ge=0.0, le=1000.0, description="clothoid length at entry and exit [m], 0 = none"
    )

    @model_validator(mode="after")
    def _cant_needs_transition(self) -> CurveSpec:
        if self.cant > 0.0 and self.transition == 0.0:
            raise ValueError(
                "given a transition length > 0 when the cant is > 0 (a curve without transition "
                "cannot be canted: that would be a step in the rail height)"
            )
        return self


class IrregularitySpec(_Model):
    level: Literal["none", "low", "high"] = "none"
    seed: int = Field(1, ge=0, le=2**32 - 1)
    band: tuple[float, float] = (3.0, 150.0)


class TrackSpec(_Model):
    approach: float = Field(
        5.0,
        ge=0.0,
        le=1e5,
        description="tangent between the first axle's start position and the curve [m] "
        "(track.curve only)",
    )
    curve: CurveSpec | None = None
    #: a whole line (tramdyn.track.route): a list of {tangent: LENGTH} and
    #: {curve: {radius, length, direction, cant, transition}}, or the path of a CSV of
    #: s, curvature, cant
    route: Any = None
    #: the path of a CSV of plan coordinates x, y [m] of the centre line
    polyline: str | None = None
    smoothing_length: float = Field(
        10.0, gt=0.0, le=1000.0,
        description="[m] polyline: wavelength kept at half amplitude by the smoothing spline",
    )
    irregularity: IrregularitySpec = IrregularitySpec()

    @field_validator("route", mode="before")
    @classmethod
    def _route(cls, route: Any) -> Any:
        from tramdyn.track.route import check_route_items, route_from_csv

        if route is None:
            return None
        if isinstance(route, str):
            route_from_csv(route)  # read and check it now: bad files fail before anything runs
            return route
        check_route_items(route)
        return route

    @model_validator(mode="after")
    def _one_geometry(self) -> TrackSpec:
        given = [name for name in ("curve", "route", "polyline") if getattr(self, name) is not None]
        if len(given) > 1:
            raise InputError(
                "track", " and ".join(f"track.{name}" for name in given),
                "one of track.curve, track.route or track.polyline (e.g. --set track.curve=null)",
            )
        if self.polyline is not None:
            from tramdyn.track.route import route_from_polyline

            route_from_polyline(self.polyline, self.smoothing_length)
        return self


class SpeedProfileSpec(_Model):
    """``drive.speed_profile``: a driver that follows speed limits and stops
    (tramdyn.drive.speed_profile)."""

    #: [[s, speed], ...]: the limit [m/s] from each s [m] (route position of the leading axle)
    limits: Any
    acceleration: float = Field(1.0, gt=0.0, le=3.0, description="largest acceleration [m/s²]")
    deceleration: float = Field(1.2, gt=0.0, le=3.0, description="service deceleration [m/s²]")
    jerk: float = Field(1.0, gt=0.0, le=10.0, description="largest rate of the acceleration "
                        "command [m/s³]")
    #: [[s, dwell], ...]: the leading axle stops at s [m] for dwell [s]
    stops: Any = Field(default_factory=list)
    bandwidth: float = Field(1.0, gt=0.0, le=20.0, description="speed controller's closed-loop "
                             "bandwidth [rad/s]")
    sample_time: float = Field(5e-4, ge=1e-5, le=0.05, description="driver's sample period "
                               "with the error-controlled integrator [s] (fixed steps: every "
                               "step)")

    @field_validator("limits", mode="before")
    @classmethod
    def _limits(cls, limits: Any) -> Any:
        from tramdyn.drive.speed_profile import check_limits

        return check_limits(limits, "drive.speed_profile.limits")

    @field_validator("stops", mode="before")
    @classmethod
    def _stops(cls, stops: Any) -> Any:
        from tramdyn.drive.speed_profile import check_stops

        return check_stops(stops, "drive.speed_profile.stops")


class DriveSpecModel(_Model):
    mode: Literal["solid", "irw", "escs", "edcs"] = "irw"
    torque: float = Field(
        0.0, ge=-20000.0, le=20000.0, description="constant driver torque per wheel [N m]"
    )
    #: driver torque program (tramdyn.drive.torque_program): coasting, a torque, or
    #: {kind: piecewise, basis: time|position, windows: [[start, end, torque], ...], ramp: s}
    driver_torque: Any = None
    parameters: str = Field("drive-hub-motor", description="drive parameter set or YAML file")
    #: overrides of the drive set's values, e.g. {edcs.hold_time: 0.4, escs.kp: 2e4}
    edcs: dict[str, Any] = Field(default_factory=dict)
    overrides: dict[str, Any] = Field(default_factory=dict)
    #: a driver following speed limits and stops instead of a torque program; implies
    #: variable speed
    speed_profile: SpeedProfileSpec | None = None

    @model_validator(mode="after")
    def _one_driver(self) -> DriveSpecModel:
        if self.speed_profile is not None and (self.driver_torque is not None or self.torque):
            raise InputError(
                "drive.speed_profile", "given with drive.driver_torque / drive.torque",
                "the only driver (the speed profile commands the torque; set "
                "drive.driver_torque=null and drive.torque=0)",
            )
        return self


class ToleranceModel(_Model):
    """Absolute tolerances of the error-controlled methods by state group."""

    positions: float = Field(3e-6, ge=1e-14, le=1.0, description="body coordinates [m, rad]")
    # 5e-5 since the spline rails: at 1e-4 (a slip of 1e-4 m/s, 1:1 for the lateral velocity)
    # IRW tangent seed 3's B1/B2 energies were 1.5-2.2 % off rk4 at 1/24 ms, moved by round-off
    # of the rails' slopes; at 5e-5 seeds 1-10 are within 0.67 % (seed 3: 0.60 %), edcs
    # 0.064 % and B1 peaks 2.29 %, at 6 % (tram35) and 11 % (module-a) more right-hand sides
    # (bench_tolerance_groups.py, labels spline-rails and vel-5e-5; docs/model.md "Integration")
    velocities: float = Field(5e-5, ge=1e-14, le=1.0, description="body velocities [m/s, rad/s]")
    # The spins' 1e-3 rad/s moves the tread's slip by 3.3e-4 m/s (creepage 3e-5 at 10 m/s).
    # Measured against rk4 at 1/24 ms with the spline rails (issue 19, bench/probe notes in
    # docs/model.md "Integration"): 3e-4 (the velocities' 1e-4 m/s of slip) -> 6e-4 -> 1e-3
    # took 89,349 -> 74,020 -> 70,123 right-hand sides in 15 s of tram35 edcs (module-a
    # 56,479 -> 49,229 -> 47,725, IRW tangent seed 1 35,350 -> 33,715 at 1e-3) at energies
    # within 0.09 % (edcs) and 1.7 % (tangent seeds 1-3, as at 3e-4); at 3e-3 the roll and
    # lateral velocities set the steps instead (no fewer, on the former rails)
    spins: float = Field(1e-3, ge=1e-14, le=1.0, description="wheel spins [rad/s]")
    drive: float = Field(
        3e-4, ge=1e-14, le=1.0, description="drive states, fraction of each one's scale [-]"
    )
    # Every velocity's atol is the one that moves the slip velocity at a tread contact by
    # about 1e-4 m/s (velocities: lateral 1:1; spins and axle roll: times the rolling radius
    # 0.33 m; axle vertical: times sin γ, 0.05 on the tram wheel's tread). Measured against
    # rk4 at 1/24 ms (issue 19, docs/model.md "Integration"): with these two groups at the
    # velocities' 1e-4 their Hertz contact modes (~300 Hz) set 98 % of the steps; at 2e-3 and
    # 3e-4 the right-hand sides fall 1.4-1.6 times, IRW tangent energy within 0.72 % on seeds
    # 1-10 (0.35 % before), edcs energies within 0.03 %; the roll at 5e-4 gave 1.47 %
    axle_vertical_velocities: float | None = Field(
        2e-3, ge=1e-14, le=1.0,
        description="axles' vertical velocities [m/s] (enter the tread's slip times sin γ); "
        "null: velocities",
    )
    axle_roll_velocities: float | None = Field(
        3e-4, ge=1e-14, le=1.0,
        description="axles' roll velocities [rad/s] (enter the lateral slip times the rolling "
        "radius); null: velocities",
    )
    # The motor currents' atol [A]: the spins' 1e-3 rad/s carried through the ESCS's
    # proportional gain into current, kp_ESCS / (n psi_m) x 1e-3 = 3e4 N m s / 5.12 N m/A x
    # 1e-3 rad/s = 5.86 A (30 N m, 91 N at the rail; a current error dies within the 1 ms loop).
    # The drive group's 3e-4 x 450 A = 0.135 A was 13 times tighter than the 1.76 A of the
    # spins' former 3e-4 and set 92 % of the steps on irregular tangent track (issue 19,
    # docs/model.md "Integration", bench_current_atol.py); 5.86 against 1.76 A: 0.3 % fewer
    # right-hand sides, the same energies (the spins, not the currents, set the steps now)
    currents: float | None = Field(
        5.86, ge=1e-9, le=1000.0,
        description="motor currents i_d, i_q [A]; null: drive times the base current",
    )


class SolverModel(_Model):
    method: Literal["ros2-adaptive", "ros34pw2-adaptive", "ros2", "ros34pw2", "rk4"] = Field(
        "ros2-adaptive",
        description="ros2-adaptive, ros34pw2-adaptive: error-controlled Rosenbrock-W (order 2, "
        "3); fixed steps: ros2, ros34pw2 (Rosenbrock-W, order 2, 3), rk4 (explicit)",
    )
    time_step: float | None = Field(
        None, ge=1e-6, le=5e-3,
        description="[s] fixed step (adaptive: the first step); null: automatic",
    )
    jacobian_interval: float = Field(
        0.1, gt=0.0, le=1.0, description="[s] longest time between Jacobian updates (Rosenbrock)"
    )
    output_rate: float = Field(200.0, ge=1.0, le=20000.0, description="[Hz]")
    yq_limit: float = Field(1.5, ge=0.1, le=10.0, description="derailment quotient limit")
    yq_distance: float = Field(2.0, gt=0.0, le=1000.0, description="[m] run above the limit")
    rtol: float = Field(3e-3, ge=1e-10, le=0.1, description="relative tolerance (adaptive)")
    atol: ToleranceModel = ToleranceModel()
    max_step: float = Field(2.5e-3, ge=1e-6, le=5e-3, description="[s] longest step (adaptive)")
    position_column: bool = Field(
        True,
        description="adaptive: W holds the forces' dependence on the vehicle position (the "
        "rails moving under the wheels); false: the axle blocks and the speed column only",
    )


class ContactModel(_Model):
    creep_law: Literal["she", "fastsim"] = "she"
    friction: float | None = Field(None, gt=0.0, le=1.0, description="null: the vehicle's")


class Scenario(_Model):
    name: str = "custom"
    description: str = ""
    vehicle: VehicleChoice = VehicleChoice()
    speed: float = Field(..., gt=0.0, le=40.0, description="forward speed [m/s]")
    duration: float = Field(..., gt=0.0, le=3600.0, description="simulated time [s]")
    variable_speed: bool = False
    track: TrackSpec = TrackSpec()
    drive: DriveSpecModel = DriveSpecModel()
    solver: SolverModel = SolverModel()
    contact: ContactModel = ContactModel()


def preset_names() -> list[str]:
    return sorted(p.stem for p in PRESET_DIR.glob("*.yaml"))


def load_scenario(spec: str, overrides: list[str] | None = None) -> Scenario:
    """A preset name or a YAML file, with ``key=value`` overrides applied, validated.

    Relative paths of route files (``track.route`` as a CSV, ``track.polyline``) written in a
    scenario file are taken from that file's folder; given with ``--set``, from the current one.
    """
    data = _read(spec)
    _resolve_paths(data, _spec_path(spec).parent)
    for item in overrides or []:
        key, value = _split_override(item)
        _apply(data, key, value)
    return validate(data)


def validate(data: dict) -> Scenario:
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        raise _input_error(exc, data) from None


def _spec_path(spec: str) -> Path:
    return PRESET_DIR / f"{spec}.yaml" if spec in preset_names() else Path(spec)


def _resolve_paths(data: dict, folder: Path) -> None:
    track = data.get("track")
    if not isinstance(track, dict):
        return
    for key in ("route", "polyline"):
        value = track.get(key)
        if isinstance(value, str) and value.strip() and not Path(value).is_absolute():
            track[key] = str(folder / value)


def _read(spec: str) -> dict:
    path = Path(spec)
    if spec in preset_names():
        path = PRESET_DIR / f"{spec}.yaml"
    elif not path.suffix:
        close = difflib.get_close_matches(spec, preset_names(), n=2)
        hint = f" (did you mean {' or '.join(close)}?)" if close else ""
        raise InputError(
            "scenario", spec, f"a preset ({', '.join(preset_names())}) or a YAML file{hint}"
        )
    if not path.is_file():
        raise InputError("scenario file", str(path), "an existing YAML file")
    try:
        text = path.read_text(encoding="utf-8")
        data = safe_load(text)
    except (OSError, UnicodeDecodeError, yaml.YAMLError) as exc:
        first = " ".join(str(exc).split())[:120]
        raise InputError("scenario file", str(path), f"readable YAML ({first})") from None
    if not isinstance(data, dict):
        raise InputError("scenario file", str(path), "a YAML mapping of scenario keys")
    return data


def _split_override(item: str) -> tuple[str, Any]:
    if "=" not in item:
        raise InputError("--set", item, "key=value, e.g. track.curve.radius=50")
    key, text = item.split("=", 1)
    key = key.strip()
    try:
        value = yaml.safe_load(text) if text.strip() else None
    except yaml.YAMLError:
        raise InputError("--set", item, "a value that parses as YAML") from None
    return key, value


def _known_keys(model: type[BaseModel] = Scenario, prefix: str = "") -> list[str]:
    keys = []
    for name, info in model.model_fields.items():
        dotted = f"{prefix}{name}"
        keys.append(dotted)
        annotation = info.annotation
        for candidate in getattr(annotation, "__args__", (annotation,)):
            if isinstance(candidate, type) and issubclass(candidate, BaseModel):
                keys.extend(_known_keys(candidate, dotted + "."))
    return keys


#: mapping-valued keys whose entries are checked where they are used (drive, vehicle parameters)
OPEN_MAPPINGS = (
    "drive.edcs.", "drive.overrides.", "drive.driver_torque.", "vehicle.overrides.",
)


def _apply(data: dict, key: str, value: Any) -> None:
    known = _known_keys()
    if key not in known and not key.startswith(OPEN_MAPPINGS):
        close = difflib.get_close_matches(key, known, n=3, cutoff=0.5)
        hint = f"; closest: {', '.join(close)}" if close else ""
        raise InputError("--set", key, f"a known scenario key{hint}")
    node = data
    parts = key.split(".")
    for part in parts[:-1]:
        if not isinstance(node.get(part), dict):
            node[part] = {}
        node = node[part]
    node[parts[-1]] = copy.deepcopy(value)


def _input_error(exc: ValidationError, data: dict) -> InputError:
    error = exc.errors()[0]
    cause = error.get("ctx", {}).get("error")
    if isinstance(cause, InputError):  # a validator's own one-line error names its field
        return cause
    location = ".".join(str(p) for p in error["loc"] if not str(p).startswith("function-"))
    value = error.get("input", "?")
    message = error["msg"]
    if error["type"] == "extra_forbidden":
        close = difflib.get_close_matches(location, _known_keys(), n=3, cutoff=0.5)
        hint = f"; closest: {', '.join(close)}" if close else ""
        return InputError(f"scenario key {location}", "unknown", f"a known key{hint}")
    if error["type"] == "missing":
        return InputError(f"scenario key {location}", "missing", "given")
    allowed = message.replace("Input should be", "").replace("Value error,", "").strip()
    if isinstance(value, dict):
        value = "{...}"
    return InputError(f"scenario key {location or 'scenario'}", value, allowed)
