"""The per-time-step contact kernel of one wheel: geometry lookup, normal problem, creep forces.

``wheel_contact`` is what the simulation calls for every wheel at every right-hand-side
evaluation; ``wheel_forces`` is its second half, shared with the quasi-static contact case (which
evaluates the geometry directly instead of from the tables). Everything is plain floats and
arrays, no allocation: callers own the work arrays.

Outputs (forces of the rail on the wheel, track frame x forward, y left, z up):
``force_out[0:3]`` force [N], ``force_out[3:6]`` moment about the axle centre [N m] (contact
forces times their lever arms plus the spin moments), and per patch a row of ``patch_out``
(see the W_* indices). The return value is the wheel's frictional power [W].
"""

from __future__ import annotations

import numpy as np

from tramdyn.contact.creep_force import patch_creep_forces
from tramdyn.contact.creepage import contact_frame, patch_creepages
from tramdyn.contact.geometry import (
    N_SLOTS,
    Q_CONTACT_ANGLE,
    Q_LEAD,
    Q_ROLLING_RADIUS,
    Q_WHEEL_Y,
    lookup,
)
from tramdyn.contact.normal import (
    N_PATCH_FIELDS,
    P_NORMAL_FORCE,
    P_PENETRATION,
    P_PENETRATION_SLOPE,
    P_SEMI_AXIS_A,
    P_SEMI_AXIS_B,
    approach_rate,
    damped_normal_force,
    normal_contact,
)
from tramdyn.kernel import kernel

# Fields of a row of ``patch_out``
W_NORMAL_FORCE = 0  #: [N]
W_CREEP_LONGITUDINAL = 1  #: creep force along x^ [N]
W_CREEP_LATERAL = 2  #: creep force along y'^ (contact plane) [N]
W_SPIN_MOMENT = 3  #: about the patch normal [N m]
W_XI = 4  #: longitudinal creepage [-]
W_ETA = 5  #: lateral creepage [-]
W_PHI = 6  #: spin [1/m]
W_POWER = 7  #: frictional power [W]
W_A = 8  #: semi-axis along x [m]
W_B = 9  #: lateral semi-axis [m]
W_CONTACT_ANGLE = 10  #: [rad]
W_FORCE_Y = 11  #: track-frame lateral force of this patch (normal + creep) [N]
W_FORCE_Z = 12  #: track-frame vertical force of this patch [N]
N_WHEEL_FIELDS = 13


@kernel
def wheel_forces(
    candidates, h0, h, rail_roll, side, taping_half_distance, nominal_radius,
    # the axle's motion
    forward_speed, lateral_velocity, vertical_velocity, roll, roll_rate, yaw, yaw_rate,
    wheel_spin, rail_velocity_y, rail_velocity_z,
    # materials and laws
    e_star, shear_modulus, poisson, friction, creep_law,
    yaw_rate_relative, damping_ratio, contact_mass,
    # work arrays and outputs
    patches, force_out, patch_out,
):
    """Contact forces of one wheel from its candidate row (see module docstring).

    ``side``: +1 left, -1 right. Kinematics are those of the axle (track frame; yaw rate
    absolute); ``wheel_spin`` the spin of this wheel about the axle [rad/s]. ``rail_roll``: roll
    of the rail plane in the track frame (cross-level, + left rail up) [rad]: the candidates'
    contact angles are relative to the rail, so the patch normals turn by it into the track
    frame (the normal problem itself is solved in the rail's frame). The normal damping of every
    patch (``damped_normal_force``) takes its approach rate with the yaw rate relative to the
    track frame ``yaw_rate_relative`` [rad/s] and is set by ``damping_ratio`` and
    ``contact_mass`` [kg]; the damped normal force replaces the elastic one in ``patches``.
    """
    normal_contact(candidates, h0, h, e_star, patches)
    c = np.cos(roll)
    s = np.sin(roll)
    for k in range(6):
        force_out[k] = 0.0
    power_total = 0.0
    for slot in range(N_SLOTS):
        for k in range(patch_out.shape[1]):
            patch_out[slot, k] = 0.0
        if patches[slot, P_NORMAL_FORCE] <= 0.0:
            continue
        # contact angle in the track frame (the table's is relative to the rail)
        angle = candidates[slot, Q_CONTACT_ANGLE] + side * rail_roll
        wheel_y = candidates[slot, Q_WHEEL_Y]
        radius = candidates[slot, Q_ROLLING_RADIUS]
        lead = candidates[slot, Q_LEAD]
        # contact point: axle frame (lead r sin(theta) ahead of the axle's plane, r cos(theta)
        # below the axis), then rotated by the roll and the yaw into the track frame
        lateral_axle = side * (taping_half_distance + wheel_y)
        vertical_axle = -np.sqrt(max(radius * radius - lead * lead, 0.0))
        contact_lateral = lateral_axle * c - vertical_axle * s
        contact_vertical = lateral_axle * s + vertical_axle * c
        contact_longitudinal = lead * np.cos(yaw) - contact_lateral * np.tan(yaw)
        rate = approach_rate(
            lateral_velocity, vertical_velocity, roll_rate, yaw_rate_relative,
            contact_longitudinal, contact_lateral, contact_vertical,
            rail_velocity_y, rail_velocity_z, angle, side,
        )
        # a patch capped at its ridge rise (its region joined to a deeper one) does not move
        # against its spring: its penetration's rate is the approach rate times the slope
        normal_force = damped_normal_force(
            patches[slot, P_NORMAL_FORCE],
            patches[slot, P_PENETRATION],
            rate * patches[slot, P_PENETRATION_SLOPE],
            damping_ratio,
            contact_mass,
        )
        patches[slot, P_NORMAL_FORCE] = normal_force
        if normal_force <= 0.0:
            continue  # a patch separating faster than its spring relaxes carries nothing
        xi, eta, phi = patch_creepages(
            forward_speed, lateral_velocity, vertical_velocity, roll, roll_rate, yaw, yaw_rate,
            wheel_spin, contact_longitudinal, contact_lateral, -contact_vertical,
            rail_velocity_y, rail_velocity_z, angle, side,
        )
        a = patches[slot, P_SEMI_AXIS_A]
        b = patches[slot, P_SEMI_AXIS_B]
        fx, fy_c, mz, power = patch_creep_forces(
            creep_law, normal_force, a, b, xi, eta, phi, friction, shear_modulus, poisson,
            forward_speed,
        )
        lat_y, lat_z, n_y, n_z = contact_frame(angle, side)
        fy = fy_c * lat_y + normal_force * n_y
        fz = fy_c * lat_z + normal_force * n_z
        rx = contact_longitudinal
        ry = contact_lateral
        rz = contact_vertical
        force_out[0] += fx
        force_out[1] += fy
        force_out[2] += fz
        force_out[3] += ry * fz - rz * fy
        force_out[4] += rz * fx - rx * fz + mz * n_y
        force_out[5] += rx * fy - ry * fx + mz * n_z
        power_total += power
        patch_out[slot, W_NORMAL_FORCE] = normal_force
        patch_out[slot, W_CREEP_LONGITUDINAL] = fx
        patch_out[slot, W_CREEP_LATERAL] = fy_c
        patch_out[slot, W_SPIN_MOMENT] = mz
        patch_out[slot, W_XI] = xi
        patch_out[slot, W_ETA] = eta
        patch_out[slot, W_PHI] = phi
        patch_out[slot, W_POWER] = power
        patch_out[slot, W_A] = a
        patch_out[slot, W_B] = b
        patch_out[slot, W_CONTACT_ANGLE] = angle
        patch_out[slot, W_FORCE_Y] = fy
        patch_out[slot, W_FORCE_Z] = fz
    return power_total


