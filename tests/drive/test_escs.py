"""ESCS: signs, mean torque, saturation and anti-windup, authority; a synthetic two-inertia axle
(two wheels of inertia J on a linear creep damper, a disturbance torque on one) against an IRW
pair and against the linear theory of the loop."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ENGINE_STEP, rk4

from tramdyn.drive import escs
from tramdyn.drive.dcs import DriveLayout, steady_drive_state
from tramdyn.drive.escs import (
    drive_system_derivatives,
    escs_axle,
    escs_references,
    initialise_escs_state,
)

WHEEL_INERTIA = 15.0  #: [kg m^2] tram35 wheel with the rotor
ROLLING_SPEED = 30.0  #: [rad/s] about 36 km/h on r = 0.33 m
#: [N m s/rad] linear creep damping f11 r^2 / V of one wheel at 40 km/h (5e6 N, r = 0.33 m)
CREEP_DAMPING = 5e6 * 0.33**2 / 11.1


def one_axle(escs_params, speed_left, speed_right, driver=0.0, authority=1.0, integral=0.0,
             filtered=None):
    filtered = speed_left - speed_right if filtered is None else filtered
    return escs_axle(speed_left, speed_right, driver, authority, integral, filtered, escs_params)


def test_the_faster_wheel_is_braked(escs_params):
    left, right, _, _, delta, *_ = one_axle(escs_params, 30.01, 30.0, driver=300.0)
    assert delta > 0.0
    assert left < 300.0 < right
    left, right, *_ = one_axle(escs_params, 30.0, 30.01, driver=300.0)
    assert right < 300.0 < left


def test_mean_reference_is_the_driver_torque_and_authority_scales_the_delta(escs_params):
    rng = np.random.default_rng(3)
    for _ in range(50):
        driver = rng.uniform(-1000, 1000)
        speeds = 30.0 + rng.normal(0, 0.005, 2)
        integral = rng.normal(0, 200.0)
        authority = rng.uniform(0, 1)
        left, right, _, _, delta, request_left, request_right = one_axle(
            escs_params, *speeds, driver=driver, authority=authority, integral=integral)
        # the requests: the driver's torque -+ a dT, whatever the drive's limit
        assert 0.5 * (request_left + request_right) == pytest.approx(driver, abs=1e-9)
        assert 0.5 * (request_right - request_left) == pytest.approx(authority * delta,
                                                                     rel=1e-12, abs=1e-9)
        if max(abs(left), abs(right)) < escs_params[escs.E_TORQUE_LIMIT]:
            assert 0.5 * (left + right) == pytest.approx(driver, abs=1e-9)
            assert 0.5 * (right - left) == pytest.approx(authority * delta, rel=1e-12,
                                                         abs=1e-9)
            assert (left, right) == pytest.approx((request_left, request_right), abs=1e-9)
    left, right, *_ = one_axle(escs_params, 30.1, 30.0, driver=-400.0, authority=0.0)
    assert left == right == -400.0


def test_references_saturate_and_the_integral_stops_winding(escs_params):
    limit = escs_params[escs.E_TORQUE_LIMIT]
    left, right, d_integral, _, delta, request_left, request_right = one_axle(
        escs_params, 30.5, 30.0, integral=0.0)
    assert (left, right) == (-limit, limit)
    assert delta > limit
    assert (request_left, request_right) == (-delta, delta)  # the request is not limited
    # the integral part settles where the tracking balances the integral action:
    # dI/dt = ki e + (limit - (kp e + I)) / T_t = 0 (e small enough that the request stays
    # within the output range: limit + kp e < D)
    e = 0.03
    settled = (escs_params[escs.E_KI] * e * escs_params[escs.E_TRACKING_TIME] + limit
               - escs_params[escs.E_KP] * e)
    _, _, d_settled, _, settled_delta, *_ = one_axle(escs_params, 30.0 + e, 30.0,
                                                     integral=settled)
    assert settled_delta < escs_params[escs.E_OUTPUT_LIMIT]
    assert abs(d_settled) < 1e-6 * escs_params[escs.E_KI] * e
    _, _, d_integral, *_ = one_axle(escs_params, 30.0 + e, 30.0, integral=0.0)
    assert d_integral > 0.0  # below the settled value it still rises
    # there the request is what the drives apply plus T_t ki e = kp e (T_t = kp/ki)
    assert settled_delta == pytest.approx(limit + escs_params[escs.E_KP] * e, rel=1e-12)
    # driver torque itself above the limit: clipped in the references, not in the requests
    left, right, _, _, _, request_left, request_right = one_axle(escs_params, 30.0, 30.0,
                                                                 driver=1e4)
    assert left == right == limit
    assert request_left == request_right == 1e4


def test_the_request_is_bounded_by_the_output_range_and_winds_back(escs_params):
    """A large slip: dT stays within +-D (output_range x limit); the back-calculation works on
    the unclipped output, so the integral still settles where the tracking balances it."""
    limit = escs_params[escs.E_TORQUE_LIMIT]
    output = escs_params[escs.E_OUTPUT_LIMIT]
    assert output == pytest.approx(2.0 * limit)
    e = 2.0  # rad/s: kp e = 60 kN m
    _, _, _, _, delta, request_left, request_right = one_axle(escs_params, 30.0 + e, 30.0)
    assert delta == output and request_right - request_left == 2.0 * output
    _, _, _, _, delta, *_ = one_axle(escs_params, 30.0 - e, 30.0)
    assert delta == -output
    integral = 0.0
    for _ in range(600):  # 0.2 s = 20 tracking times
        *_, d_integral, _, delta, _, _ = one_axle(escs_params, 30.0 + e, 30.0,
                                                  integral=integral)
        integral += ENGINE_STEP * d_integral
    assert integral == pytest.approx(limit, rel=1e-6)  # u = limit + kp e, I = limit
    # slip removed: dT is back inside the range at once (no wound-up integral to unwind)
    _, _, _, _, delta, *_ = one_axle(escs_params, 30.0, 30.0, integral=integral)
    assert delta == pytest.approx(limit)


def slow_references(escs_params, speeds, driver, authority, axles, state, n_wheels):
    """Straight from the equations of the module docstring, one axle at a time."""
    kp, ki, kd, tf, tt, limit, output = escs_params[: escs.N_ESCS_PARAMS]
    out_ref = np.zeros(n_wheels)
    out_req = np.zeros(n_wheels)
    out_d = []
    for a, (l, r) in enumerate(axles):
        integral, filtered = state[4 * n_wheels + 2 * a], state[4 * n_wheels + 2 * a + 1]
        e = speeds[l] - speeds[r]
        derivative = (e - filtered) / tf
        unclipped = kp * e + integral + kd * derivative
        delta = np.clip(unclipped, -output, output)
        t_driver = np.clip(driver, -limit, limit)
        out_ref[l] = np.clip(t_driver - authority[a] * delta, -limit, limit)
        out_ref[r] = np.clip(t_driver + authority[a] * delta, -limit, limit)
        out_req[l] = driver - authority[a] * delta
        out_req[r] = driver + authority[a] * delta
        applied = (out_ref[r] - out_ref[l]) / 2
        out_d += [ki * e + (applied - unclipped) / tt, derivative]
    return out_ref, out_req, np.array(out_d)


def test_kernel_matches_the_slow_reference(escs_params):
    rng = np.random.default_rng(11)
    n_wheels, n_axles = 16, 8
    axles = np.array([[2 * a, 2 * a + 1] for a in range(n_axles)])
    layout = DriveLayout(n_wheels, n_axles)
    for _ in range(20):
        speeds = 30.0 + rng.normal(0, 0.05, n_wheels)
        authority = rng.uniform(0, 1, n_axles)
        driver = rng.uniform(-2500, 2500)
        state = rng.normal(0, 1.0, layout.size)
        state[layout.axle_start::2] *= 1000.0
        d_state = np.full(layout.size, np.nan)
        reference, request = np.zeros(n_wheels), np.zeros(n_wheels)
        escs_references(0.0, speeds, driver, authority, axles, state, d_state, reference,
                        request, escs_params)
        expected_ref, expected_req, expected_d = slow_references(
            escs_params, speeds, driver, authority, axles, state, n_wheels)
        np.testing.assert_allclose(reference, expected_ref, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(request, expected_req, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(d_state[layout.axle_start:], expected_d, rtol=1e-10,
                                   atol=1e-6)
        assert np.all(np.isnan(d_state[: layout.axle_start]))


# ----------------------------------------------------------------------------------------------
# two-inertia axle
# ----------------------------------------------------------------------------------------------
def run_axle(drive_params, escs_params, authority, disturbance, creep=CREEP_DAMPING,
             driver=0.0, duration=0.6, dt=ENGINE_STEP):
    """Two wheels J dw/dt = T_m - c (w - w0) (+ disturbance(t) on the left one) with their
    drives and the ESCS; rows (t, w_L - w_R, T_ref,L, T_ref,R, T_m,L, T_m,R, I) per step."""
    layout = DriveLayout(2, 1)
    n = layout.size
    y = np.zeros(n + 2)
    y[n:] = ROLLING_SPEED
    steady_drive_state(y[:n], y[n:], np.array([driver, driver]), drive_params)
    axles = np.array([[0, 1]])
    initialise_escs_state(y[:n], y[n:], axles)
    authority_array = np.array([authority])
    reference, request, torque_motor = np.zeros(2), np.zeros(2), np.zeros(2)

    def rhs(t, y, dy):
        speeds = y[n:]
        drive_system_derivatives(t, speeds, driver, authority_array, axles, y[:n], dy[:n],
                                 reference, request, torque_motor, drive_params, escs_params)
        dy[n] = (torque_motor[0] - creep * (speeds[0] - ROLLING_SPEED) + disturbance(t))
        dy[n] /= WHEEL_INERTIA
        dy[n + 1] = (torque_motor[1] - creep * (speeds[1] - ROLLING_SPEED)) / WHEEL_INERTIA

    rows = []

    def record(t, y):
        rhs(t, y, np.zeros_like(y))
        rows.append((t, y[n] - y[n + 1], *reference, *torque_motor,
                     y[layout.escs_integral(0)]))

    rk4(rhs, y, 0.0, dt, int(round(duration / dt)), record)
    return np.array(rows)


def step(t):
    return 1000.0 if t >= 0.05 else 0.0


def test_electric_shaft_carries_a_step_disturbance_like_a_shaft(drive_params, escs_params):
    """1000 N m on the left wheel from 0.05 s, driver 500 N m: the IRW pair settles at
    dw = 1000/c = 0.0185 rad/s; the electric shaft brings dw back to 0 and shares the
    disturbance like a solid axle (each motor's delta 500 N m, refs 0 and 1000 N m), the mean
    reference staying the driver's at every step."""
    irw = run_axle(drive_params, escs_params, 0.0, step, driver=500.0)
    shaft = run_axle(drive_params, escs_params, 1.0, step, driver=500.0)
    steady_irw = 1000.0 / CREEP_DAMPING
    assert irw[-1, 1] == pytest.approx(steady_irw, rel=1e-6)
    assert abs(shaft[-1, 1]) < 1e-6 * steady_irw
    late = shaft[:, 0] > 0.15
    assert np.max(np.abs(shaft[late, 1])) < 0.01 * steady_irw
    # the transient: the creep (J/c = 0.3 ms) reacts before the 1 ms current loop can
    assert np.max(np.abs(shaft[:, 1])) < 0.75 * steady_irw
    np.testing.assert_allclose(0.5 * (shaft[:, 2] + shaft[:, 3]), 500.0, atol=1e-9)
    assert shaft[-1, 2] == pytest.approx(0.0, abs=1e-3)
    assert shaft[-1, 3] == pytest.approx(1000.0, rel=1e-6)
    assert shaft[-1, 6] == pytest.approx(500.0, rel=1e-6)  # the twist ki theta carries it
    np.testing.assert_allclose(irw[:, 2:4], 500.0)


def test_free_wheels_are_held_together(drive_params, escs_params):
    """No rail (c = 0): the disturbed IRW wheel runs away; the shaft keeps dw -> 0."""
    irw = run_axle(drive_params, escs_params, 0.0, step, creep=0.0, duration=0.4)
    shaft = run_axle(drive_params, escs_params, 1.0, step, creep=0.0, duration=0.4)
    assert irw[-1, 1] > 20.0
    assert abs(shaft[-1, 1]) < 1e-5
    assert np.max(np.abs(shaft[:, 1])) < 0.05


def loop_sensitivity(escs_params, drive, frequency, creep):
    """|dw_ESCS / dw_IRW| = |1 / (1 + L)| with L = 2 C(s) / ((J s + c)(tau_c s + 1))."""
    kp, ki, kd, tf = escs_params[: escs.E_TRACKING_TIME]
    s = 2j * np.pi * frequency
    controller = kp + ki / s + kd * s / (tf * s + 1)
    loop = 2.0 * controller / ((WHEEL_INERTIA * s + creep)
                               * (drive.current_loop_time_constant * s + 1))
    return abs(1.0 / (1.0 + loop))


def amplitude(rows, frequency, since):
    t, x = rows[:, 0], rows[:, 1]
    keep = t > since
    a = 2 * np.mean(x[keep] * np.sin(2 * np.pi * frequency * t[keep]))
    b = 2 * np.mean(x[keep] * np.cos(2 * np.pi * frequency * t[keep]))
    return np.hypot(a, b)


@pytest.mark.parametrize("frequency, bound", [(1.0, 0.06), (2.0, 0.11)])
def test_sinusoidal_disturbance_matches_the_linear_loop(drive, drive_params, escs_params,
                                                        frequency, bound):
    """A 1000 N m sinusoid on one wheel: the speed difference with the shaft is 5 % (1 Hz) and
    10 % (2 Hz) of the IRW pair's, as the linear theory of the loop says (measured: to 1e-6)."""
    def sinusoid(t):
        return 1000.0 * np.sin(2 * np.pi * frequency * t)

    duration = 0.5 + 2.0 / frequency
    irw = run_axle(drive_params, escs_params, 0.0, sinusoid, duration=duration)
    shaft = run_axle(drive_params, escs_params, 1.0, sinusoid, duration=duration)
    ratio = amplitude(shaft, frequency, 0.5) / amplitude(irw, frequency, 0.5)
    assert ratio == pytest.approx(loop_sensitivity(escs_params, drive, frequency,
                                                   CREEP_DAMPING), rel=1e-4)
    assert ratio < bound


def test_authority_zero_does_not_wind_up_and_switch_on_is_mild(drive_params, escs_params):
    """With authority 0 for a long constant speed difference (a curve) the integral part stays
    bounded (u -> T_t ki e = kp e, i.e. I -> 0), so that a switch-on starts from a small dT."""
    e = 0.45  # rad/s, 36 km/h on a 100 m curve
    integral = 0.0
    dt = ENGINE_STEP
    for _ in range(3000):  # 1 s
        _, _, d_integral, _, delta, *_ = one_axle(escs_params, 30.0 + e, 30.0, authority=0.0,
                                                  integral=integral)
        integral += dt * d_integral
    expected = escs_params[escs.E_TRACKING_TIME] * escs_params[escs.E_KI] * e
    assert expected == pytest.approx(escs_params[escs.E_KP] * e)  # T_t = kp / ki
    assert abs(integral) < 1e-3 * expected  # u = kp e + I settles at kp e
    assert delta == pytest.approx(min(expected, escs_params[escs.E_OUTPUT_LIMIT]), rel=1e-3)
