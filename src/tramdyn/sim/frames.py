"""The bodies' moving track frames for the right-hand side (:mod:`tramdyn.sim.rhs`).

Each body's frame runs along the centre line (at rail level, canted by φ_t) at its own
s + x0 with the speed V, turning at ω_f = V (dφ_t/ds, κ sin φ_t, κ cos φ_t). The per-body
``frames`` work array (columns ``F_*``) holds, once per call, the frame's track state, the
cosines and sines every element uses, the frame's angular velocity and the body's rates
relative to its frame (docs/model.md, "Moving frames").
"""

from __future__ import annotations

import math

from tramdyn.kernel import kernel
from tramdyn.sim.inline import inline_kernel
from tramdyn.track.layout import track_state
from tramdyn.vehicle.model import (
    BODY_AXLE,
    DOF_PITCH,
    DOF_ROLL,
    DOF_X,
    DOF_Y,
    DOF_YAW,
    DOF_Z,
)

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
#: the columns copied from :func:`tramdyn.track.layout.track_state` (κ ... dφ_t/ds)
N_TRACK_COLUMNS = 7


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
        rate_x, rate_y, rate_z, q[o + DOF_X], q[o + DOF_Y], reference_height + q[o + DOF_Z]
    )
    frames[b, F_DX] = v[o + DOF_X] - carried_x
    frames[b, F_DY] = v[o + DOF_Y] - carried_y
    frames[b, F_DZ] = v[o + DOF_Z] - carried_z
    frames[b, F_DROLL] = v[o + DOF_ROLL] - rate_x
    # an axle does not pitch (its pitch is the spin): it turns with its frame
    frames[b, F_DPITCH] = 0.0 if is_axle else v[o + DOF_PITCH] - rate_y
    frames[b, F_DYAW] = v[o + DOF_YAW] - rate_z


@inline_kernel
def fill_frames(s_vehicle, V, q, v, body_kind, body_x0, body_cg, track_arrays, frames):
    """Every row of ``frames``: the track frame of each body at s + x0 and its rates."""
    for b in range(body_kind.size):
        st = track_state(s_vehicle + body_x0[b], *track_arrays)
        for k in range(N_TRACK_COLUMNS):
            frames[b, k] = st[k]
        # cosines and sines used by every element: heading of the frame, yaw of the body
        frames[b, F_COS_HEADING] = math.cos(st[F_HEADING])
        frames[b, F_SIN_HEADING] = math.sin(st[F_HEADING])
        frames[b, F_COS_YAW] = math.cos(q[6 * b + DOF_YAW])
        frames[b, F_SIN_YAW] = math.sin(q[6 * b + DOF_YAW])
        frame_rates(b, V, q, v, body_kind[b] == BODY_AXLE, body_cg[b], frames)


@kernel(entry=True)
def rest_velocities(q, v, s_vehicle, V, body_kind, body_x0, body_cg, track_arrays):
    """Velocity states ``v`` (6 per body) of bodies at rest relative to their frames at the
    coordinates ``q``: ρ' = 0 and no relative rotation, i.e. w = ω_f × ρ and Ω = ω_f."""
    for b in range(body_kind.size):
        st = track_state(s_vehicle + body_x0[b], *track_arrays)
        rate_x, rate_y, rate_z = frame_angular_velocity(
            V, st[F_CURVATURE], st[F_CANT], st[F_CANT_SLOPE]
        )
        o = 6 * b
        v[o + DOF_X], v[o + DOF_Y], v[o + DOF_Z] = _frame_velocity(
            rate_x, rate_y, rate_z, q[o + DOF_X], q[o + DOF_Y], body_cg[b] + q[o + DOF_Z]
        )
        v[o + DOF_ROLL] = rate_x
        v[o + DOF_PITCH] = 0.0 if body_kind[b] == BODY_AXLE else rate_y
        v[o + DOF_YAW] = rate_z
