"""The vehicle engine on the parameter sets: equilibrium, mirror symmetry, convergence, and the
paper's section 2 qualitatively."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario
from tramdyn.sim import results
from tramdyn.sim.rhs import D_FZ, N_DIAG, rhs
from tramdyn.vehicle.parameters import GRAVITY, load_vehicle


def simulation(preset: str, *overrides: str):
    return build_simulation(load_scenario(preset, list(overrides)))


def bogie_energy(data, bogie: str = "B1") -> float:
    return results.bogie_energy(data)[bogie]


@pytest.mark.parametrize("vehicle", ["tram35", "module-a"])
@pytest.mark.parametrize("load", ["tare", "full"])
def test_static_equilibrium_carries_the_weight(vehicle, load):
    sim = simulation("curve", f"vehicle.name={vehicle}", f"vehicle.load={load}")
    state = sim.equilibrium()
    dstate, diagnostics, status = sim.evaluate(state)
    assert status == 0
    params = load_vehicle(vehicle)
    weight = params.total_mass(load) * GRAVITY
    wheel_loads = diagnostics[:, D_FZ]
    assert wheel_loads.sum() == pytest.approx(weight, rel=1e-3)
    assert sim.vehicle.total_mass == pytest.approx(params.total_mass(load), rel=1e-9)
    # bogie loads: the articulated chain is statically indeterminate (joint pitch stiffness,
    # secondary spring pairs), so the share differs from the parameter set's simple split
    # (each B carbody half on each neighbour) by a few per cent, and the end bogies of tram35
    # carry 5 % less; the chain is symmetric front to rear
    bogie_loads = wheel_loads.reshape(-1, 4).sum(axis=1)
    np.testing.assert_allclose(bogie_loads, params.bogie_loads(load), rtol=0.06)
    np.testing.assert_allclose(bogie_loads, bogie_loads[::-1], rtol=1e-4)
    assert wheel_loads.mean() * 2 == pytest.approx(params.mean_axle_load(load), rel=1e-3)
    # and the accelerations vanish
    nb = sim.vehicle.n_bodies
    assert np.abs(dstate[6 * nb : 12 * nb]).max() < 2e-2


def test_the_public_rhs_arguments_drive_the_rhs_as_evaluate_does():
    """``Simulation.rhs_arguments`` (the solve_ivp baseline of bench/performance/ivp.py calls
    the numba RHS with them): the same derivatives as ``evaluate``, and the simulation's own
    arrays, so a change of the shaft authority reaches both."""
    sim = simulation("edcs", "vehicle.name=module-a")
    state = sim.initial_guess()
    n_wheels = 2 * sim.vehicle.n_axles
    for authority in (1.0, 0.0):
        sim.axle_authority[:] = authority
        dstate, diagnostics = np.zeros(sim.n_state), np.zeros((n_wheels, N_DIAG))
        status = rhs(0.1, state, dstate, *sim.rhs_arguments, diagnostics)
        expected, expected_diagnostics, expected_status = sim.evaluate(state, 0.1)
        assert status == expected_status == 0
        np.testing.assert_array_equal(dstate, expected)
        np.testing.assert_array_equal(diagnostics, expected_diagnostics)
    assert any(argument is sim.axle_authority for argument in sim.rhs_arguments)


@pytest.mark.parametrize(
    ("load", "torque", "speed"),
    [("full", -863.1, 12.649), ("full", 863.1, 12.649), ("tare", -1500.0, 12.649)],
)
def test_equilibrium_under_a_driver_torque(load, torque, speed):
    """With a driver torque the x equations carry the creep forces; the equilibrium holds the
    first body's x (the mass-weighted x accelerations sum to zero identically, so a common x
    shift is free). These cases failed with the singular system (2.8e-3 g, 1.1e-3 g)."""
    sim = simulation(
        "edcs", "drive.mode=escs", f"vehicle.load={load}", f"speed={speed}",
        f"drive.driver_torque={torque}",
    )
    state = sim.equilibrium()
    dstate, diagnostics, status = sim.evaluate(state)
    assert status == 0
    nb = sim.vehicle.n_bodies
    assert state[0] == sim.initial_guess()[0]  # body 0's x held at its start value
    accelerations = dstate[6 * nb : 12 * nb]
    assert np.abs(accelerations).max() < 1e-3 * GRAVITY
    # the wheels carry the driver torque through creep: sum of contact torques = motors'
    np.testing.assert_allclose(diagnostics[:, 6], -diagnostics[:, 8], rtol=1e-3, atol=1.0)


@pytest.mark.parametrize(
    ("method", "force_tolerance", "displacement_tolerance"),
    [
        # the model's symmetry: the same fixed steps on both sides, equal to round-off
        ("ros2", 1e-3, 1e-7),
        # the error-controlled default: round-off tips the step controller differently on the
        # two sides (3376 against 3362 steps), so the runs are two approximations of the flange
        # impact at 0.9 s, each within the tolerance: forces measured within 2.1 % of their
        # peak (B1A2L lateral; longitudinal 1.0 %), displacements within 8.3e-7 m, where each
        # run is up to 2.1 % (lateral) and 3.8 % (longitudinal) of the peak, and 7.6e-7 m, from
        # the left curve at ten times tighter tolerances. (With the axles' vertical and roll
        # velocities at the other velocities' 1e-4, before issue 19's tolerance split: 0.55 %,
        # 0.72 %, 1.0e-7 m apart; 1.6 %, 3.5 % and 4.5e-7 m from the tight run.) With W's
        # position column (the default since): 3234 against 3239 steps, 0.53 % (lateral),
        # 0.42 % (longitudinal), 9.5e-8 m apart (without it on today's model: 3371 against
        # 3247, 0.82 %, 1.33 %, 3.6e-7 m); the bounds kept for the spread measured before.
        ("ros2-adaptive", 3e-2, 2e-6),
    ],
)
def test_left_and_right_curves_mirror_each_other(method, force_tolerance,
                                                 displacement_tolerance):
    runs = {}
    for direction in ("left", "right"):
        sim = simulation(
            "curve",
            "vehicle.name=module-a",
            "drive.mode=solid",
            "duration=3.0",
            f"track.curve.direction={direction}",
            f"solver.method={method}",
        )
        runs[direction] = sim.run()
    left, right = runs["left"], runs["right"]
    assert left.attrs["status"] == right.attrs["status"] == "ok"
    for axle in ("B1A1", "B1A2"):
        for a, b in ((axle + "L", axle + "R"), (axle + "R", axle + "L")):
            fy_l = left["lateral_force"].sel(wheel=a).values
            fy_r = right["lateral_force"].sel(wheel=b).values
            scale = np.abs(fy_l).max()
            assert np.abs(fy_l + fy_r).max() < force_tolerance * scale
            fx_l = left["longitudinal_force"].sel(wheel=a).values
            fx_r = right["longitudinal_force"].sel(wheel=b).values
            assert np.abs(fx_l - fx_r).max() < force_tolerance * max(np.abs(fx_l).max(), 1.0)
    np.testing.assert_allclose(
        left["axle_lateral_displacement"].values,
        -right["axle_lateral_displacement"].values,
        atol=displacement_tolerance,
    )
    assert bogie_energy(left) == pytest.approx(bogie_energy(right), rel=1e-4)


@pytest.mark.slow
@pytest.mark.parametrize("method", ["rk4", "ros2"])
def test_halving_the_step_changes_curve_results_by_under_one_percent(method):
    """Frictional energy within 1 % for both methods; the peak lateral force of the solid
    axle's curve-entry flange impact within 1 % for RK4 and 3 % for ros2 (on the undamped
    contact the L-stable ros2 damped the impact's kHz content at its 0.5 ms step and
    underestimated that peak by 13 %; with the contact's normal damping the impact has no such
    content left and halving the step moves the peak by 0.3 %)."""
    results = []
    for factor in (1.0, 0.5):
        sim = simulation("curve", "drive.mode=solid", f"solver.method={method}")
        dt = sim.time_step
        # recorded at every step of the coarse run, so both runs sample the same instants
        # (at 200 Hz the peak of the curve-entry transient would be a sampling lottery)
        sim = simulation(
            "curve",
            "drive.mode=solid",
            f"solver.method={method}",
            f"solver.time_step={dt * factor}",
            f"solver.output_rate={1 / dt}",
        )
        data = sim.run()
        assert data.attrs["status"] == "ok"
        wheels = [w for w in data["wheel"].values if str(w).startswith("B1")]
        results.append(
            (bogie_energy(data), float(np.abs(data["lateral_force"].sel(wheel=wheels)).max()))
        )
    (energy, peak), (energy_fine, peak_fine) = results
    assert energy == pytest.approx(energy_fine, rel=0.01)
    if method == "rk4":
        assert peak == pytest.approx(peak_fine, rel=0.01)
    else:
        assert peak == pytest.approx(peak_fine, rel=0.03)


@pytest.mark.slow
def test_paper_section_2_curve_longitudinal_forces():
    """R 100 m at 25 km/h: IRW longitudinal forces near zero, solid axles large (paper Fig. 4)."""
    peaks = {}
    for mode in ("solid", "irw"):
        data = simulation("curve", "vehicle.name=module-a", f"drive.mode={mode}").run()
        late = data.sel(time=slice(5.0, None))
        peaks[mode] = float(np.abs(late["longitudinal_force"]).max())
    assert peaks["solid"] > 5000.0
    assert peaks["irw"] < 0.1 * peaks["solid"]


@pytest.fixture(scope="module")
def tangent_ensemble():
    """B1's frictional energy and share of time with a wheel above 3 kN of lateral force, solid
    and IRW, on the tangent preset (40 km/h, ERRI high) for irregularity seeds 1-10, at the
    default (error-controlled) integrator, as the reproduction runs them."""
    from tramdyn.analysis.ensemble import DEFAULT_SEEDS

    seeds = range(1, DEFAULT_SEEDS + 1)
    energy = {"solid": [], "irw": []}
    flange_time = {"solid": [], "irw": []}
    for seed in seeds:
        for mode in ("solid", "irw"):
            data = simulation(
                "tangent", f"drive.mode={mode}", f"track.irregularity.seed={seed}"
            ).run()
            assert data.attrs["status"] == "ok"
            energy[mode].append(bogie_energy(data))
            wheels = [w for w in data["wheel"].values if str(w).startswith("B1")]
            lateral = np.abs(data["lateral_force"].sel(wheel=wheels).values)
            flange_time[mode].append(float((lateral > 3000.0).mean()))
    return energy, flange_time, list(seeds)


@pytest.mark.slow
def test_paper_section_2_tangent_irw_dissipates_more(tangent_ensemble):
    """Tangent, 40 km/h, ERRI high: the IRW bogie dissipates more and meets the flanges more,
    judged on an ensemble of 10 irregularity seeds with the reproduction's statistics
    (:mod:`tramdyn.analysis.ensemble`; one seed decides nothing: B1's E_IRW / E_solid is
    0.33-4.6 over seeds 1-10, 0.42 on seed 1). Measured on the issue-16 data (UNI 3332 wheel,
    Milan gauge, end modules, ky 6 MN/m) with the error-controlled default: ratio of the mean
    energies 1.99, bootstrap 90 % interval 1.11-2.86 (rk4 at 1/6 ms, the reproduction's former
    tangent integrator, gave the same 1.99, 1.11-2.86; issue-15 data: 1.49, 1.02-2.08); share of
    time with a B1 wheel above 3 kN of lateral force, IRW / solid, ratio of the means 3.5
    (1.5-5.9; rk4 1/6 ms: 3.6, 1.5-6.0), the IRW share the larger on 6 seeds of 10: the IRW
    bogie reaches the flanges in long bouts on some tracks and hardly at all on others, the
    solid axles a little on every track."""
    from tramdyn.analysis.ensemble import ensemble_ratio

    energy, flange_time, seeds = tangent_ensemble
    ratio = ensemble_ratio(energy["irw"], energy["solid"], seeds)
    assert ratio.value > 1.2
    assert ratio.ci90[0] > 1.0
    flange = ensemble_ratio(flange_time["irw"], flange_time["solid"], seeds)
    assert flange.ci90[0] > 1.0


def test_variable_speed_follows_the_wheel_torques():
    """Traction on every wheel of module A: dV/dt = (Σ T / r − R(V)) / (M + Σ J / r²)."""
    torque = 600.0
    sim = simulation(
        "curve",
        "vehicle.name=module-a",
        "drive.mode=irw",
        "variable_speed=true",
        f"drive.torque={torque}",
        "duration=2.0",
        "track.curve=null",
    )
    data = sim.run()
    assert data.attrs["status"] == "ok"
    vehicle = sim.vehicle
    r = vehicle.nominal_radius
    inertia = sim.spin_inertia.sum()  # both wheels of every axle, with their rotors
    speed = data["vehicle_speed"].values
    t = data["time"].values
    late = t > 0.5  # after the creep forces have built up
    a, b, c = vehicle.running_resistance
    resistance = a + b * speed[late] + c * speed[late] ** 2
    expected = (4 * torque / r - resistance) / (vehicle.total_mass + inertia / r**2)
    measured = np.gradient(speed, t)[late]
    np.testing.assert_allclose(measured, expected, rtol=0.02)


def test_a_failed_stretch_is_rechecked_not_reported(monkeypatch):
    """A Rosenbrock-W failure is first re-checked: the stretch since the last checkpoint is
    integrated again with W renewed at every step, and only a failure inside that re-check is
    reported. The physical case that needed it (a stale W on a braked IRW wheel leaving creep
    saturation, tram35 R 100 m full load braking, from tests/data/stale_w_start.txt) no longer
    blows up since issue 15 changed its dynamics (moving-frame terms, the wheels in the axle's
    roll and yaw inertia, contact damping); so a failure is
    injected here: one chunk reports a derailment after its steps. The re-checked run completes,
    counts one re-check, and agrees with the run that never failed. (The re-check belongs to
    the fixed-step Rosenbrock path; the error-controlled methods reject and shrink instead.)"""
    import tramdyn.sim.simulation as simulation_module

    overrides = (
        "vehicle.name=module-a", "track.irregularity.level=none", "duration=1.5",
        "solver.method=ros2",
    )
    clean = simulation("edcs", *overrides).run()
    real_run_chunk = simulation_module.run_chunk
    calls = {"n": 0}

    def failing_once(*args):
        result = real_run_chunk(*args)
        calls["n"] += 1
        if calls["n"] == 3:  # the third chunk "derails" at its end
            return (*result[:3], 2)
        return result

    monkeypatch.setattr(simulation_module, "run_chunk", failing_once)
    rechecked = simulation("edcs", *overrides).run()
    assert rechecked.attrs["status"] == "ok"
    assert rechecked.attrs["n_rechecks"] == 1
    assert clean.attrs["n_rechecks"] == 0
    np.testing.assert_array_equal(rechecked["time"].values, clean["time"].values)
    for bogie, energy in results.bogie_energy(clean).items():
        assert results.bogie_energy(rechecked)[bogie] == pytest.approx(energy, rel=1e-3)


def test_the_stale_jacobian_start_state_runs_as_rk4(tmp_path):
    """The start state that once blew up ros2 (see the data file) runs, fixed-step and
    error-controlled, and agrees with rk4.

    The state was recorded on the tram wheel of that time (tread 1:40, root R14); on today's
    wheel (1:20, R10) it is not a state of the vehicle any more (the wheels start up to 0.1 mm
    into or above their rails), so the run is made on that wheel, given as a profile file."""
    import dataclasses
    from pathlib import Path

    from tramdyn.profiles import tram_wheel, write_csv_profile
    from tramdyn.scenarios.build import vehicle_tree
    from tramdyn.vehicle.model import build_vehicle

    start = np.loadtxt(Path(__file__).parents[1] / "data" / "stale_w_start.txt")
    wheel_file = tmp_path / "tram_wheel_1_40_r14.csv"
    write_csv_profile(tram_wheel(conicity=1 / 40, flange_root_radius=0.014), wheel_file)
    overrides = (
        "drive.mode=irw", "track.irregularity.level=none", "track.curve.radius=100",
        "speed=8.944", "duration=4", "vehicle.load=full", "drive.driver_torque=-863.1",
    )
    runs = {}
    for method in ("ros2", "ros2-adaptive", "rk4"):
        base = simulation("edcs", *overrides, f"solver.method={method}")
        tree = vehicle_tree("tram35")
        tree["profiles"]["wheel"] = str(wheel_file)
        sim = dataclasses.replace(base, vehicle=build_vehicle(tree, "full", "irw"),
                                  geometry=None)
        runs[method] = sim.run(initial_state=start)
        assert runs[method].attrs["status"] == "ok", method
    assert runs["rk4"].attrs["n_rechecks"] == 0
    for bogie, energy in results.bogie_energy(runs["rk4"]).items():
        assert results.bogie_energy(runs["ros2"])[bogie] == pytest.approx(energy, rel=0.01)
        assert results.bogie_energy(runs["ros2-adaptive"])[bogie] == pytest.approx(
            energy, rel=0.01
        )
