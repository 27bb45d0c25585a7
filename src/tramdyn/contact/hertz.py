"""Hertz normal contact of one patch: the exact elliptic-integral solution, tabulated for numba.

Inputs are the curvature sums of the two bodies at the contact point: ``A`` along the rolling
direction x and ``B`` laterally [1/m] (A + B = half the sum of the four principal curvatures),
and the combined modulus E* [Pa] (``combined_modulus``). Outputs are the semi-axes a (along x)
and b (lateral) [m], the approach (virtual penetration) delta [m] and the normal force N [N],
related by N = C_H delta^1.5.

Exact solution (Vollebregt, CONTACT ``src/m_hertz.f90``, routines ``hzcalc3d`` / ``eli``;
cross-checked against Johnson, *Contact Mechanics*, 1985, sec. 4.2): with g = minor/major
semi-axis ratio, k^2 = 1 - g^2, K = K(k), E = E(k) the complete elliptic integrals,

    min(A, B) / max(A, B) = g^2 (K - E) / (E - g^2 K),
    c = sqrt(a b) = (3 N rho E / (4 pi E* sqrt(g)))^(1/3),    rho = 2 / (A + B),
    delta = 2 g c^2 K / (rho E).

The major axis lies along the direction of the smaller curvature sum. scipy's ``ellipk`` and
``ellipe`` take the *parameter* m = k^2 (not the modulus k); K is evaluated with ``ellipkm1``
(argument 1 - m = g^2) so that very elongated ellipses keep full precision.

The dimensionless factors depend on the curvature ratio q = min(A, B) / max(A, B) only. They are
tabulated once at import on ``HERTZ_TABLE_SIZE`` nodes uniform in ln q over
[``HERTZ_RATIO_MIN``, 1] and read by the numba kernels (module-level arrays are compile-time
constants for numba). Linear interpolation of the logarithms of the factors on that grid is
accurate to better than 1e-6 relative (see tests/contact/test_hertz.py).

Degenerate curvatures. A curvature sum <= 0 (conformal or concave contact: the bodies'
curvatures cancel or the gap opens in that direction) has no Hertzian solution. Rather than fail
inside a time step, the kernels clamp it to ``HERTZ_RATIO_MIN`` times the other sum, which gives
the most elongated ellipse of the table (the patch then grows along that direction as a long,
narrow strip, which is the physical tendency). Ratios below ``HERTZ_RATIO_MIN`` are clamped the
same way. If both sums are <= 0 they are replaced by ``MIN_CURVATURE_SUM`` (a sphere of radius
500 m on a plane): such a patch is not meaningful and the geometry layer should not produce it.
"""

from __future__ import annotations

import math

import numpy as np

from tramdyn.errors import InputError
from tramdyn.kernel import kernel

#: Smallest tabulated curvature ratio min(A, B) / max(A, B); smaller ratios are clamped to it.
HERTZ_RATIO_MIN = 1.0e-4
#: Number of table nodes, uniform in ln(ratio) over [HERTZ_RATIO_MIN, 1].
HERTZ_TABLE_SIZE = 2001
#: Curvature sum [1/m] used when both A and B are <= 0 (see module docstring).
MIN_CURVATURE_SUM = 1.0e-3


def combined_modulus(shear_modulus: float, poisson: float) -> float:
    """Combined (contact) modulus E* [Pa] of two bodies of the same elastic material.

    E* = E / (2 (1 - nu^2)) with Young's modulus E = 2 G (1 + nu), i.e. E* = G / (1 - nu).

    Args:
        shear_modulus: shear modulus G [Pa], > 0.
        poisson: Poisson's ratio nu [-], in (-1, 0.5].
    """
    if not (math.isfinite(shear_modulus) and shear_modulus > 0.0):
        raise InputError("shear_modulus", shear_modulus, "a finite number > 0 [Pa]")
    if not (math.isfinite(poisson) and -1.0 < poisson <= 0.5):
        raise InputError("poisson", poisson, "in (-1, 0.5]")
    young = 2.0 * shear_modulus * (1.0 + poisson)
    return young / (2.0 * (1.0 - poisson * poisson))


