"""Kalker's creepage and spin coefficients C11, C22, C23, C33 of the linear theory.

Linear theory (Kalker 1967; 1990, *Three-dimensional elastic bodies in rolling contact*),
c = sqrt(a b), G the shear modulus, forces of the rail on the wheel in the contact frame:

    Fx = -G c^2 C11 xi,   Fy = -G c^2 C22 eta - G c^3 C23 phi,   Mz = G c^3 C23 eta - G c^4 C33 phi.

Data. C11, C22 and C23: Kalker's Table E.3 exactly as in CONTACT (Vollebregt, ``src/m_hertz.f90``,
routine ``linrol``), read through the project's search tool. C33 (not in ``linrol``): the spin
column of the same table of Kalker (1967 thesis table, repeated as Table E.3 of the 1990 book and
in the railway-dynamics handbooks), entered from those reproductions: no copy of that column could
be retrieved with the project's tools to check the typing against. Every C33 value was therefore
checked against an independent computation: ``solve_linear_theory`` in
this module, a boundary-element solution of Kalker's exact linear theory (full adhesion,
quasi-identical half-spaces), extrapolated in the grid size. It reproduces the verified C11, C22,
C23 columns within 1.5 % (mean 0.2 %) and every C33 value within 1.3 % (mean 0.3 %), see
docs/validation/contact_mechanics.md.

Interpolation: g = min(a/b, b/a); between the rows g = 0.1 ... 1.0 of the table for a <= b
(g = a/b) or a >= b (g = b/a), linear in g of g^p C, with p the leading power of the slender
asymptotes (a <= b: p = 0, 0, 0, 1 for C11, C22, C23, C33; a >= b: p = 1, 1, 1.5, 0); then in nu
CONTACT's parabola in 1/C through nu = 0, 0.25, 0.5:
1/C(nu) = 8(nu-.25)(nu-.5)/C(0) - 16 nu (nu-.5)/C(.25) + 8 nu (nu-.25)/C(.5).
``linrol`` interpolates C itself linearly in g (p = 0). Between the nodes that is up to 16 % off
where C varies like 1/g (C23 at b/a = 0.15; C33 at a/b = 0.15: 11 %), measured against the
boundary-element solution; with the powers p the largest deviation is 1.6 %. At the nodes both
are exact.

Asymptotes below g = 0.1. C11, C22, C23: Kalker's slender-ellipse asymptotes as in ``linrol``.
C33, a << b: C33 = pi^2 / (16 (1 - nu) g), derived here from strip theory (each strip along x a
two-dimensional rolling contact with F' = -pi G a(y) xi_local / (2 (1 - nu)), the same strip law
that gives the C11 asymptote pi^2 / (4 (1 - nu)); spin makes xi_local = -phi y). C33, a >> b: no
asymptote was available to us; the numerical solution shows C33 nearly constant in g below
g = 0.2 (docs), so C33 is held at its g = 0.1 value there.
``linrol`` switches from table to asymptote with a jump at g = 0.1 (up to 6 %, listed in the docs);
a jump in the coefficients would make the creep forces jump with the patch shape during a time
step, so here the asymptote is blended into the table: C(g) = C_asym(g) (1 + (r - 1) g / 0.1)
with r = C_table(0.1) / C_asym(0.1). It equals the table at g = 0.1 and tends to the asymptote as
g -> 0.
"""

from __future__ import annotations

import math

import numpy as np

from tramdyn.errors import InputError
from tramdyn.kernel import kernel

