"""The electrical side of a run with hub motors: power at the motor terminals, copper losses
and their energies (issue 17, item 4), checked by the motors' energy balance."""

from __future__ import annotations

import numpy as np
import pytest
import xarray as xr

from tramdyn.drive.parameters import load_drive
from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario
from tramdyn.sim import results
from tramdyn.sim.rhs import D_ELECTRICAL_POWER

#: traction from 0.5 s, braking from 1.8 s (ramps of 0.1 s), then coasting to 3 s
TRACTION = (0.5, 1.3, 1200.0)
BRAKING = (1.8, 2.6, -1200.0)
PROGRAM = (
    "drive.driver_torque={kind: piecewise, basis: time, ramp: 0.1, windows: "
    f"[[{TRACTION[0]}, {TRACTION[1]}, {TRACTION[2]}], [{BRAKING[0]}, {BRAKING[1]}, {BRAKING[2]}]]}}"
)
ELECTRICAL = (
    "electrical_power", "electrical_energy", "copper_loss_power", "copper_loss_energy",
    "motor_power", "motor_energy", "motor_current_d", "motor_current_q",
)


def _run(mode: str, *overrides: str):
    spec = load_scenario("tangent", ["vehicle.name=module-a", f"drive.mode={mode}", *overrides])
    sim = build_simulation(spec)
    data = sim.run()
    assert data.attrs["status"] == "ok"
    return sim, data


@pytest.fixture(scope="module")
def escs_run():
    """module-a on irregular tangent track, electric shaft on, traction then braking, with
    the speed free (the motors accelerate and brake the vehicle)."""
    return _run("escs", "duration=3.0", "variable_speed=true", PROGRAM)


@pytest.fixture(scope="module")
def rk4_run():
    """The same with the explicit RK4 method at its 1/3 ms: the tight reference."""
    return _run("escs", "duration=3.0", "variable_speed=true", PROGRAM, "solver.method=rk4")


def magnetic_energy(data, record: int) -> np.ndarray:
    """L_s / 2 (i_d^2 + i_q^2) of every motor [J] at one record."""
    i_d = data["motor_current_d"].values[record]
    i_q = data["motor_current_q"].values[record]
    return 0.5 * load_drive().motor.inductance.value * (i_d**2 + i_q**2)


def gross(data, name: str = "electrical_power") -> np.ndarray:
    """Time integral of |power| per wheel [J] (trapezoid of the records): the scale of the
    energy checks, as the net energy of traction then braking is a small difference."""
    return np.trapezoid(np.abs(data[name].values), data["time"].values, axis=0)


def test_electrical_energy_is_the_integral_of_v_dot_i_on_the_rk4_stages():
    """The electrical energy the results report (a state integrating T_m w + R_s |i|^2, plus
    the magnetic energy L_s |i|^2 / 2 at the end) against the direct quadrature of the
    terminal power v_d i_d + v_q i_q over the same classical RK4 steps, written here over the
    engine's right-hand side. Torque steps (ramps of 5 ms, as RK4 loses its order on a
    discontinuity) drive the currents through their 1 ms transients: a power without the
    applied (saturated) voltages or a 3/2 factor between torque and power would show by kJ,
    a wrong start of the state by the 3.4 J of magnetic energy at the start's 600 N m."""
    program = ("drive.driver_torque={kind: piecewise, basis: time, ramp: 0.005, base: 600.0, "
               "windows: [[0.05, 0.25, 1800.0], [0.25, 0.4, -1800.0]]}")
    spec = load_scenario("tangent", ["vehicle.name=module-a", "drive.mode=escs", program])
    sim = build_simulation(spec)
    state = sim.equilibrium()
    dt = sim.time_step  # ros2's 0.5 ms: RK4 is stable there on this tangent
    direct = np.zeros(2 * sim.vehicle.n_axles)
    absolute = np.zeros_like(direct)
    t = 0.0
    for _ in range(int(round(0.4 / dt))):
        slopes, powers = [], []
        for fraction, previous in ((0.0, None), (0.5, 0), (0.5, 1), (1.0, 2)):
            point = state if previous is None else state + fraction * dt * slopes[previous]
            dstate, diag, status = sim.evaluate(point, t + fraction * dt)
            assert status == 0
            slopes.append(dstate)
            powers.append(diag[:, D_ELECTRICAL_POWER])
        state = state + dt / 6.0 * (slopes[0] + 2 * slopes[1] + 2 * slopes[2] + slopes[3])
        step = dt / 6.0 * (powers[0] + 2 * powers[1] + 2 * powers[2] + powers[3])
        direct += step
        absolute += np.abs(step)
        t += dt
    # the results' own function on the final state
    data = xr.Dataset()
    results._add_electrical_energy(data, sim, state)
    assert np.all(absolute > 5e3)
    np.testing.assert_allclose(data["electrical_energy"].values, direct, rtol=0.0,
                               atol=1e-6 * absolute.max())


