"""Metrics on a hand-made Dataset whose answers are known by construction."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from tramdyn.sweep.metrics import METRICS, compute_metrics

AXLES = ["B1A1", "B1A2", "B2A1", "B2A2"]
WHEELS = [a + side for a in AXLES for side in "LR"]
CURVE = {"B1A1": (1.0, 3.0), "B1A2": (1.2, 3.2), "B2A1": (1.5, 3.5), "B2A2": (1.7, 3.7)}


def _dataset(direction: float = 1.0) -> xr.Dataset:
    time = np.round(np.arange(0.0, 4.0 + 1e-9, 0.01), 10)
    curvature = np.zeros((time.size, len(AXLES)))
    for j, axle in enumerate(AXLES):
        start, end = CURVE[axle]
        curvature[(time >= start - 1e-9) & (time <= end + 1e-9), j] = direction * 0.01
    lateral = np.zeros((time.size, len(WHEELS)))
    outer = WHEELS.index("B1A1R" if direction > 0 else "B1A1L")
    lateral[:, outer] = 1000.0 * time  # |Y| grows linearly: peak 4000 N at 4 s
    lateral[:, WHEELS.index("B2A1L")] = -9000.0  # not the front outer wheel: ignored
    quotient = np.zeros_like(lateral)
    quotient[200, 3] = -0.7
    quotient[100, 6] = 0.5
    speed = np.full_like(lateral, 30.0)
    speed[:, WHEELS.index("B1A2L")] += 0.2 * np.sin(time)  # max |L - R| = 0.2 sin(1.57..)
    torque = np.zeros_like(lateral)
    torque[50, WHEELS.index("B2A2R")] = 3000.0
    torque[50, WHEELS.index("B2A2L")] = -1000.0
    torque[60, WHEELS.index("B2A1R")] = 9000.0  # leading axle: ignored
    return xr.Dataset(
        {
            "lateral_force": (("time", "wheel"), lateral),
            "derailment_quotient": (("time", "wheel"), quotient),
            "wheel_speed": (("time", "wheel"), speed),
            "torque_reference": (("time", "wheel"), torque),
            "frictional_energy": (("wheel",), np.arange(1.0, 9.0) * 100.0),
            "electrical_energy": (("wheel",), np.arange(1.0, 9.0) * 1000.0),
            "copper_loss_energy": (("wheel",), np.full(8, 50.0)),
            # 10, 20, ... 80 W on the wheels in order; B1's four: 100 W
            "frictional_power": (("time", "wheel"), np.tile(np.arange(1.0, 9.0) * 10.0,
                                                           (time.size, 1))),
            "axle_curvature": (("time", "axle"), curvature),
            "edcs_event_time": (("event",), np.array([1.3, 1.9, 3.5, 3.6])),
            "edcs_event_bogie": (("event",), np.array(["B1", "B2", "B1", "B2"])),
            "edcs_event_kind": (("event",), np.array(["off", "off", "on", "on"])),
        },
        coords={"time": time, "wheel": WHEELS, "axle": AXLES, "bogie": ["B1", "B2"]},
    )


def test_every_metric_against_its_construction():
    data = _dataset()
    values = compute_metrics(data, list(METRICS))
    assert values["frictional_energy_B1"] == pytest.approx(100 + 200 + 300 + 400)
    assert values["frictional_energy_B2"] == pytest.approx(500 + 600 + 700 + 800)
    assert values["electrical_energy_B1"] == pytest.approx(1000 + 2000 + 3000 + 4000)
    assert values["electrical_energy_B2"] == pytest.approx(5000 + 6000 + 7000 + 8000)
    assert values["copper_loss_energy_B2"] == pytest.approx(200.0)
    assert values["lateral_force_peak"] == pytest.approx(4000.0)
    # second half of the leading axle's curve time, 2.0..3.0 s: mean of 1000 t is 2500 N
    assert values["lateral_force_steady"] == pytest.approx(2500.0, rel=1e-9)
    assert values["edcs_off_delay_B1"] == pytest.approx(0.3)
    assert values["edcs_off_delay_B2"] == pytest.approx(0.4)
    assert values["edcs_on_delay_B1"] == pytest.approx(0.3)
    assert math.isnan(values["edcs_on_delay_B2"])  # switched on before its trailing axle left
    assert values["edcs_switch_count"] == 4
    assert values["max_derailment_quotient"] == pytest.approx(0.7)
    assert values["torque_reference_difference_max_B1"] == 0.0
    assert values["torque_reference_difference_max_B2"] == pytest.approx(4000.0)
    reference = np.max(np.abs(0.2 * np.sin(data["time"].values)))
    assert values["wheel_speed_difference_max_B1"] == pytest.approx(reference)
    assert values["wheel_speed_difference_max_B2"] == 0.0
    # the reproduction's steady state: means over the last 2 s (2..4 s: 1000 t -> 3000 N)
    assert values["steady_front_outer_lateral_force"] == pytest.approx(3000.0, rel=1e-9)
    assert values["steady_frictional_power_B1"] == pytest.approx(100.0)


def test_right_curve_takes_the_left_wheel_as_outer():
    values = compute_metrics(_dataset(direction=-1.0), ["lateral_force_peak"])
    assert values["lateral_force_peak"] == pytest.approx(4000.0)


def test_electrical_energy_is_nan_without_motors():
    data = _dataset().drop_vars(["electrical_energy", "copper_loss_energy"])
    values = compute_metrics(data, ["electrical_energy"])
    assert set(values) == {f"{v}_{b}" for v in ("electrical_energy", "copper_loss_energy")
                           for b in ("B1", "B2")}
    assert all(math.isnan(v) for v in values.values())


def test_tangent_track_gives_nan_for_curve_metrics():
    data = _dataset()
    data["axle_curvature"][:] = 0.0
    values = compute_metrics(data, ["lateral_force_steady", "edcs_off_delay", "edcs_on_delay"])
    assert all(math.isnan(v) for v in values.values())


@pytest.mark.slow
def test_metrics_of_a_real_run():
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario

    spec = load_scenario("edcs", ["vehicle.name=module-a", "duration=2"])
    data = build_simulation(spec).run()
    values = compute_metrics(data, list(METRICS))
    energy = float(data["frictional_energy"].sum())
    assert values["frictional_energy_B1"] == pytest.approx(energy)
    assert values["electrical_energy_B1"] == pytest.approx(float(data["electrical_energy"].sum()))
    # the curve starts at 0.7 s (7 m at 10 m/s): the EDCS switches off after that
    assert values["edcs_off_delay_B1"] > 0.0
    assert values["edcs_switch_count"] >= 1
    front_outer = float(np.abs(data["lateral_force"].sel(wheel="B1A1R")).max())
    assert values["lateral_force_peak"] == pytest.approx(front_outer)


# ----------------------------------------------------------------------------------------------
# edcs_timing: each bogie's switching against the envelope's targets (issue 18)
# ----------------------------------------------------------------------------------------------
STEP = 0.01


def _timing_dataset(curves: dict[str, list[tuple[float, float, float]]],
                    events: list[tuple[float, str, str]], duration: float = 20.0,
                    request: np.ndarray | None = None) -> xr.Dataset:
    """Two bogies; ``curves``: per axle, (start, end, curvature) stretches; ``events``:
    (time, bogie, kind)."""
    time = np.round(np.arange(0.0, duration + 1e-9, STEP), 10)
    curvature = np.zeros((time.size, len(AXLES)))
    for j, axle in enumerate(AXLES):
        for start, end, kappa in curves.get(axle, []):
            curvature[(time >= start - 1e-9) & (time <= end + 1e-9), j] = kappa
    variables = {
        "axle_curvature": (("time", "axle"), curvature),
        "edcs_event_time": (("event",), np.array([e[0] for e in events], dtype=float)),
        "edcs_event_bogie": (("event",), np.array([e[1] for e in events], dtype=str)),
        "edcs_event_kind": (("event",), np.array([e[2] for e in events], dtype=str)),
        "torque_reference": (("time", "wheel"), np.zeros((time.size, len(WHEELS)))),
    }
    if request is not None:
        variables["torque_request"] = (("time", "wheel"), request)
    return xr.Dataset(variables,
                      coords={"time": time, "wheel": WHEELS, "axle": AXLES, "bogie": ["B1", "B2"]})


def _one_curve(kappa: float = 0.01, start: float = 2.0, length: float = 8.0) -> dict:
    """Each bogie's leading axle 0.2 s before its trailing one; B2 1 s behind B1."""
    out = {}
    for b, delay in (("B1", 0.0), ("B2", 1.0)):
        out[f"{b}A1"] = [(start + delay, start + delay + length, kappa)]
        out[f"{b}A2"] = [(start + delay + 0.2, start + delay + 0.2 + length, kappa)]
    return out


