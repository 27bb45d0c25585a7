"""The numba right-hand side of the coupled vehicle model: dstate/dt = f(t, state).

State layout (see :class:`tramdyn.sim.layout.StateLayout`): for every body six coordinates
relative to its track frame (x, y, z, roll, pitch, yaw), then six *absolute* velocities in the
frame's axes (w_x, w_y, w_z: the velocity of the body's reference point relative to the frame
origin's translation; Ω_x, Ω_y, Ω_z: the body's angular velocity), then the wheel spins, the
vehicle position s and speed V, and the frictional energy of every wheel; with hub motors then
the drive states (:class:`tramdyn.drive.dcs.DriveLayout`) and three energies of every motor
(``E_*`` below).

Each body's frame runs along the centre line (at rail level, canted by φ_t) at its own
s + x0 with the speed V, turning at ω_f = V (dφ_t/ds, κ sin φ_t, κ cos φ_t). With absolute
velocity states the equations in the moving frame are, with ρ = (x, y, h + z):

    ρ' = w − ω_f × ρ,                       (roll, pitch, yaw)' = Ω − ω_f
    m (w' + ω_f × w) = F − m a_frame + m g,  a_frame = (dV/dt, V² κ cos φ_t, −V² κ sin φ_t)
    I Ω' + Ω × (I Ω) = M   (+ gyroscopic moments of the spinning wheels on their axle)

Absolute states carry every transport term (Coriolis, V²κ² on offsets, V² dκ/ds and dφ_t/ds
along transitions) without an impulse where κ or dφ_t/ds step (a curve without transition, the
ends of a cant ramp): there the absolute velocity stays continuous and only the relative rates
jump. Derivation and the size of every term: docs/model.md, "Moving frames". dV/dt is the
vehicle's acceleration from the external longitudinal forces (contact, running resistance); in
constant-speed mode V is held and the same acceleration is absorbed by an ideal speed control.
"""

from __future__ import annotations

import math

import numpy as np

from tramdyn.contact.wheel import W_NORMAL_FORCE, wheel_contact
from tramdyn.drive.dcs import drive_power
from tramdyn.drive.escs import drive_system_derivatives
from tramdyn.drive.torque_program import driver_torque
from tramdyn.kernel import kernel
from tramdyn.track.irregularity import interpolate_row, interpolate_row_slope
from tramdyn.track.layout import track_state

GRAVITY = 9.80665

# indices into the per-wheel diagnostic rows
D_FX = 0  #: longitudinal contact force, track frame [N]
D_FY = 1  #: lateral [N]
D_FZ = 2  #: vertical [N]
D_POWER = 3  #: frictional power [W]
D_PATCHES = 4  #: number of loaded patches
D_U = 5  #: wheel lateral position relative to its rail's table origin [m]
D_SPIN_TORQUE = 6  #: contact torque about the axle [N m]
D_TORQUE_REFERENCE = 7  #: reference torque sent to the wheel's drive [N m]
D_TORQUE_MOTOR = 8  #: electromagnetic (or, without drives, applied) torque [N m]
D_ELECTRICAL_POWER = 9  #: power into the motor at its terminals, v_d i_d + v_q i_q [W] (0 without)
D_COPPER_LOSS = 10  #: copper losses R_s (i_d^2 + i_q^2) [W] (0 without drives)
D_TORQUE_REQUEST = 11  #: torque the driver and the ESCS ask for, before the drive's limit [N m]
N_DIAG = 12

# The motors' energy states from ``electrical_offset``: one group of n_wheels per kind [J].
# The electrical energy is not integrated from v.i: v.i holds L_s i.di/dt, the derivative of
# the stiff currents, and the Rosenbrock-W method integrates the energies explicitly, from
# stage values where the currents are far from their trajectory (module-a, 3 s of traction and
# braking at 0.5 ms: 100 J off a tight RK4, converging as dt^2). The state integrates
# v.i - d/dt(L_s |i|^2 / 2) = T_m w + R_s |i|^2 instead, which is smooth, from
# -L_s |i(0)|^2 / 2, and the energy at the terminals is that state plus L_s |i(t)|^2 / 2
# (tramdyn.sim.results; identical for the exact solution, 10 times closer to RK4 at 0.5 ms).
E_ELECTRICAL = 0  #: electrical energy less the magnetic energy stored in the motor
E_COPPER_LOSS = 1  #: time integral of the copper losses (D_COPPER_LOSS)
E_MOTOR = 2  #: of the shaft power T_m w (+ traction, - braking)
N_MOTOR_ENERGIES = 3

