"""Built-in profiles by name, profile files by path, rail inclination and the standard set-ups.

``load_profile("s1002", "wheel")``, ``load_profile("60r2", "rail")``,
``load_profile("my_wheel.csv", "wheel", units="mm")``: one entry point for the CLI and scripts.
"""

from __future__ import annotations

import dataclasses
import difflib
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tramdyn.errors import InputError
from tramdyn.profiles.base import Profile, ProfileKind
from tramdyn.profiles.grooved import grooved_rail
from tramdyn.profiles.readers import Side, Units, ZDirection, read_csv_profile, read_simpack
from tramdyn.profiles.standard import s1002, uic60
from tramdyn.profiles.tram_wheel import tram_wheel, tram_wheel_worn


# ----------------------------------------------------------------------------------------------
# set-ups
# ----------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class WheelRailSetup:
    """Where wheels and rails sit relative to each other on straight track (SI units)."""

    gauge: float  #: [m] between the rails' gauge points
    gauge_height: float  #: [m] below the top of the rail where the gauge is measured
    flange_back_distance: float  #: [m] between the two wheels' back faces (back-to-back)
    inclination: float  #: rail inclination as a tangent (0.025 = 1:40, 0 = vertical)
    nominal_radius: float  #: [m] wheel radius at the taping line


#: Manchester contact benchmark (../shared/profiles/NOTICE.md): S1002 on UIC60 1:40.
MANCHESTER_SETUP = WheelRailSetup(
    gauge=1.435, gauge_height=0.014, flange_back_distance=1.360, inclination=0.025,
    nominal_radius=0.46,
)
#: Tram wheel in the 60R2 grooved rail (docs/profiles.md): standard gauge measured 14 mm below
#: the top, back-to-back 1380 mm (tram practice on grooved rail), rails vertical, r0 = 0.33 m
#: (the tram wheel radius of REFERENCE.md §5).
TRAM_SETUP = WheelRailSetup(
    gauge=1.435, gauge_height=0.014, flange_back_distance=1.380, inclination=0.0,
    nominal_radius=0.33,
)


# ----------------------------------------------------------------------------------------------
# built-in names
# ----------------------------------------------------------------------------------------------
_BUILT_IN: dict[str, tuple[ProfileKind, Callable[[], Profile]]] = {
    "s1002": ("wheel", s1002),
    "uic60": ("rail", uic60),
    "60r2": ("rail", grooved_rail),
    "tram-wheel": ("wheel", tram_wheel),
    "tram-wheel-worn": ("wheel", tram_wheel_worn),
}
_ALIASES = {
    "60e1": "uic60",
    "ri60n": "60r2",
    "tram": "tram-wheel",
    "tram_wheel": "tram-wheel",
    "tram_wheel_worn": "tram-wheel-worn",
    "tram-worn": "tram-wheel-worn",
}
_FILE_SUFFIXES = (".prr", ".prw", ".csv")


def profile_names(kind: ProfileKind | None = None) -> list[str]:
    """Built-in profile names (of one kind, or all)."""
    return [n for n, (k, _) in _BUILT_IN.items() if kind is None or k == kind]


def _built_in(name: str) -> Profile:
    return _BUILT_IN[name][1]()