# Kalker's Table E.3, index [case, row, coefficient, nu]:
#   case 0: a <= b, g = a/b;  case 1: a >= b, g = b/a;  row k: g = 0.1 (k + 1);
#   coefficient: C11, C22, C23, C33;  nu = 0, 0.25, 0.5.
# C11..C23: CONTACT src/m_hertz.f90, subroutine linrol (Vollebregt), "Table E.3 of [4]" (Kalker
# 1990). C33: Kalker's table (see module docstring), each value verified by solve_linear_theory.
_TABLE_A_LE_B = (
    # C11               C22                 C23                 C33
    ((2.51, 3.31, 4.85), (2.51, 2.52, 2.53), (0.334, 0.473, 0.731), (6.42, 8.28, 11.7)),
    ((2.59, 3.37, 4.81), (2.59, 2.63, 2.66), (0.483, 0.603, 0.809), (3.46, 4.27, 5.66)),
    ((2.68, 3.44, 4.80), (2.68, 2.75, 2.81), (0.607, 0.715, 0.889), (2.49, 2.96, 3.72)),
    ((2.78, 3.53, 4.82), (2.78, 2.88, 2.98), (0.720, 0.823, 0.977), (2.02, 2.32, 2.77)),
    ((2.88, 3.62, 4.83), (2.88, 3.01, 3.14), (0.827, 0.929, 1.07), (1.74, 1.93, 2.22)),
    ((2.98, 3.72, 4.91), (2.98, 3.14, 3.31), (0.930, 1.03, 1.18), (1.56, 1.68, 1.86)),
    ((3.09, 3.81, 4.97), (3.09, 3.28, 3.48), (1.03, 1.14, 1.29), (1.43, 1.50, 1.60)),
    ((3.19, 3.91, 5.05), (3.19, 3.41, 3.65), (1.13, 1.25, 1.40), (1.34, 1.37, 1.42)),
    ((3.29, 4.01, 5.12), (3.29, 3.54, 3.82), (1.23, 1.36, 1.51), (1.27, 1.27, 1.27)),
    ((3.40, 4.12, 5.20), (3.40, 3.67, 3.98), (1.33, 1.47, 1.63), (1.21, 1.19, 1.16)),
)
_TABLE_A_GE_B = (
    ((10.7, 11.7, 12.9), (10.7, 12.8, 16.0), (12.2, 14.6, 18.0), (0.795, 0.526, 0.228)),
    ((6.96, 7.78, 8.82), (6.96, 8.14, 9.79), (5.72, 6.63, 7.89), (0.828, 0.601, 0.341)),
    ((5.57, 6.34, 7.34), (5.57, 6.40, 7.51), (3.79, 4.32, 5.01), (0.868, 0.674, 0.446)),
    ((4.84, 5.57, 6.57), (4.84, 5.48, 6.31), (2.88, 3.24, 3.70), (0.912, 0.747, 0.549)),
    ((4.37, 5.10, 6.11), (4.37, 4.90, 5.56), (2.35, 2.62, 2.96), (0.958, 0.819, 0.650)),
    ((4.06, 4.78, 5.80), (4.06, 4.50, 5.04), (2.01, 2.23, 2.50), (1.01, 0.892, 0.751)),
    ((3.82, 4.54, 5.58), (3.82, 4.21, 4.67), (1.76, 1.95, 2.18), (1.05, 0.965, 0.852)),
    ((3.65, 4.36, 5.42), (3.65, 3.99, 4.39), (1.58, 1.75, 1.94), (1.10, 1.04, 0.954)),
    ((3.51, 4.22, 5.30), (3.51, 3.81, 4.16), (1.44, 1.59, 1.77), (1.16, 1.11, 1.06)),
    ((3.40, 4.12, 5.20), (3.40, 3.67, 3.98), (1.33, 1.47, 1.63), (1.21, 1.19, 1.16)),
)
#: Kalker's table as an array [case, row, coefficient, nu] (read-only copy for tests and docs).
KALKER_TABLE = np.array([_TABLE_A_LE_B, _TABLE_A_GE_B], dtype=np.float64)
KALKER_TABLE.setflags(write=False)
#: Poisson ratios of the table columns.
KALKER_TABLE_POISSON = (0.0, 0.25, 0.5)
#: Table rows g = 0.1 ... 1.0.
KALKER_TABLE_G = tuple(0.1 * (k + 1) for k in range(10))
#: Below this g the (blended) asymptotes are used.
KALKER_G_ASYMPTOTE = 0.1
#: Smallest g used (guards 1/g of the asymptotes for degenerate patches).
KALKER_G_FLOOR = 1.0e-6

_TABLE = np.array(KALKER_TABLE)  # numba freezes global arrays as constants
#: Powers p of the interpolation of g^p C in g, [case, coefficient] (module docstring).
KALKER_G_POWER = np.array([[0.0, 0.0, 0.0, 1.0], [1.0, 1.0, 1.5, 0.0]])
KALKER_G_POWER.setflags(write=False)
_G_POWER = np.array(KALKER_G_POWER)


