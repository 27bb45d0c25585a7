"""Track layout: tangents, circular curves and clothoid transitions with cant.

Conventions (DESIGN.md, **contract**): track frame x forward along the track, y to the left, z up.
The distance along the centre line is ``s`` [m]; the layout starts at s = 0 at the plan-view
origin (x, y) = (0, 0) with heading 0 (pointing along +x).

- ``curvature`` [1/m] is positive in a *left* curve (the track turns towards +y).
- ``heading`` [rad] is the angle of the centre line's tangent from the plan-view x axis,
  increasing to the left; d(heading)/ds = curvature.
- ``cant`` [rad] is the roll angle of the track plane (the line joining the two rails' contact
  points) about the forward x axis, right-hand rule: **positive when the left rail is higher**.
  A left curve is banked with its outer (right) rail higher, so its cant is negative; in a curve
  that is banked the right way ``cant * curvature <= 0``. Cross-level irregularity uses the same
  sign (tramdyn.track.irregularity).
- A :class:`Curve` takes its cant as the *superelevation* [m] of the outer rail over the inner
  one (what track engineers quote, always >= 0); it becomes the angle
  ``asin(superelevation / TRACK_BASE)`` with TRACK_BASE = 1.5 m, twice the half distance between
  contact points b = 0.75 m of REFERENCE.md §1.

A :class:`Transition` is a clothoid: curvature and cant vary linearly in s between the values of
its neighbours (a missing neighbour counts as tangent). A curve that follows a tangent directly
(no transition, as on most tramways and in the paper) is a *step* of curvature (and of cant, if
it has any) at its start: the curvature jumps, ``dcurvature_ds`` is 0 on both sides and the step
itself is not represented as a Dirac. The vehicle model has to cope with the step (it is a real
feature of tram track). Beyond the end of the layout, and before s = 0, the track continues as
a tangent without cant along the end (start) heading.

Evaluation: the layout is reduced to plain arrays, one row per segment plus a run-out row
(:class:`TrackArrays`), read by the numba kernel :func:`track_state` for one ``s`` — what the
vehicle model calls for each axle, every axle reading the track where it stands — and by
:meth:`TrackLayout.state` for arrays of ``s``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import MISSING, dataclass, fields
from typing import ClassVar, Literal, NamedTuple

import numpy as np

from tramdyn.errors import InputError
from tramdyn.kernel import kernel

#: Distance between the contact points of the two rails [m] (2 b, b = 0.75 m, REFERENCE.md §1):
#: converts a superelevation into a cant angle.
TRACK_BASE = 1.5
#: Largest superelevation accepted [m]: a plausibility bound, above any real track (tramways
#: seldom use more than about 0.1 m); larger values are typing errors (mm for m).
MAX_SUPERELEVATION = 0.2

Direction = Literal["left", "right"]


def _check_length(owner: str, length: object) -> float:
    if isinstance(length, bool) or not isinstance(length, int | float | np.floating | np.integer):
        raise InputError(f"{owner} length", length, "a number of metres > 0")
    value = float(length)
    if not math.isfinite(value) or value <= 0.0:
        raise InputError(f"{owner} length", length, "a finite number of metres > 0")
    return value


@dataclass(frozen=True)
class Tangent:
    """Straight track of ``length`` [m], no cant."""

    length: float
    kind: ClassVar[str] = "tangent"

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _check_length("tangent", self.length))


@dataclass(frozen=True)
class Curve:
    """Circular curve.

    Parameters
    ----------
    radius:
        Radius of the centre line [m], > 0.
    length:
        Length along the centre line [m], > 0.
    direction:
        ``"left"`` (turns towards +y, positive curvature) or ``"right"``.
    cant:
        Superelevation of the outer rail over the inner rail [m], 0 ... 0.2 m. Stored as given;
        the layout uses the angle ``asin(cant / TRACK_BASE)`` banked towards the curve centre.
    """

    radius: float
    length: float
    direction: Direction = "left"
    cant: float = 0.0
    kind: ClassVar[str] = "curve"

    def __post_init__(self) -> None:
        radius = self.radius
        if isinstance(radius, bool) or not isinstance(
            radius, int | float | np.floating | np.integer
        ):
            raise InputError("curve radius", radius, "a number of metres > 0")
        if not math.isfinite(float(radius)) or float(radius) <= 0.0:
            raise InputError("curve radius", radius, "a finite number of metres > 0")
        object.__setattr__(self, "radius", float(radius))
        object.__setattr__(self, "length", _check_length("curve", self.length))
        if self.direction not in ("left", "right"):
            raise InputError("curve direction", self.direction, "'left' or 'right'")
        cant = self.cant
        if isinstance(cant, bool) or not isinstance(cant, int | float | np.floating | np.integer):
            raise InputError(
                "curve cant", cant, f"a superelevation in m, 0 ... {MAX_SUPERELEVATION}"
            )
        if not math.isfinite(float(cant)) or not 0.0 <= float(cant) <= MAX_SUPERELEVATION:
            raise InputError(
                "curve cant", cant, f"a superelevation in m, 0 ... {MAX_SUPERELEVATION}"
            )
        object.__setattr__(self, "cant", float(cant))

    @property
    def curvature(self) -> float:
        """Signed curvature [1/m]: + for a left curve."""
        return (1.0 if self.direction == "left" else -1.0) / self.radius

    @property
    def cant_angle(self) -> float:
        """Signed cant angle [rad] (roll about x, + left rail higher): < 0 in a left curve."""
        bank = math.asin(self.cant / TRACK_BASE)
        return -bank if self.direction == "left" else bank


@dataclass(frozen=True)
class Transition:
    """Clothoid of ``length`` [m]: curvature and cant linear between the neighbouring segments."""

    length: float
    kind: ClassVar[str] = "transition"

    def __post_init__(self) -> None:
        object.__setattr__(self, "length", _check_length("transition", self.length))


Segment = Tangent | Curve | Transition
_SEGMENT_TYPES: dict[str, type] = {"tangent": Tangent, "curve": Curve, "transition": Transition}


def segment_from_dict(item: Mapping[str, object], where: str = "segment") -> Segment:
    """Build a segment from a mapping such as ``{"type": "curve", "radius": 100, "length": 50}``.

    This is the form scenario files use. Unknown types or keys raise :class:`InputError`.
    """
    if not isinstance(item, Mapping):
        raise InputError(where, item, "a mapping with a 'type' key")
    kind = item.get("type")
    if kind not in _SEGMENT_TYPES:
        raise InputError(f"{where} type", kind, "'tangent', 'curve' or 'transition'")
    cls = _SEGMENT_TYPES[str(kind)]
    allowed = {f.name for f in fields(cls)}
    extra = sorted(set(item) - allowed - {"type"})
    if extra:
        raise InputError(f"{where} ({kind}) keys", extra, f"among {sorted(allowed)}")
    missing = sorted(f.name for f in fields(cls) if f.default is MISSING and f.name not in item)
    if missing:
        raise InputError(f"{where} ({kind}) keys", missing, "given (they have no default)")
    return cls(**{key: value for key, value in item.items() if key != "type"})


class TrackArrays(NamedTuple):
    """Plain arrays describing a layout, one row per segment plus a final run-out row.

    Row i holds the state at the start of segment i; the last row starts at the layout's end and
    describes the tangent that continues it. Pass them to :func:`track_state` as
    ``track_state(s, *arrays)``.
    """

    segment_start: np.ndarray  #: s at the segment start [m], strictly increasing
    curvature: np.ndarray  #: curvature at the segment start [1/m]
    curvature_slope: np.ndarray  #: d(curvature)/ds inside the segment [1/m²]
    cant: np.ndarray  #: cant angle at the segment start [rad]
    cant_slope: np.ndarray  #: d(cant)/ds inside the segment [rad/m]
    heading: np.ndarray  #: heading at the segment start [rad]
    x: np.ndarray  #: plan-view x of the segment start [m]
    y: np.ndarray  #: plan-view y of the segment start [m]


class TrackState(NamedTuple):
    """Track geometry at given positions s (arrays shaped like the input s)."""

    curvature: np.ndarray  #: [1/m], + left
    dcurvature_ds: np.ndarray  #: [1/m²]
    heading: np.ndarray  #: [rad]
    x: np.ndarray  #: plan-view x of the centre line [m]
    y: np.ndarray  #: plan-view y (lateral position) of the centre line [m]
    cant: np.ndarray  #: cant angle [rad], + left rail higher
    dcant_ds: np.ndarray  #: [rad/m]


# 8-point Gauss-Legendre rule on [-1, 1] for the clothoid's position integral.
_GAUSS_NODES, _GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(8)
# Largest heading change per quadrature panel [rad]: the 8-point rule integrates exp(i*heading)
# to ~1e-16 relative over a panel with this much phase.
_PANEL_PHASE = 0.5


@kernel(entry=True)
def segment_offset(u, heading0, curvature0, curvature_slope):
    """Plan-view displacement (dx, dy) [m] after a distance u [m] along one segment.

    Heading along the segment: heading0 + curvature0 t + curvature_slope t² / 2. Closed forms for
    the tangent and the circular arc (chord form, stable for small curvature); composite
    Gauss-Legendre quadrature of (cos, sin)(heading) for a clothoid.
    """
    if curvature_slope == 0.0:
        if curvature0 == 0.0:
            return u * math.cos(heading0), u * math.sin(heading0)
        half_angle = 0.5 * curvature0 * u
        chord = 2.0 * math.sin(half_angle) / curvature0
        return chord * math.cos(heading0 + half_angle), chord * math.sin(heading0 + half_angle)
    # The heading rate is linear in t, so its largest magnitude is at an end of [0, u].
    rate = max(abs(curvature0), abs(curvature0 + curvature_slope * u))
    n_panels = 1 + int(rate * abs(u) / _PANEL_PHASE)
    panel = u / n_panels
    dx = 0.0
    dy = 0.0
    for j in range(n_panels):
        centre = (j + 0.5) * panel
        for k in range(_GAUSS_NODES.shape[0]):
            t = centre + 0.5 * panel * _GAUSS_NODES[k]
            heading = heading0 + curvature0 * t + 0.5 * curvature_slope * t * t
            dx += _GAUSS_WEIGHTS[k] * math.cos(heading)
            dy += _GAUSS_WEIGHTS[k] * math.sin(heading)
    return 0.5 * panel * dx, 0.5 * panel * dy


@kernel
def find_segment(s, segment_start):
    """Index i with segment_start[i] <= s < segment_start[i + 1] (binary search); -1 if s is
    before the first segment, the last index beyond the last start."""
    if s < segment_start[0]:
        return -1
    low = 0
    high = segment_start.shape[0] - 1
    while low < high:
        middle = (low + high + 1) // 2
        if segment_start[middle] <= s:
            low = middle
        else:
            high = middle - 1
    return low


@kernel
def track_state(s, segment_start, curvature, curvature_slope, cant, cant_slope, heading, x, y):
    """Track geometry at one position s [m] along the centre line.

    Returns ``(curvature [1/m], dcurvature_ds [1/m²], heading [rad], x [m], y [m], cant [rad],
    dcant_ds [rad/m])``. The arrays are those of :class:`TrackArrays`. Segment boundaries belong
    to the segment that starts there (a curvature step takes its new value at the boundary).
    """
    i = find_segment(s, segment_start)
    if i < 0:
        # Before the start: tangent, no cant, along the start heading.
        u = s - segment_start[0]
        return (
            0.0,
            0.0,
            heading[0],
            x[0] + u * math.cos(heading[0]),
            y[0] + u * math.sin(heading[0]),
            0.0,
            0.0,
        )
    u = s - segment_start[i]
    slope = curvature_slope[i]
    dx, dy = segment_offset(u, heading[i], curvature[i], slope)
    return (
        curvature[i] + slope * u,
        slope,
        heading[i] + curvature[i] * u + 0.5 * slope * u * u,
        x[i] + dx,
        y[i] + dy,
        cant[i] + cant_slope[i] * u,
        cant_slope[i],
    )


@kernel(entry=True, nrt=True)
def track_state_many(s, segment_start, curvature, curvature_slope, cant, cant_slope, heading, x, y):
    """:func:`track_state` for a 1-D array s; returns seven arrays."""
    n = s.shape[0]
    out = np.empty((7, n))
    for j in range(n):
        state = track_state(
            s[j], segment_start, curvature, curvature_slope, cant, cant_slope, heading, x, y
        )
        for k in range(7):
            out[k, j] = state[k]
    return out


class TrackLayout:
    """A track built from :class:`Tangent`, :class:`Curve` and :class:`Transition` segments.

    >>> layout = TrackLayout([Tangent(20.0), Curve(radius=100.0, length=50.0), Tangent(20.0)])
    >>> round(float(layout.state(45.0).curvature), 6)
    0.01
    """

    def __init__(self, segments: Sequence[Segment]):
        segments = list(segments)
        if not segments:
            raise InputError("track segments", "[]", "at least one segment")
        for index, segment in enumerate(segments):
            if not isinstance(segment, Tangent | Curve | Transition):
                raise InputError(
                    f"track segments[{index}]", segment, "a Tangent, Curve or Transition"
                )
        self.segments: tuple[Segment, ...] = tuple(segments)
        self.arrays: TrackArrays = _build_arrays(self.segments)

    @classmethod
    def from_profile(
        cls,
        s: Sequence[float] | np.ndarray,
        curvature: Sequence[float] | np.ndarray,
        cant: Sequence[float] | np.ndarray | None = None,
        *,
        heading: float = 0.0,
        x: float = 0.0,
        y: float = 0.0,
    ) -> TrackLayout:
        """Layout whose curvature [1/m] and cant angle [rad] are linear between the points ``s``
        [m] (strictly increasing): every interval is a clothoid-like piece, as a transition.

        The centre line starts at s[0] at the plan-view point (x, y) with ``heading`` [rad];
        heading and position are integrated from the curvature. Before s[0] and beyond s[-1]
        the track continues as a tangent without cant. ``segments`` is empty.
        """
        s = np.asarray(s, dtype=float)
        curvature = np.asarray(curvature, dtype=float)
        cant = np.zeros_like(s) if cant is None else np.asarray(cant, dtype=float)
        if s.ndim != 1 or s.size < 2 or curvature.shape != s.shape or cant.shape != s.shape:
            raise InputError(
                "track profile", f"{s.size} points", "at least two points of s, curvature, cant"
            )
        if not (np.all(np.isfinite(s)) and np.all(np.isfinite(curvature))
                and np.all(np.isfinite(cant))):
            raise InputError("track profile", "non-finite value", "finite numbers")
        if np.any(np.diff(s) <= 0.0):
            raise InputError("track profile s", "not increasing", "strictly increasing")
        layout = cls.__new__(cls)
        layout.segments = ()
        layout.arrays = _arrays_from_rows(
            float(s[0]), np.diff(s), curvature[:-1], curvature[1:], cant[:-1], cant[1:],
            float(heading), float(x), float(y),
        )
        return layout

    @classmethod
    def from_dicts(cls, items: Sequence[Mapping[str, object]]) -> TrackLayout:
        """Layout from a list of mappings (see :func:`segment_from_dict`)."""
        if isinstance(items, str | bytes) or not isinstance(items, Sequence):
            raise InputError("track segments", items, "a list of segment mappings")
        return cls(
            [segment_from_dict(item, f"track segments[{i}]") for i, item in enumerate(items)]
        )

    @property
    def start(self) -> float:
        """s at the start of the layout [m] (0 for a layout of segments)."""
        return float(self.arrays.segment_start[0])

    @property
    def end(self) -> float:
        """s at the end of the layout [m]."""
        return float(self.arrays.segment_start[-1])

    @property
    def length(self) -> float:
        """Total length of the layout [m]."""
        return self.end - self.start

    @property
    def boundaries(self) -> np.ndarray:
        """s at the start of every segment and at the end of the layout [m]."""
        return self.arrays.segment_start.copy()

    def state(self, s: float | np.ndarray) -> TrackState:
        """Track geometry at the positions ``s`` [m] (any shape; arrays of the same shape)."""
        positions = np.asarray(s, dtype=float)
        flat = np.ascontiguousarray(positions.ravel())
        if not np.all(np.isfinite(flat)):
            raise InputError("track position s", "non-finite value", "finite numbers of metres")
        values = track_state_many(flat, *self.arrays)
        return TrackState(*(row.reshape(positions.shape) for row in values))

    def __repr__(self) -> str:
        return f"TrackLayout({list(self.segments)!r})"


def _build_arrays(segments: tuple[Segment, ...]) -> TrackArrays:
    n = len(segments)
    start_curvature = np.zeros(n)
    end_curvature = np.zeros(n)
    start_cant = np.zeros(n)
    end_cant = np.zeros(n)
    for i, segment in enumerate(segments):
        if isinstance(segment, Curve):
            start_curvature[i] = end_curvature[i] = segment.curvature
            start_cant[i] = end_cant[i] = segment.cant_angle
    # Transitions take their end values from the neighbours (a missing neighbour is tangent).
    for i, segment in enumerate(segments):
        if not isinstance(segment, Transition):
            continue
        for j in (i - 1, i + 1):
            if 0 <= j < n and isinstance(segments[j], Transition):
                raise InputError(
                    f"track segments[{max(i, j)}]",
                    "transition next to a transition",
                    "a tangent or a curve on each side of a transition",
                )
        if i > 0:
            start_curvature[i] = end_curvature[i - 1]
            start_cant[i] = end_cant[i - 1]
        if i < n - 1:
            end_curvature[i] = start_curvature[i + 1]
            end_cant[i] = start_cant[i + 1]

    lengths = np.array([segment.length for segment in segments])
    return _arrays_from_rows(
        0.0, lengths, start_curvature, end_curvature, start_cant, end_cant, 0.0, 0.0, 0.0
    )


def _arrays_from_rows(
    s0: float,
    lengths: np.ndarray,
    start_curvature: np.ndarray,
    end_curvature: np.ndarray,
    start_cant: np.ndarray,
    end_cant: np.ndarray,
    heading0: float,
    x0: float,
    y0: float,
) -> TrackArrays:
    """TrackArrays of pieces of the given lengths whose curvature and cant are linear from
    their start to their end values; the first starts at s0 at (x0, y0) with heading0."""
    n = lengths.size
    rows = n + 1
    segment_start = np.zeros(rows)
    curvature = np.zeros(rows)
    curvature_slope = np.zeros(rows)
    cant = np.zeros(rows)
    cant_slope = np.zeros(rows)
    heading = np.zeros(rows)
    x = np.zeros(rows)
    y = np.zeros(rows)
    segment_start[0] = s0
    heading[0] = heading0
    x[0] = x0
    y[0] = y0
    for i in range(n):
        length = float(lengths[i])
        curvature[i] = start_curvature[i]
        curvature_slope[i] = (end_curvature[i] - start_curvature[i]) / length
        cant[i] = start_cant[i]
        cant_slope[i] = (end_cant[i] - start_cant[i]) / length
        dx, dy = segment_offset(length, heading[i], curvature[i], curvature_slope[i])
        segment_start[i + 1] = segment_start[i] + length
        heading[i + 1] = (
            heading[i] + curvature[i] * length + 0.5 * curvature_slope[i] * length * length
        )
        x[i + 1] = x[i] + dx
        y[i + 1] = y[i] + dy
    # The run-out row (index n) stays a tangent without cant: curvature, slopes and cant are 0.
    return TrackArrays(segment_start, curvature, curvature_slope, cant, cant_slope, heading, x, y)
