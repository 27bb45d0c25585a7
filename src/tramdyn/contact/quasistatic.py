"""Quasi-static contact case of a solid wheelset: how contact codes are checked against each other.

A solid wheelset at lateral shift ``y`` and yaw ``psi`` (relative to the track) rolls forward at
``speed``; each wheel carries the vertical load ``wheel_load``. The wheelset's vertical position
and roll are solved so that the vertical contact force on each wheel equals that load (normal
*and* tangential forces counted, so flange contacts balance correctly), and its spin is either
given or the free-rolling value (zero net moment of the contact forces about the axle).

Forces are those of the rail on the wheel in the track frame (x forward, y left, z up).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tramdyn.contact.creep_force import CREEP_LAW_NAMES
from tramdyn.contact.creepage import SIDE_LEFT, SIDE_RIGHT
from tramdyn.contact.geometry import (
    N_SLOTS,
    PART_NAMES,
    Q_CONTACT_ANGLE,
    Q_RAIL_CURVATURE_Y,
    Q_RAIL_Y,
    Q_WHEEL_CURVATURE_X,
    Q_WHEEL_CURVATURE_Y,
    Q_WHEEL_Y,
    ContactGeometry,
)
from tramdyn.contact.hertz import combined_modulus, hertz_from_load
from tramdyn.contact.wheel import (
    W_A,
    W_B,
    W_CONTACT_ANGLE,
    W_CREEP_LATERAL,
    W_CREEP_LONGITUDINAL,
    W_ETA,
    W_FORCE_Y,
    W_FORCE_Z,
    W_NORMAL_FORCE,
    W_PHI,
    W_POWER,
    W_SPIN_MOMENT,
    W_XI,
    wheel_forces,
    work_arrays,
)
from tramdyn.errors import ComputationError, InputError

#: creep-law codes by name (those of the simulation)
CREEP_LAWS = CREEP_LAW_NAMES


@dataclass(frozen=True)
class ContactMaterial:
    """Elastic and friction data of the wheel–rail pair."""

    shear_modulus: float = 82e9  #: G [Pa] (steel)
    poisson: float = 0.28  #: ν [-]
    friction: float = 0.3  #: μ [-]
    creep_law: str = "she"  #: "she" (Shen–Hedrick–Elkins) or "fastsim"

    def __post_init__(self) -> None:
        if not self.shear_modulus > 0:
            raise InputError("shear modulus", self.shear_modulus, "positive, in Pa")
        if not 0.0 <= self.poisson < 0.5:
            raise InputError("poisson", self.poisson, "in [0, 0.5)")
        if not self.friction > 0:
            raise InputError("mu", self.friction, "positive")
        if self.creep_law not in CREEP_LAWS:
            raise InputError("creep law", self.creep_law, "one of: " + ", ".join(CREEP_LAWS))

    @property
    def e_star(self) -> float:
        return combined_modulus(self.shear_modulus, self.poisson)


@dataclass(frozen=True)
class PatchResult:
    part: str  #: where on the wheel: "tread", "flange" (root, flank, tip) or "back"
    normal_force: float
    fx: float  #: track frame, normal + tangential force of this patch [N]
    fy: float
    fz: float
    creep_force_longitudinal: float  #: along x^ [N]
    creep_force_lateral: float  #: along y'^ in the contact plane [N]
    mz: float  #: spin moment about the patch normal [N m]
    rail_contact_y: float
    wheel_contact_y: float
    contact_angle: float
    a: float
    b: float
    creepage_longitudinal: float
    creepage_lateral: float
    spin: float
    frictional_power: float


@dataclass(frozen=True)
class WheelResult:
    fx: float
    fy: float
    fz: float
    patches: list[PatchResult]


@dataclass(frozen=True)
class ContactCase:
    y: float
    yaw: float
    roll: float
    z: float  #: axle-centre height relative to the rigid centred position [m]
    omega: float
    left: WheelResult
    right: WheelResult
    #: net moment of the contact forces of both wheels about the axle axis [N m]
    rolling_moment: float = 0.0

    def to_dict(self) -> dict:
        def wheel(w: WheelResult) -> dict:
            return {
                "total": {"fx": w.fx, "fy": w.fy, "fz": w.fz},
                "patches": [p.__dict__.copy() for p in w.patches],
            }

        return {
            "y": self.y,
            "yaw": self.yaw,
            "roll": self.roll,
            "z": self.z,
            "omega": self.omega,
            "rolling_moment": self.rolling_moment,
            "left": wheel(self.left),
            "right": wheel(self.right),
        }


def _wheel_forces(
    geometry: ContactGeometry,
    side: str,
    y: float,
    z: float,
    roll: float,
    yaw: float,
    speed: float,
    omega: float,
    material: ContactMaterial,
    detail: bool,
):
    """Contact forces on one wheel; returns (force[3], moment about the axle, patches).

    The geometry is evaluated directly (no table interpolation), then the same kernel as the
    simulation (:func:`tramdyn.contact.wheel.wheel_forces`) gives the forces.
    """
    sign = SIDE_LEFT if side == "left" else SIDE_RIGHT
    u, tilt, h = geometry.wheel_pose(y, z, roll, side)
    # the table's yaw is relative to the rail (straight, here) in the wheel's canonical sense
    h0, candidates = geometry.exact(side, u, tilt, geometry.contact_yaw(yaw, side))
    _, patches, force, patch_out = work_arrays()
    wheel_forces(
        candidates, h0, h,
        0.0,  # no cross-level: the rails stand in the track plane
        sign, geometry.taping_half_distance, geometry.wheelset.nominal_radius,
        # forward speed; lateral and vertical velocity; roll, its rate; yaw, its rate; spin
        speed, 0.0, 0.0, roll, 0.0, yaw, 0.0, omega,
        0.0, 0.0,  # the rail does not move
        material.e_star, material.shear_modulus, material.poisson, material.friction,
        CREEP_LAWS[material.creep_law],
        0.0,  # yaw rate relative to the track
        0.0, 1.0,  # static: no approach rate, so no normal damping (ratio 0, contact mass 1 kg)
        patches, force, patch_out,
    )
    axis = np.array([-np.sin(yaw) * np.cos(roll), np.cos(yaw) * np.cos(roll), np.sin(roll)])
    moment = float(np.dot(force[3:6], axis))
    results = _patch_results(geometry, side, candidates, patch_out) if detail else []
    return force[:3].copy(), moment, results


#: PatchResult fields read from the rows of ``wheel_forces``'s ``patch_out``
_PATCH_FIELDS = {
    "normal_force": W_NORMAL_FORCE,
    "fx": W_CREEP_LONGITUDINAL,
    "fy": W_FORCE_Y,
    "fz": W_FORCE_Z,
    "creep_force_longitudinal": W_CREEP_LONGITUDINAL,
    "creep_force_lateral": W_CREEP_LATERAL,
    "mz": W_SPIN_MOMENT,
    "contact_angle": W_CONTACT_ANGLE,
    "a": W_A,
    "b": W_B,
    "creepage_longitudinal": W_XI,
    "creepage_lateral": W_ETA,
    "spin": W_PHI,
    "frictional_power": W_POWER,
}


def _patch_results(
    geometry: ContactGeometry, side: str, candidates: np.ndarray, patch_out: np.ndarray
) -> list[PatchResult]:
    """The loaded patches of one wheel, from its candidates and ``wheel_forces``'s rows."""
    offset = geometry.table(side).rail_y_offset
    results = []
    for slot in range(N_SLOTS):
        row = patch_out[slot]
        if row[W_NORMAL_FORCE] <= 0.0:
            continue
        wheel_y = float(candidates[slot, Q_WHEEL_Y])
        results.append(
            PatchResult(
                part=PART_NAMES[geometry.wheel_part(side, wheel_y)],
                rail_contact_y=float(candidates[slot, Q_RAIL_Y] + offset),
                wheel_contact_y=wheel_y,
                **{name: float(row[index]) for name, index in _PATCH_FIELDS.items()},
            )
        )
    return results


