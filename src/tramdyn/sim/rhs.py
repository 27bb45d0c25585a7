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
from collections import namedtuple

import numpy as np

from tramdyn.contact.wheel import W_NORMAL_FORCE, wheel_contact
from tramdyn.drive.dcs import drive_power
from tramdyn.drive.escs import drive_system_derivatives
from tramdyn.drive.torque_program import driver_torque
from tramdyn.kernel import kernel
from tramdyn.sim.elements import Elements, suspension_forces
from tramdyn.sim.frames import (  # noqa: F401 (F_*, N_FRAME_COLUMNS: the frames' layout)
    F_CANT,
    F_CANT_SLOPE,
    F_COS_HEADING,
    F_COS_YAW,
    F_CURVATURE,
    F_CURVATURE_SLOPE,
    F_DPITCH,
    F_DROLL,
    F_DX,
    F_DY,
    F_DYAW,
    F_DZ,
    F_HEADING,
    F_RATE_X,
    F_RATE_Y,
    F_RATE_Z,
    F_SIN_HEADING,
    F_SIN_YAW,
    F_X,
    F_Y,
    N_FRAME_COLUMNS,
    fill_frames,
    frame_angular_velocity,
    frame_rates,
    rest_velocities,
)
from tramdyn.sim.inline import inline_kernel
from tramdyn.track.irregularity import interpolate_rails
from tramdyn.vehicle.model import (
    BODY_AXLE,
    DOF_PITCH,
    DOF_ROLL,
    DOF_X,
    DOF_Y,
    DOF_YAW,
    DOF_Z,
)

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

# status codes
STATUS_OK = 0
STATUS_NAN = 1
STATUS_LATERAL = 2  #: wheel beyond the tabulated lateral range (flange climb / derailment)

# columns of ``contact_constants``
C_TAPING_HALF_DISTANCE = 0  #: d [m]
C_NOMINAL_RADIUS = 1  #: r0 [m]
C_GAUGE = 2  #: [m]
C_E_STAR = 3  #: combined modulus [Pa]
C_SHEAR = 4  #: [Pa]
C_POISSON = 5
C_FRICTION = 6
C_DAMPING_RATIO = 7

# columns of the rail irregularity row and its slopes (``interpolate_rails``)
R_LEFT_LATERAL = 4
R_LEFT_VERTICAL = 5
R_RIGHT_LATERAL = 6
R_RIGHT_VERTICAL = 7

# The argument bundles the kernels below take (built in :func:`rhs` from its arguments; tuples,
# so numba passes them as structs at no cost).
#: state layout: offsets of the velocity states, spins, position s, speed V, the wheels'
#: frictional energies (the bodies' coordinates start at 0, six per body, DOF_* order)
StateLayout = namedtuple("StateLayout", "n_bodies velocities spins position speed energies")
#: per-body arrays of the vehicle: kind (BODY_*), x0, mass, principal inertia, cg height
Bodies = namedtuple("Bodies", "kind x0 mass inertia cg")
#: per-axle arrays: body, bogie (motor reaction), spin index per side, spin inertia per side
Axles = namedtuple("Axles", "body bogie spin spin_inertia")
#: contact tables (left, right), ``contact_constants`` (C_*) and the creep law code
Contact = namedtuple("Contact", "left right constants creep_law")
#: the rails' irregularity table (start, step, rows)
Irregularity = namedtuple("Irregularity", "start step table")
#: hub drives: on, state offset and size, offset of the motor energies, parameters, axle
#: wheels and shaft authority (:func:`tramdyn.drive.escs.drive_system_derivatives`)
Drives = namedtuple(
    "Drives", "on offset size electrical_offset params escs_params axle_wheels authority"
)
#: per-wheel torque work arrays: spin speed, reference, request (before the limit), motor
Wheels = namedtuple("Wheels", "speed torque_reference torque_request torque_motor")


@inline_kernel
def state_layout(n_bodies, n_spin):
    """The :class:`StateLayout` of a vehicle of ``n_bodies`` bodies and ``n_spin`` spins."""
    spins = 12 * n_bodies
    return StateLayout(n_bodies, 6 * n_bodies, spins, spins + n_spin, spins + n_spin + 1,
                       spins + n_spin + 2)


