"""Routes: a whole line as a list of tangents and curves, a curvature CSV, or a plan polyline.

Three ways to give a route (scenario keys ``track.route`` and ``track.polyline``):

- **Segments** (:func:`route_from_items`): a list, in order, of ``{tangent: LENGTH}`` and
  ``{curve: {radius, length, direction, cant, transition}}`` (the keys of ``track.curve``).
  ``length`` is the circular arc; ``transition`` [m] the clothoid at each end of it, along
  which curvature and cant vary linearly between the neighbouring values. A curve next to a
  tangent gets its transition from (to) zero curvature. Two curves given one after the other
  join through *one* clothoid between their two curvatures, as long as both their
  transitions together: for a reverse curve of equal radii and transitions this is the usual
  pair of clothoids meeting at the point of inflection, for a compound curve the clothoid
  between the two radii. Transitions of 0 at such a joint give a step of curvature.
- **Curvature CSV** (:func:`route_from_csv`): columns ``s, curvature, cant`` (m, 1/m with + for
  a left curve, m of superelevation of the outer rail; units in the header allowed, ``cant``
  optional); curvature and cant are linear between the rows.
- **Polyline CSV** (:func:`route_from_polyline`): plan coordinates ``x, y`` [m] of the centre
  line, e.g. from a survey or a map. The points are parametrised by their chord length and
  x(s), y(s) are each fitted with a cubic smoothing spline (scipy's ``make_smoothing_spline``,
  weights = the length each point stands for), whose penalty λ = (L / 2π)⁴ is set from the
  *smoothing length* L [m]: a wave of length L along the line keeps half its amplitude, longer
  waves pass almost unchanged (transfer 1 / (1 + (L/λ_w)⁴) for a wavelength λ_w), shorter ones
  are removed. The curvature (x'y'' − y'x'') / (x'² + y'²)^{3/2} is then sampled every
  ``step`` metres and the route built from it as from a curvature CSV, starting at the first
  point with the fitted heading, so the results carry the plan coordinates of the map. A
  polyline has no cant.

Every route starts at its first ``s`` (0 for segments and polylines); the leading axle of the
vehicle starts there and the rest of the vehicle stands on the tangent that continues the route
backwards (:mod:`tramdyn.track.layout`). Bad input raises :class:`InputError` naming the key
(``track.route[3].curve.radius``, ``track.route CSV line 12``, ...).
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tramdyn.errors import InputError
from tramdyn.track.layout import (
    MAX_SUPERELEVATION,
    TRACK_BASE,
    Curve,
    Tangent,
    TrackLayout,
    Transition,
)

#: Smallest radius of a route [m]: below the tightest tram curves (about 15–18 m in depots,
#: 20–25 m in streets); the same bound as ``track.curve.radius``.
MIN_RADIUS = 10.0
#: Largest radius [m] accepted for a curve (larger: give a tangent).
MAX_RADIUS = 1e5
#: Longest segment or transition [m]: a plausibility bound (larger values are unit errors).
MAX_LENGTH = 1e5
#: Default smoothing length of a polyline [m]; see the module docstring.
DEFAULT_SMOOTHING_LENGTH = 10.0
#: Spacing of the curvature samples taken from a polyline's spline [m].
DEFAULT_PROFILE_STEP = 0.5
#: Two polyline points closer than this are one point given twice [m].
DUPLICATE_DISTANCE = 1e-3
#: Largest turn of the chord direction at one polyline point [deg]: more is a corner in the
#: data (or points out of order), not a track. At 1 m spacing a 10 m radius turns 5.7°.
MAX_TURN_DEG = 20.0

_HEADER_CELL = re.compile(r"^\s*([A-Za-z_]+)\s*(?:\[\s*([^\]]*?)\s*\])?\s*$")


@dataclass(frozen=True)
class RouteSegment:
    """One piece of a route as given, for tables and reports."""

    kind: str  #: "tangent", "transition" or "curve"
    start: float  #: s at its start [m]
    end: float  #: s at its end [m]
    radius: float = math.inf  #: curve radius [m] (inf for tangents and transitions)
    direction: str = ""  #: "left" / "right" for curves
    cant: float = 0.0  #: superelevation [m] (curves)


@dataclass(frozen=True)
class Route:
    """A route: its layout, where it came from and its pieces."""

    layout: TrackLayout
    source: str  #: "segments", or "csv:<path>" / "polyline:<path>"
    segments: tuple[RouteSegment, ...] = ()
    #: polyline only: smoothing length [m] and the given points (x, y) [m]
    smoothing_length: float | None = None
    points: np.ndarray | None = field(default=None, repr=False)

    @property
    def start(self) -> float:
        return self.layout.start

    @property
    def end(self) -> float:
        return self.layout.end

    @property
    def length(self) -> float:
        return self.layout.length

    def profile(self, step: float = 1.0) -> dict[str, np.ndarray]:
        """The route's geometry every ``step`` metres: s, curvature, heading, x, y, cant."""
        n = max(2, int(math.ceil(self.length / step - 1e-9)) + 1)
        s = np.linspace(self.start, self.end, n)
        state = self.layout.state(s)
        return {
            "s": s, "curvature": state.curvature, "heading": state.heading, "x": state.x,
            "y": state.y, "cant": state.cant,
        }


