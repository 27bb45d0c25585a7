"""The speed-profile driver in the engine (module A): on a route with an S-curve, a lower limit
and a stop, through the drives (edcs) and applied directly (irw); the implicit speed row lets
the vehicle brake to rest, stand for the dwell and leave again without drifting."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario

# the start of the preset line: a tangent, an S-curve of 150 m radii (10 m between), a stop
ROUTE = ("[{tangent: 60}, {curve: {radius: 150, length: 40, direction: right, cant: 0.03, "
         "transition: 20}}, {tangent: 10}, {curve: {radius: 150, length: 40, direction: left, "
         "cant: 0.03, transition: 20}}, {tangent: 140}]")
PROFILE = ("{limits: [[0, 11.0], [55, 8.0], [235, 11.0]], acceleration: 0.9, deceleration: 0.9, "
           "jerk: 1.0, stops: [[300, 4.0]]}")
TOLERANCE = 0.05  # [m/s] actual speed above the limit in force


def run(mode):
    scenario = load_scenario("line", [
        "vehicle.name=module-a", f"drive.mode={mode}", f"track.route={ROUTE}",
        f"drive.speed_profile={PROFILE}", "speed=10.0", "duration=60",
        "track.irregularity.level=none", "solver.output_rate=200",
    ])
    sim = build_simulation(scenario)
    return sim, sim.run()


@pytest.fixture(scope="module", params=["edcs", "irw"])
def result(request):
    return run(request.param)


def test_runs_to_the_end_of_the_route(result):
    sim, data = result
    assert data.attrs["status"] == "ok"
    assert data.attrs["run_end"] == "route end"
    front = data["vehicle_position"].values[-1] + sim.front_axle_x
    assert front >= 360.0
    for name in ("speed_command", "speed_limit", "driver_torque", "route_curvature",
                 "route_heading", "stop_arrival_time"):
        assert name in data


def test_follows_the_limits_within_the_tolerance(result):
    sim, data = result
    speed = data["vehicle_speed"].values
    limit = data["speed_limit"].values
    command = data["speed_command"].values
    assert np.max(speed - limit) < TOLERANCE
    assert np.max(np.abs(speed - command)) < 0.15
    front = data["vehicle_position"].values + sim.front_axle_x
    in_curves = (front > 90.0) & (front < 230.0)
    assert np.all(np.abs(speed[in_curves] - 8.0) < TOLERANCE)  # the S-curve at its limit
    at_limit = np.searchsorted(front, 55.0)
    assert speed[at_limit] < 8.0 + TOLERANCE  # braked before the lower limit


def test_stops_for_the_dwell_without_drifting(result):
    sim, data = result
    t = data["time"].values
    arrival, departure = (float(data[name].values[0])
                          for name in ("stop_arrival_time", "stop_departure_time"))
    assert departure - arrival == pytest.approx(4.0, abs=0.01)
    standing = (t >= arrival) & (t <= departure)
    front = data["vehicle_position"].values[standing] + sim.front_axle_x
    assert np.all(np.abs(front - 300.0) < 0.3)
    assert np.abs(data["vehicle_speed"].values[standing]).max() < 0.02
    # standing still: the axles stay near the track centre (no jolt from a drifting state)
    lateral = np.abs(data["axle_lateral_displacement"].values[standing])
    assert lateral.max() < 0.005


def test_acceleration_stays_within_the_limits(result):
    sim, data = result
    # the last record is the final state, off the output grid
    t = data["time"].values[:-1]
    command = data["speed_command"].values[:-1]
    dt = t[1] - t[0]
    # the command: within the limits (the recorded samples are 1/200 s apart)
    rate = np.diff(command) / dt
    assert rate.max() <= 0.9 + 1e-6 and rate.min() >= -0.9 - 1e-6
    # jerk within its limit, except where the command comes to rest at the stop: there the
    # last few hundredths of a m/s² go at once (the release, decided once per step, ends a
    # little after the speed does)
    jump = np.abs(np.diff(rate))
    at_rest = command[2:] == 0.0
    assert jump[~at_rest].max() / dt <= 1.0 * (1 + 1e-6)
    assert jump[at_rest].max() < 0.03
    # the vehicle, over 0.5 s windows (the contact dynamics add fast ripple): within 10 %, or
    # 25 % with the electric shaft, whose trailing wheels slip at the adhesion limit when it
    # starts from rest (the vehicle then catches up with its command)
    speed = data["vehicle_speed"].values[:-1]
    window = int(round(0.5 / dt))
    smooth = (speed[window:] - speed[:-window]) / (t[window:] - t[:-window])
    margin = 1.25 if sim.drive.mode == "edcs" else 1.1
    assert smooth.max() < 0.9 * margin
    assert smooth.min() > -0.9 * margin
