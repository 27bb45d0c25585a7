"""Multi-Hertzian normal contact of one wheel: every penetrating candidate is a Hertz patch.

For each candidate of the geometry table (a separate valley of the gap; see ``geometry``) the
virtual penetration is ``delta = (h0 - h) cos(contact_angle) - clearance`` for a wheel whose
taping point stands at height ``h`` (h0: rigid contact height). A patch with delta > 0 carries
``N = C_H delta^1.5`` with its own Hertz constant from the local curvatures (Pascal & Sauvage;
Piotrowski & Kik), and acts along the rail normal at its contact angle.

Every candidate is an interior minimum of the gap separated from its neighbours by a ridge.
Whether the two interpenetration regions are still apart is decided here, from the actual
approach (:func:`capped_penetration`): while the ridge towards the nearest deeper valley stands
above the approach, both are patches in full; once the approach floods it, the regions are one
and the interpenetration above the ridge is counted once, shared between the two floors
(``Q_RIDGE_SHARE``): a valley well above its neighbour keeps only its peak above the saddle (a
penetration of its ridge rise ``Q_RIDGE_RISE``), two level floors half each, so the load is
continuous in the approach and when the floors' depths cross.

Normal damping (:func:`damped_normal_force`): each loaded patch adds a viscous force along its
normal, ``N = max(0, C_H delta^1.5 + c_n delta_dot)``, with the damping of the linearised Hertz
spring, ``k_n = dN/d delta = 1.5 C_H delta^0.5`` and ``c_n = 2 zeta sqrt(k_n m)`` (``zeta`` the
contact damping ratio, ``m`` the mass that moves against the patch). ``c_n`` grows as
delta^0.25 from zero, so the force has no jump when a patch touches down; the clip at zero
means no adhesive pull when the wheel lifts off, and the damping part never adds energy (its
power -(N - N_elastic) delta_dot is <= 0). ``delta_dot`` is the approach rate of
:func:`approach_rate`.
"""

from __future__ import annotations

import numpy as np

from tramdyn.contact.geometry import (
    N_SLOTS,
    Q_CLEARANCE,
    Q_CONTACT_ANGLE,
    Q_RAIL_CURVATURE_Y,
    Q_RIDGE_RISE,
    Q_RIDGE_SHARE,
    Q_WHEEL_CURVATURE_X,
    Q_WHEEL_CURVATURE_Y,
)
from tramdyn.contact.hertz import hertz_from_penetration
from tramdyn.kernel import kernel

# Fields of a patch row (output of :func:`normal_contact`)
P_PENETRATION = 0  #: [m]
P_NORMAL_FORCE = 1  #: [N]
P_SEMI_AXIS_A = 2  #: [m] along the rolling direction
P_SEMI_AXIS_B = 3  #: [m] lateral
P_CONTACT_ANGLE = 4  #: [rad]
#: d(penetration)/d(rigid penetration): 1 while the patch's region is apart from its
#: neighbour's, 1 - share once the ridge is flooded (the approach rate of the damping is scaled
#: by it: a patch capped at its ridge rise does not move against its spring) [-]
P_PENETRATION_SLOPE = 5
N_PATCH_FIELDS = 6

#: Width of the rounding of the corner of :func:`capped_penetration` at delta = p (the ridge
#: rise), as a fraction of p, centred on it: the patch's stiffness (and the damping's rate
#: factor) goes from full to 1 - share over delta in p (1 +- CAP_ROUNDING / 2) instead of at
#: once. The rounding changes the penetration by at most CAP_ROUNDING p / 8 (2.5 % of the rise,
#: at delta = p); any small width gives the same forces, it only keeps the stiffness continuous
#: [-]
CAP_ROUNDING = 0.2


@kernel
def capped_penetration(rigid_penetration, ridge_rise, share):
    """(penetration, slope) of a patch whose rigid penetration is ``rigid_penetration`` [m],
    whose ridge to the neighbouring valley rises ``ridge_rise`` above its floor [m] and which
    leaves ``share`` of its interpenetration above that ridge to the neighbour (Q_RIDGE_SHARE).

    While the approach stays below the ridge (rigid penetration < rise) the regions are apart
    and the patch takes its whole rigid penetration; beyond, the two regions are one and the
    part above the ridge is shared: penetration = delta - share (delta - rise), the corner
    rounded over CAP_ROUNDING x rise. ``slope``: d(penetration)/d(rigid penetration).
    """
    half = 0.5 * CAP_ROUNDING * ridge_rise
    start = ridge_rise - half
    if rigid_penetration <= start:
        return rigid_penetration, 1.0
    if rigid_penetration >= ridge_rise + half:
        return rigid_penetration - share * (rigid_penetration - ridge_rise), 1.0 - share
    x = rigid_penetration - start
    width = 2.0 * half
    return rigid_penetration - share * x * x / (2.0 * width), 1.0 - share * x / width