def load_profile(
    spec: str | os.PathLike[str],
    kind: ProfileKind,
    *,
    units: Units | None = None,
    side: Side = "left",
    z_direction: ZDirection = "up",
    flange_back_y: float | None = None,
) -> Profile:
    """A built-in profile by name (case-insensitive) or a profile file (.prr, .prw, .csv).

    ``units``, ``side`` and ``z_direction`` apply to CSV files (see
    :func:`~tramdyn.profiles.readers.read_csv_profile`); a CSV file without ``units`` must state
    them in a ``# units:`` comment. ``flange_back_y`` [m] (wheels only) replaces the profile's
    flange back, e.g. -0.070 for the Manchester S1002 file, whose first point is at -0.0696.
    """
    if kind not in ("wheel", "rail"):
        raise InputError("profile kind", kind, "'wheel' or 'rail'")
    if flange_back_y is not None:
        if kind != "wheel":
            raise InputError("flange back y", flange_back_y, "given for wheel profiles only")
        if not (np.isfinite(flange_back_y) and -0.2 < flange_back_y < 0.0):
            raise InputError("flange back y", flange_back_y, "between -0.2 and 0 m")
        profile = load_profile(spec, kind, units=units, side=side, z_direction=z_direction)
        return dataclasses.replace(profile, flange_back_y=float(flange_back_y))
    text = os.fspath(spec).strip()
    key = _ALIASES.get(text.lower(), text.lower())
    if key in _BUILT_IN:
        builtin_kind = _BUILT_IN[key][0]
        if builtin_kind != kind:
            raise InputError(
                f"{kind} profile", text,
                f"a {kind} profile ({text!r} is a {builtin_kind}; {kind}s: "
                f"{', '.join(profile_names(kind))})",
            )
        return _built_in(key)
    path = Path(text)
    suffix = path.suffix.lower()
    if suffix in _FILE_SUFFIXES or path.exists():
        if not path.is_file():
            raise InputError(f"{kind} profile file", text, "an existing .prr, .prw or .csv file")
        if suffix in (".prr", ".prw"):
            return read_simpack(path, kind)
        if suffix == ".csv":
            return read_csv_profile(path, kind, units=units, side=side, z_direction=z_direction)
        raise InputError(f"{kind} profile file", text, "a .prr, .prw or .csv file")
    names = profile_names(kind)
    close = difflib.get_close_matches(key, list(_BUILT_IN) + list(_ALIASES), n=1, cutoff=0.5)
    hint = ""
    if close:
        hint = f"; did you mean {_ALIASES.get(close[0], close[0])!r}?"
    raise InputError(
        f"{kind} profile", text,
        f"one of {', '.join(names)} or a .prr, .prw or .csv file{hint}",
    )


# ----------------------------------------------------------------------------------------------
# rails: inclination and reference
# ----------------------------------------------------------------------------------------------
def incline(rail: Profile, inclination: float) -> Profile:
    """The rail inclined by ``inclination`` (tangent: 0.025 for 1:40, 0.05 for 1:20, 0).

    Rotates about the rail's reference (the top of the un-inclined head) so that the head rises
    towards the field side (:meth:`Profile.rotated`), then shifts z so that the new top is at
    z = 0. A negative value un-inclines a rail that was given inclined.
    """
    if rail.kind != "rail":
        raise InputError("incline profile", rail.name, "a rail profile")
    if not (np.isfinite(inclination) and abs(inclination) <= 0.1):
        raise InputError("inclination", inclination, "a tangent between -0.1 and 0.1")
    rotated = rail.rotated(float(np.arctan(inclination)))
    return rotated.shifted(dz=-float(rotated.z.max()))


def gauge_point_y(rail: Profile, gauge_height: float) -> float:
    """Lateral position [m] of the gauge point: ``gauge_height`` below the rail top, gauge side.

    Going from the highest point towards the gauge side (decreasing y), the first crossing of
    z = top - gauge_height (for a grooved rail this is the running head's gauge face, not the
    guard).
    """
    if not 0 < gauge_height < 0.05:
        raise InputError("gauge height", gauge_height, "between 0 and 0.05 m")
    top = int(np.argmax(rail.z))
    level = float(rail.z[top]) - gauge_height
    below = np.flatnonzero(rail.z[: top + 1] <= level)
    if below.size == 0:
        raise InputError(
            "gauge height", gauge_height, f"within the gauge face of rail {rail.name!r}"
        )
    i = int(below[-1])
    z0, z1 = rail.z[i], rail.z[i + 1]
    t = (level - z0) / (z1 - z0)
    return float(rail.y[i] + t * (rail.y[i + 1] - rail.y[i]))


def centre_rail_head(rail: Profile, depth: float = 0.020) -> Profile:
    """The rail shifted laterally so that the head centre (the mid-point between gauge and
    field side at ``depth`` below the top) is at y = 0; for symmetric heads given with another
    reference (e.g. a file's)."""
    top = int(np.argmax(rail.z))
    level = float(rail.z[top]) - depth
    gauge = gauge_point_y(rail, depth)
    above = np.flatnonzero(rail.z[top:] <= level)
    if above.size == 0:
        raise InputError("head centre depth", depth, f"within the field side of {rail.name!r}")
    j = top + int(above[0])
    z0, z1 = rail.z[j - 1], rail.z[j]
    field = float(rail.y[j - 1] + (level - z0) / (z1 - z0) * (rail.y[j] - rail.y[j - 1]))
    return rail.shifted(dy=-0.5 * (gauge + field))