def test_edcs_timing_of_a_sharp_curve_against_its_construction():
    # B1: trailing axle on the curve 2.2 - 10.2 s; B2: 3.2 - 11.2 s
    data = _timing_dataset(_one_curve(), [(3.2, "B1", "off"), (12.2, "B1", "on"),
                                          (5.0, "B2", "off"), (12.5, "B2", "on")])
    values = compute_metrics(data, ["edcs_timing"])
    assert values["edcs_off_after_entry_B1"] == pytest.approx(1.0)
    assert values["edcs_on_after_exit_B1"] == pytest.approx(2.0)
    assert values["edcs_pass_B1"] == 1.0
    assert values["edcs_off_after_entry_B2"] == pytest.approx(1.8)  # later than 1.5 s
    assert values["edcs_pass_B2"] == 0.0
    assert values["edcs_pass"] == 0.0
    assert values["edcs_events_B1"] == 2.0 and values["edcs_tangent_events_B2"] == 0.0


@pytest.mark.parametrize("off_delay, on_delay, passes", [
    (1.5, 3.5, True),                       # at the allowances: pass
    (1.5 + STEP, 2.0, False),               # one sample late off
    (1.0, 3.5 + STEP, False),               # one sample late on
    (-0.2, 2.0, True),                      # off as the leading axle enters: allowed
    (-0.2 - STEP, 2.0, False),              # before the bogie reached the curve: tangent
    (1.0, 0.0, False),                      # on before the trailing axle left
])
def test_edcs_timing_allowances_hold_to_one_sample(off_delay, on_delay, passes):
    entry, exit_time = 2.2, 10.2  # B1's trailing axle
    data = _timing_dataset(_one_curve(), [(entry + off_delay, "B1", "off"),
                                          (exit_time + on_delay, "B1", "on")])
    values = compute_metrics(data, ["edcs_timing"])
    assert values["edcs_pass_B1"] == (1.0 if passes else 0.0)
    assert values["edcs_pass_B2"] == 0.0  # B2 never switched in its sharp curve


