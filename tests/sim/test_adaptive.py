"""The error-controlled integrators (tramdyn.sim.adaptive): orders of the embedded pairs, the
W-scale stability that sets the re-factorisation rule, error control, stops, records, EDCS."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario
from tramdyn.sim.adaptive import (
    L_OUTCOME,
    L_STEP,
    L_STOP,
    L_TIME,
    L_WORST,
    N_LOG,
    STOP_POSITION,
    embedded_tableau,
    w_scale_stability,
)
from tramdyn.sim.results import bogie_energy
from tramdyn.vehicle.model import DOF_ROLL, DOF_Z

# -- the tableaus, in plain numpy -------------------------------------------------------------


def _step(f, y, h, w, tableau):
    """One step of an embedded Rosenbrock-W pair (transformed variables, dense W):
    (solution, embedded solution)."""
    a, c, m, e = tableau[:4]
    gamma = tableau[5]
    matrix = np.eye(y.size) - gamma * h * w
    stages = []
    for i in range(m.size):
        point = y + sum(a[i, j] * stages[j] for j in range(i))
        rhs = gamma * h * f(point) + sum(c[i, j] * stages[j] for j in range(i))
        stages.append(np.linalg.solve(matrix, rhs))
    solution = y + sum(m[j] * stages[j] for j in range(m.size))
    return solution, solution - sum(e[j] * stages[j] for j in range(m.size))


def _oscillator(y):
    """A nonlinear, mildly stiff test problem (damped Duffing-like oscillator + a decay)."""
    return np.array([y[1], -4.0 * y[0] - 0.5 * y[1] - y[0] ** 3, -20.0 * (y[2] - np.sin(y[0]))])


def _jacobian(y):
    return np.array(
        [[0.0, 1.0, 0.0], [-4.0 - 3.0 * y[0] ** 2, -0.5, 0.0], [20.0 * np.cos(y[0]), 0.0, -20.0]]
    )


@pytest.mark.parametrize(("name", "order", "embedded"), [("ros2", 2, 1), ("ros34pw2", 3, 2)])
@pytest.mark.parametrize("w_kind", ["exact", "zero", "wrong"])
def test_embedded_pairs_keep_their_orders_for_any_w(name, order, embedded, w_kind):
    """Solution and embedded solution are W-methods: their global orders hold with the exact
    Jacobian, with W = 0 and with a deliberately wrong W."""
    tableau = embedded_tableau(name)
    assert tableau[6] == embedded
    wrong = np.random.default_rng(7).normal(scale=3.0, size=(3, 3))
    y0 = np.array([1.0, 0.0, 0.2])

    def solve(steps, which):
        y = y0.copy()
        h = 1.0 / steps
        for _ in range(steps):
            w = {"exact": _jacobian(y), "zero": np.zeros((3, 3)), "wrong": wrong}[w_kind]
            y = _step(_oscillator, y, h, w, tableau)[which]
        return y

    for which, expected in ((0, order), (1, embedded)):
        reference = solve(4096, 0)
        errors = [np.linalg.norm(solve(n, which) - reference) for n in (32, 64, 128)]
        observed = np.log2(errors[0] / errors[1]), np.log2(errors[1] / errors[2])
        assert min(observed) > expected - 0.3, (which, observed)
        assert max(observed) < expected + 0.7, (which, observed)


@pytest.mark.parametrize(("name", "local"), [("ros2", 2), ("ros34pw2", 3)])
def test_the_error_estimate_is_of_the_embedded_local_order(name, local):
    """|y - ŷ| of one step falls as h^(q+1), q the embedded order, also with a wrong W."""
    tableau = embedded_tableau(name)
    wrong = np.random.default_rng(3).normal(scale=3.0, size=(3, 3))
    y0 = np.array([1.0, 0.0, 0.2])
    estimates = []
    for h in (0.02, 0.01, 0.005):
        solution, embedded_solution = _step(_oscillator, y0, h, wrong, tableau)
        estimates.append(np.linalg.norm(solution - embedded_solution))
    observed = np.log2(estimates[0] / estimates[1]), np.log2(estimates[1] / estimates[2])
    assert min(observed) > local - 0.3, observed
    assert max(observed) < local + 0.5, observed


def test_steps_longer_than_the_factorised_one_are_unstable_for_ros2():
    """With W = (h_f / h) J, ROS2 stays stable for every h ≤ h_f (the steps shortened to a
    stop keep the matrices) and not for h = 1.25 h_f: a longer step re-factorises."""
    tableau = embedded_tableau("ros2")
    for scale in (1.0, 1.1, 1.5, 3.0, 10.0, 100.0):
        assert w_scale_stability(scale, tableau, points=60) <= 1.0 + 1e-9, scale
    assert w_scale_stability(0.8, tableau, points=60) > 1.2


# -- the engine ---------------------------------------------------------------------------------


def _scaled(sim, factor):
    """The simulation with every tolerance of its solver scaled by ``factor``."""
    s = sim.solver
    sim.solver = dataclasses.replace(
        s, rtol=s.rtol * factor, atol_positions=s.atol_positions * factor,
        atol_velocities=s.atol_velocities * factor, atol_spins=s.atol_spins * factor,
        atol_drive=s.atol_drive * factor,
        atol_axle_vertical_velocities=s.axle_vertical_velocity_tolerance * factor,
        atol_axle_roll_velocities=s.axle_roll_velocity_tolerance * factor,
        atol_currents=None if s.atol_currents is None else s.atol_currents * factor,
    )
    return sim


CURVE_ENTRY = ("vehicle.name=module-a", "track.irregularity.level=none", "duration=1.0")


@pytest.fixture(scope="module")
def curve_entry_reference():
    """module-a entering the 100 m curve of `edcs` (flange impact at 0.8 s): rk4 at 0.02 ms."""
    sim = build_simulation(
        load_scenario("edcs", [*CURVE_ENTRY, "solver.method=rk4", "solver.time_step=2e-5"])
    )
    return sim.run()


@pytest.mark.slow
@pytest.mark.parametrize("method", ["ros2-adaptive", "ros34pw2-adaptive"])
def test_tighter_tolerances_give_proportionally_smaller_errors(method, curve_entry_reference):
    """Ten times tighter tolerances: about ten times smaller frictional-energy error against
    the tight rk4 run (measured 6.3 for ros2, 7.3 for ros34pw2 with the currents' own atol;
    5.5 and 5.3 before it; 9.2 and 14 on the model before issue 16's data), and more steps."""
    reference = bogie_energy(curve_entry_reference)["B1"]
    errors, steps = [], []
    for factor in (1.0, 0.1):
        sim = _scaled(build_simulation(load_scenario("edcs", [*CURVE_ENTRY,
                                                               f"solver.method={method}"])), factor)
        data = sim.run()
        assert data.attrs["status"] == "ok"
        errors.append(abs(bogie_energy(data)["B1"] / reference - 1.0))
        steps.append(data.attrs["n_accepted"])
    assert 3.0 < errors[0] / errors[1] < 40.0, errors
    assert steps[1] > steps[0]


def test_steps_land_on_the_curvature_step_and_rejections_are_counted():
    """Every body's track frame passes the curve's start (no transition: the curvature steps)
    at the end of a step, and the rejected steps of the log are those of the attrs."""
    sim = build_simulation(load_scenario("edcs", list(CURVE_ENTRY)))
    sim.step_log = np.zeros((50000, N_LOG))
    data = sim.run()
    log = sim.step_log[: sim._step_log_count[0]]
    accepted = log[log[:, L_OUTCOME] == 0.0]
    assert data.attrs["n_accepted"] == len(accepted)
    assert data.attrs["n_rejected"] == int((log[:, L_OUTCOME] == 1.0).sum())
    assert data.attrs["n_rejected"] > 0  # the flange impact at curve entry
    assert data.attrs["min_step_s"] == pytest.approx(accepted[:, L_STEP].min())
    assert data.attrs["max_step_s"] == pytest.approx(accepted[:, L_STEP].max())
    curve_start = float(sim.layout.boundaries[1])
    ends = accepted[:, L_TIME] + accepted[:, L_STEP]
    landed = accepted[:, L_STOP] == STOP_POSITION + 1
    for x0 in np.unique(sim.vehicle.body_x0):
        crossing = (curve_start - x0 - sim.start) / sim.speed
        assert np.min(np.abs(ends[landed] - crossing)) < 1e-8, x0


def test_records_are_at_the_output_instants_and_do_not_steer_the_steps():
    """Dense output: the samples are at k / output_rate exactly, and doubling the output rate
    changes neither the steps nor the samples they share."""
    runs = {}
    for rate in (200.0, 400.0):
        sim = build_simulation(load_scenario("edcs", [*CURVE_ENTRY, f"solver.output_rate={rate}"]))
        runs[rate] = sim.run()
        time = runs[rate]["time"].values
        np.testing.assert_allclose(time, np.arange(time.size) / rate, rtol=0, atol=1e-12)
    coarse, fine = runs[200.0], runs[400.0]
    assert coarse.attrs["n_accepted"] == fine.attrs["n_accepted"]
    np.testing.assert_allclose(
        fine["lateral_force"].values[::2], coarse["lateral_force"].values, rtol=1e-9, atol=1e-6
    )


def test_edcs_switches_on_the_sample_grid_like_the_fixed_step():
    """module-a, `edcs`: the switch-off is an instant of the 0.5 ms sample grid, the one of the
    fixed 0.5 ms ros2 step (the switching is not smeared by the longer steps)."""
    times = {}
    for method in ("ros2-adaptive", "ros2"):
        sim = build_simulation(load_scenario("edcs", ["vehicle.name=module-a", "duration=1.6",
                                                      f"solver.method={method}"]))
        data = sim.run()
        times[method] = data["edcs_event_time"].values
    sample = 0.5e-3
    assert times["ros2-adaptive"].size == 1
    off = float(times["ros2-adaptive"][0])
    assert abs(off / sample - round(off / sample)) < 1e-6
    assert off == pytest.approx(float(times["ros2"][0]), abs=1.01 * sample)


def test_a_run_whose_step_collapses_stops_failed_and_keeps_its_samples():
    """Tolerances no step can meet: the step falls below solver.min_step, the run stops with
    status failed and the samples recorded so far."""
    sim = build_simulation(load_scenario("edcs", [*CURVE_ENTRY, "solver.rtol=1e-10",
                                                  "solver.atol.velocities=1e-14"]))
    sim.solver = dataclasses.replace(sim.solver, min_step=1e-6)
    data = sim.run()
    assert data.attrs["status"].startswith("failed: diverged (the error-controlled step")
    assert data.sizes["time"] >= 1


STOP_RUN = (
    "vehicle.name=module-a", "drive.mode=irw", "track.irregularity.level=none", "speed=5.0",
    "track.route=[{tangent: 120}]", "duration=14",
    "drive.speed_profile={limits: [[0, 5.0]], acceleration: 0.9, deceleration: 0.9, "
    "jerk: 1.0, stops: [[40, 1.0]]}",
)


@pytest.mark.slow
def test_the_speed_profile_driver_samples_on_its_grid_and_stops_as_with_the_fixed_step():
    """The speed-profile driver with error-controlled steps: a sampled controller every
    speed_profile.sample_time (0.5 ms) on which the steps end, with the stop (arrival,
    departure, position) of the fixed 0.5 ms ros2 run, its samples a step apart at most."""
    runs = {}
    for method in ("ros2-adaptive", "ros2"):
        sim = build_simulation(load_scenario("line", [*STOP_RUN, f"solver.method={method}"]))
        if method == "ros2-adaptive":
            sim.step_log = np.zeros((400000, N_LOG))
        runs[method] = (sim, sim.run())
    sim, data = runs["ros2-adaptive"]
    _, fixed = runs["ros2"]
    assert data.attrs["status"] == fixed.attrs["status"] == "ok"
    sample = data.attrs["driver_sample_time_s"]
    assert sample == pytest.approx(0.5e-3)
    log = sim.step_log[: sim._step_log_count[0]]
    assert sim._step_log_count[0] < sim.step_log.shape[0]
    accepted = log[log[:, L_OUTCOME] == 0.0]
    ends = accepted[:, L_TIME] + accepted[:, L_STEP]
    # every sample instant while moving is the end of a step (none is stepped over)
    arrival, departure = (float(data[name].values[0])
                          for name in ("stop_arrival_time", "stop_departure_time"))
    assert 10.0 < arrival < departure < 13.0  # the stop is reached (11.2 s) and left
    grid = np.arange(1, int(round(14.0 / sample))) * sample
    moving = grid[(grid < arrival - 0.1) | (grid > departure + 0.1)]
    nearest = np.abs(ends[np.searchsorted(ends, moving).clip(0, ends.size - 1)] - moving)
    assert nearest.max() < 1e-9
    # the stop as with the fixed step
    for name in ("stop_arrival_time", "stop_departure_time"):
        assert float(data[name].values[0]) == pytest.approx(float(fixed[name].values[0]),
                                                           abs=0.01)
    assert departure - arrival == pytest.approx(1.0, abs=2 * sample)
    front = (data["vehicle_position"].values + sim.front_axle_x)
    standing = (data["time"].values > arrival) & (data["time"].values < departure)
    fixed_front = fixed["vehicle_position"].values + sim.front_axle_x
    assert np.ptp(front[standing]) == 0.0  # the state is held while standing
    assert front[standing][0] == pytest.approx(
        fixed_front[(fixed["time"].values > arrival) & (fixed["time"].values < departure)][0],
        abs=0.01)


# -- the tolerance groups of the axles' vertical and roll velocities --------------------------

AXLE_GROUPS = ("axle_vertical_velocities", "axle_roll_velocities")


def _axle_velocity_states(sim, dof):
    """Indices of the axles' velocity states of coordinate ``dof``."""
    vehicle = sim.vehicle
    return 6 * vehicle.n_bodies + 6 * np.asarray(vehicle.axle_body) + dof


def _with_axle_atol(values, extra=()):
    overrides = [f"solver.atol.{g}={v}" for g, v in zip(AXLE_GROUPS, values, strict=True)]
    return build_simulation(load_scenario("edcs", [*CURVE_ENTRY, *overrides, *extra]))


def test_the_axle_vertical_and_roll_velocity_tolerances_sit_on_their_states_only():
    """Each group's atol is on the axles' vertical (roll) velocities and nowhere else; null
    gives them the body velocities' atol."""
    sim = _with_axle_atol((7e-3, 5e-4))
    plain = _with_axle_atol(("null", "null"))
    atol, rtol = sim.tolerance_arrays()
    atol_plain, rtol_plain = plain.tolerance_arrays()
    vertical, roll = _axle_velocity_states(sim, DOF_Z), _axle_velocity_states(sim, DOF_ROLL)
    assert vertical.size == roll.size == 2  # module-a: two axles
    assert np.all(atol[vertical] == 7e-3) and np.all(atol[roll] == 5e-4)
    assert np.all(atol_plain[vertical] == plain.solver.atol_velocities)
    assert np.all(atol_plain[roll] == plain.solver.atol_velocities)
    others = np.ones(atol.size, dtype=bool)
    others[vertical] = others[roll] = False
    np.testing.assert_array_equal(atol[others], atol_plain[others])
    np.testing.assert_array_equal(rtol, rtol_plain)


def _limiting_share(sim):
    """(accepted steps, share of the free accepted steps whose largest error ratio is an
    axle's vertical or roll velocity)."""
    sim.step_log = np.zeros((200000, N_LOG))
    data = sim.run()
    assert data.attrs["status"] == "ok"
    log = sim.step_log[: sim._step_log_count[0]]
    assert sim._step_log_count[0] < sim.step_log.shape[0]
    free = log[(log[:, L_OUTCOME] == 0.0) & (log[:, L_STOP] == 0.0)]
    group = np.concatenate(
        [_axle_velocity_states(sim, DOF_Z), _axle_velocity_states(sim, DOF_ROLL)]
    )
    share = float(np.isin(free[:, L_WORST].astype(int), group).mean())
    return int(data.attrs["n_accepted"]), share


def test_the_axle_velocity_groups_set_the_step_when_tight_and_free_it_when_loose():
    """module-a entering the curve (no irregularity): with the two groups tight (1e-5) their
    error estimates set the step (the largest error ratio of most free steps: measured 82 %;
    the spins and drive states most of the rest), loose (1e-2) they leave it to the other
    states (measured 0 %) and the run takes half the steps (1758 against 3643)."""
    tight_steps, tight_share = _limiting_share(_with_axle_atol((1e-5, 1e-5)))
    loose_steps, loose_share = _limiting_share(_with_axle_atol((1e-2, 1e-2)))
    assert tight_share > 0.7, tight_share
    assert loose_share < 0.05, loose_share
    assert loose_steps < 0.6 * tight_steps, (loose_steps, tight_steps)


# -- the error norm and the step-size controller -----------------------------------------------


def _settings(**controller):
    from tramdyn.sim.adaptive import CONTROLLER, CONTROLLER_SLOTS, N_SETTINGS

    settings = np.zeros(N_SETTINGS)
    for key, value in {**CONTROLLER, **controller}.items():
        settings[CONTROLLER_SLOTS[key]] = value
    return settings


def test_the_error_norm_is_the_largest_ratio_or_their_root_mean_square():
    """Ratios |error| / (atol + rtol max(|y_n|, |y_n+1|)) of 0.5, 2 and 1 (the third state's
    scale from y_n+1), and a state with atol inf (an energy) left out of both norms, also out
    of the RMS's count; a NaN there still makes the norm infinite."""
    from tramdyn.sim.adaptive import _error_norm

    error = np.array([0.5e-3, -2e-3, 3e-3, 1e6])
    state = np.array([0.0, 0.0, 1.0, 1.0])
    y_new = np.array([0.0, 0.0, -2.0, 1.0])
    atol = np.array([1e-3, 1e-3, 1e-3, np.inf])
    rtol = np.array([0.0, 0.0, 1e-3, 0.0])
    assert _error_norm(error, state, y_new, atol, rtol, 0.0) == pytest.approx((2.0, 1))
    norm, worst = _error_norm(error, state, y_new, atol, rtol, 1.0)
    assert norm == pytest.approx(np.sqrt((0.25 + 4.0 + 1.0) / 3.0)) and worst == 1
    error[3] = np.nan
    assert _error_norm(error, state, y_new, atol, rtol, 1.0)[0] == np.inf
    error[3], error[0] = 0.0, np.nan
    assert _error_norm(error, state, y_new, atol, rtol, 0.0)[0] == np.inf


def test_the_controller_is_the_classical_one_by_default_and_pi_when_asked():
    """I control: safety · norm^(−1/(q+1)) clipped to [shrink_min, growth]; PI (0.7, 0.4):
    the previous accepted step's norm enters as previous^(0.4/(q+1)), none after a rejection
    (previous 0)."""
    from tramdyn.sim.adaptive import _accepted_factor

    exponent = -0.5  # ROS2's order-1 estimate
    plain = _settings()
    assert _accepted_factor(0.25, 0.5, exponent, 2.0, plain) == pytest.approx(0.9 * 2.0)
    assert _accepted_factor(1e-6, 0.5, exponent, 2.0, plain) == 2.0  # clipped to the growth
    assert _accepted_factor(0.0, 0.5, exponent, 1.0, plain) == 1.0
    assert _accepted_factor(0.9, 0.5, exponent, 2.0, plain) == pytest.approx(0.9 / 0.9**0.5)
    pi = _settings(pi_current=0.7, pi_previous=0.4)
    assert _accepted_factor(0.5, 0.25, exponent, 2.0, pi) == pytest.approx(
        0.9 * 0.5 ** (-0.35) * 0.25 ** 0.2
    )
    assert _accepted_factor(0.5, 0.0, exponent, 2.0, pi) == pytest.approx(0.9 * 0.5 ** (-0.35))


def _decreases_after_accepted_steps(hold_shrink):
    """(share of the accepted free steps followed by a shorter attempt, factorisations) of
    module-a entering the curve, with CONTROLLER["hold_shrink"] at ``hold_shrink``."""
    from tramdyn.sim.adaptive import CONTROLLER

    saved = dict(CONTROLLER)
    CONTROLLER["hold_shrink"] = hold_shrink
    try:
        sim = build_simulation(load_scenario("edcs", list(CURVE_ENTRY)))
        sim.step_log = np.zeros((200000, N_LOG))
        data = sim.run()
    finally:
        CONTROLLER.clear()
        CONTROLLER.update(saved)
    assert data.attrs["status"] == "ok"
    log = sim.step_log[: sim._step_log_count[0]]
    before, after = log[:-1], log[1:]
    # an accepted step not shortened to a stop, followed by an attempt not shortened either
    free = (before[:, L_OUTCOME] == 0.0) & (before[:, L_STOP] == 0.0) & (after[:, L_STOP] == 0.0)
    shorter = after[free, L_STEP] < before[free, L_STEP] * (1.0 - 1e-12)
    return float(shorter.mean()), int(data.attrs["n_factorizations"])


def test_after_an_accepted_step_the_step_shrinks_only_on_a_rejection():
    """hold_shrink 0.9 (the default, = the safety factor): an accepted step is not followed by
    a shorter one (what remains are the halvings of a step before a near stop, not marked as
    landings: measured 0.11 %), and the run re-factorises less often (measured 531 against
    941); with the band off (1.0) the controller shortens after 24 % of the accepted steps."""
    held, held_factorisations = _decreases_after_accepted_steps(0.9)
    free, free_factorisations = _decreases_after_accepted_steps(1.0)
    assert held < 0.02, held
    assert free > 0.1, free
    assert held_factorisations < 0.8 * free_factorisations, (held_factorisations,
                                                              free_factorisations)


def test_the_position_column_is_in_w_by_default_and_lets_the_steps_grow_on_irregular_track():
    """``solver.position_column`` (default on) puts the forces' dependence on the vehicle
    position into W: on irregular tangent track (IRWs) ROS2's estimate then no longer carries
    the missing (∂f/∂s)·V term, so the run takes far fewer right-hand sides (here 1480 against
    4325, 2.9x; 2.4x on 10 s, seeds 1-10, bench/bench_tolerance_groups.py) at the same
    frictional energy (0.3 % apart). Renewed with the Jacobian only, not after each position
    stop, the column saves 1.8x (CONTROLLER position_refresh 0), which this check fails. Off, W
    is the former one: the attrs say so and the column is absent from the blocks."""
    base = ["drive.mode=irw", "duration=1.0"]
    runs = {}
    for on in (True, False):
        sim = build_simulation(load_scenario(
            "tangent", [*base, f"solver.position_column={'true' if on else 'false'}"]))
        data = sim.run()
        assert data.attrs["status"] == "ok"
        assert data.attrs["position_column"] == int(on)
        assert (sim._adaptive_arguments().blocks[25][0] >= 0) == on
        runs[on] = data
    assert load_scenario("tangent", base).solver.position_column  # the default
    on, off = runs[True].attrs, runs[False].attrs
    assert on["n_rhs"] < off["n_rhs"] / 2.3, (on["n_rhs"], off["n_rhs"])
    energy_on, energy_off = bogie_energy(runs[True]), bogie_energy(runs[False])
    for bogie, value in energy_off.items():
        assert energy_on[bogie] == pytest.approx(value, rel=0.02), bogie


# -- the motor currents' tolerance -------------------------------------------------------------


def _current_states(sim):
    """Indices of every wheel's i_d and i_q states."""
    from tramdyn.drive.dcs import I_D, I_Q, WHEEL_STATES

    offsets = sim.index_drive + WHEEL_STATES * np.arange(sim.drive_layout.n_wheels)
    return offsets + I_D, offsets + I_Q


def test_the_currents_tolerance_sits_on_the_currents_only():
    """solver.atol.currents [A] is on every motor's i_d and i_q and nowhere else; null gives
    them the drive group's atol times the base current (the former default)."""
    sim = build_simulation(load_scenario("edcs", [*CURVE_ENTRY, "solver.atol.currents=2.5"]))
    plain = build_simulation(load_scenario("edcs", [*CURVE_ENTRY, "solver.atol.currents=null"]))
    atol, rtol = sim.tolerance_arrays()
    atol_plain, rtol_plain = plain.tolerance_arrays()
    i_d, i_q = _current_states(sim)
    assert i_d.size == i_q.size == 4  # module-a: four hub motors
    assert np.all(atol[i_d] == 2.5) and np.all(atol[i_q] == 2.5)
    base_current = float(plain.drive.drive_parameters().dcs.base_current.value)
    assert np.all(atol_plain[i_q] == pytest.approx(plain.solver.atol_drive * base_current))
    others = np.ones(atol.size, dtype=bool)
    others[i_d] = others[i_q] = False
    np.testing.assert_array_equal(atol[others], atol_plain[others])
    np.testing.assert_array_equal(rtol, rtol_plain)


def test_the_currents_tolerance_frees_the_steps_on_irregular_tangent():
    """With the ESCS on irregular tangent track the q currents' former atol (0.135 A) set the
    steps; the default 1.76 A (the spins' atol through the ESCS gain) takes fewer right-hand
    sides at the same frictional energy (module-a, 2 s: 6197 against 4143 right-hand sides,
    B1's energy 0.034 % apart)."""
    runs = {}
    for value in ("null", "1.76"):
        sim = build_simulation(load_scenario("edcs", [
            "vehicle.name=module-a", "track.curve=null", "duration=2.0",
            f"solver.atol.currents={value}"]))
        runs[value] = sim.run()
    tight, default = runs["null"], runs["1.76"]
    assert tight.attrs["status"] == default.attrs["status"] == "ok"
    assert default.attrs["atol_currents"] == 1.76
    assert default.attrs["n_rhs"] < 0.9 * tight.attrs["n_rhs"]
    energy_tight, energy = bogie_energy(tight)["B1"], bogie_energy(default)["B1"]
    assert energy == pytest.approx(energy_tight, rel=5e-3)