# ----------------------------------------------------------------------------------------------
# placing a wheel over its rail (left side, track frame) and the flange clearances
# ----------------------------------------------------------------------------------------------
def rail_in_track(rail: Profile, setup: WheelRailSetup) -> tuple[np.ndarray, np.ndarray]:
    """Left rail in track coordinates (y left, z up, z = 0 at the top): inclined, gauge point
    at y = gauge / 2. The right rail is the mirror image (y -> -y)."""
    inclined = incline(rail, setup.inclination)
    y_gauge = gauge_point_y(inclined, setup.gauge_height)
    return inclined.y - y_gauge + 0.5 * setup.gauge, inclined.z.copy()


def wheel_rest_height(
    wheel_y: np.ndarray, wheel_z: np.ndarray, rail_y: np.ndarray, rail_z: np.ndarray,
    resolution: float = 1e-5,
) -> tuple[float, float]:
    """Rigid contact of one wheel on one rail, both as (y, z) in the same frame, no roll.

    Returns (dz, y_contact): the lift to add to the wheel's z so that it just touches the rail
    (smallest vertical gap zero) and the lateral position of that touching point. Both profiles
    are treated as functions of y on a common grid of spacing ``resolution`` [m].
    """
    lo = max(wheel_y[0], rail_y[0])
    hi = min(wheel_y[-1], rail_y[-1])
    if not hi > lo:
        raise InputError("wheel position", f"{lo:.4g}..{hi:.4g} m", "over its rail")
    grid = np.linspace(lo, hi, int(np.ceil((hi - lo) / resolution)) + 1)
    gap = np.interp(grid, wheel_y, wheel_z) - np.interp(grid, rail_y, rail_z)
    i = int(np.argmin(gap))
    return -float(gap[i]), float(grid[i])


def wheel_in_track(
    wheel: Profile, setup: WheelRailSetup, lateral_shift: float = 0.0
) -> tuple[np.ndarray, np.ndarray]:
    """Left wheel in track coordinates, not yet lifted onto the rail: back face at
    y = flange_back_distance / 2 + lateral_shift, taping line at z = 0."""
    assert wheel.flange_back_y is not None
    offset = 0.5 * setup.flange_back_distance - wheel.flange_back_y + lateral_shift
    return wheel.y + offset, wheel.z.copy()


@dataclass(frozen=True)
class FlangeClearances:
    """Lateral play of the left wheel from its centred position (rigid, no roll) [m]."""

    front: float  #: shift towards the field side until the contact is on the flange flank/root
    back: float  #: shift towards the track centre until the flange back touches the rail
    front_contact_y: float  #: track y of that flange contact [m]
    back_contact_y: float  #: track y of that flange-back contact [m]


def flange_clearances(
    wheel: Profile, rail: Profile, setup: WheelRailSetup, *, step: float = 2e-5,
    limit: float = 0.03,
) -> FlangeClearances:
    """How far the left wheel moves laterally before its flange touches the rail.

    The wheel rests on the rail (rigid contact, no roll) at each lateral shift; the front
    clearance is the smallest shift towards the field side at which the contact point is on
    the flange side of ``wheel.tread_start_y``, the back clearance the smallest shift towards
    the track centre at which it is behind the flange tip (flange back: the guard of a grooved
    rail, or nothing on a plain rail). Found on a grid of ``step`` [m], refined by bisection.
    """
    rail_y, rail_z = rail_in_track(rail, setup)
    tip_index = int(np.argmin(wheel.z))
    tip_y = float(wheel.y[tip_index])
    tread_start = wheel.tread_start_y if wheel.tread_start_y is not None else tip_y

    def contact_wheel_y(shift: float) -> tuple[float, float]:
        wy, wz = wheel_in_track(wheel, setup, shift)
        _, y_contact = wheel_rest_height(wy, wz, rail_y, rail_z)
        return y_contact - (wy[0] - wheel.y[0]), y_contact

    def first(direction: float, hit: Callable[[float], bool]) -> tuple[float, float]:
        previous = 0.0
        shift = step
        while shift <= limit:
            if hit(contact_wheel_y(direction * shift)[0]):
                lo, hi = previous, shift
                for _ in range(30):
                    mid = 0.5 * (lo + hi)
                    if hit(contact_wheel_y(direction * mid)[0]):
                        hi = mid
                    else:
                        lo = mid
                return hi, contact_wheel_y(direction * hi)[1]
            previous, shift = shift, shift + step
        return float("inf"), float("nan")

    front, front_y = first(+1.0, lambda y_w: y_w < tread_start)
    back, back_y = first(-1.0, lambda y_w: y_w < tip_y)
    return FlangeClearances(front, back, front_y, back_y)