def curvature_ratio_function(g: np.ndarray | float) -> np.ndarray:
    """Curvature ratio q = min/max of the curvature sums for semi-axis ratio g = minor/major.

    q(g) = g^2 (K - E) / (E - g^2 K).
    Increases monotonically from 0 (g -> 0) to 1 (g = 1). Pure numpy/scipy.
    """
    g = np.asarray(g, dtype=float)
    g2 = g * g
    from scipy.special import ellipe, ellipkm1  # here: see _table

    k_int = ellipkm1(g2)  # K(m) with m = 1 - g^2
    e_int = ellipe(1.0 - g2)
    with np.errstate(invalid="ignore", divide="ignore"):
        q = g2 * (k_int - e_int) / (e_int - g2 * k_int)
    return np.where(g >= 1.0, 1.0, q)


def semi_axis_ratio(curvature_ratio: np.ndarray | float, iterations: int = 80) -> np.ndarray:
    """Semi-axis ratio g = minor/major for curvature ratio q = min(A, B)/max(A, B) in (0, 1].

    Vectorised bisection in ln g on the exact relation ``curvature_ratio_function``.
    """
    q = np.atleast_1d(np.asarray(curvature_ratio, dtype=float))
    lo = np.full(q.shape, math.log(1.0e-9))
    hi = np.zeros(q.shape)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        too_high = curvature_ratio_function(np.exp(mid)) > q
        hi = np.where(too_high, mid, hi)
        lo = np.where(too_high, lo, mid)
    g = np.exp(0.5 * (lo + hi))
    return np.where(q >= 1.0, 1.0, g)


def _build_table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """ln g, ln c-factor and ln delta-factor on nodes uniform in ln q.

    c = cfac * (N rho / E*)^(1/3) and delta = lam * (N rho / E*)^(2/3) / rho, so that
    the table is independent of load, size and material.
    """
    log_q = np.linspace(math.log(HERTZ_RATIO_MIN), 0.0, HERTZ_TABLE_SIZE)
    g = semi_axis_ratio(np.exp(log_q))
    g[-1] = 1.0
    g2 = g * g
    from scipy.special import ellipe, ellipkm1  # here: see _table

    k_int = ellipkm1(g2)
    e_int = ellipe(1.0 - g2)
    cfac = (3.0 * e_int / (4.0 * math.pi * np.sqrt(g))) ** (1.0 / 3.0)
    lam = 2.0 * g * k_int / e_int * cfac**2
    return np.log(g), np.log(cfac), np.log(lam)


