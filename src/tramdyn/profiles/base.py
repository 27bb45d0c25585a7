"""The profile type: a wheel or rail cross-section with a smooth arc-length parametrisation.

Canonical coordinates (**every profile in tramdyn is stored this way**, whatever its source):

- ``y`` [m] lateral, positive towards the *field side* (away from the track centre). For the
  left rail / left wheel this is the track's +y; the right side is the mirror image.
- ``z`` [m] height, positive *up*.
  Rails: z = 0 at the top of the (un-inclined) rail head, y = 0 at the rail's own reference.
  Wheels: the running surface seen in the wheel's cross-section below the axle, relative to the
  taping line: (y, z) = (0, 0) at the taping line (nominal rolling circle) and z = -(R - r0)
  (the flange points down, z < 0). The wheel's material is above its curve, the rail's below.
- Points are ordered by increasing y (gauge side first). Vertical faces are allowed
  (equal y); undercuts (y going back) are not, since every contact search here assumes a profile
  that is a function of y almost everywhere.

Outward normals: rail ``(-dz/ds, dy/ds)``, wheel ``(dz/ds, -dy/ds)``. ``convex_curvature`` is
positive where the body is convex there (rail crown, wheel flange tip), negative where it is
concave (wheel flange root), as Hertz theory needs it.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal

import numpy as np

if TYPE_CHECKING:  # scipy.interpolate is imported where the splines are made: 0.5 s of start-up
    from scipy.interpolate import CubicSpline

from tramdyn.errors import InputError

ProfileKind = Literal["wheel", "rail"]

#: Smallest number of points a profile may have (a spline needs some, a contact search more).
MIN_POINTS = 8


@dataclass(frozen=True)
class ProfileSamples:
    """A profile resampled at even arc-length steps: what contact searches work on."""

    s: np.ndarray  #: arc length [m] from the first point
    y: np.ndarray  #: lateral coordinate [m]
    z: np.ndarray  #: height [m]
    tangent_y: np.ndarray  #: unit tangent, y component
    tangent_z: np.ndarray  #: unit tangent, z component
    normal_y: np.ndarray  #: outward unit normal (out of the body's material), y component
    normal_z: np.ndarray  #: outward unit normal, z component
    convex_curvature: np.ndarray  #: [1/m], positive where the body is convex


@dataclass(frozen=True)
class Profile:
    """A wheel or rail profile in canonical coordinates (see the module docstring)."""

    y: np.ndarray
    z: np.ndarray
    kind: ProfileKind
    name: str = "profile"
    #: wheels only: canonical y of the flange back face (the inner face of the wheel) [m]
    flange_back_y: float | None = None
    #: wheels only: lowest wheel-profile y of the tread (tread/flange boundary; names the
    #: part of the wheel a contact patch lies on) [m]
    tread_start_y: float | None = None
    #: where the points come from (a standard, a file, a set of assumptions)
    source: str = ""
    _spline: tuple[CubicSpline, CubicSpline, float] | None = field(
        default=None, init=False, repr=False, compare=False
    )

    def __getstate__(self) -> dict:
        # the splines are a cache: pickled without them (a cached contact geometry then loads
        # without importing scipy.interpolate, 0.5 s of every warm start)
        state = dict(self.__dict__)
        state["_spline"] = None
        return state

    def __setstate__(self, state: dict) -> None:
        for key, value in state.items():
            object.__setattr__(self, key, value)

    def __post_init__(self) -> None:
        y = np.asarray(self.y, dtype=float).ravel()
        z = np.asarray(self.z, dtype=float).ravel()
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)
        validate_points(y, z, f"{self.kind} profile {self.name!r}")
        if self.kind not in ("wheel", "rail"):
            raise InputError("profile kind", self.kind, "'wheel' or 'rail'")
        if self.kind == "wheel" and self.flange_back_y is None:
            object.__setattr__(self, "flange_back_y", float(y[0]))

    # -- smooth parametrisation ------------------------------------------------------------
    @property
    def arc_length(self) -> np.ndarray:
        """Arc length of the input points [m], from the first point (chord approximation)."""
        seg = np.hypot(np.diff(self.y), np.diff(self.z))
        return np.concatenate(([0.0], np.cumsum(seg)))

    def _splines(self) -> tuple[CubicSpline, CubicSpline, float]:
        if self._spline is None:
            from scipy.interpolate import CubicSpline

            s = self.arc_length
            keep = np.concatenate(([True], np.diff(s) > 1e-12))
            s, y, z = s[keep], self.y[keep], self.z[keep]
            sy = CubicSpline(s, y, bc_type="natural")
            sz = CubicSpline(s, z, bc_type="natural")
            object.__setattr__(self, "_spline", (sy, sz, float(s[-1])))
        assert self._spline is not None
        return self._spline

    @property
    def length(self) -> float:
        """Total arc length [m]."""
        return self._splines()[2]

    def evaluate(self, s: np.ndarray | float) -> ProfileSamples:
        """Position, unit tangent, outward normal and convex curvature at arc lengths ``s``."""
        sy, sz, total = self._splines()
        s = np.clip(np.atleast_1d(np.asarray(s, dtype=float)), 0.0, total)
        y, z = sy(s), sz(s)
        dy, dz = sy(s, 1), sz(s, 1)
        ddy, ddz = sy(s, 2), sz(s, 2)
        speed = np.hypot(dy, dz)
        ty, tz = dy / speed, dz / speed
        # signed curvature w.r.t. the left normal (-tz, ty)
        kappa = (dy * ddz - dz * ddy) / speed**3
        if self.kind == "rail":
            ny, nz, convex = -tz, ty, -kappa
        else:
            ny, nz, convex = tz, -ty, kappa
        return ProfileSamples(s, y, z, ty, tz, ny, nz, convex)

    def sample(self, step: float = 1e-4) -> ProfileSamples:
        """The profile at even arc-length steps of about ``step`` [m]."""
        if not step > 0:
            raise InputError("profile sample step", step, "a positive length in metres")
        n = max(int(np.ceil(self.length / step)) + 1, 2)
        return self.evaluate(np.linspace(0.0, self.length, n))

    def height_at(self, y: np.ndarray | float) -> np.ndarray:
        """Height z at lateral positions y by linear interpolation of the points.

        Where the profile has a vertical face the highest point at that y is taken for a rail,
        the lowest for a wheel (the surface a vertical probe meets first).
        """
        return np.interp(np.asarray(y, dtype=float), self.y, self.z)

    # -- transformations -------------------------------------------------------------------
    def _replace(self, y: np.ndarray, z: np.ndarray, name: str, **changes: object) -> Profile:
        values = dict(
            kind=self.kind,
            name=name,
            flange_back_y=self.flange_back_y,
            tread_start_y=self.tread_start_y,
            source=self.source,
        )
        values.update(changes)
        return Profile(y, z, **values)  # type: ignore[arg-type]

    def shifted(self, dy: float = 0.0, dz: float = 0.0) -> Profile:
        """The same profile moved by (dy, dz) [m]."""
        fb = None if self.flange_back_y is None else self.flange_back_y + dy
        ts = None if self.tread_start_y is None else self.tread_start_y + dy
        return self._replace(
            self.y + dy, self.z + dz, self.name, flange_back_y=fb, tread_start_y=ts
        )

    def rotated(self, angle: float, centre: tuple[float, float] = (0.0, 0.0)) -> Profile:
        """The profile rotated by ``angle`` [rad] counter-clockwise in the (y, z) plane.

        For a rail, a positive angle tilts its head towards the track centre: an inclination
        of 1:40 is ``rotated(np.arctan(1 / 40))`` and the head then rises towards the field
        side, matching a coned tread.
        """
        c, s = np.cos(angle), np.sin(angle)
        y0, z0 = centre
        y = y0 + c * (self.y - y0) - s * (self.z - z0)
        z = z0 + s * (self.y - y0) + c * (self.z - z0)
        return self._replace(y, z, self.name)

    def mirrored(self) -> Profile:
        """Mirror image y -> -y (left <-> right), re-ordered by increasing y.

        The result is no longer canonical for tramdyn's contact code; use it for input
        conversion (profiles given for the other side) and for drawing the right-hand side.
        """
        fb = None if self.flange_back_y is None else -self.flange_back_y
        ts = None if self.tread_start_y is None else -self.tread_start_y
        return Profile(
            -self.y[::-1],
            self.z[::-1].copy(),
            kind=self.kind,
            name=f"{self.name} (mirrored)",
            flange_back_y=fb,
            tread_start_y=ts,
            source=self.source,
        )


def validate_points(y: np.ndarray, z: np.ndarray, what: str) -> None:
    """Check that (y, z) points can be a tramdyn profile; raise :class:`InputError` if not."""
    if y.shape != z.shape:
        raise InputError(f"{what} points", f"{y.size} y and {z.size} z values", "paired")
    if y.size < MIN_POINTS:
        raise InputError(f"{what} points", f"{y.size} points", f"at least {MIN_POINTS} points")
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(z))):
        raise InputError(f"{what} points", "NaN or infinite values", "finite numbers")
    step = np.diff(y)
    span = float(y.max() - y.min())
    if span <= 0:
        raise InputError(f"{what} lateral extent", span, "positive")
    tolerance = 1e-9 + 1e-6 * span
    if np.any(step < -tolerance):
        i = int(np.argmax(step < -tolerance))
        raise InputError(
            f"{what} point order",
            f"y goes back from {y[i]:.6g} m to {y[i + 1]:.6g} m at point {i + 1}",
            "monotonic in y (ordered from gauge side to field side, no undercut)",
        )
    if span > 1.0 or span < 5e-3:
        raise InputError(
            f"{what} lateral extent",
            f"{span:.6g} m",
            "between 5 mm and 1 m (are the points in metres? use the reader's unit option)",
        )