@kernel
def normal_contact(candidates, h0, h, e_star, patches):
    """Normal problem of one wheel; fills ``patches`` (N_SLOTS x N_PATCH_FIELDS).

    ``candidates``: the interpolated table row (geometry.lookup), ``h0`` its rigid contact
    height, ``h`` the actual taping-point height relative to the rail [m], ``e_star`` the
    combined modulus [Pa]. Returns the number of loaded patches.
    """
    approach = h0 - h
    loaded = 0
    for slot in range(N_SLOTS):
        angle = candidates[slot, Q_CONTACT_ANGLE]
        penetration, slope = capped_penetration(
            approach * np.cos(angle) - candidates[slot, Q_CLEARANCE],
            candidates[slot, Q_RIDGE_RISE],
            candidates[slot, Q_RIDGE_SHARE],
        )
        patches[slot, P_CONTACT_ANGLE] = angle
        patches[slot, P_PENETRATION_SLOPE] = slope
        if penetration <= 0.0:
            patches[slot, P_PENETRATION] = 0.0
            patches[slot, P_NORMAL_FORCE] = 0.0
            patches[slot, P_SEMI_AXIS_A] = 0.0
            patches[slot, P_SEMI_AXIS_B] = 0.0
            continue
        curvature_sum_x = 0.5 * candidates[slot, Q_WHEEL_CURVATURE_X]  # straight rail
        curvature_sum_y = 0.5 * (
            candidates[slot, Q_WHEEL_CURVATURE_Y] + candidates[slot, Q_RAIL_CURVATURE_Y]
        )
        force, a, b = hertz_from_penetration(curvature_sum_x, curvature_sum_y, penetration, e_star)
        patches[slot, P_PENETRATION] = penetration
        patches[slot, P_NORMAL_FORCE] = force
        patches[slot, P_SEMI_AXIS_A] = a
        patches[slot, P_SEMI_AXIS_B] = b
        loaded += 1
    return loaded


@kernel
def vertical_force(patches, side_sign):
    """Vertical and lateral (track frame) components of the normal forces of one wheel.

    ``side_sign`` = +1 for the left wheel (normal (0, -sin γ, cos γ)), -1 for the right
    (normal (0, +sin γ, cos γ)). Returns (fy, fz) [N].
    """
    fy = 0.0
    fz = 0.0
    for slot in range(patches.shape[0]):
        force = patches[slot, P_NORMAL_FORCE]
        angle = patches[slot, P_CONTACT_ANGLE]
        fy -= side_sign * force * np.sin(angle)
        fz += force * np.cos(angle)
    return fy, fz


@kernel
def approach_rate(
    lateral_velocity,
    vertical_velocity,
    roll_rate,
    yaw_rate,
    contact_lead,
    contact_lateral,
    contact_vertical,
    rail_velocity_y,
    rail_velocity_z,
    contact_angle,
    side,
):
    """Rate of penetration d(delta)/dt [m/s] of a patch: > 0 while the wheel approaches the rail.

    The rate of the gap at a contact point is the velocity of the wheel's body point there,
    relative to the rail, along the patch normal (the contact point's own sliding along both
    surfaces does not change the gap to first order). All relative to the track frame: the
    axle's lateral and vertical velocities (``lateral_velocity``, ``vertical_velocity``), roll
    rate ``roll_rate`` and yaw rate ``yaw_rate`` (relative: the frame's own V kappa moves the
    wheel along the curved rail, not towards it), the contact point at (``contact_lead``,
    ``contact_lateral``, ``contact_vertical``) from the axle centre (vertical < 0 below it), the
    rail's velocity (``rail_velocity_y``, ``rail_velocity_z``: irregularity rates). The wheel's
    spin is left out on purpose: a wheel is a solid of revolution, turning about its axis moves
    no surface point along its normal.

    With n = (0, -s sin(gamma), cos(gamma)) (``contact_frame``; s = ``side``):
    delta_dot = -(v_y n_y + v_z n_z), v_y = ydot + psi_dot x_c - theta_dot z_c - v_ry,
    v_z = zdot + theta_dot y_c - v_rz.
    """
    s = 1.0 if side >= 0 else -1.0
    v_y = (
        lateral_velocity + yaw_rate * contact_lead - roll_rate * contact_vertical
        - rail_velocity_y
    )
    v_z = vertical_velocity + roll_rate * contact_lateral - rail_velocity_z
    return s * np.sin(contact_angle) * v_y - np.cos(contact_angle) * v_z


@kernel
def damped_normal_force(elastic_force, penetration, rate, damping_ratio, mass):
    """Normal force [N] of a patch with damping: max(0, N_e + c_n rate).

    ``elastic_force`` N_e = C_H delta^1.5 [N] at ``penetration`` delta [m]; ``rate`` the
    approach rate d(delta)/dt [m/s] (``approach_rate``); ``damping_ratio`` zeta [-] of the
    linearised Hertz spring k_n = 1.5 N_e / delta on ``mass`` m [kg]: c_n = 2 zeta sqrt(k_n m).
    """
    if elastic_force <= 0.0 or penetration <= 0.0:
        return 0.0
    stiffness = 1.5 * elastic_force / penetration
    force = elastic_force + 2.0 * damping_ratio * np.sqrt(stiffness * mass) * rate
    return force if force > 0.0 else 0.0


def empty_patches() -> np.ndarray:
    return np.zeros((N_SLOTS, N_PATCH_FIELDS))