def _both_wheels(geometry, y, z, roll, yaw, speed, spin, material, detail):
    """``_wheel_forces`` of the left and of the right wheel."""
    return tuple(
        _wheel_forces(geometry, side, y, z, roll, yaw, speed, spin, material, detail)
        for side in ("left", "right")
    )


def contact_case(
    geometry: ContactGeometry,
    y: float,
    yaw: float,
    wheel_load: float,
    speed: float,
    omega: float | None = None,
    material: ContactMaterial | None = None,
) -> ContactCase:
    """Solve the quasi-static contact case (see the module docstring)."""
    material = material or ContactMaterial()
    if not wheel_load > 0:
        raise InputError("wheel load", wheel_load, "a positive vertical load per wheel in N")
    if not speed > 0:
        raise InputError("speed", speed, "a positive forward speed in m/s")
    if not abs(yaw) <= 0.1:
        raise InputError("yaw", yaw, "within ±0.1 rad")
    if omega is not None and not omega > 0:
        raise InputError("omega", omega, "a positive wheel spin in rad/s (rolling forward)")
    lo, hi = -geometry.grid.lateral_range, geometry.grid.lateral_range
    if not lo <= y <= hi:
        raise InputError("y", y, f"within the table's lateral range [{lo}, {hi}] m (see --ymax)")
    rigid = geometry.rigid(y, yaw=yaw)
    centre = geometry.rigid(0.0).z
    r0 = geometry.wheelset.nominal_radius
    # first guess of the elastic approach: Hertz of the rigid tread contact at the wheel load
    approach = []
    for point in (rigid.left, rigid.right):
        row = point.candidates[point.slot]
        _, _, delta = hertz_from_load(
            0.5 * row[Q_WHEEL_CURVATURE_X],
            0.5 * (row[Q_WHEEL_CURVATURE_Y] + row[Q_RAIL_CURVATURE_Y]),
            wheel_load,
            material.e_star,
        )
        approach.append(delta / max(np.cos(row[Q_CONTACT_ANGLE]), 0.2))
    z_guess = rigid.z - float(np.mean(approach))
    free_rolling = omega is None
    scale = wheel_load

    def unpack(x):
        z, roll = x[0] * 1e-3 + rigid.z, x[1] * 1e-3 + rigid.roll
        spin = speed / r0 * (1.0 + 1e-3 * x[2]) if free_rolling else omega
        return z, roll, spin

    def residual(x):
        z, roll, spin = unpack(x)
        (f_l, m_l, _), (f_r, m_r, _) = _both_wheels(
            geometry, y, z, roll, yaw, speed, spin, material, False
        )
        out = [(f_l[2] - wheel_load) / scale, (f_r[2] - wheel_load) / scale]
        if free_rolling:
            out.append((m_l + m_r) / (scale * r0))
        return out

    x0 = [(z_guess - rigid.z) * 1e3, 0.0] + ([0.0] if free_rolling else [])
    # The residual is smooth only down to the sampling of the profiles (sub-micrometre), so
    # judge convergence by the force balance itself: 1e-5 of the wheel load.
    from scipy.optimize import root  # here: 0.6 s of import a warm run does not need

    solution = root(residual, x0, method="hybr", options={"xtol": 1e-12})
    if np.max(np.abs(residual(solution.x))) > 1e-5:
        solution = root(residual, solution.x, method="lm", options={"xtol": 1e-14})
    if np.max(np.abs(residual(solution.x))) > 1e-5:
        raise ComputationError(
            f"contact case did not converge at y = {y} m, yaw = {yaw} rad: {solution.message}"
        )
    z, roll, spin = unpack(solution.x)
    (f_l, m_l, patches_l), (f_r, m_r, patches_r) = _both_wheels(
        geometry, y, z, roll, yaw, speed, spin, material, True
    )
    return ContactCase(
        y=y,
        yaw=yaw,
        roll=roll,
        z=z - centre,
        omega=spin,
        left=WheelResult(float(f_l[0]), float(f_l[1]), float(f_l[2]), patches_l),
        right=WheelResult(float(f_r[0]), float(f_r[1]), float(f_r[2]), patches_r),
        rolling_moment=m_l + m_r,
    )


__all__ = ["ContactCase", "ContactMaterial", "contact_case"]
