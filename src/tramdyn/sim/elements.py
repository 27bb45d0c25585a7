"""Suspension elements of the right-hand side (:mod:`tramdyn.sim.rhs`): forces and moments
of springs, dampers, bump stops and rotational springs between two bodies or a body and its
track frame (the ground), added to the bodies' ``force`` and ``moment`` rows (frame axes).

``elements`` is the :class:`Elements` bundle of the vehicle's element arrays
(:class:`tramdyn.vehicle.model.VehicleModel`, ``element_*``); every kernel reads the bodies'
coordinates ``q``, velocity states ``v`` and the ``frames`` work array (:mod:`.frames`).
"""

from __future__ import annotations

import math
from collections import namedtuple

from tramdyn.kernel import kernel
from tramdyn.sim.frames import (
    F_CANT,
    F_COS_HEADING,
    F_COS_YAW,
    F_CURVATURE,
    F_DPITCH,
    F_DROLL,
    F_DX,
    F_DY,
    F_DYAW,
    F_DZ,
    F_HEADING,
    F_SIN_HEADING,
    F_SIN_YAW,
    F_X,
    F_Y,
)
from tramdyn.sim.inline import inline_kernel
from tramdyn.vehicle.model import (
    DOF_PITCH,
    DOF_ROLL,
    DOF_X,
    DOF_Y,
    DOF_YAW,
    DOF_Z,
    ELEMENT_BUMPSTOP,
    ELEMENT_ROTATIONAL,
)

#: the vehicle's element arrays: kind (ELEMENT_*), bodies (i, j; j < 0 the ground), points
#: (2 x 3 attachment points in the bodies' axes), stiffness and damping (3 directions or
#: axes), clearance (bump stops) [SI]
Elements = namedtuple("Elements", "kind bodies points stiffness damping clearance")


@kernel
def attachment(b, frame, px, py, pz, q, frames, V):
    """World position/velocity (plan view) and vertical position/velocity of a body point.

    ``b`` < 0 is the ground: the track frame ``frame`` itself (no displacement), so that test
    rigs and fixed supports are elements too.
    """
    curvature = frames[frame, F_CURVATURE]
    ch, sh = frames[frame, F_COS_HEADING], frames[frame, F_SIN_HEADING]
    if b >= 0:
        o = 6 * b
        x, y, z = q[o + DOF_X], q[o + DOF_Y], q[o + DOF_Z]
        roll, pitch = q[o + DOF_ROLL], q[o + DOF_PITCH]
        # rates relative to the body's frame (the velocity states are absolute)
        dx, dy, dz = frames[b, F_DX], frames[b, F_DY], frames[b, F_DZ]
        droll, dpitch, dyaw = frames[b, F_DROLL], frames[b, F_DPITCH], frames[b, F_DYAW]
        cy, sy = frames[b, F_COS_YAW], frames[b, F_SIN_YAW]
    else:
        x = y = z = roll = pitch = 0.0
        dx = dy = dz = droll = dpitch = dyaw = 0.0
        cy, sy = 1.0, 0.0
    rx = px * cy - py * sy
    ry = px * sy + py * cy
    ax = x + rx
    ay = y + ry - pz * roll
    az = z + py * roll - px * pitch
    dax = dx - ry * dyaw
    day = dy + rx * dyaw - pz * droll
    daz = dz + py * droll - px * dpitch
    wx = frames[frame, F_X] + ax * ch - ay * sh
    wy = frames[frame, F_Y] + ax * sh + ay * ch
    along = V + dax - ay * curvature * V
    across = day + ax * curvature * V
    vx = along * ch - across * sh
    vy = along * sh + across * ch
    return wx, wy, az, vx, vy, daz, rx, ry


@kernel
def add_force(b, fx_world, fy_world, fz, rx, ry, pz, frames, force, moment):
    """Add a force (plan-view world components, vertical) at lever arm (rx, ry, pz) to body b."""
    ch, sh = frames[b, F_COS_HEADING], frames[b, F_SIN_HEADING]
    fx = fx_world * ch + fy_world * sh
    fy = -fx_world * sh + fy_world * ch
    force[b, 0] += fx
    force[b, 1] += fy
    force[b, 2] += fz
    moment[b, 0] += ry * fz - pz * fy
    moment[b, 1] += pz * fx - rx * fz
    moment[b, 2] += rx * fy - ry * fx


@inline_kernel
def rotational_element(e, i, j, elements, q, v, frames, moment):
    """Rotational spring-damper between bodies i and j on their relative roll (with the
    cants), pitch and yaw (with the headings): +M on i, −M on j."""
    stiffness, damping = elements.stiffness, elements.damping
    d_roll = (q[6 * j + DOF_ROLL] + frames[j, F_CANT]) - (q[6 * i + DOF_ROLL] + frames[i, F_CANT])
    d_pitch = q[6 * j + DOF_PITCH] - q[6 * i + DOF_PITCH]
    d_yaw = (q[6 * j + DOF_YAW] + frames[j, F_HEADING]) - (
        q[6 * i + DOF_YAW] + frames[i, F_HEADING]
    )
    r_roll = v[6 * j + DOF_ROLL] - v[6 * i + DOF_ROLL]
    r_pitch = v[6 * j + DOF_PITCH] - v[6 * i + DOF_PITCH]
    r_yaw = v[6 * j + DOF_YAW] - v[6 * i + DOF_YAW]
    m_roll = stiffness[e, 0] * d_roll + damping[e, 0] * r_roll
    m_pitch = stiffness[e, 1] * d_pitch + damping[e, 1] * r_pitch
    m_yaw = stiffness[e, 2] * d_yaw + damping[e, 2] * r_yaw
    moment[i, 0] += m_roll
    moment[i, 1] += m_pitch
    moment[i, 2] += m_yaw
    moment[j, 0] -= m_roll
    moment[j, 1] -= m_pitch
    moment[j, 2] -= m_yaw