@inline_kernel
def motor_energy_rates(w, wheel_speed, torque_reference, torque_motor, drive_state, drives,
                       n_wheels, dstate, diagnostics):
    """Rates of motor w's three energy states (E_*) and its electrical power and copper loss
    diagnostics: the energies integrated as states (at the method's accuracy, where a sum of
    the recorded samples would miss the current ripple between them)."""
    electrical, copper = drive_power(
        w, wheel_speed[w], torque_reference[w], drive_state, drives.params
    )
    shaft = torque_motor[w] * wheel_speed[w]
    base = drives.electrical_offset
    dstate[base + E_ELECTRICAL * n_wheels + w] = shaft + copper
    dstate[base + E_COPPER_LOSS * n_wheels + w] = copper
    dstate[base + E_MOTOR * n_wheels + w] = shaft
    diagnostics[w, D_ELECTRICAL_POWER] = electrical
    diagnostics[w, D_COPPER_LOSS] = copper


@inline_kernel
def wheel_torques(t, s_vehicle, state, dstate, spin, axles, drives, program, wheels,
                  diagnostics):
    """The wheels' torques: the driver's program through the drives and the electric shaft
    (escs, edcs modes: motor currents and controller states are states, their rates go to
    ``dstate``) or applied directly; fills ``wheels``."""
    driver = driver_torque(t, s_vehicle, program)
    for a in range(axles.body.size):
        wheels.speed[2 * a] = spin[axles.spin[a, 0]]
        wheels.speed[2 * a + 1] = spin[axles.spin[a, 1]]
    n_wheels = wheels.speed.size
    if drives.on:
        o, n = drives.offset, drives.size
        drive_state = state[o : o + n]
        drive_system_derivatives(
            t, wheels.speed, driver, drives.authority, drives.axle_wheels, drive_state,
            dstate[o : o + n], wheels.torque_reference, wheels.torque_request,
            wheels.torque_motor, drives.params, drives.escs_params,
        )
        for w in range(n_wheels):
            motor_energy_rates(w, wheels.speed, wheels.torque_reference, wheels.torque_motor,
                               drive_state, drives, n_wheels, dstate, diagnostics)
    else:
        for w in range(n_wheels):
            wheels.torque_reference[w] = driver
            wheels.torque_request[w] = driver
            wheels.torque_motor[w] = driver
            diagnostics[w, D_ELECTRICAL_POWER] = 0.0
            diagnostics[w, D_COPPER_LOSS] = 0.0


@inline_kernel
def motor_loads(axles, torque_motor, spin_acc, moment):
    """Start ``spin_acc`` (torques about the spins) with the motors' torques; each motor's
    stator reacts on its bogie frame (pitch)."""
    for k in range(spin_acc.size):
        spin_acc[k] = 0.0
    for a in range(axles.body.size):
        for side in range(2):
            # a solid axle's two wheel torques add on its one spin
            spin_acc[axles.spin[a, side]] += torque_motor[2 * a + side]
            moment[axles.bogie[a], 1] -= torque_motor[2 * a + side]


@inline_kernel
def rail_under_wheel(side, y_taping, z_taping, roll, yaw, rail_roll, half_gauge, rails,
                     rail_slopes, V):
    """(u, h, tilt, contact yaw, rail velocity y, z) of one wheel's taping point relative to
    its own rail (side 0 left, 1 right, mirrored to the canonical sense): the inputs of the
    contact tables."""
    if side == 0:
        u = y_taping - half_gauge - rails[R_LEFT_LATERAL]
        h = z_taping - rails[R_LEFT_VERTICAL]
        tilt = roll - rail_roll
        # yaw relative to the rail (its alignment slope), canonical sense
        contact_yaw = yaw - rail_slopes[R_LEFT_LATERAL]
        rail_vy = V * rail_slopes[R_LEFT_LATERAL]
        rail_vz = V * rail_slopes[R_LEFT_VERTICAL]
    else:
        u = -y_taping - half_gauge + rails[R_RIGHT_LATERAL]
        h = z_taping - rails[R_RIGHT_VERTICAL]
        tilt = -(roll - rail_roll)
        contact_yaw = -(yaw - rail_slopes[R_RIGHT_LATERAL])
        rail_vy = V * rail_slopes[R_RIGHT_LATERAL]
        rail_vz = V * rail_slopes[R_RIGHT_VERTICAL]
    return u, h, tilt, contact_yaw, rail_vy, rail_vz