def _slope_at(profile: Profile, y: float) -> float:
    i = int(np.clip(np.searchsorted(profile.y, y), 1, profile.y.size - 1))
    return float((profile.z[i] - profile.z[i - 1]) / max(profile.y[i] - profile.y[i - 1], 1e-12))


@dataclass(frozen=True)
class ContactJump:
    """The jump of the left wheel's contact point from the tread to the flange root."""

    shift: float  #: lateral shift of the wheel at which the contact jumps [m]
    tread_y: float  #: wheel-profile y of the tread contact just before the jump [m]
    root_y: float  #: wheel-profile y of the root contact just after it [m]
    ridge_y: float  #: wheel-profile y of the highest gap between the two, at the jump [m]


def tread_flange_jump(
    wheel: Profile, rail: Profile, setup: WheelRailSetup, *, jump: float = 0.002,
    root_slope: float = 0.15, step: float = 1e-5, limit: float = 0.03,
    resolution: float = 1e-5,
) -> ContactJump | None:
    """Where the rigid contact (left wheel, no roll) jumps onto the flange root while the
    wheel moves towards the field side; None if it never does.

    A jump is a move of the contact point by more than ``jump`` [m] on the wheel between two
    shifts ``step`` apart; the one onto the root is the first that lands where the wheel
    profile's slope is at least ``root_slope`` (jumps across the tread, as S1002 on UIC60 makes
    near the centre, land on flat parts). The ridge is the lateral position of the largest gap
    between the two contact points at the last shift before the jump (both valleys then nearly
    touch the rail).
    """
    rail_y, rail_z = rail_in_track(rail, setup)

    def contact(shift: float) -> tuple[float, np.ndarray, np.ndarray, float]:
        wy, wz = wheel_in_track(wheel, setup, shift)
        offset = float(wy[0] - wheel.y[0])
        lift, y_contact = wheel_rest_height(wy, wz, rail_y, rail_z, resolution)
        return y_contact - offset, wy, wz + lift, offset

    previous = contact(0.0)[0]
    shift = step
    while shift <= limit:
        y_w, wy, wz, offset = contact(shift)
        if previous - y_w > jump and _slope_at(wheel, y_w) >= root_slope:
            before_y, wy, wz, offset = contact(shift - step)
            lo, hi = min(y_w, before_y), max(y_w, before_y)
            grid = np.linspace(lo, hi, max(int((hi - lo) / resolution), 2)) + offset
            gap = np.interp(grid, wy, wz) - np.interp(grid, rail_y, rail_z)
            ridge = float(grid[int(np.argmax(gap))] - offset)
            return ContactJump(shift, before_y, y_w, ridge)
        previous, shift = y_w, shift + step
    return None


# ----------------------------------------------------------------------------------------------
# comparisons
# ----------------------------------------------------------------------------------------------
def distances_to_profile(profile: Profile, y: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Shortest distance [m] from each point (y, z) to the profile's polyline (its points
    joined by straight segments)."""
    py, pz = profile.y, profile.z
    ay, az = py[:-1], pz[:-1]
    dy, dz = np.diff(py), np.diff(pz)
    length2 = np.maximum(dy * dy + dz * dz, 1e-30)
    out = np.empty(np.size(y))
    for k, (qy, qz) in enumerate(zip(np.ravel(y), np.ravel(z), strict=True)):
        t = np.clip(((qy - ay) * dy + (qz - az) * dz) / length2, 0.0, 1.0)
        out[k] = float(np.sqrt(np.min((ay + t * dy - qy) ** 2 + (az + t * dz - qz) ** 2)))
    return out