def test_edcs_timing_mild_curves_allow_no_switching_or_one_clean_pair():
    mild = _one_curve(kappa=1.0 / 300.0)
    none = compute_metrics(_timing_dataset(mild, []), ["edcs_timing"])
    assert none["edcs_pass"] == 1.0
    assert math.isnan(none["edcs_off_after_entry_B1"])
    pair = _timing_dataset(mild, [(4.0, "B1", "off"), (12.0, "B1", "on")])
    assert compute_metrics(pair, ["edcs_timing"])["edcs_pass_B1"] == 1.0
    chatter = _timing_dataset(mild, [(4.0, "B1", "off"), (6.0, "B1", "on"),
                                     (7.0, "B1", "off"), (12.0, "B1", "on")])
    assert compute_metrics(chatter, ["edcs_timing"])["edcs_pass_B1"] == 0.0
    # the boundary: R 100 m is sharp (must switch), R 200 m mild
    assert compute_metrics(_timing_dataset(_one_curve(0.01), []), ["edcs_timing"])[
        "edcs_pass"] == 0.0
    assert compute_metrics(_timing_dataset(_one_curve(0.005), []), ["edcs_timing"])[
        "edcs_pass"] == 1.0


def test_edcs_timing_tangent_events_fail():
    tangent = compute_metrics(_timing_dataset({}, []), ["edcs_timing"])
    assert tangent["edcs_pass"] == 1.0 and tangent["edcs_events_B1"] == 0.0
    switched = compute_metrics(_timing_dataset({}, [(5.0, "B2", "off")]), ["edcs_timing"])
    assert switched["edcs_tangent_events_B2"] == 1.0
    assert switched["edcs_pass_B2"] == 0.0 and switched["edcs_pass_B1"] == 1.0


def _reverse_curve(gap: float) -> dict:
    """B1 only: two sharp curves of 4 s (left, then right) ``gap`` s apart at the trailing
    axle; B2 on tangent."""
    lead = [(2.0, 6.0, 0.02), (6.0 + gap, 10.0 + gap, -0.02)]
    trail = [(2.2, 6.2, 0.02), (6.2 + gap, 10.2 + gap, -0.02)]
    return {"B1A1": lead, "B1A2": trail}


