"""The speed-profile driver (tramdyn.drive.speed_profile): braking distances against a direct
integration of the jerk-limited profile, the limit in force between the end axles, and the
closed loop on a point mass (a vehicle of mass M driven by the controller's wheel torque):
reaches each limit without exceeding it, keeps the acceleration and jerk limits, brakes before
a lower limit, stops at each stop for its dwell. Bad input names the field."""

from __future__ import annotations

import math

import numba
import numpy as np
import pytest

from tramdyn.drive.speed_profile import (
    PHASE_DWELL,
    X_ACCELERATION,
    X_LIMIT,
    X_PHASE,
    X_SPEED,
    SpeedProfile,
    allowed_speed,
    braking_distance,
    check_limits,
    check_stops,
    limit_in_force,
    limits_for_route,
    speed_profile_step,
)
from tramdyn.errors import InputError

DECELERATION, JERK = 1.1, 0.8


def integrated_braking_distance(v, a, target, deceleration, jerk, dt=1e-5):
    """The obviously-right reference: integrate the profile the kernel describes — jerk −j
    down to the deceleration, hold it, and release (jerk +j) as soon as v − target reaches
    a² / (2 j) — until the acceleration is back to 0."""
    s = 0.0
    releasing = False
    while True:
        if not releasing and a < 0.0 and v - target <= 0.5 * a * a / jerk:
            releasing = True
        if releasing:
            a_next = min(0.0, a + jerk * dt)
        else:
            a_next = max(-deceleration, a - jerk * dt)
        s += v * dt + 0.5 * a * dt * dt
        v += 0.5 * (a + a_next) * dt
        a = a_next
        if releasing and a >= 0.0:
            return s, v


@pytest.mark.parametrize("v, a, target", [
    (12.0, 0.0, 4.0),    # reaches the deceleration and holds it
    (6.0, 0.0, 5.5),     # short: never reaches it
    (10.0, 0.9, 0.0),    # accelerating when braking starts
    (8.0, -0.5, 2.0),    # already braking
    (15.0, -1.1, 0.0),   # at the deceleration
])
def test_braking_distance_is_the_integrated_profile(v, a, target):
    distance, end_speed = integrated_braking_distance(v, a, target, DECELERATION, JERK)
    assert end_speed == pytest.approx(target, abs=1e-3)
    assert braking_distance(v, a, target, DECELERATION, JERK) == pytest.approx(distance,
                                                                               abs=2e-3)


def test_braking_distance_of_a_slowing_command_that_overshoots():
    # braking harder than needed: easing off at once ends below the target
    v, a = 3.0, -1.1
    assert v - a * a / (2 * JERK) < 2.9
    expected = v * (-a / JERK) + 0.5 * a * (a / JERK) ** 2 + JERK * (-a / JERK) ** 3 / 6
    assert braking_distance(v, a, 2.9, DECELERATION, JERK) == pytest.approx(expected)
    assert braking_distance(4.0, 0.0, 5.0, DECELERATION, JERK) == 0.0


def test_allowed_speed_inverts_the_braking_distance():
    for distance, target in [(5.0, 0.0), (80.0, 4.0), (300.0, 8.0)]:
        speed = allowed_speed(distance, target, DECELERATION, JERK)
        assert braking_distance(speed, 0.0, target, DECELERATION, JERK) == pytest.approx(
            distance, rel=1e-9)
    assert allowed_speed(-1.0, 3.0, DECELERATION, JERK) == 3.0


def test_limit_in_force_between_the_end_axles():
    s = np.array([0.0, 100.0, 200.0])
    v = np.array([10.0, 5.0, 12.0])
    assert limit_in_force(-20.0, -5.0, s, v) == 10.0  # before the first: the first holds
    assert limit_in_force(80.0, 99.0, s, v) == 10.0
    assert limit_in_force(90.0, 101.0, s, v) == 5.0  # the front has reached the lower one
    assert limit_in_force(199.0, 230.0, s, v) == 5.0  # the rear is still in it
    assert limit_in_force(200.5, 230.0, s, v) == 12.0


