"""The right-hand side's kernels against plain-Python references written from the equations
(docs/model.md, "Moving frames"), on random physical states: small displacements, speeds
0-20 m/s, curvatures up to 1/25 m, cants up to 0.15 rad."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tramdyn.sim.elements import Elements, suspension_forces
from tramdyn.sim.frames import N_FRAME_COLUMNS, frame_rates
from tramdyn.sim.rhs import (
    GRAVITY,
    Bodies,
    body_derivatives,
    rail_under_wheel,
    running_resistance,
    state_layout,
    vehicle_acceleration,
)
from tramdyn.vehicle.model import BODY_AXLE, BODY_BOGIE, BODY_CARBODY

RTOL = 1e-12
N_BODIES = 4  # carbody, bogie, two axles


def _random_frames(rng, q, v, V, kinds, x0, cg):
    """Frames of the bodies at s + x0 of one random track (a common heading and origin,
    the bodies' frames a few milliradians apart), rates from the reference below."""
    frames = np.zeros((kinds.size, N_FRAME_COLUMNS))
    heading0, origin = rng.uniform(-math.pi, math.pi), rng.uniform(-20.0, 20.0, 2)
    for b in range(kinds.size):
        curvature = rng.uniform(-0.04, 0.04)
        heading = heading0 + rng.normal(0.0, 3e-3)
        cant, cant_slope = rng.uniform(-0.15, 0.15), rng.uniform(-0.003, 0.003)
        position = origin + x0[b] * np.array([math.cos(heading0), math.sin(heading0)])
        frames[b, :7] = [curvature, 0.0, heading, *position, cant, cant_slope]
        frames[b, 7:11] = [math.cos(heading), math.sin(heading), math.cos(q[6 * b + 5]),
                           math.sin(q[6 * b + 5])]
        frames[b, 11:] = _reference_rates(V, frames[b], q[6 * b : 6 * b + 6],
                                          v[6 * b : 6 * b + 6], kinds[b] == BODY_AXLE, cg[b])
    return frames


def _reference_rates(V, row, q, v, is_axle, height):
    """ω_f = V (dφ/ds, κ sin φ, κ cos φ); ρ' = w − ω_f × ρ, ρ = (x, y, h + z); Θ' = Ω − ω_f."""
    curvature, cant, cant_slope = row[0], row[5], row[6]
    omega = V * np.array([cant_slope, curvature * math.sin(cant), curvature * math.cos(cant)])
    rho = np.array([q[0], q[1], height + q[2]])
    relative = v[:3] - np.cross(omega, rho)
    turn = v[3:] - omega
    if is_axle:
        turn[1] = 0.0
    return np.concatenate([omega, relative, turn])


def _random_vehicle(rng):
    kinds = np.array([BODY_CARBODY, BODY_BOGIE, BODY_AXLE, BODY_AXLE])
    x0 = np.array([0.0, 0.0, 1.0, -1.0])
    mass = np.array([20000.0, 3000.0, 1200.0, 1200.0])
    inertia = np.array([[4e4, 3e5, 3e5], [2e3, 2e3, 3e3], [600.0, 80.0, 600.0],
                        [600.0, 80.0, 600.0]])
    cg = np.array([1.6, 0.6, 0.33, 0.33])
    V = rng.uniform(0.0, 20.0)
    q = rng.normal(0.0, 1e-3, 6 * N_BODIES)
    v = rng.normal(0.0, 0.05, 6 * N_BODIES)
    frames = _random_frames(rng, q, v, V, kinds, x0, cg)
    return Bodies(kinds, x0, mass, inertia, cg), q, v, V, frames


def _close(actual, expected, scale=None):
    """Equal to RTOL of ``scale`` (default the largest expected value)."""
    scale = max(np.max(np.abs(expected)), 1e-300) if scale is None else scale
    np.testing.assert_allclose(actual, expected, rtol=0.0, atol=RTOL * scale)


@pytest.mark.parametrize("seed", range(20))
def test_frame_rates(seed):
    rng = np.random.default_rng(seed)
    bodies, q, v, V, frames = _random_vehicle(rng)
    for b in range(N_BODIES):
        out = frames.copy()
        out[b, 11:] = 0.0
        frame_rates(b, V, q, v, bodies.kind[b] == BODY_AXLE, bodies.cg[b], out)
        _close(out[b, 11:], frames[b, 11:])


def _attachment_reference(b, frame, p, q, frames, V):
    """Plan-view world position and velocity, height and vertical rate of point p of body b
    (b < 0: of the track frame ``frame``), small roll and pitch."""
    row = frames[frame]
    if b >= 0:
        x, y, z, roll, pitch, yaw = q[6 * b : 6 * b + 6]
        dx, dy, dz, droll, dpitch, dyaw = frames[b, 14:20]
    else:
        x = y = z = roll = pitch = yaw = dx = dy = dz = droll = dpitch = dyaw = 0.0
    r = np.array([p[0] * math.cos(yaw) - p[1] * math.sin(yaw),
                  p[0] * math.sin(yaw) + p[1] * math.cos(yaw)])
    local = np.array([x + r[0], y + r[1] - p[2] * roll])  # in the frame, plan view
    height = z + p[1] * roll - p[0] * pitch
    # relative velocity in the frame plus the frame's motion at that point (turning at V κ)
    rate = np.array([dx - r[1] * dyaw, dy + r[0] * dyaw - p[2] * droll])
    rate += np.array([V - local[1] * row[0] * V, local[0] * row[0] * V])
    rotation = np.array([[math.cos(row[2]), -math.sin(row[2])],
                         [math.sin(row[2]), math.cos(row[2])]])
    return (row[3:5] + rotation @ local, rotation @ rate, height,
            dz + p[1] * droll - p[0] * dpitch, r)


def _suspension_reference(elements, x0, q, v, frames, V):
    force = np.zeros((N_BODIES, 3))
    moment = np.zeros((N_BODIES, 3))
    for e in range(elements.kind.size):
        i, j = elements.bodies[e]
        k, c = elements.stiffness[e], elements.damping[e]
        if elements.kind[e] == 1:
            if j >= 0:
                angle = lambda b: q[6 * b + 3 : 6 * b + 6] + [frames[b, 5], 0.0, frames[b, 2]]  # noqa: E731
                rates = v[6 * j + 3 : 6 * j + 6] - v[6 * i + 3 : 6 * i + 6]
                m = k * (angle(j) - angle(i)) + c * rates
                moment[i] += m
                moment[j] -= m
            else:
                moment[i] -= k * q[6 * i + 3 : 6 * i + 6] + c * frames[i, 17:20]
            continue
        fj = j if j >= 0 else i
        pi, pj = elements.points[e]
        wi, vi, zi, dzi, ri = _attachment_reference(i, i, pi, q, frames, V)
        wj, vj, zj, dzj, rj = _attachment_reference(j, fj, pj, q, frames, V)
        heading = lambda b, yaw: frames[b, 2] + yaw  # noqa: E731
        angle_i = heading(i, q[6 * i + 5])
        angle_j = heading(fj, q[6 * j + 5] if j >= 0 else 0.0)
        mean = 0.5 * (angle_i + angle_j)  # the bisector
        axes = np.array([[math.cos(mean), math.sin(mean)], [-math.sin(mean), math.cos(mean)]])
        separation = wj - wi
        deformation = axes @ separation - [x0[fj] + pj[0] - x0[i] - pi[0], pj[1] - pi[1]]
        turn = 0.5 * (V * frames[i, 0] + frames[i, 19] + V * frames[fj, 0]
                      + (frames[j, 19] if j >= 0 else 0.0))
        rate = axes @ (vj - vi + turn * np.array([separation[1], -separation[0]]))
        if elements.kind[e] == 2:
            gap = abs(deformation[1]) - elements.clearance[e]
            f = np.array([0.0, k[1] * gap * np.sign(deformation[1]) if gap > 0 else 0.0, 0.0])
        else:
            f = k * np.array([*deformation, zj - zi]) + c * np.array([*rate, dzj - dzi])
        world = axes.T @ f[:2]
        for body, sign, r, p in ((i, 1.0, ri, pi), (j, -1.0, rj, pj)):
            if body < 0:
                continue
            h = frames[body, 2]
            local = sign * np.array([world[0] * math.cos(h) + world[1] * math.sin(h),
                                     -world[0] * math.sin(h) + world[1] * math.cos(h), f[2]])
            force[body] += local
            moment[body] += np.cross([r[0], r[1], p[2]], local)
    return force, moment


@pytest.mark.parametrize("seed", range(20))
def test_suspension_forces(seed):
    rng = np.random.default_rng(100 + seed)
    bodies, q, v, V, frames = _random_vehicle(rng)
    # spring (carbody-bogie), bump stop, rotational, spring to ground, rotational to ground,
    # primary springs (bogie-axles)
    kind = np.array([0, 2, 1, 0, 1, 0, 0])
    pairs = np.array([[1, 0], [1, 0], [1, 0], [0, -1], [1, -1], [2, 1], [3, 1]])
    points = rng.uniform(-1.5, 1.5, (kind.size, 2, 3))
    stiffness = rng.uniform(1e5, 1e6, (kind.size, 3))
    damping = rng.uniform(1e3, 1e4, (kind.size, 3))
    clearance = np.where(kind == 2, rng.uniform(0.0, 2e-3), 0.0)
    points[1, :, 1] = 0.0  # the bump stop's points across the track from each other
    points[1, 1, 1] = rng.choice([-1.0, 1.0]) * 0.003
    elements = Elements(kind, pairs, points, stiffness, damping, clearance)
    force, moment = np.zeros((N_BODIES, 3)), np.zeros((N_BODIES, 3))
    suspension_forces(elements, bodies.x0, q, v, frames, V, force, moment)
    expected_force, expected_moment = _suspension_reference(elements, bodies.x0, q, v, frames, V)
    # the deformations are differences of world positions (up to ~30 m from the origin): to
    # RTOL of stiffness times those positions; moments with lever arms up to 3 m
    scale = stiffness.max() * 30.0
    _close(force, expected_force, scale=scale)
    _close(moment, expected_moment, scale=3.0 * scale)
    assert np.any(force != 0.0)


@pytest.mark.parametrize("seed", range(20))
def test_body_equations(seed):
    """m (w' + ω_f × w) = F − m a_frame + m g and I Ω' + Ω × (I Ω) = M per body; dV/dt the
    mass mean of the bodies' longitudinal accelerations (variable speed)."""
    rng = np.random.default_rng(200 + seed)
    bodies, q, v, V, frames = _random_vehicle(rng)
    force = rng.normal(0.0, 1e4, (N_BODIES, 3))
    moment = rng.normal(0.0, 1e3, (N_BODIES, 3))
    resistance = np.array([500.0, 20.0, 3.0])
    running = running_resistance(V, resistance)
    assert running == pytest.approx(resistance @ [1.0, V, V * V], rel=RTOL)
    total_mass = bodies.mass.sum()
    fx = rng.normal(0.0, 1e4)
    assert vehicle_acceleration(V, running, total_mass, fx, False, bodies, v, frames,
                                force) == pytest.approx((fx - running) / total_mass, rel=RTOL)
    acceleration = vehicle_acceleration(V, running, total_mass, fx, True, bodies, v, frames,
                                        force)
    layout = state_layout(N_BODIES, 4)
    dstate = np.zeros(12 * N_BODIES + 6)
    for b in range(N_BODIES):
        body_derivatives(b, V, acceleration, running, total_mass, bodies, v, frames, force,
                         moment, layout, dstate)
    translational = np.zeros(N_BODIES)
    for b in range(N_BODIES):
        row, m = frames[b], bodies.mass[b]
        omega_f = row[11:14]
        w = v[6 * b : 6 * b + 3]
        curvature, cant = row[0], row[5]
        a_frame = np.array([acceleration, V * V * curvature * math.cos(cant),
                            -V * V * curvature * math.sin(cant)])
        gravity = GRAVITY * np.array([0.0, -math.sin(cant), -math.cos(cant)])
        applied = force[b] - [running * m / total_mass, 0.0, 0.0]
        expected = applied / m - a_frame + gravity - np.cross(omega_f, w)
        translational[b] = force[b, 0] / m - np.cross(omega_f, w)[0]
        _close(dstate[6 * N_BODIES + 6 * b : 6 * N_BODIES + 6 * b + 3], expected)
        inertia = bodies.inertia[b]
        omega = v[6 * b + 3 : 6 * b + 6].copy()
        if bodies.kind[b] == BODY_AXLE:
            omega[1] = omega_f[1]  # an axle turns with its frame in pitch
        euler = (moment[b] - np.cross(omega, inertia * omega)) / inertia
        if bodies.kind[b] == BODY_AXLE:
            euler[1] = 0.0
        _close(dstate[6 * N_BODIES + 6 * b + 3 : 6 * N_BODIES + 6 * b + 6], euler)
        rates = row[14:20].copy()
        _close(dstate[6 * b : 6 * b + 6], rates)
    # variable speed: the mass-weighted longitudinal accelerations relative to the frames vanish
    mean = (bodies.mass * translational).sum() - running
    assert acceleration == pytest.approx(mean / total_mass, rel=1e-10)


@pytest.mark.parametrize("seed", range(20))
def test_rail_under_wheel(seed):
    """Each wheel relative to its own rail, the right one mirrored: u from the gauge face,
    height over the rail, roll relative to the rail plane, yaw relative to the rail."""
    rng = np.random.default_rng(300 + seed)
    rails = rng.normal(0.0, 2e-3, 8)
    slopes = rng.normal(0.0, 1e-3, 8)
    roll, yaw, V = rng.normal(0.0, 1e-3), rng.normal(0.0, 2e-3), rng.uniform(0.0, 20.0)
    half_gauge, rail_roll = 0.7175, rng.normal(0.0, 1e-3)
    y_taping, z_taping = rng.normal(0.0, 3e-3) + 0.75, rng.normal(0.0, 1e-4)
    for side, sign in ((0, 1.0), (1, -1.0)):
        lateral, vertical = (4, 5) if side == 0 else (6, 7)
        # the right rail's lateral irregularity, positive to the left, widens its gauge face
        expected = (sign * (y_taping - rails[lateral]) - half_gauge,
                    z_taping - rails[vertical], sign * (roll - rail_roll),
                    sign * (yaw - slopes[lateral]), V * slopes[lateral], V * slopes[vertical])
        actual = rail_under_wheel(side, y_taping, z_taping, roll, yaw, rail_roll, half_gauge,
                                  rails, slopes, V)
        np.testing.assert_allclose(actual, expected, rtol=RTOL, atol=1e-15)