def test_edcs_timing_reverse_curve_one_pair_or_one_per_curve():
    short = _reverse_curve(gap=1.0)  # 1 s of tangent: one group
    one_pair = compute_metrics(_timing_dataset(short, [(2.5, "B1", "off"), (13.0, "B1", "on")]),
                               ["edcs_timing"])
    assert one_pair["edcs_pass_B1"] == 1.0 and one_pair["edcs_strict_pass_B1"] == 1.0
    assert one_pair["edcs_on_after_exit_B1"] == pytest.approx(13.0 - 11.2)
    # one clean pair per curve of the group: also clean
    per_curve = compute_metrics(
        _timing_dataset(short, [(2.5, "B1", "off"), (6.9, "B1", "on"), (7.5, "B1", "off"),
                                (13.0, "B1", "on")]), ["edcs_timing"])
    assert per_curve["edcs_pass_B1"] == 1.0
    assert per_curve["edcs_strict_pass_B1"] == 0.0  # strict: stays off across the tangent
    # on in the gap but never off again in the second curve: not clean
    late = _timing_dataset(short, [(2.5, "B1", "off"), (6.9, "B1", "on")])
    assert compute_metrics(late, ["edcs_timing"])["edcs_pass_B1"] == 0.0
    # a long gap (5 s): two groups, each needs its own pair
    long = _reverse_curve(gap=5.0)
    one = _timing_dataset(long, [(2.5, "B1", "off"), (17.0, "B1", "on")])
    assert compute_metrics(one, ["edcs_timing"])["edcs_pass_B1"] == 0.0
    two = compute_metrics(_timing_dataset(long, [(2.5, "B1", "off"), (8.0, "B1", "on"),
                                                 (11.5, "B1", "off"), (17.0, "B1", "on")]),
                          ["edcs_timing"])
    assert two["edcs_pass_B1"] == 1.0 and two["edcs_strict_pass_B1"] == 1.0


def test_edcs_switching_by_curve_rows_per_bogie_and_group():
    from tramdyn.sweep.metrics import edcs_switching_by_curve

    long = _reverse_curve(gap=5.0)  # two groups for B1, none for B2
    data = _timing_dataset(long, [(2.5, "B1", "off"), (8.0, "B1", "on"), (11.5, "B1", "off"),
                                  (17.0, "B1", "on"), (4.0, "B2", "off")])
    rows, tangent = edcs_switching_by_curve(data)
    assert [(r["bogie"], r["group"]) for r in rows] == [("B1", 0), ("B1", 1)]
    first, second = rows
    assert first["entry"] == pytest.approx(2.2) and first["exit"] == pytest.approx(6.2)
    assert first["radius"] == pytest.approx(50.0) and first["sharp"] and first["curves"] == 1
    assert first["off_after_entry"] == pytest.approx(0.3)
    assert first["on_after_exit"] == pytest.approx(1.8)
    assert second["off_after_entry"] == pytest.approx(11.5 - 11.2)
    assert second["on_after_exit"] == pytest.approx(17.0 - 15.2)
    assert first["passed"] and second["passed"] and second["strict"]
    assert [k for _, k in first["events"]] == ["off", "on"]
    assert tangent == {"B1": 0, "B2": 1}


def test_sustained_difference_takes_the_request_where_recorded():
    """The EDCS watches the request: with ``torque_request`` in the file the sustained
    difference is the request's, the reference's otherwise."""
    request = np.zeros((int(round(20.0 / STEP)) + 1, len(WHEELS)))
    request[100:200, WHEELS.index("B1A2R")] = 3000.0  # 1 s at 3000 N m
    data = _timing_dataset({}, [], request=request)
    with_request = compute_metrics(data, ["torque_difference_sustained",
                                          "trailing_torque_difference_max"])
    assert with_request["torque_difference_sustained_B1"] == pytest.approx(3000.0)
    assert with_request["torque_request_difference_max_B1"] == pytest.approx(3000.0)
    assert with_request["torque_reference_difference_max_B1"] == 0.0
    older = compute_metrics(data.drop_vars("torque_request"), ["torque_difference_sustained"])
    assert older["torque_difference_sustained_B1"] == 0.0