def _table() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_build_table`, kept in the package's cache folder (that of numba's cache, one per
    source digest): building it imports scipy.special, 0.2 s of every start, which a warm start
    then skips (issue 19's 1.5 s to the first step)."""
    from tramdyn import _numba_cache_dir
    from tramdyn.io import atomic_path

    try:
        path = _numba_cache_dir() / f"hertz_table_{HERTZ_TABLE_SIZE}.npy"
        table = np.load(path) if path.is_file() else None
    except (OSError, ValueError):
        path, table = None, None
    if table is not None and table.shape == (3, HERTZ_TABLE_SIZE) and np.all(np.isfinite(table)):
        return table[0], table[1], table[2]
    built = _build_table()
    if path is not None:
        try:
            with atomic_path(path) as tmp:
                np.save(tmp, np.array(built))
        except OSError:  # a read-only cache: built again next time
            pass
    return built


_LOG_G, _LOG_CFAC, _LOG_LAMBDA = _table()
_LOG_Q_MIN = math.log(HERTZ_RATIO_MIN)
_LOG_Q_STEP = -_LOG_Q_MIN / (HERTZ_TABLE_SIZE - 1)


@kernel
def hertz_shape_factors(
    curvature_x: float, curvature_y: float
) -> tuple[float, float, float, float]:
    """Load-independent Hertz factors for curvature sums A (x) and B (y) [1/m].

    Returns (rho, a_factor, b_factor, delta_factor) with rho = 2/(A+B) [m] and, for a load N and
    combined modulus E*, s = (N rho / E*)^(1/3): a = a_factor s, b = b_factor s,
    delta = delta_factor s^2 / rho. Degenerate curvatures are clamped (module docstring).
    """
    big = max(curvature_x, curvature_y)
    if big <= 0.0:
        curvature_x = MIN_CURVATURE_SUM
        curvature_y = MIN_CURVATURE_SUM
        big = MIN_CURVATURE_SUM
    floor = HERTZ_RATIO_MIN * big
    if curvature_x < floor:
        curvature_x = floor
    if curvature_y < floor:
        curvature_y = floor
    rho = 2.0 / (curvature_x + curvature_y)
    log_q = math.log(min(curvature_x, curvature_y) / big)
    u = (log_q - _LOG_Q_MIN) / _LOG_Q_STEP
    i = int(u)
    if i < 0:
        i = 0
    elif i > HERTZ_TABLE_SIZE - 2:
        i = HERTZ_TABLE_SIZE - 2
    t = u - i
    log_g = _LOG_G[i] + t * (_LOG_G[i + 1] - _LOG_G[i])
    log_c = _LOG_CFAC[i] + t * (_LOG_CFAC[i + 1] - _LOG_CFAC[i])
    log_l = _LOG_LAMBDA[i] + t * (_LOG_LAMBDA[i + 1] - _LOG_LAMBDA[i])
    sqrt_g = math.exp(0.5 * log_g)
    cfac = math.exp(log_c)
    major = cfac / sqrt_g
    minor = cfac * sqrt_g
    # the major semi-axis lies along the direction of the smaller curvature sum
    if curvature_x <= curvature_y:
        return rho, major, minor, math.exp(log_l)
    return rho, minor, major, math.exp(log_l)


@kernel(entry=True)
def hertz_from_load(
    curvature_x: float, curvature_y: float, normal_force: float, e_star: float
) -> tuple[float, float, float]:
    """Semi-axes a (along x) and b (lateral) [m] and approach delta [m] for a normal force N [N].

    Args:
        curvature_x: curvature sum A along the rolling direction [1/m].
        curvature_y: curvature sum B in the lateral direction [1/m].
        normal_force: N [N]; N <= 0 gives (0, 0, 0).
        e_star: combined modulus E* [Pa] (``combined_modulus``).
    """
    if normal_force <= 0.0:
        return 0.0, 0.0, 0.0
    rho, a_factor, b_factor, delta_factor = hertz_shape_factors(curvature_x, curvature_y)
    s = (normal_force * rho / e_star) ** (1.0 / 3.0)
    return a_factor * s, b_factor * s, delta_factor * s * s / rho


@kernel
def hertz_from_penetration(
    curvature_x: float, curvature_y: float, penetration: float, e_star: float
) -> tuple[float, float, float]:
    """Normal force N [N] and semi-axes a (x), b (lateral) [m] for an approach delta [m].

    N = C_H delta^1.5 (``hertz_stiffness_coefficient``). delta <= 0 gives (0, 0, 0).
    """
    if penetration <= 0.0:
        return 0.0, 0.0, 0.0
    rho, a_factor, b_factor, delta_factor = hertz_shape_factors(curvature_x, curvature_y)
    s = math.sqrt(penetration * rho / delta_factor)
    return e_star * s * s * s / rho, a_factor * s, b_factor * s


@kernel
def hertz_stiffness_coefficient(curvature_x: float, curvature_y: float, e_star: float) -> float:
    """C_H [N/m^1.5] of N = C_H delta^1.5: C_H = E* sqrt(rho) / delta_factor^1.5."""
    rho, _, _, delta_factor = hertz_shape_factors(curvature_x, curvature_y)
    return e_star * math.sqrt(rho) / delta_factor**1.5


@kernel
def hertz_max_pressure(normal_force: float, a: float, b: float) -> float:
    """Peak Hertz pressure p0 = 3 N / (2 pi a b) [Pa] (0 for an empty patch)."""
    if normal_force <= 0.0 or a <= 0.0 or b <= 0.0:
        return 0.0
    return 1.5 * normal_force / (math.pi * a * b)
