"""PMSM (paper eq. 2) with its DCS: closed forms of the step, locked-rotor and no-load cases,
saturations, anti-windup, and the kernels against a slow reference written with complex dq
vectors."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import ENGINE_STEP, rk4

from tramdyn.drive import dcs
from tramdyn.drive.dcs import (
    DriveLayout,
    current_reference,
    drive_derivatives,
    drive_power,
    drive_voltages,
    steady_drive_state,
)


def run_motor(params, wheel_speed, torque, duration, dt=ENGINE_STEP, state=None,
              torque_after=None, switch_time=None):
    """One motor at a constant wheel speed; rows (t, i_d, i_q, z_d, z_q, v_d, v_q, T_m) after
    every step (the first row is the initial state)."""
    layout = DriveLayout(1, 0)
    y = layout.zeros() if state is None else state.copy()
    speed = np.array([float(wheel_speed)])
    reference = np.zeros(1)
    torque_motor = np.zeros(1)
    voltages = np.zeros((1, 2))

    def reference_at(t):
        return torque if switch_time is None or t < switch_time - 1e-12 else torque_after

    def rhs(t, y, dy):
        reference[0] = reference_at(t)
        drive_derivatives(t, speed, reference, y, dy, torque_motor, params)

    rows = []

    def record(t, y):
        reference[0] = reference_at(t)
        drive_voltages(speed, reference, y, voltages, params)
        drive_derivatives(t, speed, reference, y, np.zeros_like(y), torque_motor, params)
        rows.append((t, *y[:4], voltages[0, 0], voltages[0, 1], torque_motor[0]))

    record(0.0, y)
    rk4(rhs, y, 0.0, dt, int(round(duration / dt)), record)
    return np.array(rows)


def rise_time(t, x, final):
    """10-90 % rise time by linear interpolation on the monotonic start of x."""
    fraction = x / final
    stop = int(np.argmax(fraction > 0.95))
    return (np.interp(0.9, fraction[:stop], t[:stop])
            - np.interp(0.1, fraction[:stop], t[:stop]))


def start_state(params, wheel_speed, torque=0.0):
    y = DriveLayout(1, 0).zeros()
    steady_drive_state(y, np.array([float(wheel_speed)]), np.array([float(torque)]), params)
    return y


# ----------------------------------------------------------------------------------------------
# the tuning's promise: a first-order closed loop with tau_c
# ----------------------------------------------------------------------------------------------
def test_packaged_tuning_cancels_the_winding_pole(drive):
    assert drive.current_loop_time_constant == pytest.approx(1e-3, rel=1e-5)
    assert abs(drive.current_loop_cancellation_error) < 1e-5


@pytest.mark.parametrize("wheel_speed", [0.0, 30.0, -20.0])
def test_torque_step_follows_the_first_order_response(drive, drive_params, wheel_speed):
    """With decoupling and the PI zero on the winding pole, i_q(t) = i_ref (1 - e^(-t/tau_c))
    at any constant speed; at the engine step the RK4 error is 5e-5 of the step."""
    tau = drive.current_loop_time_constant
    torque = 1000.0
    i_ref = torque / drive.torque_constant
    rows = run_motor(drive_params, wheel_speed, torque, 0.02,
                     state=start_state(drive_params, wheel_speed))
    t, i_d, i_q, torque_motor = rows[:, 0], rows[:, 1], rows[:, 2], rows[:, 7]
    exact = i_ref * (1.0 - np.exp(-t / tau))
    assert np.max(np.abs(i_q - exact)) < 1e-4 * i_ref
    assert np.max(np.abs(i_d)) < 1e-9 * i_ref
    assert torque_motor[-1] == pytest.approx(torque, rel=1e-6)


def test_rise_time_is_the_promised_one(drive, drive_params):
    tau = drive.current_loop_time_constant
    torque = 1000.0
    rows = run_motor(drive_params, 25.0, torque, 0.012, dt=5e-6,
                     state=start_state(drive_params, 25.0))
    measured = rise_time(rows[:, 0], rows[:, 7], torque)
    assert measured == pytest.approx(tau * math.log(9.0), rel=1e-3)  # 2.197 ms


def test_without_decoupling_the_plain_pi_is_first_order_only_at_standstill(drive, drive_params):
    """At standstill there is nothing to decouple; at speed the cross-coupling slows the
    plain PI (measured 8.2 ms instead of 2.2 ms at 30 rad/s) and i_d is disturbed."""
    params = drive_params.copy()
    params[dcs.P_DECOUPLING] = 0.0
    tau = drive.current_loop_time_constant
    i_ref = 1000.0 / drive.torque_constant
    still = run_motor(params, 0.0, 1000.0, 0.02)
    assert np.max(np.abs(still[:, 2] - i_ref * (1 - np.exp(-still[:, 0] / tau)))) < 1e-4 * i_ref
    moving = run_motor(params, 30.0, 1000.0, 0.03, dt=1e-5, state=start_state(params, 30.0))
    assert rise_time(moving[:, 0], moving[:, 2], i_ref) > 2.0 * tau * math.log(9.0)
    assert np.max(np.abs(moving[:, 1])) > 0.05 * i_ref


# ----------------------------------------------------------------------------------------------
# closed forms
# ----------------------------------------------------------------------------------------------
def test_locked_rotor_reaches_the_reference(drive, drive_params):
    """w = 0, voltage not saturated: i_q -> i_ref, v_q -> R_s i_q, v_d -> 0."""
    i_ref = 1200.0 / drive.torque_constant
    rows = run_motor(drive_params, 0.0, 1200.0, 0.03)
    assert rows[-1, 2] == pytest.approx(i_ref, rel=1e-9)
    assert rows[-1, 6] == pytest.approx(drive.motor.resistance.value * i_ref, rel=1e-9)
    assert abs(rows[-1, 5]) < 1e-9


def test_locked_rotor_with_saturated_voltage_gives_v_over_r(drive, drive_params):
    """w = 0 with a 3 V limit: the q voltage saturates at the limit, i_q -> V_max / R_s (a
    third of the reference here), i_d stays 0, |v| never exceeds the limit."""
    params = drive_params.copy()
    params[dcs.P_VOLTAGE_LIMIT] = 3.0
    torque = drive.motor.torque_limit.value
    rows = run_motor(params, 0.0, torque, 0.25)
    resistance = drive.motor.resistance.value
    assert rows[-1, 2] == pytest.approx(3.0 / resistance, rel=1e-4)
    assert 3.0 / resistance < 0.4 * torque / drive.torque_constant
    assert np.max(np.abs(rows[:, 1])) < 1e-9
    assert np.max(np.hypot(rows[:, 5], rows[:, 6])) <= 3.0 * (1 + 1e-12)


@pytest.mark.parametrize("decoupling", [1.0, 0.0])
def test_no_load_balances_the_back_emf(drive, drive_params, decoupling):
    """No torque reference at 50 rad/s from zero currents: i -> 0, v_q -> n psi_m w (the
    back-EMF), v_d -> 0. With decoupling the feed-forward holds i = 0 from the start; without,
    the integrator has to build the back-EMF up (a current transient first)."""
    params = drive_params.copy()
    params[dcs.P_DECOUPLING] = decoupling
    rows = run_motor(params, 50.0, 0.0, 0.6)  # the plain PI settles in about 0.5 s
    emf = drive.back_emf(50.0)
    assert rows[-1, 6] == pytest.approx(emf, rel=1e-6)
    assert abs(rows[-1, 5]) < 1e-5 * emf
    assert np.hypot(rows[-1, 1], rows[-1, 2]) < 1e-3
    if decoupling:
        assert np.max(np.abs(rows[:, 1:3])) < 1e-9
    else:
        assert np.max(np.abs(rows[:, 2])) > 100.0  # the transient the feed-forward avoids


# ----------------------------------------------------------------------------------------------
# saturations and anti-windup
# ----------------------------------------------------------------------------------------------
def test_reference_saturates_at_the_torque_and_current_limits(drive, drive_params):
    limit = drive.motor.torque_limit.value
    for torque in (1e5, -1e5):
        rows = run_motor(drive_params, 20.0, torque, 0.02, state=start_state(drive_params, 20.0))
        assert rows[-1, 7] == pytest.approx(math.copysign(limit, torque), rel=1e-6)
        assert np.max(np.abs(rows[:, 7])) <= limit * (1 + 1e-9)
    params = drive_params.copy()
    params[dcs.P_CURRENT_LIMIT] = 200.0  # below the torque limit's 273 A: the current binds
    assert current_reference(1e5, params) == 200.0
    assert current_reference(-1e5, params) == -200.0
    assert current_reference(100.0, params) == pytest.approx(100.0 / drive.torque_constant)


def closed_form_saturated_current(drive, wheel_speed):
    """Largest i_q with i_d = 0 at |v| = V_max: (R i + E)^2 + (w_e L i)^2 = V_max^2."""
    m = drive.motor
    resistance, emf = m.resistance.value, drive.back_emf(wheel_speed)
    reactance = m.pole_pairs.value * wheel_speed * m.inductance.value
    a = resistance**2 + reactance**2
    b = 2.0 * resistance * emf
    c = emf**2 - drive.voltage_limit**2
    return (-b + math.sqrt(b * b - 4.0 * a * c)) / (2.0 * a)


def test_voltage_saturation_at_high_speed_holds_i_d_zero(drive, drive_params):
    """80 rad/s (95 km/h) and the full torque asked: |v| stays at the 424 V limit, the d axis
    keeps i_d = 0 (priority) and i_q settles at the closed-form largest current (145 A,
    743 N m instead of 1400)."""
    rows = run_motor(drive_params, 80.0, 5000.0, 0.1, state=start_state(drive_params, 80.0))
    magnitude = np.hypot(rows[:, 5], rows[:, 6])
    assert np.max(magnitude) <= drive.voltage_limit * (1 + 1e-12)
    assert magnitude[-1] == pytest.approx(drive.voltage_limit, rel=1e-9)
    expected = closed_form_saturated_current(drive, 80.0)
    assert rows[-1, 2] == pytest.approx(expected, rel=1e-6)
    assert abs(rows[-1, 1]) < 1e-6
    assert expected * drive.torque_constant < 0.7 * drive.motor.torque_limit.value


def test_anti_windup_leaves_saturation_along_the_first_order_response(drive, drive_params):
    """Saturated for 50 ms at 80 rad/s, then 500 N m: with the tracking time kp/ki the current
    follows i_ref + (i_0 - i_ref) e^(-t/tau_c) from the saturated value; without anti-windup it
    is still off after 100 ms."""
    tau = drive.current_loop_time_constant
    start = start_state(drive_params, 80.0)
    target = 500.0 / drive.torque_constant
    rows = run_motor(drive_params, 80.0, 5000.0, 0.15, state=start, torque_after=500.0,
                     switch_time=0.05)
    t, i_q = rows[:, 0], rows[:, 2]
    after = t >= 0.05 - 1e-12
    i_0 = i_q[after][0]
    exact = target + (i_0 - target) * np.exp(-(t[after] - t[after][0]) / tau)
    assert np.max(np.abs(i_q[after] - exact)) < 2e-3 * (i_0 - target)
    params = drive_params.copy()
    params[dcs.P_TRACKING_RATE] = 0.0
    wound = run_motor(params, 80.0, 5000.0, 0.15, state=start, torque_after=500.0,
                      switch_time=0.05)
    # without anti-windup the wound-up integrator still holds the current off after 100 ms,
    # where the anti-windup run has settled
    assert abs(wound[-1, 2] - target) > 0.01 * target
    assert abs(wound[-1, 2] - target) > 20 * abs(i_q[-1] - target)


# ----------------------------------------------------------------------------------------------
# the kernel against a slow reference (complex dq vectors, written from the equations)
# ----------------------------------------------------------------------------------------------
def slow_derivatives(drive, wheel_speed, torque_reference, state, decoupling, tracking_rate):
    m, c = drive.motor, drive.dcs
    n, psi, r, inductance = (m.pole_pairs.value, m.magnet_flux.value, m.resistance.value,
                             m.inductance.value)
    i_b, v_b, kp, ki = c.base_current.value, c.base_voltage.value, c.kp.value, c.ki.value
    v_max = drive.voltage_limit
    torque = max(-m.torque_limit.value, min(m.torque_limit.value, torque_reference))
    i_q_ref = max(-m.current_limit.value, min(m.current_limit.value, torque / (n * psi)))
    current = complex(state[0], state[1])  # i_d + j i_q
    integral = complex(state[2], state[3])
    w_e = n * wheel_speed
    error = (complex(0.0, i_q_ref) - current) / i_b
    feed = 0j
    if decoupling:
        # the rotating-frame terms j w_e (L i + psi_m) of the winding, fed forward
        feed = 1j * w_e * (inductance * current + psi) / v_b
    command = kp * error + integral + feed
    v_d = max(-v_max / v_b, min(v_max / v_b, command.real))
    room = math.sqrt(max((v_max / v_b) ** 2 - v_d**2, 0.0))
    applied = complex(v_d, max(-room, min(room, command.imag)))
    d_integral = ki * error + tracking_rate * (applied - command)
    voltage = applied * v_b
    # L di/dt = v - R i - j w_e (L i + psi_m): the dq form of eq. 2
    d_current = (voltage - r * current - 1j * w_e * (inductance * current + psi)) / inductance
    return (np.array([d_current.real, d_current.imag, d_integral.real, d_integral.imag]),
            n * psi * current.imag)


@pytest.mark.parametrize("decoupling", [1.0, 0.0])
def test_kernel_matches_the_slow_reference(drive, drive_params, decoupling):
    rng = np.random.default_rng(6)
    params = drive_params.copy()
    params[dcs.P_DECOUPLING] = decoupling
    n_wheels = 16
    layout = DriveLayout(n_wheels, 8)
    for _ in range(20):
        speed = rng.uniform(-70.0, 70.0, n_wheels)
        torque = rng.uniform(-3000.0, 3000.0, n_wheels)
        state = layout.zeros()
        state[: 4 * n_wheels] = rng.normal(0.0, [200.0, 300.0, 0.3, 0.8] * n_wheels)
        d_state = np.full(layout.size, np.nan)
        torque_motor = np.zeros(n_wheels)
        drive_derivatives(0.0, speed, torque, state, d_state, torque_motor, params)
        for w in range(n_wheels):
            expected, expected_torque = slow_derivatives(
                drive, speed[w], torque[w], state[layout.wheel(w):layout.wheel(w) + 4],
                decoupling, params[dcs.P_TRACKING_RATE])
            got = d_state[layout.wheel(w):layout.wheel(w) + 4]
            np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())
            assert torque_motor[w] == pytest.approx(expected_torque, rel=1e-12)
        assert np.all(np.isnan(d_state[layout.axle_start:]))  # axle entries untouched


def test_energy_balance_of_the_motor_equations(drive, drive_params):
    """v.i = R |i|^2 + T_m w + d/dt(L |i|^2 / 2) for any state (power-invariant frame)."""
    rng = np.random.default_rng(1)
    layout = DriveLayout(4, 0)
    speed = rng.uniform(-60, 60, 4)
    state = rng.normal(0, [100.0, 300.0, 0.2, 0.6] * 4)
    reference = rng.uniform(-2000, 2000, 4)
    d_state = layout.zeros()
    torque_motor = np.zeros(4)
    voltages = np.zeros((4, 2))
    drive_derivatives(0.0, speed, reference, state, d_state, torque_motor, drive_params)
    drive_voltages(speed, reference, state, voltages, drive_params)
    r, inductance = drive.motor.resistance.value, drive.motor.inductance.value
    for w in range(4):
        i_d, i_q = state[4 * w], state[4 * w + 1]
        electrical = voltages[w, 0] * i_d + voltages[w, 1] * i_q
        magnetic = inductance * (i_d * d_state[4 * w] + i_q * d_state[4 * w + 1])
        mechanical = torque_motor[w] * speed[w]
        assert electrical == pytest.approx(r * (i_d**2 + i_q**2) + mechanical + magnetic,
                                           rel=1e-9, abs=1e-6)


# ----------------------------------------------------------------------------------------------
# layout
# ----------------------------------------------------------------------------------------------
def test_drive_power_is_v_dot_i_with_the_applied_voltages(drive, drive_params):
    """drive_power (what the engine records and integrates) against v.i from drive_voltages
    and R |i|^2, on random states of which many have the voltage vector on its limit (the
    power must use the saturated voltages the currents see, not the controllers' demand)."""
    rng = np.random.default_rng(3)
    n_wheels = 16
    speed = rng.uniform(-70.0, 70.0, n_wheels)
    reference = rng.uniform(-3000.0, 3000.0, n_wheels)
    state = rng.normal(0.0, [200.0, 300.0, 0.3, 0.8] * n_wheels)
    voltages = np.zeros((n_wheels, 2))
    drive_voltages(speed, reference, state, voltages, drive_params)
    limit = drive_params[dcs.P_VOLTAGE_LIMIT]
    on_limit = np.isclose(np.hypot(voltages[:, 0], voltages[:, 1]), limit, rtol=1e-9)
    assert 3 <= on_limit.sum() < n_wheels
    r = drive.motor.resistance.value
    for w in range(n_wheels):
        electrical, copper = drive_power(w, speed[w], reference[w], state, drive_params)
        i_d, i_q = state[4 * w], state[4 * w + 1]
        assert electrical == pytest.approx(voltages[w, 0] * i_d + voltages[w, 1] * i_q,
                                           rel=1e-13, abs=1e-9)
        assert copper == pytest.approx(r * (i_d**2 + i_q**2), rel=1e-13)


def test_drive_layout_indices():
    layout = DriveLayout(16, 8)
    assert layout.size == 16 * 4 + 8 * 2 == 80
    assert layout.current_d(0) == 0 and layout.current_q(0) == 1
    assert layout.integrator_d(3) == 14 and layout.integrator_q(3) == 15
    assert layout.escs_integral(0) == 64 and layout.escs_filter(7) == 79
    names = layout.names()
    assert len(names) == layout.size and len(set(names)) == layout.size
    assert names[layout.current_q(5)] == "i_q[5]"
    assert names[layout.escs_filter(2)] == "escs_filter[2]"
    x = np.arange(layout.size, dtype=float)
    assert list(x[layout.currents_q]) == [layout.current_q(w) for w in range(16)]
    with pytest.raises(IndexError):
        layout.wheel(16)
    with pytest.raises(IndexError):
        layout.axle(-1)
