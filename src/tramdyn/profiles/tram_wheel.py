"""A parametric tram wheel for grooved rail (no public point data exists; REFERENCE.md §4).

The profile, from the flange back to the field side (canonical coordinates, base module: y from
the taping line, negative towards the flange; z up, z = -(R - r0)):

- flange back: a convex arc, tangent to the wheel's inner (back) face plane
  ``y = flange_back_y`` at height ``back_tangent_height`` and tangent to the tip arc; its radius
  follows from these tangencies (it is the surface that bears on the guard of a grooved rail);
- flange tip: a convex arc of radius ``flange_tip_radius`` whose lowest point is
  ``flange_height`` below the taping line;
- flange flank: a straight line at ``flange_angle`` to the horizontal, placed so that the flange
  is ``flange_thickness`` thick (from the back face plane) at ``flange_thickness_height`` below
  the taping line (the EN 15313 way of measuring it, 10 mm; for a 20 mm flange this is also
  10 mm above the tip);
- flange root: a concave arc of radius ``flange_root_radius`` tangent to flank and tread;
- tread: a cone ``z = conicity * y`` up to the outer face, ``wheel_width`` from the back face;
  optionally worn hollow: a smooth concave band ``hollow_width`` wide and ``hollow_depth`` deep,
  starting where the root meets the tread (the profile is then re-referenced so that the taping
  line stays at z = 0).

The defaults are the new wheel: tread 1:20 and root R10 as the Italian tramway wheel profile
UNI 3332 has them, the rest documented assumptions. :data:`TRAM_WHEEL_WORN` is a worn state of
it. Every dimension and its source or reasoning is listed in docs/profiles.md. The recommended track
set-up for this wheel in the 60R2 grooved rail is :data:`tramdyn.profiles.library.TRAM_SETUP`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tramdyn.errors import InputError
from tramdyn.profiles import _shapes
from tramdyn.profiles.base import Profile
from tramdyn.profiles.grooved import RI60N
from tramdyn.profiles.standard import DEFAULT_STEP


@dataclass(frozen=True)
class TramWheelDimensions:
    """Dimensions of the tram wheel [m, rad]; the defaults are the new wheel (docs/profiles.md).

    Flange height and the flange-back geometry are those of the cone before any hollow wear.
    """

    conicity: float = 1 / 20  #: tread cone (tangent; UNI 3332: 1:20); 0: cylindrical
    flange_height: float = 0.020  #: taping line to flange tip
    flange_thickness: float = 0.022  #: from the back face plane to the flank ...
    flange_thickness_height: float = 0.010  #: ... this far below the taping line
    flange_angle: float = float(np.radians(70.0))  #: flank angle to the horizontal
    flange_tip_radius: float = 0.008
    flange_root_radius: float = 0.010  #: tread-flange fillet (UNI 3332: R10)
    flange_back_y: float = -0.055  #: back face plane, from the taping line
    back_tangent_height: float = 0.0  #: where the flange back touches the back face plane
    wheel_width: float = 0.110  #: back face to outer face
    hollow_depth: float = 0.0  #: worn tread: largest depth of the hollow [m]
    hollow_width: float = 0.0  #: worn tread: width of the hollow from the root/tread joint [m]


#: Defaults of :func:`tram_wheel`: the new wheel.
TRAM_WHEEL = TramWheelDimensions()

#: Width of the worn band of the tread, from the root/tread joint (docs/profiles.md, "Worn tram
#: wheel"): where the 1:20 tread runs on the 60R2 crown at TRAM_SETUP, from the root (flange on
#: the gauge corner) to the contact with the flange back on the guard (15 mm inside the
#: taping line when centred, +9.4 mm of play) plus a contact-patch half-width.
WORN_BAND_WIDTH = 0.024
#: A worn state of :data:`TRAM_WHEEL` on the 60R2 rail :data:`RI60N` (docs/profiles.md, "Worn
#: tram wheel"): root worn conformal to the rail's gauge corner (its radius + 0.5 mm: a
#: concave surface worn by a convex corner ends up no tighter than the corner, and with equal
#: radii the corner would touch only the root's ends), flange 1 mm thinner (the most the
#: 20 mm flange allows with that root while the 10 mm measuring point stays on the straight
#: flank), tread hollowed over the band it runs on, as deep as a concavity no tighter than the
#: rail crown allows: the hollow (1 - s^2)^3 of half-width h and depth d has its largest
#: curvature 6 d / h^2 at its bottom, and a rail of crown radius R wears a wheel no tighter
#: than 1/R (a tighter hollow would bear on its edges and wear them flat).
TRAM_WHEEL_WORN = TramWheelDimensions(
    flange_thickness=TRAM_WHEEL.flange_thickness - 0.001,
    flange_root_radius=RI60N.gauge_corner_radius + 0.0005,
    hollow_width=WORN_BAND_WIDTH,
    hollow_depth=(0.5 * WORN_BAND_WIDTH) ** 2 / (6 * RI60N.crown_radius),
)


def _check(d: TramWheelDimensions) -> None:
    def need(name: str, ok: bool, allowed: str) -> None:
        if not ok:
            raise InputError(f"tram wheel {name}", getattr(d, name), allowed)

    for name in TramWheelDimensions.__dataclass_fields__:
        need(name, bool(np.isfinite(getattr(d, name))), "a finite number")
    need("conicity", 0.0 <= d.conicity <= 0.2, "a tangent between 0 and 0.2")
    need("flange_height", 0.005 <= d.flange_height <= 0.040, "between 0.005 and 0.040 m")
    need("flange_thickness", 0.010 <= d.flange_thickness <= 0.040, "between 0.010 and 0.040 m")
    need(
        "flange_thickness_height",
        0.0 < d.flange_thickness_height < d.flange_height,
        "between 0 and the flange height",
    )
    need(
        "flange_angle",
        np.radians(45.0) <= d.flange_angle <= np.radians(85.0),
        "between 45° and 85° (in radians)",
    )
    need("flange_tip_radius", 0.001 <= d.flange_tip_radius <= 0.030, "between 0.001 and 0.030 m")
    need(
        "flange_root_radius", 0.002 <= d.flange_root_radius <= 0.040, "between 0.002 and 0.040 m"
    )
    need("flange_back_y", -0.100 <= d.flange_back_y <= -0.030, "between -0.100 and -0.030 m")
    need(
        "back_tangent_height",
        -0.5 * d.flange_height <= d.back_tangent_height <= 0.01,
        "between -flange_height/2 and 0.01 m",
    )
    need(
        "wheel_width",
        -d.flange_back_y + 0.010 <= d.wheel_width <= 0.200,
        "at least 10 mm more than the back face distance and at most 0.200 m",
    )
    need("hollow_depth", 0.0 <= d.hollow_depth <= 0.005, "between 0 and 0.005 m")
    need("hollow_width", 0.0 <= d.hollow_width <= 0.150, "between 0 and 0.150 m")
    need(
        "hollow_width",
        d.hollow_depth == 0.0 or d.hollow_width >= 0.005,
        "at least 0.005 m when hollow_depth > 0",
    )


def tram_wheel_geometry(d: TramWheelDimensions = TRAM_WHEEL) -> dict[str, tuple[float, ...]]:
    """Centres, radii and tangent points of the construction (all in metres)."""
    _check(d)
    alpha = d.flange_angle
    flank_dir = np.array([np.cos(alpha), np.sin(alpha)])  # up the flank, towards the tread
    flank_normal = np.array([-np.sin(alpha), np.cos(alpha)])  # into the flange material
    p_thick = np.array([d.flange_back_y + d.flange_thickness, -d.flange_thickness_height])
    # tip arc: lowest point at -h, tangent to the flank line
    r_t = d.flange_tip_radius
    tip_z = -d.flange_height + r_t
    tip_y = p_thick[0] + (np.cos(alpha) * (tip_z - p_thick[1]) - r_t) / np.sin(alpha)
    tip_centre = np.array([tip_y, tip_z])
    flank_bottom = tip_centre - r_t * flank_normal
    # flange back arc: centre (y_b + R, z_b), internally tangent to the tip arc
    a = d.flange_back_y - tip_y
    b = d.back_tangent_height - tip_z
    if not a + r_t < 0:
        raise InputError(
            "tram wheel flange_back_y", d.flange_back_y,
            "far enough behind the flange tip arc (thicker flange or smaller tip radius)",
        )
    r_back = (r_t**2 - a**2 - b**2) / (2 * (a + r_t))
    if not r_back > r_t:
        raise InputError(
            "tram wheel back_tangent_height", d.back_tangent_height,
            "low enough for a convex flange back (back arc larger than the tip arc)",
        )
    back_centre = np.array([d.flange_back_y + r_back, d.back_tangent_height])
    towards_tip = (tip_centre - back_centre) / np.hypot(*(tip_centre - back_centre))
    back_tip_joint = back_centre + r_back * towards_tip
    # root arc: concave, centre below both the flank line and the tread line
    lam = d.conicity
    tread_normal = np.array([-lam, 1.0]) / np.hypot(lam, 1.0)
    r_r = d.flange_root_radius
    matrix = np.array([flank_normal, tread_normal])
    rhs = np.array([flank_normal @ p_thick - r_r, -r_r])
    root_centre = np.linalg.solve(matrix, rhs)
    flank_top = root_centre + r_r * flank_normal
    root_tread_joint = root_centre + r_r * tread_normal
    # the middle of the root arc (by angle): the tread/flange boundary (tread_start_y)
    bisector = (flank_normal + tread_normal) / np.hypot(*(flank_normal + tread_normal))
    root_middle = root_centre + r_r * bisector
    outer_y = d.flange_back_y + d.wheel_width
    checks = (
        (flank_top[1] > flank_bottom[1], "flange_root_radius", "small enough to leave a flank"),
        (
            flank_bottom[1] <= p_thick[1] <= flank_top[1],
            "flange_thickness_height",
            "on the straight flank (between the tip and root arcs)",
        ),
        (back_tip_joint[1] < d.back_tangent_height, "back_tangent_height", "above the tip"),
        (root_tread_joint[0] < outer_y, "wheel_width", "wide enough to reach past the root"),
        (
            root_tread_joint[0] + d.hollow_width <= outer_y,
            "hollow_width",
            "within the tread (from the root/tread joint to the outer face)",
        ),
    )
    for ok, name, allowed in checks:
        if not ok:
            raise InputError(f"tram wheel {name}", getattr(d, name), allowed)
    del flank_dir
    return {
        "back_centre": tuple(back_centre),
        "back_radius": (float(r_back),),
        "back_start": (d.flange_back_y, d.back_tangent_height),
        "back_tip_joint": tuple(back_tip_joint),
        "tip_centre": tuple(tip_centre),
        "flank_bottom": tuple(flank_bottom),
        "flank_top": tuple(flank_top),
        "root_centre": tuple(root_centre),
        "root_tread_joint": tuple(root_tread_joint),
        "root_middle": tuple(root_middle),
        "outer_end": (outer_y, lam * outer_y),
    }


def _angle(point, centre) -> float:
    return float(np.arctan2(point[1] - centre[1], point[0] - centre[0]))


def hollow_wear(y: np.ndarray, start: float, width: float, depth: float) -> np.ndarray:
    """Height [m] the hollow raises the tread by (material worn off): ``depth (1 - s^2)^3`` with
    s = (y - centre) / (width / 2) on the band [start, start + width], 0 outside. Twice
    continuously differentiable, so the worn tread stays smooth where the band ends."""
    y = np.asarray(y, dtype=float)
    if depth == 0.0:
        return np.zeros_like(y)
    half = 0.5 * width
    s = (y - (start + half)) / half
    return np.where(np.abs(s) < 1.0, depth * (1.0 - s * s) ** 3, 0.0)


def tram_wheel(
    step: float = DEFAULT_STEP, name: str = "tram wheel", **dimensions: float
) -> Profile:
    """The parametric tram wheel in canonical coordinates, points at most ``step`` [m] apart.

    Keyword arguments override the fields of :class:`TramWheelDimensions` (SI units, angles in
    radians); an unknown keyword raises :class:`~tramdyn.errors.InputError`. The tread/flange
    boundary ``tread_start_y`` is the middle of the root arc: with the root fillet between the
    tread contact and the flank contact, a patch on the tread side of it is a tread contact,
    one on the flank side a flange contact (docs/profiles.md).
    """
    unknown = sorted(set(dimensions) - set(TramWheelDimensions.__dataclass_fields__))
    if unknown:
        raise InputError(
            "tram wheel parameter", ", ".join(unknown),
            "one of " + ", ".join(TramWheelDimensions.__dataclass_fields__),
        )
    d = TramWheelDimensions(**{k: float(v) for k, v in dimensions.items()})
    g = tram_wheel_geometry(d)
    r_back = g["back_radius"][0]
    back_end = _angle(g["back_tip_joint"], g["back_centre"]) % (2 * np.pi)
    back = _shapes.arc(g["back_centre"], r_back, np.pi, back_end, step)
    tip_start = _angle(g["back_tip_joint"], g["tip_centre"])
    tip_end = _angle(g["flank_bottom"], g["tip_centre"])
    if tip_end < tip_start:
        tip_end += 2 * np.pi
    # split at the lowest point so that the flange tip is a sample point
    tip = _shapes.join([
        _shapes.arc(g["tip_centre"], d.flange_tip_radius, tip_start, -0.5 * np.pi, step),
        _shapes.arc(g["tip_centre"], d.flange_tip_radius, -0.5 * np.pi, tip_end, step),
    ], tolerance=1e-12)
    flank = _shapes.line(g["flank_bottom"], g["flank_top"], step)
    root = _shapes.arc(
        g["root_centre"], d.flange_root_radius, _angle(g["flank_top"], g["root_centre"]),
        _angle(g["root_tread_joint"], g["root_centre"]), step,
    )
    start = g["root_tread_joint"][0]
    if d.hollow_depth > 0.0:
        tread = _shapes.graph(
            lambda y: d.conicity * y + hollow_wear(y, start, d.hollow_width, d.hollow_depth),
            start, g["outer_end"][0], step,
        )
        tread[1][0] = g["root_tread_joint"][1]  # exactly the root's end (the hollow is 0 there)
    else:
        tread = _shapes.line(g["root_tread_joint"], g["outer_end"], step)
    y, z = _shapes.join([back, tip, flank, root, tread], tolerance=1e-9)
    # the worn taping line is the new reference: z = 0 at y = 0
    z = z - float(hollow_wear(np.array([0.0]), start, d.hollow_width, d.hollow_depth)[0])
    return Profile(
        y,
        z,
        kind="wheel",
        name=name,
        flange_back_y=d.flange_back_y,
        tread_start_y=float(g["root_middle"][0]),
        source="parametric tram wheel, dimensions and sources in docs/profiles.md",
    )


def tram_wheel_worn(step: float = DEFAULT_STEP, name: str = "tram wheel worn") -> Profile:
    """The worn tram wheel :data:`TRAM_WHEEL_WORN` (docs/profiles.md, "Worn tram wheel")."""
    from dataclasses import asdict

    return tram_wheel(step=step, name=name, **asdict(TRAM_WHEEL_WORN))