@kernel
def wheel_contact(
    u0,
    du,
    tilt0,
    dtilt,
    dyaw,
    values,
    height,
    u,
    tilt,
    contact_yaw,
    h,
    rail_roll,
    side,
    taping_half_distance,
    nominal_radius,
    forward_speed,
    lateral_velocity,
    vertical_velocity,
    roll,
    roll_rate,
    yaw,
    yaw_rate,
    wheel_spin,
    rail_velocity_y,
    rail_velocity_z,
    e_star,
    shear_modulus,
    poisson,
    friction,
    creep_law,
    yaw_rate_relative,
    damping_ratio,
    contact_mass,
    candidates,
    patches,
    force_out,
    patch_out,
):
    """Table lookup at (u, tilt, contact_yaw) followed by :func:`wheel_forces`; returns the
    power [W].

    ``tilt`` is the wheel's roll relative to its rail (axle roll minus the rail plane's
    ``rail_roll``, mirrored for the right wheel).
    ``contact_yaw``: the axle's yaw relative to this wheel's rail, canonical sense
    (``ContactGeometry.contact_yaw``); ``yaw`` (below) is the axle's yaw relative to the track
    frame, for the kinematics. ``candidates`` (N_SLOTS x N_QUANTITIES) and ``patches``
    (N_SLOTS x N_PATCH_FIELDS) are work arrays; (u0, du, tilt0, dtilt, dyaw, values, height)
    come from ``WheelTable.arrays()``.
    """
    h0 = lookup(u0, du, tilt0, dtilt, dyaw, values, height, u, tilt, contact_yaw, candidates)
    return wheel_forces(
        candidates,
        h0,
        h,
        rail_roll,
        side,
        taping_half_distance,
        nominal_radius,
        forward_speed,
        lateral_velocity,
        vertical_velocity,
        roll,
        roll_rate,
        yaw,
        yaw_rate,
        wheel_spin,
        rail_velocity_y,
        rail_velocity_z,
        e_star,
        shear_modulus,
        poisson,
        friction,
        creep_law,
        yaw_rate_relative,
        damping_ratio,
        contact_mass,
        patches,
        force_out,
        patch_out,
    )


def work_arrays() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(candidates, patches, force_out, patch_out) work arrays of the right shapes."""
    from tramdyn.contact.geometry import N_QUANTITIES

    return (
        np.zeros((N_SLOTS, N_QUANTITIES)),
        np.zeros((N_SLOTS, N_PATCH_FIELDS)),
        np.zeros(6),
        np.zeros((N_SLOTS, N_WHEEL_FIELDS)),
    )
