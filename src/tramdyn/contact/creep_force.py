"""Creep forces of one patch: Kalker's linear theory, Shen-Hedrick-Elkins saturation, law dispatch.

Forces are those of the rail on the wheel in the patch's contact frame (tramdyn.contact.creepage):
fx along x^, fy along y'^, mz about n^.

Shen-Hedrick-Elkins (Shen, Hedrick & Elkins, VSD 12 (1983); REFERENCE.md section 3): with the
linear-theory forces (spin coupling included) F = sqrt(Fx^2 + Fy^2) and beta = F / (mu N),

    F' = mu N (beta - beta^2/3 + beta^3/27) for beta <= 3,   F' = mu N for beta > 3,

and Fx, Fy and Mz are all multiplied by the same epsilon = F'/F. Why Mz too: the frictional
power of the linear theory is

    -(Fx xi + Fy eta + Mz phi) V = G V (c^2 C11 xi^2 + c^2 C22 eta^2 + c^4 C33 phi^2) >= 0,

because the coupling terms -G c^3 C23 phi eta (in Fy eta) and +G c^3 C23 eta phi (in Mz phi)
cancel. A common factor keeps that cancellation, so the saturated power is epsilon times a
positive quadratic form and never negative; scaling Fy and Mz differently would leave a term
(eps_Fy - eps_Mz) G c^3 C23 eta phi V of either sign. Limitation of the law: Mz is not saturated
on its own (a patch with Fy ~ 0 but large spin keeps the linear spin moment).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from tramdyn.contact.creepage import reference_speed
from tramdyn.contact.fastsim import (
    FASTSIM_DEFAULT_ELEMENTS,
    FASTSIM_DEFAULT_STRIPS,
    fastsim_creep_forces,
)
from tramdyn.contact.kalker import check_poisson, kalker_coefficients
from tramdyn.errors import InputError
from tramdyn.kernel import kernel

#: Law code: Kalker linear theory with Shen-Hedrick-Elkins saturation.
CREEP_LAW_SHE = 0
#: Law code: FASTSIM (Kalker's simplified theory).
CREEP_LAW_FASTSIM = 1
#: Law names accepted by ``creep_law_code``.
CREEP_LAW_NAMES = {"she": CREEP_LAW_SHE, "fastsim": CREEP_LAW_FASTSIM}


@kernel
def kalker_linear_forces(
    a: float,
    b: float,
    shear_modulus: float,
    c11: float,
    c22: float,
    c23: float,
    c33: float,
    xi: float,
    eta: float,
    phi: float,
) -> tuple[float, float, float]:
    """Linear-theory (fx, fy [N], mz [N m]): Fx = -G c^2 C11 xi, Fy = -G c^2 C22 eta - G c^3 C23
    phi, Mz = G c^3 C23 eta - G c^4 C33 phi, with c = sqrt(ab) [m], G [Pa]."""
    c2 = a * b
    c3 = c2 * math.sqrt(c2)
    c4 = c2 * c2
    g = shear_modulus
    fx = -g * c2 * c11 * xi
    fy = -g * c2 * c22 * eta - g * c3 * c23 * phi
    mz = g * c3 * c23 * eta - g * c4 * c33 * phi
    return fx, fy, mz


@kernel
def she_reduction(linear_force: float, mu_normal_force: float) -> float:
    """epsilon = F'/F of Shen-Hedrick-Elkins for the linear resultant F [N] and mu N [N]."""
    if linear_force <= 0.0:
        return 1.0
    if mu_normal_force <= 0.0:
        return 0.0
    beta = linear_force / mu_normal_force
    if beta >= 3.0:
        return mu_normal_force / linear_force
    return 1.0 - beta / 3.0 + beta * beta / 27.0  # (beta - beta^2/3 + beta^3/27) / beta


# The laws' kernels take the patch as plain scalars, each the same list (she_creep_forces,
# fastsim_creep_forces, patch_creep_forces): the time step's kernels pass floats, not objects.
@kernel
def she_creep_forces(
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
    c33: float,
    V: float,  # noqa: N803 (reference speed, as in the brief)
) -> tuple[float, float, float, float]:
    """Saturated (fx, fy, mz) and frictional power P = -(fx xi + fy eta + mz phi) V_ref [W] >= 0.

    V_ref = ``reference_speed(V)``, the speed the creepages were divided by. P is evaluated in its
    exactly non-negative form epsilon G V_ref (c^2 C11 xi^2 + c^2 C22 eta^2 + c^4 C33 phi^2)
    (module docstring). An empty patch, N <= 0 or mu <= 0 gives zeros.
    """
    if normal_force <= 0.0 or a <= 0.0 or b <= 0.0 or mu <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    fx, fy, mz = kalker_linear_forces(a, b, shear_modulus, c11, c22, c23, c33, xi, eta, phi)
    eps = she_reduction(math.sqrt(fx * fx + fy * fy), mu * normal_force)
    c2 = a * b
    power_linear = shear_modulus * (
        c2 * (c11 * xi * xi + c22 * eta * eta) + c2 * c2 * c33 * phi * phi
    )
    return eps * fx, eps * fy, eps * mz, eps * power_linear * reference_speed(V)