@kernel
def _nu_parabola(c0: float, c25: float, c50: float, nu: float) -> float:
    """CONTACT's interpolation in nu: a parabola in 1/C through nu = 0, 0.25, 0.5."""
    inv = (
        8.0 * (nu - 0.25) * (nu - 0.5) / c0
        - 16.0 * nu * (nu - 0.5) / c25
        + 8.0 * nu * (nu - 0.25) / c50
    )
    return 1.0 / inv


@kernel
def _scaled_weight(ratio: float, power: float) -> float:
    """ratio^power for the powers 0, 1, 1.5 used here (no pow call), general otherwise."""
    if power == 0.0:
        return 1.0
    if power == 1.0:
        return ratio
    if power == 1.5:
        return ratio * math.sqrt(ratio)
    return ratio**power


@kernel
def _table_row(g: float) -> tuple[int, float, float, float]:
    """Row k (g_k = 0.1 (k + 1) <= g), weight t of row k + 1, ratios g_k / g and g_(k+1) / g."""
    u = g * 10.0 - 1.0
    row = int(u)
    if row < 0:
        row = 0
    elif row > 8:
        row = 8
    return row, u - row, 0.1 * (row + 1) / g, 0.1 * (row + 2) / g


@kernel
def _table_coefficient(
    case: int, row: int, t: float, ratio0: float, ratio1: float, coefficient: int, nu: float
) -> float:
    """g^p C linear in g between rows ``row`` and ``row + 1``, then the nu-parabola."""
    power = _G_POWER[case, coefficient]
    w0 = (1.0 - t) * _scaled_weight(ratio0, power)
    w1 = t * _scaled_weight(ratio1, power)
    c0 = w0 * _TABLE[case, row, coefficient, 0] + w1 * _TABLE[case, row + 1, coefficient, 0]
    c25 = w0 * _TABLE[case, row, coefficient, 1] + w1 * _TABLE[case, row + 1, coefficient, 1]
    c50 = w0 * _TABLE[case, row, coefficient, 2] + w1 * _TABLE[case, row + 1, coefficient, 2]
    return _nu_parabola(c0, c25, c50, nu)


@kernel
def _table_value(case: int, g: float, coefficient: int, nu: float) -> float:
    """Interpolated table value of one coefficient at g (0.1 <= g <= 1)."""
    row, t, ratio0, ratio1 = _table_row(g)
    return _table_coefficient(case, row, t, ratio0, ratio1, coefficient, nu)


@kernel
def kalker_asymptotes(case: int, g: float, nu: float) -> tuple[float, float, float, float]:
    """Slender-ellipse asymptotes (C11, C22, C23, C33) for g -> 0 (unblended).

    case 0 (a << b, g = a/b) and case 1 (a >> b, g = b/a); C11..C23 as CONTACT ``linrol``,
    C33 see the module docstring (case 1: NaN, no asymptote; the caller holds the table value).
    """
    pi = math.pi
    if case == 0:
        c11 = pi * pi / (4.0 * (1.0 - nu))
        c22 = pi * pi / 4.0
        c23 = pi * math.sqrt(g) / (3.0 * (1.0 - nu)) * (1.0 + nu * (math.log(16.0 / g) - 5.0))
        c33 = pi * pi / (16.0 * (1.0 - nu) * g)
        return c11, c22, c23, c33
    big_l = math.log(16.0 / (g * g))
    c11 = 2.0 * pi / ((big_l - 2.0 * nu) * g) * (1.0 + (3.0 - math.log(4.0)) / (big_l - 2.0 * nu))
    den = (1.0 - nu) * big_l + 2.0 * nu
    c22 = 2.0 * pi / g * (1.0 + (1.0 - nu) * (3.0 - math.log(4.0)) / den) / den
    c23 = 2.0 * pi / (3.0 * g**1.5 * ((1.0 - nu) * big_l - 2.0 + 4.0 * nu))
    return c11, c22, c23, math.nan