# columns of the per-body ``frames`` work array (track frame of each body, filled once per call)
F_CURVATURE = 0  #: κ [1/m]
F_CURVATURE_SLOPE = 1  #: dκ/ds [1/m²]
F_HEADING = 2  #: plan-view heading [rad]
F_X = 3  #: plan-view position [m]
F_Y = 4
F_CANT = 5  #: φ_t [rad]
F_CANT_SLOPE = 6  #: dφ_t/ds [rad/m]
F_COS_HEADING = 7
F_SIN_HEADING = 8
F_COS_YAW = 9  #: of the body's yaw relative to its frame
F_SIN_YAW = 10
F_RATE_X = 11  #: frame angular velocity, frame axes: p = V dφ_t/ds [rad/s]
F_RATE_Y = 12  #: q = V κ sin φ_t
F_RATE_Z = 13  #: r = V κ cos φ_t
F_DX = 14  #: body velocity relative to its frame (dx/dt, dy/dt, dz/dt of its coordinates) [m/s]
F_DY = 15
F_DZ = 16
F_DROLL = 17  #: body rotation rates relative to its frame (roll, pitch, yaw) [rad/s]
F_DPITCH = 18
F_DYAW = 19
N_FRAME_COLUMNS = 20

# status codes
STATUS_OK = 0
STATUS_NAN = 1
STATUS_LATERAL = 2  #: wheel beyond the tabulated lateral range (flange climb / derailment)


@kernel
def _attachment(b, frame, px, py, pz, q, v, frames, V):
    """World position/velocity (plan view) and vertical position/velocity of a body point.

    ``b`` < 0 is the ground: the track frame ``frame`` itself (no displacement), so that test
    rigs and fixed supports are elements too.
    """
    curvature = frames[frame, F_CURVATURE]
    ch, sh = frames[frame, F_COS_HEADING], frames[frame, F_SIN_HEADING]
    if b >= 0:
        o = 6 * b
        x, y, z, roll, pitch = q[o], q[o + 1], q[o + 2], q[o + 3], q[o + 4]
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
    wx = frames[frame, 3] + ax * ch - ay * sh
    wy = frames[frame, 4] + ax * sh + ay * ch
    along = V + dax - ay * curvature * V
    across = day + ax * curvature * V
    vx = along * ch - across * sh
    vy = along * sh + across * ch
    return wx, wy, az, vx, vy, daz, rx, ry


@kernel
def frame_angular_velocity(V, curvature, cant, cant_slope):
    """ω_f = (p, q, r) = V (dφ_t/ds, κ sin φ_t, κ cos φ_t): the angular velocity of a track
    frame moving at V along the centre line, in its own (canted) axes [rad/s]."""
    return V * cant_slope, V * curvature * math.sin(cant), V * curvature * math.cos(cant)


@kernel
def _frame_velocity(rate_x, rate_y, rate_z, x, y, height):
    """ω_f × ρ for ρ = (x, y, height): the velocity a point fixed in the frame has relative to
    the frame origin's translation [m/s]."""
    return rate_y * height - rate_z * y, rate_z * x - rate_x * height, rate_x * y - rate_y * x


