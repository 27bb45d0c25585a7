"""Hertz normal contact: exact solution vs classic m,n table, closed forms and a slow reference."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from tramdyn.contact.hertz import (
    HERTZ_RATIO_MIN,
    combined_modulus,
    hertz_from_load,
    hertz_from_penetration,
    hertz_max_pressure,
    hertz_stiffness_coefficient,
)
from tramdyn.errors import InputError

E_STAR = 82e9 / (1.0 - 0.28)


def _integrals(e2: float) -> tuple[float, float, float]:
    """K(e), S = int sin^2/w dt = (K - E)/e^2 and C = int cos^2/w dt = K - S over [0, pi/2],
    w = sqrt(1 - e^2 sin^2 t), by the arithmetic-geometric mean (independent of scipy.special).

    K = pi / (2 AGM(1, sqrt(1 - e^2))), K - E = K sum_n 2^(n-1) c_n^2 with c_0^2 = e^2 and
    c_n = (a_(n-1) - b_(n-1)) / 2; the differences are formed without cancellation.
    """
    a, b = 1.0, math.sqrt(1.0 - e2)
    diff = e2 / (1.0 + b)  # a_0 - b_0
    series = 0.5  # 2^-1 c_0^2 / e^2
    weight = 1.0
    for _ in range(60):
        c = 0.5 * diff
        series += weight * c * c / e2 if e2 > 0.0 else 0.0
        weight *= 2.0
        a_next, b_next = 0.5 * (a + b), math.sqrt(a * b)
        diff = (a - b) ** 2 / (4.0 * (a_next + b_next)) if a != b else 0.0  # a_n - b_n
        a, b = a_next, b_next
        if diff <= 1e-17 * a:
            break
    k = 0.5 * math.pi / a
    s = k * series
    return k, s, k - s


def reference_hertz(curv_x: float, curv_y: float, load: float, e_star: float):
    """Slow, independent Hertz solution (Johnson, Contact Mechanics, sec. 4.2; AGM integrals).

    For semi-axes major >= minor, g = minor/major, e^2 = 1 - g^2 and w = sqrt(1 - e^2 sin^2 t):
    B/A = (1/g^2) int cos^2/w / int sin^2/w  (A the smaller curvature sum, along the major axis),
    A = 3 N (K - E) / (2 pi E* e^2 major^3) with (K - E)/e^2 = int sin^2/w,
    delta = p0 minor K / E*, p0 = 3 N / (2 pi major minor).
    """
    small, big = sorted((curv_x, curv_y))
    target = big / small
    if target < 1.0 + 1e-12:
        g = 1.0
    else:

        def f(log_g):
            g = math.exp(log_g)
            _, s, c = _integrals(1.0 - g * g)
            return c / (g * g * s) - target

        g = math.exp(brentq(f, math.log(1e-7), 0.0, xtol=1e-15, rtol=1e-14))
    k, s, _ = _integrals(1.0 - g * g)
    major = (3.0 * load * s / (2.0 * math.pi * e_star * small)) ** (1.0 / 3.0)
    minor = g * major
    p0 = 3.0 * load / (2.0 * math.pi * major * minor)
    delta = p0 * minor * k / e_star
    a, b = (major, minor) if curv_x <= curv_y else (minor, major)
    return a, b, delta


# Classic table (REFERENCE.md section 2): theta = arccos(|B - A| / (A + B)) [deg] -> (m, n).
CLASSIC_MN = {
    10: (6.612, 0.319),
    20: (3.778, 0.408),
    30: (2.731, 0.493),
    40: (2.13, 0.567),
    50: (1.754, 0.641),
    60: (1.486, 0.717),
    70: (1.284, 0.802),
    80: (1.128, 0.893),
    90: (1.0, 1.0),
}


@pytest.mark.parametrize("theta_deg", sorted(CLASSIC_MN))
def test_classic_m_n_table(theta_deg):
    """a = m s, b = n s, s = (3 N (1 - nu^2) / (2 E (A + B)))^(1/3) = (3 N / (4 E* (A + B)))^(1/3).

    Tolerance 1.1 %: the table has 3-4 significant digits and some entries are off; the worst are
    at 20 deg (m, n both +1.0 %) and n at 10 deg (-2.5 %, allowed 3 %): there the tabulated
    n/m = 0.0482 contradicts the exact semi-axis ratio 0.04704 that the independent reference
    (AGM, ``reference_hertz``) confirms to 1e-9.
    """
    m, n = CLASSIC_MN[theta_deg]
    cos_t = math.cos(math.radians(theta_deg))
    curv_x, curv_y = 0.5 * (1.0 - cos_t), 0.5 * (1.0 + cos_t)  # A + B = 1, A <= B: a is major
    load = 1.0e4
    a, b, _ = hertz_from_load(curv_x, curv_y, load, E_STAR)
    s = (3.0 * load / (4.0 * E_STAR * (curv_x + curv_y))) ** (1.0 / 3.0)
    assert a / s == pytest.approx(m, rel=0.011)
    assert b / s == pytest.approx(n, rel=0.03 if theta_deg == 10 else 0.011)
    ref_a, ref_b, _ = reference_hertz(curv_x, curv_y, load, E_STAR)
    assert (b / a) == pytest.approx(ref_b / ref_a, rel=1e-6)


@pytest.mark.parametrize("radius", [0.01, 0.3, 0.46])
@pytest.mark.parametrize("load", [1.0, 1e4, 1e5])
def test_sphere_on_plane(radius, load):
    """A = B = 1/(2R): a = b = (3 N R / (4 E*))^(1/3), delta = a^2 / R, N = C_H delta^1.5."""
    curv = 0.5 / radius
    a, b, delta = hertz_from_load(curv, curv, load, E_STAR)
    exact_a = (3.0 * load * radius / (4.0 * E_STAR)) ** (1.0 / 3.0)
    assert a == pytest.approx(exact_a, rel=1e-9)
    assert b == pytest.approx(exact_a, rel=1e-9)
    assert delta == pytest.approx(exact_a**2 / radius, rel=1e-9)
    c_h = 4.0 / 3.0 * E_STAR * math.sqrt(radius)  # N = (4/3) E* sqrt(R) delta^1.5
    assert hertz_stiffness_coefficient(curv, curv, E_STAR) == pytest.approx(c_h, rel=1e-9)


@settings(max_examples=60, deadline=None)
@given(
    log_x=st.floats(math.log(0.05), math.log(200.0)),
    log_ratio=st.floats(math.log(HERTZ_RATIO_MIN) + 0.01, -math.log(HERTZ_RATIO_MIN) - 0.01),
    log_load=st.floats(math.log(10.0), math.log(2e5)),
)
def test_kernel_matches_slow_reference(log_x, log_ratio, log_load):
    """Tabulated numba kernel vs the quadrature reference: 1e-6 relative (table interpolation)."""
    curv_x = math.exp(log_x)
    curv_y = curv_x * math.exp(log_ratio)
    load = math.exp(log_load)
    got = hertz_from_load(curv_x, curv_y, load, E_STAR)
    ref = reference_hertz(curv_x, curv_y, load, E_STAR)
    np.testing.assert_allclose(got, ref, rtol=1e-6)


@settings(max_examples=80, deadline=None)
@given(
    curv_x=st.floats(0.01, 500.0),
    curv_y=st.floats(0.01, 500.0),
    load=st.floats(1.0, 3e5),
)
def test_penetration_inverts_load(curv_x, curv_y, load):
    """N(delta(N)) = N, same semi-axes, and N = C_H delta^1.5."""
    a, b, delta = hertz_from_load(curv_x, curv_y, load, E_STAR)
    n_back, a_back, b_back = hertz_from_penetration(curv_x, curv_y, delta, E_STAR)
    assert n_back == pytest.approx(load, rel=1e-10)
    assert a_back == pytest.approx(a, rel=1e-10)
    assert b_back == pytest.approx(b, rel=1e-10)
    c_h = hertz_stiffness_coefficient(curv_x, curv_y, E_STAR)
    assert c_h * delta**1.5 == pytest.approx(load, rel=1e-10)
    p0 = hertz_max_pressure(load, a, b)
    assert p0 * 2.0 * math.pi * a * b / 3.0 == pytest.approx(load, rel=1e-12)


def test_continuous_and_monotone_in_curvature_ratio():
    """A + B = 1 fixed, B/A swept over the table range across A = B: a grows, b shrinks, delta
    peaks at A = B; neighbouring samples (log step 5.8e-4) differ by < 3e-4 (no jumps)."""
    ratio = np.logspace(-4, 4, 32001)
    curv_x = 1.0 / (1.0 + ratio)
    curv_y = ratio / (1.0 + ratio)
    values = np.array(
        [hertz_from_load(x, y, 1.0e4, E_STAR) for x, y in zip(curv_x, curv_y, strict=True)]
    )
    steps = np.diff(values, axis=0)
    assert np.all(steps[:, 0] > 0.0)
    assert np.all(steps[:, 1] < 0.0)
    centre = len(ratio) // 2
    assert ratio[centre] == pytest.approx(1.0)
    assert np.all(steps[:centre, 2] > 0.0) and np.all(steps[centre:, 2] < 0.0)
    assert np.abs(np.diff(np.log(values), axis=0)).max() < 3e-4
    forces = np.array(
        [hertz_from_penetration(x, y, 5e-5, E_STAR)[0] for x, y in zip(curv_x, curv_y, strict=True)]
    )
    assert np.abs(np.diff(np.log(forces))).max() < 3e-4


def test_degenerate_curvatures_are_clamped():
    """A <= 0 behaves as A = HERTZ_RATIO_MIN * B; both <= 0 stays finite; no load gives zeros."""
    clamped = hertz_from_load(-3.0, 2.0, 1e4, E_STAR)
    floor = hertz_from_load(HERTZ_RATIO_MIN * 2.0, 2.0, 1e4, E_STAR)
    np.testing.assert_allclose(clamped, floor, rtol=1e-12)
    assert clamped[0] > clamped[1]  # long along x: small x-curvature
    assert all(math.isfinite(v) and v > 0.0 for v in hertz_from_load(0.0, -1.0, 1e4, E_STAR))
    assert hertz_from_load(1.0, 1.0, 0.0, E_STAR) == (0.0, 0.0, 0.0)
    assert hertz_from_penetration(1.0, 1.0, -1e-6, E_STAR) == (0.0, 0.0, 0.0)


def test_combined_modulus():
    g, nu = 82e9, 0.28
    young = 2.0 * g * (1.0 + nu)
    assert combined_modulus(g, nu) == pytest.approx(young / (2.0 * (1.0 - nu**2)), rel=1e-14)
    assert combined_modulus(g, nu) == pytest.approx(g / (1.0 - nu), rel=1e-14)
    for bad_g in (0.0, -1.0, math.inf, math.nan):
        with pytest.raises(InputError, match="shear_modulus"):
            combined_modulus(bad_g, nu)
    for bad_nu in (0.6, -1.0, math.nan):
        with pytest.raises(InputError, match="poisson"):
            combined_modulus(g, bad_nu)


def test_the_table_kept_on_disk_is_the_built_one(tmp_path, monkeypatch):
    """The Hertz table is read from the cache folder when there (a warm start then skips
    scipy.special), written there when not, and equal to a fresh build either way."""
    import tramdyn
    from tramdyn.contact import hertz

    monkeypatch.setattr(tramdyn, "_numba_cache_dir", lambda: tmp_path)
    built = hertz._build_table()
    first = hertz._table()  # builds and writes
    path = tmp_path / f"hertz_table_{hertz.HERTZ_TABLE_SIZE}.npy"
    assert path.is_file()
    second = hertz._table()  # reads
    for a, b, c in zip(built, first, second, strict=True):
        np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(a, c)
    for a, b in zip(built, (hertz._LOG_G, hertz._LOG_CFAC, hertz._LOG_LAMBDA), strict=True):
        np.testing.assert_array_equal(a, b)
    np.save(path, np.zeros((3, 5)))  # a table of another size: built again
    for a, b in zip(built, hertz._table(), strict=True):
        np.testing.assert_array_equal(a, b)