@inline_kernel
def rotational_to_ground(e, i, elements, q, frames, moment):
    """Rotational spring-damper between body i and its track frame: on i's rotations
    relative to the frame."""
    for k in range(3):
        rel = q[6 * i + DOF_ROLL + k]
        rate = frames[i, F_DROLL + k]
        moment[i, k] -= elements.stiffness[e, k] * rel + elements.damping[e, k] * rate


@inline_kernel
def element_axes(i, j, fj, frames):
    """(cos, sin) of the element's plan-view axes: the bisector of the two bodies'
    orientations (heading + yaw); ``fj`` the frame of j (i's for the ground, j < 0)."""
    cyj, syj = (frames[j, F_COS_YAW], frames[j, F_SIN_YAW]) if j >= 0 else (1.0, 0.0)
    ce = (frames[i, F_COS_HEADING] * frames[i, F_COS_YAW]
          - frames[i, F_SIN_HEADING] * frames[i, F_SIN_YAW]
          + frames[fj, F_COS_HEADING] * cyj - frames[fj, F_SIN_HEADING] * syj)
    se = (frames[i, F_SIN_HEADING] * frames[i, F_COS_YAW]
          + frames[i, F_COS_HEADING] * frames[i, F_SIN_YAW]
          + frames[fj, F_SIN_HEADING] * cyj + frames[fj, F_COS_HEADING] * syj)
    norm = math.sqrt(ce * ce + se * se)
    ce /= norm
    se /= norm
    return ce, se


@inline_kernel
def translational_element(e, i, j, elements, body_x0, q, frames, V, force, moment):
    """Spring-damper (three directions) or lateral bump stop between attachment points of
    bodies i and j (j < 0: the track frame of i), in the element's axes
    (:func:`element_axes`): the element pulls i towards j by f and j towards i by −f."""
    points = elements.points
    fj = j if j >= 0 else i
    pix, piy, piz = points[e, 0, 0], points[e, 0, 1], points[e, 0, 2]
    pjx, pjy, pjz = points[e, 1, 0], points[e, 1, 1], points[e, 1, 2]
    wxi, wyi, azi, vxi, vyi, dazi, rxi, ryi = attachment(i, i, pix, piy, piz, q, frames, V)
    wxj, wyj, azj, vxj, vyj, dazj, rxj, ryj = attachment(j, fj, pjx, pjy, pjz, q, frames, V)
    ce, se = element_axes(i, j, fj, frames)
    dxw, dyw = wxj - wxi, wyj - wyi
    dvx, dvy = vxj - vxi, vyj - vyi
    # undeformed: the attachment points' separation on straight track
    lx = (body_x0[fj] + pjx) - (body_x0[i] + pix)
    ly = pjy - piy
    dl_x = dxw * ce + dyw * se - lx
    dl_y = -dxw * se + dyw * ce - ly
    dl_z = azj - azi
    # deformation rate in the element's axes, which turn (plan view) at the mean of the two
    # bodies' heading rates: the separation's rotation is not a deformation rate (else a
    # damper between points apart across the track would load in a steady curve)
    turn_i = V * frames[i, F_CURVATURE] + frames[i, F_DYAW]
    turn_j = V * frames[fj, F_CURVATURE] + (frames[j, F_DYAW] if j >= 0 else 0.0)
    turn = 0.5 * (turn_i + turn_j)
    dvx += turn * dyw
    dvy -= turn * dxw
    rate_x = dvx * ce + dvy * se
    rate_y = -dvx * se + dvy * ce
    rate_z = dazj - dazi
    stiffness, damping = elements.stiffness, elements.damping
    if elements.kind[e] == ELEMENT_BUMPSTOP:
        # lateral bump stop: force only beyond the clearance
        gap = abs(dl_y) - elements.clearance[e]
        f_x = 0.0
        f_y = stiffness[e, 1] * gap * (1.0 if dl_y > 0 else -1.0) if gap > 0 else 0.0
        f_z = 0.0
    else:
        f_x = stiffness[e, 0] * dl_x + damping[e, 0] * rate_x
        f_y = stiffness[e, 1] * dl_y + damping[e, 1] * rate_y
        f_z = stiffness[e, 2] * dl_z + damping[e, 2] * rate_z
    fxw = f_x * ce - f_y * se
    fyw = f_x * se + f_y * ce
    add_force(i, fxw, fyw, f_z, rxi, ryi, piz, frames, force, moment)
    if j >= 0:
        add_force(j, -fxw, -fyw, -f_z, rxj, ryj, pjz, frames, force, moment)


@inline_kernel
def suspension_forces(elements, body_x0, q, v, frames, V, force, moment):
    """Add every element's forces and moments, in the elements' order."""
    for e in range(elements.kind.size):
        i = elements.bodies[e, 0]
        j = elements.bodies[e, 1]  # j < 0: ground (the track frame of body i)
        if elements.kind[e] == ELEMENT_ROTATIONAL:
            if j >= 0:
                rotational_element(e, i, j, elements, q, v, frames, moment)
            else:
                rotational_to_ground(e, i, elements, q, frames, moment)
        else:
            translational_element(e, i, j, elements, body_x0, q, frames, V, force, moment)