@kernel
def patch_creep_forces(
    law: int,
    normal_force: float,
    a: float,
    b: float,
    xi: float,
    eta: float,
    phi: float,
    mu: float,
    shear_modulus: float,
    poisson: float,
    V: float,  # noqa: N803 (reference speed, as in the brief)
) -> tuple[float, float, float, float]:
    """Creep forces of one patch and its frictional power, for the selected law.

    Args:
        law: ``CREEP_LAW_SHE`` or ``CREEP_LAW_FASTSIM`` (any other code: SHE).
        normal_force: N [N]; a, b: semi-axes along x (rolling) and lateral [m].
        xi, eta [-], phi [1/m]: creepages (tramdyn.contact.creepage).
        mu: friction coefficient [-]; shear_modulus: G [Pa]; poisson: nu [-].
        V: forward speed [m/s]; the power uses V_ref = ``creepage.reference_speed(V)``, the
            speed the creepages were divided by.

    Returns (fx [N], fy [N], mz [N m], frictional_power [W]): forces of the rail on the wheel in
    the contact frame; power -(fx xi + fy eta + mz phi) V_ref for SHE, the integrated dissipation
    for FASTSIM (FASTSIM_DEFAULT_STRIPS x FASTSIM_DEFAULT_ELEMENTS). Both are >= 0.
    """
    if normal_force <= 0.0 or a <= 0.0 or b <= 0.0 or mu <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    c11, c22, c23, c33 = kalker_coefficients(a, b, poisson)
    if law == CREEP_LAW_FASTSIM:
        return fastsim_creep_forces(
            normal_force,
            a,
            b,
            xi,
            eta,
            phi,
            mu,
            shear_modulus,
            c11,
            c22,
            c23,
            V,
            FASTSIM_DEFAULT_STRIPS,
            FASTSIM_DEFAULT_ELEMENTS,
        )
    return she_creep_forces(
        normal_force, a, b, xi, eta, phi, mu, shear_modulus, c11, c22, c23, c33, V
    )


# ---------------------------------------------------------------------------------------------
# Thin typed layer with input checks (for the API and the CLI; kernels do not raise).
# ---------------------------------------------------------------------------------------------


class PatchCreepForces(NamedTuple):
    """Creep forces of one patch, contact frame, rail on wheel."""

    fx: float  #: along x^ [N]
    fy: float  #: along y'^ [N]
    mz: float  #: about n^ [N m]
    frictional_power: float  #: [W], >= 0


def creep_law_code(law: str | int) -> int:
    """Law code for a name ("she", "fastsim", any case) or a valid code."""
    if isinstance(law, str):
        key = law.strip().lower()
        if key in CREEP_LAW_NAMES:
            return CREEP_LAW_NAMES[key]
    elif isinstance(law, int) and law in CREEP_LAW_NAMES.values():
        return int(law)
    raise InputError("creep_law", law, "one of " + ", ".join(sorted(CREEP_LAW_NAMES)))


def check_friction(mu: float, field: str = "mu") -> float:
    """Validate a friction coefficient (finite, > 0)."""
    if not (isinstance(mu, int | float) and math.isfinite(mu) and mu > 0.0):
        raise InputError(field, mu, "a finite number > 0")
    return float(mu)


def compute_patch_creep_forces(
    law: str | int,
    normal_force: float,
    a: float,
    b: float,
    xi: float,
    eta: float,
    phi: float,
    mu: float,
    shear_modulus: float,
    poisson: float,
    speed: float,
) -> PatchCreepForces:
    """Checked wrapper of ``patch_creep_forces`` (raises InputError on bad input)."""
    code = creep_law_code(law)
    if not (math.isfinite(normal_force) and normal_force >= 0.0):
        raise InputError("normal_force", normal_force, "a finite number >= 0 [N]")
    for name, value in (("a", a), ("b", b)):
        if not (math.isfinite(value) and value >= 0.0):
            raise InputError(name, value, "a finite semi-axis >= 0 [m]")
    for name, value in (("xi", xi), ("eta", eta), ("phi", phi), ("speed", speed)):
        if not math.isfinite(value):
            raise InputError(name, value, "a finite number")
    check_friction(mu)
    if not (math.isfinite(shear_modulus) and shear_modulus > 0.0):
        raise InputError("shear_modulus", shear_modulus, "a finite number > 0 [Pa]")
    check_poisson(poisson)
    return PatchCreepForces(
        *patch_creep_forces(
            code, normal_force, a, b, xi, eta, phi, mu, shear_modulus, poisson, speed
        )
    )