# -- segments ------------------------------------------------------------------------------


def _number(value: object, key: str, allowed: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(key, value, allowed)
    number = float(value)
    if not math.isfinite(number):
        raise InputError(key, value, allowed)
    return number


def _length(value: object, key: str) -> float:
    allowed = f"a length in m, > 0 and <= {MAX_LENGTH:g}"
    number = _number(value, key, allowed)
    if not 0.0 < number <= MAX_LENGTH:
        raise InputError(key, value, allowed)
    return number


@dataclass(frozen=True)
class _CurveItem:
    radius: float
    length: float
    direction: str
    cant: float
    transition: float


CURVE_KEYS = ("radius", "length", "direction", "cant", "transition")


def check_route_items(items: object, key: str = "track.route") -> list[float | _CurveItem]:
    """The items of a segment route, checked: a length for a tangent, a curve record."""
    if isinstance(items, str | bytes) or not isinstance(items, Sequence) or len(items) == 0:
        raise InputError(
            key, items, "a non-empty list of {tangent: LENGTH} and {curve: {radius, length, ...}}, "
            "or the path of a CSV file"
        )
    checked: list[float | _CurveItem] = []
    for i, item in enumerate(items):
        where = f"{key}[{i}]"
        if not isinstance(item, Mapping) or len(item) != 1 or next(iter(item)) not in (
            "tangent", "curve"
        ):
            raise InputError(where, item, "{tangent: LENGTH} or {curve: {radius, length, ...}}")
        kind, value = next(iter(item.items()))
        if kind == "tangent":
            checked.append(_length(value, f"{where}.tangent"))
            continue
        if not isinstance(value, Mapping):
            raise InputError(f"{where}.curve", value, "a mapping of " + ", ".join(CURVE_KEYS))
        unknown = sorted(set(value) - set(CURVE_KEYS))
        if unknown:
            raise InputError(f"{where}.curve.{unknown[0]}", value[unknown[0]],
                             "a curve key: " + ", ".join(CURVE_KEYS))
        for required in ("radius", "length"):
            if required not in value:
                raise InputError(f"{where}.curve.{required}", "missing", "given")
        radius_allowed = f"a radius in m, {MIN_RADIUS:g} ... {MAX_RADIUS:g}"
        radius = _number(value["radius"], f"{where}.curve.radius", radius_allowed)
        if not MIN_RADIUS <= radius <= MAX_RADIUS:
            raise InputError(f"{where}.curve.radius", value["radius"], radius_allowed)
        length = _length(value["length"], f"{where}.curve.length")
        direction = value.get("direction", "left")
        if direction not in ("left", "right"):
            raise InputError(f"{where}.curve.direction", direction, "left or right")
        cant_allowed = f"a superelevation in m, 0 ... {MAX_SUPERELEVATION}"
        cant = _number(value.get("cant", 0.0), f"{where}.curve.cant", cant_allowed)
        if not 0.0 <= cant <= MAX_SUPERELEVATION:
            raise InputError(f"{where}.curve.cant", value.get("cant"), cant_allowed)
        transition_allowed = f"a clothoid length in m, 0 ... {MAX_LENGTH:g} (0: none)"
        transition = _number(
            value.get("transition", 0.0), f"{where}.curve.transition", transition_allowed
        )
        if not 0.0 <= transition <= MAX_LENGTH:
            raise InputError(f"{where}.curve.transition", value.get("transition"),
                             transition_allowed)
        if cant > 0.0 and transition == 0.0:
            raise InputError(
                f"{where}.curve.transition", 0, "> 0 when the cant is > 0 (a canted curve "
                "without transition would be a step in the rail height)"
            )
        checked.append(_CurveItem(radius, length, str(direction), cant, transition))
    return checked


def route_from_items(items: object, key: str = "track.route") -> Route:
    """A route from the segment list of ``track.route`` (see the module docstring)."""
    checked = check_route_items(items, key)
    layout_segments: list[Tangent | Curve | Transition] = []
    table: list[RouteSegment] = []
    s = 0.0
    pending = 0.0  # exit transition of the curve before, not yet placed

    def place(segment, row: RouteSegment | None = None) -> None:
        nonlocal s
        layout_segments.append(segment)
        start = s
        s += segment.length
        if row is None:
            table.append(RouteSegment(segment.kind, start, s))
        else:
            table.append(RouteSegment(row.kind, start, s, row.radius, row.direction, row.cant))

    for item in checked:
        if isinstance(item, float):
            if pending > 0.0:
                place(Transition(pending))
                pending = 0.0
            place(Tangent(item))
            continue
        joint = pending + item.transition
        if joint > 0.0:
            place(Transition(joint))
        place(
            Curve(item.radius, item.length, item.direction, item.cant),
            RouteSegment("curve", 0.0, 0.0, item.radius, item.direction, item.cant),
        )
        pending = item.transition
    if pending > 0.0:
        place(Transition(pending))
    return Route(TrackLayout(layout_segments), "segments", tuple(table))


# -- CSV files -------------------------------------------------------------------------------


def _read_table(
    path: object, key: str, units: dict[str, str], required: tuple[str, ...]
) -> tuple[Path, dict[str, np.ndarray], list[int]]:
    """Columns of a CSV with a header of ``name`` or ``name [unit]`` cells, and the file line
    of every row."""
    if not isinstance(path, str | Path) or not str(path).strip():
        raise InputError(key, path, "the path of a CSV file")
    file = Path(path)
    label = f"{key} {file.name}"
    try:
        text = file.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError(key, str(path), "an existing CSV file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(key, str(path), f"a readable UTF-8 CSV file ({exc.__class__.__name__})"
                         ) from None
    lines = [(n, line) for n, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith("#")]
    if not lines:
        raise InputError(label, "empty", "a header row, e.g. " + ",".join(
            f"{name} [{units[name]}]" for name in required))
    names = []
    for cell in lines[0][1].split(","):
        match = _HEADER_CELL.match(cell)
        if match is None or match.group(1) not in units:
            raise InputError(f"{label} header", cell.strip(),
                             f"a column among {', '.join(units)} (optionally 'name [unit]')")
        name, unit = match.group(1), match.group(2)
        if unit is not None and unit != units[name]:
            raise InputError(f"{label} unit of {name}", unit, f"'{units[name]}' (SI)")
        if name in names:
            raise InputError(f"{label} column", name, "given once")
        names.append(name)
    missing = [name for name in required if name not in names]
    if missing:
        raise InputError(f"{label} columns", ",".join(names),
                         "with " + ", ".join(required))
    rows, numbers = [], []
    for number, line in lines[1:]:
        cells = line.split(",")
        if len(cells) != len(names):
            raise InputError(f"{label} line {number}", f"{len(cells)} values",
                             f"{len(names)} values, one per column")
        try:
            values = [float(cell) for cell in cells]
        except ValueError:
            raise InputError(f"{label} line {number}", line.strip(), "numbers") from None
        if not all(math.isfinite(v) for v in values):
            raise InputError(f"{label} line {number}", line.strip(), "finite numbers")
        rows.append(values)
        numbers.append(number)
    data = np.array(rows, dtype=float).reshape(-1, len(names))
    return file, {name: data[:, j] for j, name in enumerate(names)}, numbers


def route_from_csv(path: object, key: str = "track.route") -> Route:
    """A route from a CSV of ``s, curvature[, cant]`` (see the module docstring)."""
    file, columns, lines = _read_table(
        path, key, {"s": "m", "curvature": "1/m", "cant": "m"}, ("s", "curvature")
    )
    label = f"{key} {file.name}"
    s = columns["s"]
    if s.size < 2:
        raise InputError(f"{label} rows", s.size, "at least 2")
    steps = np.diff(s)
    if np.any(steps <= 0.0):
        bad = int(np.flatnonzero(steps <= 0.0)[0]) + 1
        raise InputError(f"{label} s", f"{s[bad]:g} m at line {lines[bad]} after {s[bad - 1]:g} m",
                         "strictly increasing")
    curvature = columns["curvature"]
    too_sharp = np.abs(curvature) > 1.0 / MIN_RADIUS
    if np.any(too_sharp):
        bad = int(np.flatnonzero(too_sharp)[0])
        raise InputError(
            f"{label} curvature", f"{curvature[bad]:g} 1/m at line {lines[bad]} (radius "
            f"{1.0 / abs(curvature[bad]):.3g} m)", f"at most 1/{MIN_RADIUS:g} m in magnitude "
            f"(radius >= {MIN_RADIUS:g} m)",
        )
    superelevation = columns.get("cant", np.zeros_like(s))
    bad_cant = (superelevation < 0.0) | (superelevation > MAX_SUPERELEVATION)
    if np.any(bad_cant):
        bad = int(np.flatnonzero(bad_cant)[0])
        raise InputError(f"{label} cant", f"{superelevation[bad]:g} m at line {lines[bad]}",
                         f"a superelevation of the outer rail, 0 ... {MAX_SUPERELEVATION} m")
    no_side = (curvature == 0.0) & (superelevation > 0.0)
    if np.any(no_side):
        bad = int(np.flatnonzero(no_side)[0])
        raise InputError(
            f"{label} cant", f"{superelevation[bad]:g} m at line {lines[bad]} with zero "
            "curvature", "0 where the curvature is 0 (its sign says which rail is the outer one)"
        )
    # the outer rail is the right one in a left curve: cant angle < 0 (layout convention)
    cant = -np.sign(curvature) * np.arcsin(superelevation / TRACK_BASE)
    layout = TrackLayout.from_profile(s, curvature, cant)
    return Route(layout, f"csv:{file}")


def route_from_polyline(
    path: object,
    smoothing_length: float = DEFAULT_SMOOTHING_LENGTH,
    step: float = DEFAULT_PROFILE_STEP,
    key: str = "track.polyline",
) -> Route:
    """A route from a CSV of plan coordinates ``x, y`` [m] (see the module docstring)."""
    from scipy.interpolate import make_smoothing_spline

    smoothing = _number(smoothing_length, "track.smoothing_length", "a length in m > 0")
    if not 0.0 < smoothing <= 1000.0:
        raise InputError("track.smoothing_length", smoothing_length, "a length in m, 0 ... 1000")
    file, columns, lines = _read_table(path, key, {"x": "m", "y": "m"}, ("x", "y"))
    label = f"{key} {file.name}"
    points = np.column_stack([columns["x"], columns["y"]])
    if points.shape[0] < 5:
        raise InputError(f"{label} rows", points.shape[0], "at least 5 points")
    chords = np.diff(points, axis=0)
    chord_length = np.hypot(chords[:, 0], chords[:, 1])
    duplicate = chord_length < DUPLICATE_DISTANCE
    if np.any(duplicate):
        bad = int(np.flatnonzero(duplicate)[0]) + 1
        raise InputError(
            f"{label} line {lines[bad]}", f"({points[bad, 0]:g}, {points[bad, 1]:g})",
            f"a point more than {DUPLICATE_DISTANCE * 1e3:g} mm from the one before "
            "(a duplicated point)",
        )
    direction = np.arctan2(chords[:, 1], chords[:, 0])
    turn = np.degrees(np.abs(np.angle(np.exp(1j * np.diff(direction)))))
    kinks = turn > MAX_TURN_DEG
    if np.any(kinks):
        bad = int(np.flatnonzero(kinks)[0]) + 1
        raise InputError(
            f"{label} line {lines[bad]}", f"a turn of {turn[bad - 1]:.1f} deg at "
            f"({points[bad, 0]:g}, {points[bad, 1]:g})",
            f"a smooth line: at most {MAX_TURN_DEG:g} deg between consecutive chords (a kink)",
        )
    parameter = np.concatenate([[0.0], np.cumsum(chord_length)])
    # weight of each point: the length it stands for, so that the penalty is per metre of line
    weights = np.empty_like(parameter)
    weights[1:-1] = 0.5 * (parameter[2:] - parameter[:-2])
    weights[0] = 0.5 * chord_length[0]
    weights[-1] = 0.5 * chord_length[-1]
    spline = make_smoothing_spline(
        parameter, points, w=weights, lam=(smoothing / (2.0 * math.pi)) ** 4
    )
    n = max(2, int(math.ceil(parameter[-1] / step - 1e-9)) + 1)
    u = np.linspace(0.0, parameter[-1], n)
    first = spline.derivative(1)(u)
    second = spline.derivative(2)(u)
    speed = np.hypot(first[:, 0], first[:, 1])
    curvature = (first[:, 0] * second[:, 1] - first[:, 1] * second[:, 0]) / speed**3
    # the spline's own arc length (its parameter is the chord length of the points)
    arc = np.concatenate([[0.0], np.cumsum(0.5 * (speed[1:] + speed[:-1]) * np.diff(u))])
    too_sharp = np.abs(curvature) > 1.0 / MIN_RADIUS
    if np.any(too_sharp):
        bad = int(np.flatnonzero(too_sharp)[0])
        raise InputError(
            f"{label} curvature", f"{curvature[bad]:.3g} 1/m at s = {arc[bad]:.1f} m (radius "
            f"{1.0 / abs(curvature[bad]):.3g} m)",
            f"a radius >= {MIN_RADIUS:g} m after smoothing over {smoothing:g} m",
        )
    start = spline(0.0)
    heading = math.atan2(first[0, 1], first[0, 0])
    layout = TrackLayout.from_profile(
        arc, curvature, None, heading=heading, x=float(start[0]), y=float(start[1])
    )
    return Route(layout, f"polyline:{file}", smoothing_length=smoothing, points=points)


def route_from_layout(layout: TrackLayout, source: str = "segments") -> Route:
    """A route of an existing segment layout (the ``track.curve`` shorthand), for results."""
    table = []
    s = layout.start
    for segment in layout.segments:
        if isinstance(segment, Curve):
            table.append(RouteSegment("curve", s, s + segment.length, segment.radius,
                                      segment.direction, segment.cant))
        else:
            table.append(RouteSegment(segment.kind, s, s + segment.length))
        s += segment.length
    return Route(layout, source, tuple(table))


def route_from_spec(track: object) -> Route | None:
    """The route of a scenario's ``track`` (its pydantic model or a mapping): None when it has
    neither ``route`` nor ``polyline``."""
    get = track.get if isinstance(track, Mapping) else lambda key, default=None: getattr(
        track, key, default)
    route, polyline = get("route"), get("polyline")
    if route is not None:
        return route_from_csv(route) if isinstance(route, str | Path) else route_from_items(route)
    if polyline is not None:
        return route_from_polyline(
            polyline, get("smoothing_length", DEFAULT_SMOOTHING_LENGTH) or
            DEFAULT_SMOOTHING_LENGTH,
        )
    return None