@kernel
def frame_rates(b, V, q, v, is_axle, reference_height, frames):
    """Frame angular velocity and the body's rates relative to its frame (``frames`` row b).

    The frame of body b moves along the centre line at V with the angular velocity
    :func:`frame_angular_velocity`. The body's velocity states are absolute (see docs/model.md,
    "Moving frames"): w = ρ' + ω_f × ρ, the velocity of the body's reference point relative to
    the frame origin's translation, frame axes, with ρ = (x, y, h + z) its position from the
    frame origin on the centre line at rail level (h the reference point's nominal height);
    Ω = ω_f + (roll, pitch, yaw rates). So ρ' = w − ω_f × ρ.
    """
    o = 6 * b
    rate_x, rate_y, rate_z = frame_angular_velocity(
        V, frames[b, F_CURVATURE], frames[b, F_CANT], frames[b, F_CANT_SLOPE]
    )
    frames[b, F_RATE_X] = rate_x
    frames[b, F_RATE_Y] = rate_y
    frames[b, F_RATE_Z] = rate_z
    carried_x, carried_y, carried_z = _frame_velocity(
        rate_x, rate_y, rate_z, q[o], q[o + 1], reference_height + q[o + 2]
    )
    frames[b, F_DX] = v[o] - carried_x
    frames[b, F_DY] = v[o + 1] - carried_y
    frames[b, F_DZ] = v[o + 2] - carried_z
    frames[b, F_DROLL] = v[o + 3] - rate_x
    # an axle does not pitch (its pitch is the spin): it turns with its frame
    frames[b, F_DPITCH] = 0.0 if is_axle else v[o + 4] - rate_y
    frames[b, F_DYAW] = v[o + 5] - rate_z


@kernel(entry=True)
def rest_velocities(q, v, s_vehicle, V, body_kind, body_x0, body_cg, track_arrays):
    """Velocity states ``v`` (6 per body) of bodies at rest relative to their frames at the
    coordinates ``q``: ρ' = 0 and no relative rotation, i.e. w = ω_f × ρ and Ω = ω_f."""
    for b in range(body_kind.size):
        st = track_state(s_vehicle + body_x0[b], *track_arrays)
        rate_x, rate_y, rate_z = frame_angular_velocity(V, st[0], st[5], st[6])
        o = 6 * b
        v[o], v[o + 1], v[o + 2] = _frame_velocity(
            rate_x, rate_y, rate_z, q[o], q[o + 1], body_cg[b] + q[o + 2]
        )
        v[o + 3] = rate_x
        v[o + 4] = 0.0 if body_kind[b] == 2 else rate_y
        v[o + 5] = rate_z


@kernel
def _add_force(b, fx_world, fy_world, fz, rx, ry, pz, frames, force, moment):
    """Add a force (plan-view world components, vertical) at lever arm (rx, ry, pz) to body b."""
    ch, sh = frames[b, 7], frames[b, 8]
    fx = fx_world * ch + fy_world * sh
    fy = -fx_world * sh + fy_world * ch
    force[b, 0] += fx
    force[b, 1] += fy
    force[b, 2] += fz
    moment[b, 0] += ry * fz - pz * fy
    moment[b, 1] += pz * fx - rx * fz
    moment[b, 2] += rx * fy - ry * fx


