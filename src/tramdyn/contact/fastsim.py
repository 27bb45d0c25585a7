"""FASTSIM: Kalker's simplified theory of rolling contact on a Hertzian ellipse.

Kalker, "A fast algorithm for the simplified theory of rolling contact", VSD 11 (1982) 1-13;
flexibilities as in CONTACT (Vollebregt, ``src/m_hertz.f90``, routine ``simpflex``):

    L1 = 8 a / (3 C11 G),   L2 = 8 a / (3 C22 G),   L3 = pi a sqrt(a/b) / (4 C23 G),

a along the rolling direction. They make the small-creepage forces equal those of Kalker's
linear theory for pure xi (Fx), pure eta (Fy) and pure phi (Fy); the simplified theory then gives
the spin moment with its known deficit (``fastsim_linear_spin_ratios``).

Algorithm. The patch x^2/a^2 + y^2/b^2 <= 1 is cut into strips along x at y_j = b sin(theta_j),
theta_j the midpoints of a uniform partition of [-pi/2, pi/2] with widths b cos(theta_j) dtheta
(midpoint rule in theta: errors O(n^-4) for the smooth integrands here). Each strip runs from its
leading edge x = a_j (traction 0) to the trailing edge -a_j in ``n_elements`` steps; tractions
live at element midpoints; the peak pressure is scaled so that the discrete pressure sums to N
exactly (full sliding then gives |F| = mu N exactly). The adhesion update integrates the rigid
slip exactly over the step,

    p_trial = p_prev - ((xi/L1 - phi y/L3) dx,  eta dx/L2 + phi (x_prev^2 - x^2)/(2 L3)),

and where |p_trial| exceeds the traction bound mu p(x, y) (elliptic Hertz pressure) the traction
is scaled back onto the bound (slip). Tractions are those of the rail on the wheel.

Dissipated power. Every particle of a strip passes all steps, so the power is V times the strip
width times the sum over the steps of (friction traction x slip displacement). In a slip step the
slip displacement is opposite to the traction (Coulomb), of length L_loc |p_trial - p|, where
L_loc = |r| / |d| turns the step's traction increment d of the adhesion update into its rigid
slip displacement r (the integral of the creepage over the step). L_loc equals L1, L2 or L3 for
pure creepages and makes full sliding dissipate mu p |w| for any mix (a single weighted
flexibility such as (L1|xi| + L2|eta| + L3 c|phi|) / sqrt(xi^2 + eta^2 + c^2 phi^2) would not).
The traction is taken as the mean of its magnitudes at the start and end of the step. The
pressure vanishes at the trailing edge, so the traction that reaches it is released there by
slip, dissipating L |p|^2 / 2 (the elastic energy it carries).
The power is >= 0 by construction, equals V mu N |w| in full sliding and the linear-theory power
-(Fx xi + Fy eta + Mz phi) V for pure small creepages. With three flexibilities the simplified
theory has no single elastic energy, so for mixed creepages at partial slip it differs from
-(Fx xi + Fy eta + Mz phi) V (docs/validation/contact_mechanics.md).
"""

from __future__ import annotations

import math

from tramdyn.contact.creepage import reference_speed
from tramdyn.kernel import kernel

#: Default number of strips across the patch.
FASTSIM_DEFAULT_STRIPS = 21
#: Default number of elements along each strip.
FASTSIM_DEFAULT_ELEMENTS = 21


@kernel
def fastsim_flexibilities(
    a: float, b: float, shear_modulus: float, c11: float, c22: float, c23: float
) -> tuple[float, float, float]:
    """Kalker's flexibilities (L1, L2, L3) [m/Pa] of the simplified theory."""
    l1 = 8.0 * a / (3.0 * c11 * shear_modulus)
    l2 = 8.0 * a / (3.0 * c22 * shear_modulus)
    l3 = math.pi * a * math.sqrt(a / b) / (4.0 * c23 * shear_modulus)
    return l1, l2, l3


@kernel
def fastsim_linear_spin_ratios(a: float, b: float, c22: float, c23: float, c33: float):
    """Simplified-theory coupling coefficients divided by Kalker's, at small creepage.

    Returns (C32_fastsim / C23, C33_fastsim / C33) with, from the flexibilities above,
    C32_fastsim = (3 pi / 32) C22 sqrt(a/b) and C33_fastsim = (32 / (15 pi)) C23 (b/a)^1.5
    (e.g. 0.74 and 0.84 for a circle with nu = 0.25). Fy(phi) and Fx, Fy(xi, eta) are exact.
    """
    c32_fastsim = 3.0 * math.pi / 32.0 * c22 * math.sqrt(a / b)
    c33_fastsim = 32.0 / (15.0 * math.pi) * c23 * (b / a) ** 1.5
    return c32_fastsim / c23, c33_fastsim / c33