@inline_kernel
def wheel_loads(a, side, b, power, u, axis_x, axis_y, axis_z, w_roll, w_yaw, spin, axles,
                wheels, contact_force, patch_out, force, moment, spin_acc, diagnostics):
    """Add one wheel's contact force and moment (``contact_force``) to its axle body and
    spin, with the spinning wheel's gyroscopic moments; write its diagnostics row. Returns
    the spin torque."""
    force[b, 0] += contact_force[0]
    force[b, 1] += contact_force[1]
    force[b, 2] += contact_force[2]
    m_spin = contact_force[3] * axis_x + contact_force[4] * axis_y + contact_force[5] * axis_z
    # about the axle axis to the spin, the rest to roll and yaw (no axle pitch)
    k_spin = axles.spin[a, side]
    moment[b, 0] += contact_force[3] - m_spin * axis_x
    moment[b, 2] += contact_force[5] - m_spin * axis_z
    spin_acc[k_spin] += m_spin
    # gyroscopic moments of the spinning wheel (angular momentum J Ω along the axle)
    h_spin = axles.spin_inertia[a, side] * spin[k_spin]
    if axles.spin[a, 0] == axles.spin[a, 1]:
        h_spin *= 0.5  # solid axle: each wheel carries half of the axle's inertia
    moment[b, 0] += h_spin * w_yaw
    moment[b, 2] -= h_spin * w_roll
    row = 2 * a + side
    diagnostics[row, D_FX] = contact_force[0]
    diagnostics[row, D_FY] = contact_force[1]
    diagnostics[row, D_FZ] = contact_force[2]
    diagnostics[row, D_POWER] = power
    loaded = 0.0
    for p in range(patch_out.shape[0]):
        if patch_out[p, W_NORMAL_FORCE] > 0.0:
            loaded += 1.0
    diagnostics[row, D_PATCHES] = loaded
    diagnostics[row, D_U] = u
    diagnostics[row, D_SPIN_TORQUE] = m_spin
    diagnostics[row, D_TORQUE_REFERENCE] = wheels.torque_reference[row]
    diagnostics[row, D_TORQUE_MOTOR] = wheels.torque_motor[row]
    diagnostics[row, D_TORQUE_REQUEST] = wheels.torque_request[row]


@inline_kernel
def axle_contact(a, s_vehicle, V, q, v, spin, bodies, axles, contact, irregularity, frames,
                 work, wheels, force, moment, spin_acc, diagnostics, dstate, layout,
                 total_contact_fx):
    """Both wheels of axle a on their rails (:func:`tramdyn.contact.wheel.wheel_contact`):
    loads on the axle and its spins, diagnostics, frictional powers. Returns (status,
    ``total_contact_fx`` plus the wheels' longitudinal forces, in order)."""
    constants = contact.constants
    d = constants[C_TAPING_HALF_DISTANCE]
    r0 = constants[C_NOMINAL_RADIUS]
    half_gauge = 0.5 * constants[C_GAUGE]
    rails, rail_slopes, candidates, patches, patch_out, contact_force = work
    status = STATUS_OK
    b = axles.body[a]
    o = 6 * b
    x, y, z, roll, yaw = q[o + DOF_X], q[o + DOF_Y], q[o + DOF_Z], q[o + DOF_ROLL], q[o + DOF_YAW]
    w_roll, w_yaw = v[o + DOF_ROLL], v[o + DOF_YAW]
    # velocity of the axle centre relative to its frame, plus the frame's yaw rate acting on
    # the axle's offset from the frame origin: what the wheels slip over the frame's rails
    frame_yaw_rate = frames[b, F_RATE_Z]
    dy = frames[b, F_DY] + frame_yaw_rate * x
    dz = frames[b, F_DZ]
    s_axle = s_vehicle + bodies.x0[b]
    interpolate_rails(
        s_axle, irregularity.start, irregularity.step, irregularity.table, rails, rail_slopes
    )
    droll = frames[b, F_DROLL]
    forward = V + frames[b, F_DX] - frame_yaw_rate * y
    # cross-level: the two rails' heights tilt the rail plane by rail_roll (+ left rail up);
    # each wheel's table is read at its roll relative to that plane (the lateral and
    # vertical position of each wheel stays relative to its own rail)
    rail_roll = (rails[R_LEFT_VERTICAL] - rails[R_RIGHT_VERTICAL]) / (2.0 * d)
    c, s = math.cos(roll), math.sin(roll)
    axis_x = -math.sin(yaw) * c
    axis_y = math.cos(yaw) * c
    axis_z = s
    for side in range(2):
        sign = 1.0 if side == 0 else -1.0
        y_taping = y + sign * d * c + r0 * s
        z_taping = z + r0 + sign * d * s - r0 * c
        u, h, tilt, contact_yaw, rail_vy, rail_vz = rail_under_wheel(
            side, y_taping, z_taping, roll, yaw, rail_roll, half_gauge, rails, rail_slopes, V
        )
        geometry = contact.left if side == 0 else contact.right
        u0, du, t0, dt, dyaw, values, height, u_min, u_max = geometry
        if u < u_min or u > u_max:
            status = STATUS_LATERAL
        power = wheel_contact(
            u0, du, t0, dt, dyaw, values, height, u, tilt, contact_yaw, h, rail_roll,
            int(sign), d, r0, forward, dy, dz, roll, droll, yaw, w_yaw,
            spin[axles.spin[a, side]], rail_vy, rail_vz, constants[C_E_STAR],
            constants[C_SHEAR], constants[C_POISSON], constants[C_FRICTION], contact.creep_law,
            frames[b, F_DYAW], constants[C_DAMPING_RATIO],
            0.5 * bodies.mass[b],  # the wheel's share of the axle moves against its patches
            candidates, patches, contact_force, patch_out,
        )
        total_contact_fx += contact_force[0]
        wheel_loads(a, side, b, power, u, axis_x, axis_y, axis_z, w_roll, w_yaw, spin, axles,
                    wheels, contact_force, patch_out, force, moment, spin_acc, diagnostics)
        dstate[layout.energies + 2 * a + side] = power
    return status, total_contact_fx


