"""Drives and control layers in the coupled model: ESCS as an electric shaft, EDCS switching on
the paper's cases (Barbera et al. 2014, sections 4-5)."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario


def run(preset: str, *overrides: str):
    data = build_simulation(load_scenario(preset, list(overrides))).run()
    assert data.attrs["status"] == "ok"
    return data


def bogie_wheels(data, bogie: str = "B1") -> list[str]:
    return [w for w in data["wheel"].values if str(w).startswith(bogie + "A")]


def events(data, bogie: str = "B1") -> list[tuple[float, str]]:
    return [
        (float(t), str(k))
        for t, b, k in zip(
            data["edcs_event_time"].values, data["edcs_event_bogie"].values,
            data["edcs_event_kind"].values, strict=True,
        )
        if str(b) == bogie
    ]


def curve_interval(data, axle: str) -> tuple[float, float]:
    """First and last recorded time with the axle in the curve."""
    inside = data["time"].values[data["axle_curvature"].sel(axle=axle).values != 0.0]
    return float(inside[0]), float(inside[-1])


@pytest.mark.slow
def test_edcs_switches_off_at_curve_entry_and_on_after_exit():
    data = run("edcs")
    entry, exit_ = curve_interval(data, "B1A2")
    switches = events(data)
    assert [kind for _, kind in switches] == ["off", "on"]
    off, on = switches[0][0], switches[1][0]
    # off: the 0.5 s hold after the trailing axle's references saturate; they do so as the
    # leading axle yaws the bogie into the curve, just before the trailing axle reaches it
    assert entry + 0.3 <= off <= entry + 0.9
    # on: after the trailing axle has left the curve, once the 2 s average has settled
    assert exit_ < on < exit_ + 3.0
    shaft = data["shaft_active"].sel(bogie="B1")
    t = data["time"]
    assert float(shaft.where(t < entry, drop=True).min()) == 1.0
    assert float(shaft.where(t > on + 0.2, drop=True).min()) == 1.0
    assert float(shaft.where((t > off + 0.2) & (t < exit_), drop=True).max()) == 0.0


@pytest.mark.slow
def test_edcs_energy_at_full_load_is_that_of_irw_and_below_solid_axles():
    energy = {}
    for mode in ("edcs", "solid", "irw"):
        data = run("edcs", "vehicle.load=full", f"drive.mode={mode}")
        energy[mode] = float(data["frictional_energy"].sel(wheel=bogie_wheels(data)).sum())
    assert energy["edcs"] < 0.85 * energy["solid"]
    assert energy["edcs"] == pytest.approx(energy["irw"], rel=0.10)


@pytest.mark.slow
def test_edcs_switches_once_each_way_with_braking_and_traction():
    data = run("edcs-braking")
    assert [kind for _, kind in events(data)] == ["off", "on"]
    speed = data["vehicle_speed"].values
    assert speed.min() < 0.8 * speed[0]  # it did brake
    motor = data["torque_motor"].sel(wheel=bogie_wheels(data))
    braking = motor.sel(time=slice(2.0, 4.0)).mean()
    assert float(braking) < -500.0  # the driver's braking reached the wheels


@pytest.mark.slow
def test_escs_bogie_behaves_like_solid_axles_on_tangent_track():
    results = {}
    for mode in ("escs", "solid"):
        data = run("tangent", f"drive.mode={mode}")
        wheels = bogie_wheels(data)
        # the 99th percentile of each wheel's lateral force, not its single largest impact
        # peak (ros2 at 0.5 ms is within ±20 % on those, docs/model.md; with the wheels'
        # yaw inertia in the axles, issue 15, one B1 wheel's peak differed by 11.8 %, its
        # 99th percentile by 0.3 %)
        results[mode] = (
            float(data["frictional_energy"].sel(wheel=wheels).sum()),
            np.percentile(np.abs(data["lateral_force"].sel(wheel=wheels)).values, 99, axis=0),
        )
    (energy_escs, peaks_escs), (energy_solid, peaks_solid) = results["escs"], results["solid"]
    assert energy_escs == pytest.approx(energy_solid, rel=0.10)
    np.testing.assert_allclose(peaks_escs, peaks_solid, rtol=0.10)


@pytest.mark.slow
def test_every_bogie_switches_in_time_in_a_slow_sharp_curve():
    """Issue 18: R 25 m at 3.5 m/s (0.5 m/s^2), tare, ERRI high. With the reference torques as
    the EDCS's signal (drive limit 2050 N m) B1 switched off 5.7 s after its trailing axle
    entered and B4 never (main at 73af0a7: the trailing references of B1 needed only 3.3-3.9
    kN m of difference, unsaturated, below 4000 N m). The ESCS's request switches every bogie
    off within 1.5 s of its trailing axle's entry and on within 3.5 s of its exit."""
    from tramdyn.sweep.metrics import edcs_timing

    data = run("edcs", "track.curve.radius=25", "speed=3.536", "duration=32")
    values = edcs_timing(data)
    for bogie in ("B1", "B2", "B3", "B4"):
        assert values[f"edcs_pass_{bogie}"] == 1.0, (bogie, values)
        assert values[f"edcs_off_after_entry_{bogie}"] < 1.5