@kernel
def _step(px, py, x_prev, x, y, xi, eta, phi, l1, l2, l3, l_fallback):
    """Adhesion increment of one step from x_prev to x < x_prev along a strip at y.

    Returns the trial traction (tx, ty) and the local flexibility L_loc = |r| / |d| that turns a
    traction deficit into a slip displacement: r is the rigid slip displacement over the step,
    integral of (xi - phi y, eta + phi x) dx, and d = p - p_trial its traction increment.
    """
    step = x_prev - x
    quad = 0.5 * (x_prev * x_prev - x * x)
    dx_t = (xi / l1 - phi * y / l3) * step
    dy_t = eta * step / l2 + phi * quad / l3
    rx = (xi - phi * y) * step
    ry = eta * step + phi * quad
    d_norm = math.sqrt(dx_t * dx_t + dy_t * dy_t)
    l_local = math.sqrt(rx * rx + ry * ry) / d_norm if d_norm > 0.0 else l_fallback
    return px - dx_t, py - dy_t, l_local


@kernel
def fastsim_creep_forces(
    normal_force: float,
    a: float,
    b: float,
    xi: float,
    eta: float,
    phi: float,
    mu: float,
    shear_modulus: float,
    c11: float,
    c22: float,
    c23: float,
    V: float,  # noqa: N803 (reference speed, as in the brief)
    n_strips: int,
    n_elements: int,
) -> tuple[float, float, float, float]:
    """FASTSIM forces (fx, fy [N], mz [N m]) of the rail on the wheel and dissipated power [W].

    Args:
        normal_force: N [N]; a, b: semi-axes along x and y [m].
        xi, eta [-], phi [1/m]: creepages; mu: friction coefficient [-].
        shear_modulus: G [Pa]; c11, c22, c23: Kalker's coefficients for a/b and nu.
        V: forward speed [m/s]; the power is scaled by V_ref = ``creepage.reference_speed(V)``.
        n_strips, n_elements: discretisation (defaults FASTSIM_DEFAULT_*; >= 1).
    An empty patch, N <= 0 or mu <= 0 gives zeros.
    """
    if normal_force <= 0.0 or a <= 0.0 or b <= 0.0 or mu <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    if n_strips < 1:
        n_strips = 1
    if n_elements < 1:
        n_elements = 1
    l1, l2, l3 = fastsim_flexibilities(a, b, shear_modulus, c11, c22, c23)
    # fallback flexibility where the adhesion increment vanishes: CONTACT's combined L (simpflex)
    spin_scale = phi * 3.0 * math.pi * a / 32.0
    num = xi * xi + eta * eta + spin_scale * spin_scale
    den = xi * xi / l1 + eta * eta / l2 + spin_scale * spin_scale / l3
    l_fallback = num / den if den > 0.0 else l1
    d_theta = math.pi / n_strips
    # Scale the peak pressure so that the discrete pressure integrates to N exactly: full
    # sliding then gives |F| = mu N exactly (the plain quadrature is off by ~0.1 % at 21 x 21).
    row_sum = 0.0
    for i in range(n_elements):
        u = 1.0 - ((i + 0.5) * 2.0 / n_elements - 1.0) ** 2
        row_sum += math.sqrt(u)
    column_sum = 0.0
    for j in range(n_strips):
        column_sum += math.cos(-0.5 * math.pi + (j + 0.5) * d_theta) ** 3
    discrete_load = row_sum * (2.0 * a / n_elements) * column_sum * b * d_theta
    bound_peak = mu * normal_force / discrete_load  # mu p0, with p0 ~ 3N / (2 pi a b)
    fx = 0.0
    fy = 0.0
    mz = 0.0
    dissipation = 0.0  # per unit rolled distance: sum of traction x slip displacement x width
    for j in range(n_strips):
        theta = -0.5 * math.pi + (j + 0.5) * d_theta
        cos_t = math.cos(theta)
        y = b * math.sin(theta)
        width = b * cos_t * d_theta
        half_chord = a * cos_t
        dx = 2.0 * half_chord / n_elements
        area = dx * width
        px = 0.0
        py = 0.0
        x_prev = half_chord
        bound = 0.0
        for i in range(n_elements):
            x = half_chord - (i + 0.5) * dx  # dx/2 from the leading edge, then steps of dx
            tx, ty, l_local = _step(px, py, x_prev, x, y, xi, eta, phi, l1, l2, l3, l_fallback)
            ratio = 1.0 - (x / half_chord) ** 2
            previous_magnitude = math.sqrt(px * px + py * py)
            bound = bound_peak * cos_t * math.sqrt(ratio if ratio > 0.0 else 0.0)
            magnitude = math.sqrt(tx * tx + ty * ty)
            if magnitude > bound:
                scale = bound / magnitude
                px = tx * scale
                py = ty * scale
                # slip displacement against the mean traction magnitude of the step
                slip = l_local * (magnitude - bound)
                dissipation += 0.5 * (previous_magnitude + bound) * slip * width
            else:
                px = tx
                py = ty
            fx += px * area
            fy += py * area
            mz += (x * py - y * px) * area
            x_prev = x
        # The pressure vanishes at the trailing edge x = -a_j: the traction arriving there (last
        # midpoint plus the adhesion increment of the last half element) is released by slip.
        # Mean traction of the release: half the smaller of that traction (adhesion up to the
        # edge) and the last bound (sliding down the vanishing bound).
        tx, ty, l_local = _step(
            px, py, x_prev, -half_chord, y, xi, eta, phi, l1, l2, l3, l_fallback
        )
        released = math.sqrt(tx * tx + ty * ty)
        dissipation += 0.5 * min(released, bound) * l_local * released * width
    return fx, fy, mz, dissipation * reference_speed(V)