@kernel(entry=True)
def rhs(
    t,
    state,
    dstate,
    # vehicle
    body_kind,
    body_x0,
    body_mass,
    body_inertia,
    body_cg,
    element_kind,
    element_bodies,
    element_points,
    element_stiffness,
    element_damping,
    element_clearance,
    axle_body,
    axle_bogie,
    axle_spin,
    axle_spin_inertia,
    # contact
    geometry_left,
    geometry_right,
    contact_constants,
    creep_law,
    # track
    track_arrays,
    irregularity_start,
    irregularity_step,
    irregularity_table,
    # drive and mode
    drive_on,
    drive_offset,
    drive_size,
    electrical_offset,
    drive_params,
    escs_params,
    axle_wheels,
    authority,
    torque_program,
    variable_speed,
    resistance,
    # work arrays
    frames,
    force,
    moment,
    spin_acc,
    work,
    wheel_speed,
    torque_reference,
    torque_request,
    torque_motor,
    diagnostics,
):
    """Fill ``dstate``; per-wheel results go to ``diagnostics`` (2 rows per axle).

    Returns a status code (STATUS_*).
    """
    nb = body_kind.size
    na = axle_body.size
    n_spin = spin_acc.size
    q = state[0 : 6 * nb]
    v = state[6 * nb : 12 * nb]
    spin = state[12 * nb : 12 * nb + n_spin]
    s_vehicle = state[12 * nb + n_spin]
    V = state[12 * nb + n_spin + 1]
    e0 = 12 * nb + n_spin + 2
    # track frames of the bodies
    for b in range(nb):
        st = track_state(s_vehicle + body_x0[b], *track_arrays)
        for k in range(7):
            frames[b, k] = st[k]
        # cosines and sines used by every element: heading of the frame, yaw of the body
        frames[b, F_COS_HEADING] = math.cos(st[2])
        frames[b, F_SIN_HEADING] = math.sin(st[2])
        frames[b, F_COS_YAW] = math.cos(q[6 * b + 5])
        frames[b, F_SIN_YAW] = math.sin(q[6 * b + 5])
        frame_rates(b, V, q, v, body_kind[b] == 2, body_cg[b], frames)
        for k in range(3):
            force[b, k] = 0.0
            moment[b, k] = 0.0
    # wheel torques: the driver's program, through the drives and the electric shaft (escs,
    # edcs modes: motor currents and controller states are states) or applied directly
    driver = driver_torque(t, s_vehicle, torque_program)
    for a in range(axle_body.size):
        wheel_speed[2 * a] = spin[axle_spin[a, 0]]
        wheel_speed[2 * a + 1] = spin[axle_spin[a, 1]]
    n_wheels = wheel_speed.size
    if drive_on:
        drive_state = state[drive_offset : drive_offset + drive_size]
        drive_system_derivatives(
            t, wheel_speed, driver, authority, axle_wheels, drive_state,
            dstate[drive_offset : drive_offset + drive_size],
            torque_reference, torque_request, torque_motor, drive_params, escs_params,
        )
        # the motors' energies, integrated as states (at the method's accuracy, where a sum
        # of the recorded samples would miss the current ripple between them)
        for w in range(n_wheels):
            electrical, copper = drive_power(
                w, wheel_speed[w], torque_reference[w], drive_state, drive_params
            )
            shaft = torque_motor[w] * wheel_speed[w]
            dstate[electrical_offset + E_ELECTRICAL * n_wheels + w] = shaft + copper
            dstate[electrical_offset + E_COPPER_LOSS * n_wheels + w] = copper
            dstate[electrical_offset + E_MOTOR * n_wheels + w] = shaft
            diagnostics[w, D_ELECTRICAL_POWER] = electrical
            diagnostics[w, D_COPPER_LOSS] = copper
    else:
        for w in range(n_wheels):
            torque_reference[w] = driver
            torque_request[w] = driver
            torque_motor[w] = driver
            diagnostics[w, D_ELECTRICAL_POWER] = 0.0
            diagnostics[w, D_COPPER_LOSS] = 0.0
    for k in range(n_spin):
        spin_acc[k] = 0.0
    for a in range(axle_body.size):
        for side in range(2):
            # a solid axle's two wheel torques add on its one spin
            spin_acc[axle_spin[a, side]] += torque_motor[2 * a + side]
            # the motor's stator reacts on the bogie frame (pitch)
            moment[axle_bogie[a], 1] -= torque_motor[2 * a + side]
    # force elements
    for e in range(element_kind.size):
        i = element_bodies[e, 0]
        j = element_bodies[e, 1]  # j < 0: ground (the track frame of body i)
        fj = j if j >= 0 else i
        if element_kind[e] == 1 and j >= 0:
            # rotational: relative roll (with the cants), pitch, yaw (with the headings)
            d_roll = (q[6 * j + 3] + frames[j, 5]) - (q[6 * i + 3] + frames[i, 5])
            d_pitch = q[6 * j + 4] - q[6 * i + 4]
            d_yaw = (q[6 * j + 5] + frames[j, 2]) - (q[6 * i + 5] + frames[i, 2])
            r_roll = v[6 * j + 3] - v[6 * i + 3]
            r_pitch = v[6 * j + 4] - v[6 * i + 4]
            r_yaw = v[6 * j + 5] - v[6 * i + 5]
            m_roll = element_stiffness[e, 0] * d_roll + element_damping[e, 0] * r_roll
            m_pitch = element_stiffness[e, 1] * d_pitch + element_damping[e, 1] * r_pitch
            m_yaw = element_stiffness[e, 2] * d_yaw + element_damping[e, 2] * r_yaw
            moment[i, 0] += m_roll
            moment[i, 1] += m_pitch
            moment[i, 2] += m_yaw
            moment[j, 0] -= m_roll
            moment[j, 1] -= m_pitch
            moment[j, 2] -= m_yaw
            continue
        pix, piy, piz = element_points[e, 0, 0], element_points[e, 0, 1], element_points[e, 0, 2]
        pjx, pjy, pjz = element_points[e, 1, 0], element_points[e, 1, 1], element_points[e, 1, 2]
        if element_kind[e] == 1:
            # rotational element to ground
            for k in range(3):
                rel = q[6 * i + 3 + k]
                rate = frames[i, F_DROLL + k]
                moment[i, k] -= element_stiffness[e, k] * rel + element_damping[e, k] * rate
            continue
        wxi, wyi, azi, vxi, vyi, dazi, rxi, ryi = _attachment(i, i, pix, piy, piz, q, v, frames, V)
        wxj, wyj, azj, vxj, vyj, dazj, rxj, ryj = _attachment(j, fj, pjx, pjy, pjz, q, v, frames, V)
        # element axes: the bisector of the two bodies' orientations (heading + yaw)
        cyj, syj = (frames[j, 9], frames[j, 10]) if j >= 0 else (1.0, 0.0)
        ce = (frames[i, 7] * frames[i, 9] - frames[i, 8] * frames[i, 10]
              + frames[fj, 7] * cyj - frames[fj, 8] * syj)
        se = (frames[i, 8] * frames[i, 9] + frames[i, 7] * frames[i, 10]
              + frames[fj, 8] * cyj + frames[fj, 7] * syj)
        norm = math.sqrt(ce * ce + se * se)
        ce /= norm
        se /= norm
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
        if element_kind[e] == 2:
            # lateral bump stop: force only beyond the clearance
            gap = abs(dl_y) - element_clearance[e]
            f_x = 0.0
            f_y = element_stiffness[e, 1] * gap * (1.0 if dl_y > 0 else -1.0) if gap > 0 else 0.0
            f_z = 0.0
        else:
            f_x = element_stiffness[e, 0] * dl_x + element_damping[e, 0] * rate_x
            f_y = element_stiffness[e, 1] * dl_y + element_damping[e, 1] * rate_y
            f_z = element_stiffness[e, 2] * dl_z + element_damping[e, 2] * rate_z
        # the element pulls i towards j by f and j towards i by -f
        fxw = f_x * ce - f_y * se
        fyw = f_x * se + f_y * ce
        _add_force(i, fxw, fyw, f_z, rxi, ryi, piz, frames, force, moment)
        if j >= 0:
            _add_force(j, -fxw, -fyw, -f_z, rxj, ryj, pjz, frames, force, moment)
    # wheel-rail contact
    d = contact_constants[0]
    r0 = contact_constants[1]
    half_gauge = 0.5 * contact_constants[2]
    e_star = contact_constants[3]
    shear = contact_constants[4]
    poisson = contact_constants[5]
    friction = contact_constants[6]
    damping_ratio = contact_constants[7]
    rails, rail_slopes, candidates, patches, patch_out, contact_force = work
    status = 0
    total_contact_fx = 0.0
    for a in range(na):
        b = axle_body[a]
        o = 6 * b
        x, y, z, roll, yaw = q[o], q[o + 1], q[o + 2], q[o + 3], q[o + 5]
        w_roll, w_yaw = v[o + 3], v[o + 5]
        # velocity of the axle centre relative to its frame, plus the frame's yaw rate acting on
        # the axle's offset from the frame origin: what the wheels slip over the frame's rails
        frame_yaw_rate = frames[b, F_RATE_Z]
        dy = frames[b, F_DY] + frame_yaw_rate * x
        dz = frames[b, F_DZ]
        s_axle = s_vehicle + body_x0[b]
        interpolate_row(s_axle, irregularity_start, irregularity_step, irregularity_table, rails)
        interpolate_row_slope(
            s_axle, irregularity_start, irregularity_step, irregularity_table, rail_slopes
        )
        droll = frames[b, F_DROLL]
        forward = V + frames[b, F_DX] - frame_yaw_rate * y
        # cross-level: the two rails' heights tilt the rail plane by rail_roll (+ left rail up);
        # each wheel's table is read at its roll relative to that plane (the lateral and
        # vertical position of each wheel stays relative to its own rail, as below)
        rail_roll = (rails[5] - rails[7]) / (2.0 * d)
        c, s = math.cos(roll), math.sin(roll)
        axis_x = -math.sin(yaw) * c
        axis_y = math.cos(yaw) * c
        axis_z = s
        for side in range(2):
            sign = 1.0 if side == 0 else -1.0
            y_taping = y + sign * d * c + r0 * s
            z_taping = z + r0 + sign * d * s - r0 * c
            # irregularity columns 4..7: left lateral, left vertical, right lateral, right vertical
            if side == 0:
                u = y_taping - half_gauge - rails[4]
                h = z_taping - rails[5]
                tilt = roll - rail_roll
                # yaw relative to the rail (its alignment slope), canonical sense
                contact_yaw = yaw - rail_slopes[4]
                geometry = geometry_left
                rail_vy = V * rail_slopes[4]
                rail_vz = V * rail_slopes[5]
            else:
                u = -y_taping - half_gauge + rails[6]
                h = z_taping - rails[7]
                tilt = -(roll - rail_roll)
                contact_yaw = -(yaw - rail_slopes[6])
                geometry = geometry_right
                rail_vy = V * rail_slopes[6]
                rail_vz = V * rail_slopes[7]
            u0, du, t0, dt, dyaw, values, height, u_min, u_max = geometry
            if u < u_min or u > u_max:
                status = 2
            k_spin = axle_spin[a, side]
            power = wheel_contact(
                u0,
                du,
                t0,
                dt,
                dyaw,
                values,
                height,
                u,
                tilt,
                contact_yaw,
                h,
                rail_roll,
                int(sign),
                d,
                r0,
                forward,
                dy,
                dz,
                roll,
                droll,
                yaw,
                w_yaw,
                spin[k_spin],
                rail_vy,
                rail_vz,
                e_star,
                shear,
                poisson,
                friction,
                creep_law,
                frames[b, F_DYAW],
                damping_ratio,
                0.5 * body_mass[b],  # the wheel's share of the axle moves against its patches
                candidates,
                patches,
                contact_force,
                patch_out,
            )
            force[b, 0] += contact_force[0]
            force[b, 1] += contact_force[1]
            force[b, 2] += contact_force[2]
            total_contact_fx += contact_force[0]
            m_spin = (
                contact_force[3] * axis_x + contact_force[4] * axis_y + contact_force[5] * axis_z
            )
            # about the axle axis to the spin, the rest to roll and yaw (no axle pitch)
            moment[b, 0] += contact_force[3] - m_spin * axis_x
            moment[b, 2] += contact_force[5] - m_spin * axis_z
            spin_acc[k_spin] += m_spin
            # gyroscopic moments of the spinning wheel (angular momentum J Ω along the axle)
            h_spin = axle_spin_inertia[a, side] * spin[k_spin]
            if axle_spin[a, 0] == axle_spin[a, 1]:
                h_spin *= 0.5  # solid axle: each wheel carries half of the axle's inertia
            moment[b, 0] += h_spin * w_yaw
            moment[b, 2] -= h_spin * w_roll
            row = 2 * a + side
            diagnostics[row, 0] = contact_force[0]
            diagnostics[row, 1] = contact_force[1]
            diagnostics[row, 2] = contact_force[2]
            diagnostics[row, 3] = power
            loaded = 0.0
            for p in range(patch_out.shape[0]):
                if patch_out[p, W_NORMAL_FORCE] > 0.0:
                    loaded += 1.0
            diagnostics[row, 4] = loaded
            diagnostics[row, 5] = u
            diagnostics[row, 6] = m_spin
            diagnostics[row, 7] = torque_reference[row]
            diagnostics[row, 8] = torque_motor[row]
            diagnostics[row, D_TORQUE_REQUEST] = torque_request[row]
            dstate[e0 + row] = power
    # vehicle longitudinal acceleration from the external forces
    total_mass = 0.0
    for b in range(nb):
        total_mass += body_mass[b]
    running = resistance[0] + resistance[1] * abs(V) + resistance[2] * V * V
    if V < 0:
        running = -running
    acceleration = (total_contact_fx - running) / total_mass
    if variable_speed:
        # The speed is that of the vehicle's mass centre along the track: dV/dt is the mass
        # mean of the bodies' longitudinal accelerations in their frames, so that their
        # mass-weighted longitudinal motion relative to the frames stays zero. The contact
        # forces alone do not make it: in a curve the bodies' frames point along different
        # tangents, so forces between bodies do not cancel along them, and the Coriolis terms
        # of the rotating frames add (module-a, R 25 m at 15 km/h: the bodies drifted 0.7 m
        # behind their frames over 32 m of curve, 5 mm of lateral error).
        mean = 0.0
        for b in range(nb):
            o = 6 * b
            omega_z_term = frames[b, F_RATE_Y] * v[o + 2] - frames[b, F_RATE_Z] * v[o + 1]
            mean += force[b, 0] - body_mass[b] * omega_z_term
        acceleration = (mean - running) / total_mass
    # equations of motion of each body in its moving frame (docs/model.md, "Moving frames"):
    # m (w' + ω_f × w) = F − m a_frame + m g;  Euler: I Ω' + Ω × (I Ω) = M (principal axes
    # along the frame's, the body's small relative rotations neglected there)
    for b in range(nb):
        o = 6 * b
        m = body_mass[b]
        curvature = frames[b, F_CURVATURE]
        cant = frames[b, F_CANT]
        cc, sc = math.cos(cant), math.sin(cant)
        p_f, q_f, r_f = frames[b, F_RATE_X], frames[b, F_RATE_Y], frames[b, F_RATE_Z]
        w_x, w_y, w_z = v[o], v[o + 1], v[o + 2]
        is_axle = body_kind[b] == 2
        omega_x, omega_z = v[o + 3], v[o + 5]
        omega_y = q_f if is_axle else v[o + 4]
        # running resistance acts on every body in proportion to its mass
        fx = force[b, 0] - running * m / total_mass
        dstate[o] = frames[b, F_DX]
        dstate[o + 1] = frames[b, F_DY]
        dstate[o + 2] = frames[b, F_DZ]
        dstate[o + 3] = frames[b, F_DROLL]
        dstate[o + 5] = frames[b, F_DYAW]
        dstate[6 * nb + o] = fx / m - acceleration - (q_f * w_z - r_f * w_y)
        dstate[6 * nb + o + 1] = (
            force[b, 1] / m - (V * V * curvature * cc + GRAVITY * sc) - (r_f * w_x - p_f * w_z)
        )
        dstate[6 * nb + o + 2] = (
            force[b, 2] / m + V * V * curvature * sc - GRAVITY * cc - (p_f * w_y - q_f * w_x)
        )
        i_x, i_y, i_z = body_inertia[b, 0], body_inertia[b, 1], body_inertia[b, 2]
        dstate[6 * nb + o + 3] = (moment[b, 0] - (i_z - i_y) * omega_y * omega_z) / i_x
        dstate[6 * nb + o + 5] = (moment[b, 2] - (i_y - i_x) * omega_x * omega_y) / i_z
        if is_axle:  # axles do not pitch: the pitch is the spin
            dstate[o + 4] = 0.0
            dstate[6 * nb + o + 4] = 0.0
        else:
            dstate[o + 4] = frames[b, F_DPITCH]
            dstate[6 * nb + o + 4] = (moment[b, 1] - (i_x - i_z) * omega_z * omega_x) / i_y
    # spins
    for a in range(na):
        k_left = axle_spin[a, 0]
        k_right = axle_spin[a, 1]
        if k_left == k_right:
            dstate[12 * nb + k_left] = spin_acc[k_left] / axle_spin_inertia[a, 0]
        else:
            dstate[12 * nb + k_left] = spin_acc[k_left] / axle_spin_inertia[a, 0]
            dstate[12 * nb + k_right] = spin_acc[k_right] / axle_spin_inertia[a, 1]
    dstate[12 * nb + n_spin] = V
    dstate[12 * nb + n_spin + 1] = acceleration if variable_speed else 0.0
    return status


def work_array() -> tuple[np.ndarray, ...]:
    """Scratch arrays of the RHS (contiguous, reused for every wheel): rail irregularity row
    and slopes, contact candidates, patches, patch results, wheel force and moment."""
    from tramdyn.contact.wheel import work_arrays

    candidates, patches, force_out, patch_out = work_arrays()
    return (np.zeros(8), np.zeros(8), candidates, patches, patch_out, force_out)