@kernel
def _blended(case: int, g: float, coefficient: int, nu: float, asym_g: float, asym_01: float):
    ratio = _table_value(case, KALKER_G_ASYMPTOTE, coefficient, nu) / asym_01
    return asym_g * (1.0 + (ratio - 1.0) * g / KALKER_G_ASYMPTOTE)


@kernel
def kalker_coefficients(a: float, b: float, nu: float) -> tuple[float, float, float, float]:
    """Kalker's coefficients (C11, C22, C23, C33) [-] for semi-axes a (rolling x), b (lateral).

    Args:
        a: semi-axis along the rolling direction [m] (> 0).
        b: lateral semi-axis [m] (> 0).
        nu: Poisson's ratio [-], tabulated for 0 <= nu <= 0.5 (outside: parabola extrapolated).
    An empty patch (a <= 0 or b <= 0) returns zeros.
    """
    if a <= 0.0 or b <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    if a <= b:
        case = 0
        g = a / b
    else:
        case = 1
        g = b / a
    if g >= KALKER_G_ASYMPTOTE:
        row, t, r0, r1 = _table_row(g)
        return (
            _table_coefficient(case, row, t, r0, r1, 0, nu),
            _table_coefficient(case, row, t, r0, r1, 1, nu),
            _table_coefficient(case, row, t, r0, r1, 2, nu),
            _table_coefficient(case, row, t, r0, r1, 3, nu),
        )
    if g < KALKER_G_FLOOR:
        g = KALKER_G_FLOOR
    s11, s22, s23, s33 = kalker_asymptotes(case, g, nu)
    t11, t22, t23, t33 = kalker_asymptotes(case, KALKER_G_ASYMPTOTE, nu)
    c11 = _blended(case, g, 0, nu, s11, t11)
    c22 = _blended(case, g, 1, nu, s22, t22)
    c23 = _blended(case, g, 2, nu, s23, t23)
    if case == 0:
        c33 = _blended(case, g, 3, nu, s33, t33)
    else:
        c33 = _table_value(case, KALKER_G_ASYMPTOTE, 3, nu)
    return c11, c22, c23, c33


def check_poisson(poisson: float) -> float:
    """Validate a Poisson ratio for the creep laws (Kalker's table covers 0 ... 0.5)."""
    if not (math.isfinite(poisson) and 0.0 <= poisson <= 0.5):
        raise InputError("poisson", poisson, "in [0, 0.5] (range of Kalker's table)")
    return float(poisson)


# ---------------------------------------------------------------------------------------------
# Independent check: boundary-element solution of Kalker's exact linear theory (pure numpy).
# ---------------------------------------------------------------------------------------------