@inline_kernel
def running_resistance(V, resistance):
    """The vehicle's running resistance a + b |V| + c V², against the motion [N]."""
    running = resistance[0] + resistance[1] * abs(V) + resistance[2] * V * V
    return -running if V < 0 else running


@inline_kernel
def vehicle_acceleration(V, running, total_mass, total_contact_fx, variable_speed, bodies, v,
                         frames, force):
    """dV/dt from the external longitudinal forces: the contact forces less the running
    resistance over the mass; with variable speed the mass mean of the bodies' longitudinal
    accelerations in their frames.

    The speed is that of the vehicle's mass centre along the track: dV/dt is the mass mean of
    the bodies' longitudinal accelerations in their frames, so that their mass-weighted
    longitudinal motion relative to the frames stays zero. The contact forces alone do not make
    it: in a curve the bodies' frames point along different tangents, so forces between bodies
    do not cancel along them, and the Coriolis terms of the rotating frames add (module-a,
    R 25 m at 15 km/h: the bodies drifted 0.7 m behind their frames over 32 m of curve, 5 mm of
    lateral error)."""
    acceleration = (total_contact_fx - running) / total_mass
    if variable_speed:
        mean = 0.0
        for b in range(bodies.kind.size):
            o = 6 * b
            omega_z_term = (frames[b, F_RATE_Y] * v[o + DOF_Z]
                            - frames[b, F_RATE_Z] * v[o + DOF_Y])
            mean += force[b, 0] - bodies.mass[b] * omega_z_term
        acceleration = (mean - running) / total_mass
    return acceleration


@inline_kernel
def body_derivatives(b, V, acceleration, running, total_mass, bodies, v, frames, force, moment,
                     layout, dstate):
    """Rates of body b's coordinates and velocity states: the equations of motion in its
    moving frame (docs/model.md, "Moving frames"), m (w' + ω_f × w) = F − m a_frame + m g, and
    Euler's I Ω' + Ω × (I Ω) = M (principal axes along the frame's, the body's small relative
    rotations neglected there)."""
    o = 6 * b
    ov = layout.velocities + o
    m = bodies.mass[b]
    curvature = frames[b, F_CURVATURE]
    cant = frames[b, F_CANT]
    cc, sc = math.cos(cant), math.sin(cant)
    p_f, q_f, r_f = frames[b, F_RATE_X], frames[b, F_RATE_Y], frames[b, F_RATE_Z]
    w_x, w_y, w_z = v[o + DOF_X], v[o + DOF_Y], v[o + DOF_Z]
    is_axle = bodies.kind[b] == BODY_AXLE
    omega_x, omega_z = v[o + DOF_ROLL], v[o + DOF_YAW]
    omega_y = q_f if is_axle else v[o + DOF_PITCH]
    # running resistance acts on every body in proportion to its mass
    fx = force[b, 0] - running * m / total_mass
    dstate[o + DOF_X] = frames[b, F_DX]
    dstate[o + DOF_Y] = frames[b, F_DY]
    dstate[o + DOF_Z] = frames[b, F_DZ]
    dstate[o + DOF_ROLL] = frames[b, F_DROLL]
    dstate[o + DOF_YAW] = frames[b, F_DYAW]
    dstate[ov + DOF_X] = fx / m - acceleration - (q_f * w_z - r_f * w_y)
    dstate[ov + DOF_Y] = (
        force[b, 1] / m - (V * V * curvature * cc + GRAVITY * sc) - (r_f * w_x - p_f * w_z)
    )
    dstate[ov + DOF_Z] = (
        force[b, 2] / m + V * V * curvature * sc - GRAVITY * cc - (p_f * w_y - q_f * w_x)
    )
    i_x, i_y, i_z = bodies.inertia[b, 0], bodies.inertia[b, 1], bodies.inertia[b, 2]
    dstate[ov + DOF_ROLL] = (moment[b, 0] - (i_z - i_y) * omega_y * omega_z) / i_x
    dstate[ov + DOF_YAW] = (moment[b, 2] - (i_y - i_x) * omega_x * omega_y) / i_z
    if is_axle:  # axles do not pitch: the pitch is the spin
        dstate[o + DOF_PITCH] = 0.0
        dstate[ov + DOF_PITCH] = 0.0
    else:
        dstate[o + DOF_PITCH] = frames[b, F_DPITCH]
        dstate[ov + DOF_PITCH] = (moment[b, 1] - (i_x - i_z) * omega_z * omega_x) / i_y