def test_entrance_saturates_the_trailing_axle_references():
    """Fig. 8: with the shaft on at curve entrance the trailing axle's references saturate at
    the drive's limit, and the difference of the torques the ESCS requires (the EDCS's signal,
    before the limit) exceeds the 4000 N m threshold; the leading axle's stay small."""
    from tramdyn.drive.parameters import load_drive

    limit = load_drive().motor.torque_limit.value
    data = run("entrance", "vehicle.name=module-a", "duration=3.0")
    reference = data["torque_reference"]
    trailing = reference.sel(wheel="B1A2R") - reference.sel(wheel="B1A2L")
    assert float(np.abs(trailing).max()) == pytest.approx(2.0 * limit)
    request = data["torque_request"]
    trailing_request = request.sel(wheel="B1A2R") - request.sel(wheel="B1A2L")
    assert float(np.abs(trailing_request).max()) > 4000.0
    # with the shaft fully on and no driver torque the requests are the references until
    # the limit
    unsaturated = np.abs(reference).values < limit
    np.testing.assert_allclose(request.values[unsaturated], reference.values[unsaturated],
                               atol=1e-6)
    leading = reference.sel(wheel=["B1A1L", "B1A1R"])
    # 99th percentile: the leading axle's flange impact at the curve entry gives one spike of
    # 10 ms (to the drive's limit with the wheels' yaw inertia in the axles, issue 15),
    # otherwise its references stay below 1000 N m
    small = float(np.percentile(np.abs(leading).values, 99))
    assert small < 0.5 * float(np.abs(trailing_request).max())


@pytest.mark.slow
def test_shafts_ramping_on_and_off_at_once_keep_the_step_consistent():
    """One bogie's shaft switching on while another's switches off, at the same rate: the
    sum of the authorities then stays constant, and the engine used to take that for "no
    change" (k1 from the old authorities, and a W renewed on such a step differenced against
    it: the drive currents blew up within a step; the `line`, tram35 edcs, seeds 5 and 10,
    stopped at t = 146.5 s as a "derailment"). A 15 m curve of 100 m radius is as long as
    puts B1's switch-on on B4's switch-off; 1 s ramps (the paper's 0.1 s made longer) make
    them overlap for 0.9 s. Before the fix ros2 failed at 4.71 s; now it runs and agrees
    with rk4, which needs no W."""
    overrides = (
        "track.curve=null",
        "track.route=[{tangent: 10}, {curve: {radius: 100, length: 15}}, {tangent: 80}]",
        "track.irregularity.level=none", "vehicle.load=full", "duration=6",
        "drive.edcs.switch_on_time=1.0", "drive.edcs.switch_off_time=1.0",
    )
    runs = {method: run("edcs", *overrides, f"solver.method={method}")
            for method in ("ros2", "rk4")}
    data = runs["ros2"]
    assert data.attrs["n_rechecks"] == 0
    # the case: B1 ramping on while B4 ramps off, over many steps
    change = data["shaft_active"].diff("time")
    opposite = (change.sel(bogie="B1") > 0) & (change.sel(bogie="B4") < 0)
    assert int(opposite.sum()) > 100
    assert [kind for _, kind in events(data, "B1")] == ["off", "on"]
    for bogie in ("B1", "B2", "B3", "B4"):
        wheels = bogie_wheels(data, bogie)
        assert float(data["frictional_energy"].sel(wheel=wheels).sum()) == pytest.approx(
            float(runs["rk4"]["frictional_energy"].sel(wheel=wheels).sum()), rel=0.01
        ), bogie