def _log_x_plus_r(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """ln(x + sqrt(x^2 + y^2)) without cancellation for x < 0 (y != 0)."""
    abs_y = np.abs(y)
    return np.log(abs_y) + np.arcsinh(x / abs_y)


def _rectangle_integrals(dx: np.ndarray, dy: np.ndarray, half_x, half_y):
    """Integrals of 1/r, X^2/r^3, Y^2/r^3, XY/r^3 over a source rectangle.

    (dx, dy) = field point minus rectangle centre; antiderivatives in X, Y:
    1/r -> X ln(Y+r) + Y ln(X+r);  X^2/r^3 -> Y ln(X+r);  Y^2/r^3 -> X ln(Y+r);  XY/r^3 -> -r.
    """
    total = [0.0, 0.0, 0.0, 0.0]
    for sx, sy, sign in ((1, 1, 1), (-1, 1, -1), (1, -1, -1), (-1, -1, 1)):
        x = dx + sx * half_x
        y = dy + sy * half_y
        ln_x = _log_x_plus_r(x, y)
        ln_y = _log_x_plus_r(y, x)
        total[0] = total[0] + sign * (x * ln_y + y * ln_x)
        total[1] = total[1] + sign * (y * ln_x)
        total[2] = total[2] + sign * (x * ln_y)
        total[3] = total[3] - sign * np.hypot(x, y)
    return total


def solve_linear_theory(
    a_over_b: float, poisson: float, n_strips: int = 24, n_per_strip: int = 24
) -> tuple[float, float, float, float, float]:
    """Kalker's linear-theory coefficients by a boundary-element solution (slow reference).

    Steady rolling of quasi-identical elastic half-spaces with full adhesion on the ellipse
    x^2/a^2 + y^2/b^2 <= 1 (c = sqrt(ab) = 1, G = 1). The ellipse is cut into ``n_strips``
    strips along x (edges at b sin(theta), theta uniform, chord chosen to keep each strip's exact
    area), each into ``n_per_strip`` rectangles with uniform tractions. The surface displacement
    difference u = u_wheel - u_rail follows from the Boussinesq-Cerruti point-force solution
    integrated over each rectangle; the no-slip condition of steady rolling in +x,
    (u(x + dx) - u(x)) / dx = (xi - phi y, eta + phi x), is imposed at every element (the upstream
    point of a leading element lies outside the patch and carries no traction).

    Returns (C11, C22, C23, C32, C33) with Fx = -C11 xi, Fy = -C22 eta - C23 phi,
    Mz = C32 eta - C33 phi; the theory's reciprocity gives C32 = C23. The discretisation error
    is O(1/n): use ``linear_theory_extrapolated`` for table-grade values. Cost O(n^6) time,
    O(n^4) memory (n = 32: about 3 s and 0.3 GB).
    """
    a = math.sqrt(a_over_b)
    b = 1.0 / a
    edges = b * np.sin(np.linspace(-0.5 * math.pi, 0.5 * math.pi, n_strips + 1))
    y_centre = 0.5 * (edges[1:] + edges[:-1])
    half_y = 0.5 * (edges[1:] - edges[:-1])

    def strip_area_primitive(y):
        t = np.arcsin(np.clip(y / b, -1.0, 1.0))
        return a * b * (t + np.sin(t) * np.cos(t))

    strip_area = strip_area_primitive(edges[1:]) - strip_area_primitive(edges[:-1])
    chord_half = strip_area / (4.0 * half_y)
    step = 2.0 * chord_half / n_per_strip
    offsets = np.arange(n_per_strip) + 0.5
    x = (chord_half[:, None] - offsets[None, :] * step[:, None]).ravel()
    y = np.repeat(y_centre, n_per_strip)
    hx = np.repeat(0.5 * step, n_per_strip)
    hy = np.repeat(half_y, n_per_strip)
    dxe = 2.0 * hx
    nu = poisson

    def influence(field_x, field_y):
        integrals = _rectangle_integrals(
            field_x[:, None] - x[None, :], field_y[:, None] - y[None, :], hx[None, :], hy[None, :]
        )
        i1, ixx, iyy, ixy = integrals
        return (
            ((1.0 - nu) * i1 + nu * ixx) / math.pi,
            nu * ixy / math.pi,
            ((1.0 - nu) * i1 + nu * iyy) / math.pi,
        )

    here = influence(x, y)
    upstream = influence(x + dxe, y)
    d_xx, d_xy, d_yy = ((upstream[k] - here[k]) / dxe[:, None] for k in range(3))
    matrix = np.block([[d_xx, d_xy], [d_xy, d_yy]])
    n = x.size
    rhs = np.stack(
        [
            np.concatenate([np.ones(n), np.zeros(n)]),  # xi = 1
            np.concatenate([np.zeros(n), np.ones(n)]),  # eta = 1
            np.concatenate([-y, x]),  # phi = 1
        ],
        axis=1,
    )
    traction = np.linalg.solve(matrix, rhs)
    area = 4.0 * hx * hy
    px, py = traction[:n], traction[n:]
    fx = area @ px
    fy = area @ py
    mz = area @ (x[:, None] * py - y[:, None] * px)
    return (-fx[0], -fy[1], -fy[2], mz[1], -mz[2])


def linear_theory_extrapolated(
    a_over_b: float, poisson: float, resolutions: tuple[int, ...] = (16, 24, 32)
) -> np.ndarray:
    """``solve_linear_theory`` on several grids n x n, fitted as C0 + k1/n + k2/n^2 ... -> C0.

    Returns the array (C11, C22, C23, C32, C33) extrapolated to an infinitely fine grid.
    """
    values = np.array([solve_linear_theory(a_over_b, poisson, n, n) for n in resolutions])
    design = np.array([[n ** (-k) for k in range(len(resolutions))] for n in resolutions])
    return np.linalg.solve(design, values)[0]