@inline_kernel
def spin_derivatives(axles, spin_acc, layout, dstate):
    """Spin accelerations: each spin's torque over its inertia (a solid axle's one spin)."""
    for a in range(axles.body.size):
        k_left = axles.spin[a, 0]
        k_right = axles.spin[a, 1]
        dstate[layout.spins + k_left] = spin_acc[k_left] / axles.spin_inertia[a, 0]
        if k_left != k_right:
            dstate[layout.spins + k_right] = spin_acc[k_right] / axles.spin_inertia[a, 1]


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
    bodies = Bodies(body_kind, body_x0, body_mass, body_inertia, body_cg)
    elements = Elements(element_kind, element_bodies, element_points, element_stiffness,
                        element_damping, element_clearance)
    axles = Axles(axle_body, axle_bogie, axle_spin, axle_spin_inertia)
    contact = Contact(geometry_left, geometry_right, contact_constants, creep_law)
    irregularity = Irregularity(irregularity_start, irregularity_step, irregularity_table)
    drives = Drives(drive_on, drive_offset, drive_size, electrical_offset, drive_params,
                    escs_params, axle_wheels, authority)
    wheels = Wheels(wheel_speed, torque_reference, torque_request, torque_motor)
    nb = body_kind.size
    layout = state_layout(nb, spin_acc.size)
    q = state[0 : layout.velocities]
    v = state[layout.velocities : layout.spins]
    spin = state[layout.spins : layout.position]
    s_vehicle = state[layout.position]
    V = state[layout.speed]
    fill_frames(s_vehicle, V, q, v, body_kind, body_x0, body_cg, track_arrays, frames)
    for b in range(nb):
        for k in range(3):
            force[b, k] = 0.0
            moment[b, k] = 0.0
    wheel_torques(t, s_vehicle, state, dstate, spin, axles, drives, torque_program, wheels,
                  diagnostics)
    motor_loads(axles, torque_motor, spin_acc, moment)
    suspension_forces(elements, body_x0, q, v, frames, V, force, moment)
    status = STATUS_OK
    total_contact_fx = 0.0
    for a in range(axle_body.size):
        axle_status, total_contact_fx = axle_contact(
            a, s_vehicle, V, q, v, spin, bodies, axles, contact, irregularity, frames, work,
            wheels, force, moment, spin_acc, diagnostics, dstate, layout, total_contact_fx,
        )
        if axle_status != STATUS_OK:
            status = axle_status
    total_mass = 0.0
    for b in range(nb):
        total_mass += body_mass[b]
    running = running_resistance(V, resistance)
    acceleration = vehicle_acceleration(V, running, total_mass, total_contact_fx,
                                        variable_speed, bodies, v, frames, force)
    for b in range(nb):
        body_derivatives(b, V, acceleration, running, total_mass, bodies, v, frames, force,
                         moment, layout, dstate)
    spin_derivatives(axles, spin_acc, layout, dstate)
    dstate[layout.position] = V
    dstate[layout.speed] = acceleration if variable_speed else 0.0
    return status


def work_array() -> tuple[np.ndarray, ...]:
    """Scratch arrays of the RHS (contiguous, reused for every wheel): rail irregularity row
    and slopes, contact candidates, patches, patch results, wheel force and moment."""
    from tramdyn.contact.wheel import work_arrays

    candidates, patches, force_out, patch_out = work_arrays()
    return (np.zeros(8), np.zeros(8), candidates, patches, patch_out, force_out)