# -- closed loop on a point mass --------------------------------------------------------------

MASS, RADIUS, WHEELS, HALF_LENGTH = 40000.0, 0.33, 16, 12.0
RESISTANCE = (800.0, 5.0, 4.0)


@numba.njit(cache=True)
def point_mass_run(duration, dt, s0, v0, params, limit_s, limit_v, stop_s, stop_dwell, state,
                   stop_times, record_every):
    """M dV/dt = n T / r − R(V) under the driver; records (t, front, V, v_c, a_c, limit,
    phase, T)."""
    n = int(duration / dt)
    out = np.zeros((n // record_every + 1, 8))
    s = s0
    speed = v0
    t = 0.0
    k = 0
    for i in range(n):
        torque = speed_profile_step(t, dt, s, speed, params, limit_s, limit_v, stop_s,
                                    stop_dwell, state, stop_times)
        moving = min(abs(speed) / 0.1, 1.0) * (1.0 if speed >= 0.0 else -1.0)
        resistance = RESISTANCE[0] * moving + RESISTANCE[1] * speed + RESISTANCE[2] * speed**2
        acceleration = (WHEELS * torque / RADIUS - resistance) / MASS
        if i % record_every == 0:
            out[k] = (t, s + HALF_LENGTH, speed, state[X_SPEED], state[X_ACCELERATION],
                      state[X_LIMIT], state[X_PHASE], torque)
            k += 1
        speed += acceleration * dt
        s += speed * dt
        t += dt
    return out[:k]


PROFILE = SpeedProfile(
    limits=((0.0, 10.0), (300.0, 5.0), (420.0, 12.5), (760.0, 4.0), (820.0, 11.0)),
    acceleration=1.0, deceleration=DECELERATION, jerk=JERK,
    stops=((600.0, 15.0), (1000.0, 5.0)),
)


@pytest.fixture(scope="module")
def loop():
    params, limit_s, limit_v, stop_s, stop_dwell = PROFILE.arrays(
        MASS, RADIUS, WHEELS, HALF_LENGTH, -HALF_LENGTH, 2050.0, RESISTANCE
    )
    state = PROFILE.initial_state(6.0, 0.0)
    stop_times = np.full((2, 2), np.nan)
    dt = 5e-4
    record = point_mass_run(200.0, dt, -HALF_LENGTH, 6.0, params, limit_s, limit_v, stop_s,
                            stop_dwell, state, stop_times, 1)
    return record, stop_times, dt


SPEED_TOLERANCE = 0.02  # [m/s] actual speed above the limit in force


def test_never_faster_than_the_limit_in_force(loop):
    record, _, _ = loop
    speed, command, limit = record[:, 2], record[:, 3], record[:, 5]
    assert np.max(command - limit) <= 1e-3
    assert np.max(speed - limit) <= SPEED_TOLERANCE


def test_reaches_each_limit(loop):
    record, _, _ = loop
    front, speed = record[:, 1], record[:, 2]
    # on the long stretches at a constant limit the speed is the limit within the tolerance
    for start, end, limit in [(150.0, 240.0, 10.0), (330.0, 430.0, 5.0), (790.0, 815.0, 4.0)]:
        inside = (front > start) & (front < end)
        assert np.all(np.abs(speed[inside] - limit) < SPEED_TOLERANCE), (start, limit)
    between = (front > 430.0) & (front < 600.0)
    assert speed[between].max() > 12.5 - SPEED_TOLERANCE  # up to the higher limit


def test_acceleration_and_jerk_limits(loop):
    record, _, dt = loop
    command = record[:, 4]
    assert command.max() <= 1.0 + 1e-12
    assert command.min() >= -DECELERATION - 1e-12
    assert np.abs(np.diff(command)).max() <= JERK * dt * (1 + 1e-9)
    # the vehicle follows: its own acceleration stays within 5 % of the limits
    actual = np.diff(record[:, 2]) / dt
    assert actual.max() < 1.05 and actual.min() > -1.05 * DECELERATION


def test_brakes_before_a_lower_limit(loop):
    record, _, _ = loop
    front, speed, command = record[:, 1], record[:, 2], record[:, 3]
    for point, limit in [(300.0, 5.0), (760.0, 4.0)]:
        at = np.searchsorted(front, point)
        assert speed[at] <= limit + SPEED_TOLERANCE
        # and not needlessly early: the braking ends within a few metres of the point
        faster = np.flatnonzero(command[:at] > limit + 1e-6)
        reached = front[faster[-1] + 1]
        assert 0.0 <= point - reached < 3.0, (point, reached)


def test_stops_at_each_stop_for_its_dwell(loop):
    record, stop_times, _ = loop
    t, front, speed, phase = record[:, 0], record[:, 1], record[:, 2], record[:, 6]
    for k, (position, dwell) in enumerate(PROFILE.stops):
        arrival, departure = stop_times[k]
        assert departure - arrival == pytest.approx(dwell, abs=1e-3)
        standing = (t >= arrival) & (t < departure)
        assert np.all(np.abs(speed[standing]) < 0.02)
        assert np.all(phase[standing] == PHASE_DWELL)
        assert np.all(np.abs(front[standing] - position) < 0.1), k
    assert stop_times[0, 1] < stop_times[1, 0]


# -- the limits by radius and bad input -----------------------------------------------------


def test_limits_by_radius_follow_the_lateral_acceleration_rule():
    from tramdyn.track.route import route_from_items

    route = route_from_items([
        {"tangent": 100},
        {"curve": {"radius": 25, "length": 30}},                       # sqrt(0.8·25) = 16.1 km/h
        {"tangent": 100},
        {"curve": {"radius": 150, "length": 40, "cant": 0.03, "transition": 20}},
        {"tangent": 100},
    ])
    limits = limits_for_route(route, line_speed=50 / 3.6)
    kmh = [[s, round(v * 3.6, 6)] for s, v in limits]
    # R 150 m, 30 mm: sqrt((0.8 + 9.80665 · 0.02) · 150) = 12.23 m/s = 44.0 km/h -> 40
    assert kmh == [[0.0, 50.0], [99, 15.0], [130, 50.0], [230, 40.0], [310, 50.0]]


@pytest.mark.parametrize("value, field", [
    ([[0, 10.0], [50, 0.0]], "drive.speed_profile.limits[1] speed"),
    ([[0, 10.0], [50, -3.0]], "drive.speed_profile.limits[1] speed"),
    ([[0, 10.0], [0, 5.0]], "drive.speed_profile.limits[1] s"),
    ([[0, 10.0], [100, 5.0], [90, 8.0]], "drive.speed_profile.limits[2] s"),
    ([[0, 10.0, 3]], "drive.speed_profile.limits[0]"),
    ([], "drive.speed_profile.limits"),
    ("fast", "drive.speed_profile.limits"),
])
def test_bad_limits_name_the_field(value, field):
    with pytest.raises(InputError) as info:
        check_limits(value)
    assert info.value.field == field
    assert "\n" not in str(info.value)


def test_bad_stops_name_the_field():
    with pytest.raises(InputError, match=r"stops\[1\] dwell = -2"):
        check_stops([[100, 20], [200, -2]])
    with pytest.raises(InputError, match=r"stops\[1\] s"):
        check_stops([[100, 20], [100, 5]])
    assert check_stops(None) == []


def test_controller_gains_give_the_stated_poles():
    params = PROFILE.arrays(MASS, RADIUS, WHEELS, 1.0, -1.0, 2050.0)[0]
    from tramdyn.drive.speed_profile import P_KI, P_KP

    # M dV/dt = n/r (Kp e + Ki ∫e): s² + (n Kp / r M) s + n Ki / (r M), poles at -ω/2 (double)
    a1 = WHEELS * params[P_KP] / (RADIUS * MASS)
    a0 = WHEELS * params[P_KI] / (RADIUS * MASS)
    roots = np.roots([1.0, a1, a0])
    np.testing.assert_allclose(roots.real, -PROFILE.bandwidth / 2, rtol=1e-6)
    assert math.isclose(a1, PROFILE.bandwidth)