def test_energy_balance_at_the_engine_step_against_rk4(escs_run, rk4_run):
    """E_el = E_mech + E_cu + Δ(L/2 |i|^2) per motor, and ros2's electrical energy at 0.5 ms
    within 1e-3 of the gross energy of RK4's at 1/3 ms (measured 2e-4; integrated from v.i
    itself, over ros2's explicit stages, up to 2.7e-3 off, converging as dt^2). The balance
    holds by construction (the electrical energy's state integrates T_m w + R_s |i|^2): it
    checks that the results add the magnetic energy of the right record."""
    for _, data in (escs_run, rk4_run):
        magnetic = magnetic_energy(data, -1) - magnetic_energy(data, 0)
        balance = data["motor_energy"].values + data["copper_loss_energy"].values + magnetic
        np.testing.assert_allclose(data["electrical_energy"].values, balance, rtol=0.0,
                                   atol=1e-9 * gross(data).max())
    (_, fast), (_, tight) = escs_run, rk4_run
    scale = gross(tight)
    assert np.all(scale > 2e4)  # the motors did work (traction and braking)
    np.testing.assert_allclose(fast["electrical_energy"].values,
                               tight["electrical_energy"].values, rtol=0.0,
                               atol=1e-3 * scale.min())


def test_currents_are_those_of_the_torque(escs_run):
    """i_q = T_m / (n psi_m) exactly; i_d held near 0 by its controller."""
    _, data = escs_run
    motor = load_drive().motor
    np.testing.assert_allclose(
        data["motor_current_q"].values * motor.pole_pairs.value * motor.magnet_flux.value,
        data["torque_motor"].values, rtol=1e-12, atol=1e-9)
    assert float(np.abs(data["motor_current_d"]).max()) < 0.1 * float(
        np.abs(data["motor_current_q"]).max())


def test_copper_losses_are_positive_and_at_least_r_iq_squared(escs_run):
    """P_cu = R_s (i_d^2 + i_q^2) >= R_s (T_m / (n psi_m))^2, close to it with i_d held at 0."""
    _, data = escs_run
    motor = load_drive().motor
    copper = data["copper_loss_power"].values
    i_q = data["torque_motor"].values / (motor.pole_pairs.value * motor.magnet_flux.value)
    floor = motor.resistance.value * i_q**2
    assert np.all(copper >= floor * (1.0 - 1e-12))
    assert np.all(data["copper_loss_energy"].values > 0.0)
    # i_d is controlled to zero: its share is small where the torque is large
    loaded = np.abs(data["torque_motor"].values) > 800.0
    assert loaded.any()
    np.testing.assert_allclose(copper[loaded], floor[loaded], rtol=0.02)


def test_electrical_power_is_positive_in_traction_and_negative_in_braking(escs_run):
    """Traction draws power from the supply; braking at 40 km/h regenerates more than the
    copper losses (1200 N m x 34 rad/s = 41 kW against R i^2 = 1.6 kW). The electric shaft
    moves each wheel's torque by some hundred N m on the irregular track, so the bogie's
    total is checked at every record, each wheel on its mean."""
    _, data = escs_run
    power = data["electrical_power"]
    traction = power.sel(time=slice(TRACTION[0] + 0.2, TRACTION[1] - 0.2))
    braking = power.sel(time=slice(BRAKING[0] + 0.2, BRAKING[1] - 0.2))
    assert float(traction.sum("wheel").min()) > 4 * 30e3
    assert float(braking.sum("wheel").max()) < -4 * 30e3
    assert float(traction.mean("time").min()) > 30e3
    assert float(braking.mean("time").max()) < -30e3


def test_energies_are_the_time_integrals_of_the_recorded_powers(escs_run):
    """The energy states and the 200 Hz power samples describe the same thing: a trapezoid of
    the samples is within 1 % of the gross energy from the integrated one (the samples miss
    the ripple between them)."""
    _, data = escs_run
    t = data["time"].values
    for power, energy in (("electrical_power", "electrical_energy"),
                          ("copper_loss_power", "copper_loss_energy"),
                          ("motor_power", "motor_energy")):
        trapezoid = np.trapezoid(data[power].values, t, axis=0)
        np.testing.assert_allclose(trapezoid, data[energy].values, rtol=0.0,
                                   atol=0.01 * gross(data, power).min())
        assert data[power].attrs["units"] == "W"
        assert data[energy].attrs["units"] == "J"
        assert data[power].dims == ("time", "wheel")
        assert data[energy].dims == ("wheel",)


def test_bogie_energy_sums_the_electrical_energy_of_a_bogie(escs_run):
    _, data = escs_run
    total = float(data["electrical_energy"].sum())
    assert results.bogie_energy(data, "electrical_energy")["B1"] == pytest.approx(total)
    assert results.bogie_energy(data)["B1"] == pytest.approx(
        float(data["frictional_energy"].sum()))


@pytest.mark.parametrize("mode", ["solid", "irw"])
def test_no_electrical_variables_without_motors(mode):
    _, data = _run(mode, "duration=0.3")
    for name in ELECTRICAL:
        assert name not in data
