"""tramdyn.analysis.report: the per-segment table against a synthetic run with known answers.

The synthetic run: two bogies of two axles, constant 10 m/s along a route tangent 100 m –
transition 20 m – curve R 100 m, 50 m – transition 20 m – tangent 110 m, each wheel with its
own frictional power on the curve and off it, a traction – coasting – braking torque. The
expected energies are closed forms (power × time on the segment) and, for every column, a
naive per-sample loop.
"""

from __future__ import annotations

import json
import math
import types

import numpy as np
import pytest
import xarray as xr

from tramdyn.analysis import report, report_page
from tramdyn.errors import InputError
from tramdyn.sim.results import _add_route
from tramdyn.track.route import route_from_items

SPEED = 10.0  # [m/s]
RADIUS_WHEEL = 0.3  # [m]
DT = 0.01  # [s]
OFFSETS = {"B1A1": 1.0, "B1A2": -1.0, "B2A1": -9.0, "B2A2": -11.0}  # [m] from the reference
WHEELS = [axle + side for axle in OFFSETS for side in "LR"]
CURVE = (120.0, 170.0)
TANGENT_POWER = 10.0 * np.arange(1, 9)  # [W] per wheel, off the curve
CURVE_POWER = 1000.0 * np.arange(1, 9)  # [W] per wheel, on the curve
ROUTE = [
    {"tangent": 100.0},
    {"curve": {"radius": 100.0, "length": 50.0, "direction": "left", "cant": 0.0,
               "transition": 20.0}},
    {"tangent": 110.0},
]


def torque_of(t):
    """Traction 100 N m for 10 s, coasting, braking −50 N m from 20 s."""
    return np.where(t < 10.0, 100.0, np.where(t < 20.0, 0.0, -50.0))


def synthetic(duration: float = 30.0, electrical: bool = False) -> xr.Dataset:
    t = np.arange(0.0, duration + 0.5 * DT, DT)
    position = -1.0 + SPEED * t  # the leading axle (offset +1 m) starts at s = 0
    offsets = np.array(list(OFFSETS.values()))
    wheel_s = (position[:, None] + offsets[None, :])[:, np.repeat(np.arange(4), 2)]
    on_curve = (wheel_s >= CURVE[0]) & (wheel_s <= CURVE[1])
    power = np.where(on_curve, CURVE_POWER, TANGENT_POWER)
    yq = np.full(power.shape, 0.1)
    spike = int(np.argmin(np.abs(wheel_s[:, WHEELS.index("B2A1R")] - 150.0)))
    yq[spike, WHEELS.index("B2A1R")] = 0.9
    torque = np.repeat(torque_of(t)[:, None], 8, axis=1)
    omega = np.full(power.shape, SPEED / RADIUS_WHEEL)
    dims = ("time", "wheel")
    data = xr.Dataset(
        {
            "frictional_power": (dims, power, {"units": "W"}),
            "frictional_energy": (("wheel",), np.trapezoid(power, t, axis=0), {"units": "J"}),
            "wear_number": (dims, power / SPEED, {"units": "N"}),
            "derailment_quotient": (dims, yq, {"units": "1"}),
            "torque_motor": (dims, torque, {"units": "N m"}),
            "wheel_speed": (dims, omega, {"units": "rad/s"}),
            "lateral_force": (dims, np.zeros(power.shape), {"units": "N"}),
            "vertical_force": (dims, np.full(power.shape, 3e4), {"units": "N"}),
            "shaft_active": (("time", "bogie"), np.ones((t.size, 2)), {"units": "1"}),
            "vehicle_speed": (("time",), np.full(t.size, SPEED), {"units": "m/s"}),
            "vehicle_position": (("time",), position, {"units": "m"}),
            "edcs_event_time": (("event",), np.array([12.2, 18.0, 5.0])),
            "edcs_event_bogie": (("event",), np.array(["B1", "B1", "B2"])),
            "edcs_event_kind": (("event",), np.array(["off", "on", "off"])),
        },
        coords={
            "time": t, "wheel": WHEELS, "axle": list(OFFSETS),
            "axle_offset": ("axle", offsets), "bogie": ["B1", "B2"],
        },
        attrs={"scenario": "synthetic", "status": "ok", "vehicle": "two bogies",
               "load": "full", "config": json.dumps({"drive": {"mode": "edcs"},
                                                     "duration": duration})},
    )
    if electrical:
        data["electrical_power"] = (dims, 1.2 * torque * omega, {"units": "W"})
    _add_route(data, types.SimpleNamespace(route=route_from_items(ROUTE)))
    return data


def naive(data, values: np.ndarray, bogie: str) -> list[float]:
    """∑ over samples and the bogie's wheels of w_i × value, per segment: the obviously-right
    loop the vectorised table must agree with."""
    t = data["time"].values
    weights = [
        0.5 * ((t[i + 1] - t[i]) if i + 1 < t.size else 0.0) + 0.5 * ((t[i] - t[i - 1]) if i
                                                                         else 0.0)
        for i in range(t.size)
    ]
    segments = report.route_segments(data)
    out = [0.0] * len(segments)
    for j, wheel in enumerate(WHEELS):
        if not wheel.startswith(bogie):
            continue
        offset = OFFSETS[wheel[:-1]]
        for i in range(t.size):
            s = float(data["vehicle_position"].values[i]) + offset
            for k, segment in enumerate(segments):
                last = k == len(segments) - 1
                if segment.start <= s < segment.end or (last and s == segment.end):
                    out[k] += weights[i] * values[i, j]
                    break
    return out


@pytest.fixture(scope="module")
def data():
    return synthetic()


@pytest.fixture(scope="module")
def table(data):
    return report.segment_table(data)


def test_segments_come_from_the_route(table):
    kinds = table.columns["kind"]
    assert kinds == ["tangent", "transition", "curve", "transition", "tangent"]
    assert table.columns["s_start_m"] == pytest.approx([0, 100, 120, 170, 190])
    assert table.columns["s_end_m"] == pytest.approx([100, 120, 170, 190, 300])
    assert table.columns["radius_m"][2] == pytest.approx(100.0)
    assert table.columns["radius_m"][0] is None
    assert table.columns["direction"][2] == "left"


def test_frictional_energy_on_the_curve_is_power_times_time_under_each_wheel(table):
    # every wheel spends 50 m / 10 m/s = 5 s on the curve, dissipating its curve power
    for bogie, wheels in (("B1", slice(0, 4)), ("B2", slice(4, 8))):
        expected = CURVE_POWER[wheels].sum() * 5.0
        got = table.columns[f"frictional_energy_{bogie}_J"][2]
        assert got == pytest.approx(expected, rel=2e-3), bogie
        # mean wear number: energy per metre and per wheel = the mean curve power / speed
        assert table.columns[f"wear_number_mean_{bogie}_N"][2] == pytest.approx(
            CURVE_POWER[wheels].mean() / SPEED, rel=2e-3)
        assert table.columns[f"wear_number_peak_{bogie}_N"][2] == pytest.approx(
            CURVE_POWER[wheels].max() / SPEED)
        assert table.columns[f"frictional_energy_per_km_{bogie}_J_per_km"][2] == pytest.approx(
            1e3 * expected / 50.0, rel=3e-3)


def test_every_column_agrees_with_a_naive_loop(data, table):
    power = data["frictional_power"].values
    mechanical = data["torque_motor"].values * data["wheel_speed"].values
    for bogie in ("B1", "B2"):
        for column, values in (
            ("frictional_energy", power),
            ("traction_energy", np.maximum(mechanical, 0.0)),
            ("braking_energy", np.maximum(-mechanical, 0.0)),
        ):
            assert table.columns[f"{column}_{bogie}_J"] == pytest.approx(
                naive(data, values, bogie), rel=1e-9, abs=1e-9), (column, bogie)


def test_traction_and_braking_follow_the_torque(table):
    omega = SPEED / RADIUS_WHEEL
    # B1A1 (s = 10 t) is on the first tangent for 0-10 s, all of it under traction
    # B1A2 (s = 10 t - 2) for 0.2-10.2 s, of which 9.8 s under traction
    expected = 2 * 100.0 * omega * (10.0 + 9.8)
    assert table.columns["traction_energy_B1_J"][0] == pytest.approx(expected, rel=2e-3)
    assert table.columns["braking_energy_B1_J"][0] == 0.0
    # last tangent (190-300 m): B1A1 from 19 s, braking from 20 s to the end (30 s)
    braking = 2 * 50.0 * omega * ((30.0 - 20.0) + (30.0 - 20.0))  # B1A2 there from 19.2 s
    assert table.columns["braking_energy_B1_J"][4] == pytest.approx(braking, rel=2e-3)


def test_what_happened_off_the_segments_is_kept_apart_and_the_totals_close(data, table):
    # behind the route's start at the beginning: B1A2 for 0.2 s, B2A1 1.0 s, B2A2 1.2 s
    assert table.off["frictional_energy_B1_J"] == pytest.approx(
        (TANGENT_POWER[2] + TANGENT_POWER[3]) * 0.2, rel=0.06)
    assert table.off["frictional_energy_B2_J"] == pytest.approx(
        (TANGENT_POWER[4] + TANGENT_POWER[5]) * 1.0 + (TANGENT_POWER[6] + TANGENT_POWER[7]) * 1.2,
        rel=0.02)
    totals = report.run_totals(data, table)
    for bogie in ("B1", "B2"):
        assert totals[bogie]["frictional_energy_J"] == pytest.approx(
            totals[bogie]["frictional_energy_solver_J"], rel=1e-9)


def test_distance_run_is_short_of_the_last_segment_where_the_run_ends(table):
    # resolution: a sample is booked whole to one segment, so a boundary is good to one
    # output interval, V dt = 0.1 m
    assert table.columns["distance_B1_m"][2] == pytest.approx(50.0, abs=SPEED * DT)
    # at 30 s B2A1 is at 290 m, B2A2 at 288 m: 100 m and 98 m into the 110 m tangent
    assert table.columns["distance_B2_m"][4] == pytest.approx(99.0, abs=SPEED * DT)


def test_peak_yq_and_its_wheel(table):
    assert table.columns["yq_peak"][2] == pytest.approx(0.9)
    assert table.columns["yq_peak_wheel"][2] == "B2A1R"
    assert table.columns["yq_peak_B1"][2] == pytest.approx(0.1)
    assert table.columns["yq_peak"][0] == pytest.approx(0.1)


def test_edcs_switchings_are_booked_under_the_bogie_centre(table):
    # B1 off at 12.2 s (centre at 121 m: curve), on at 18 s (179 m: exit transition);
    # B2 off at 5 s (centre at 39 m: first tangent)
    assert table.columns["edcs_switchings_B1"] == [0, 0, 1, 1, 0]
    assert table.columns["edcs_switchings_B2"] == [1, 0, 0, 0, 0]


def test_electrical_energy_columns_only_when_the_results_have_them(table):
    assert not any("electrical" in name for name in table.columns)
    electrical = report.segment_table(synthetic(electrical=True))
    for bogie in ("B1", "B2"):
        for k in range(5):
            expected = 1.2 * (electrical.columns[f"traction_energy_{bogie}_J"][k]
                              - electrical.columns[f"braking_energy_{bogie}_J"][k])
            assert electrical.columns[f"electrical_energy_{bogie}_J"][k] == pytest.approx(
                expected, rel=1e-9, abs=1e-6)


def test_segments_csv_has_one_row_per_segment(tmp_path, table):
    import csv

    path = report.write_segments_csv(table, tmp_path / "segments.csv")
    rows = list(csv.DictReader(path.open()))
    assert len(rows) == 5
    assert rows[2]["kind"] == "curve" and float(rows[2]["radius_m"]) == 100.0
    assert rows[0]["radius_m"] == ""
    assert float(rows[2]["frictional_energy_B1_J"]) == pytest.approx(5e4, rel=2e-3)
    assert rows[2]["yq_peak_wheel"] == "B2A1R"


def test_route_power_is_the_sum_of_the_wheels_power_where_they_passed(data):
    s, power = report.route_power(data)
    at = lambda where: power[int(np.argmin(np.abs(s - where)))]  # noqa: E731
    assert at(150.0) == pytest.approx(CURVE_POWER.sum())
    assert at(50.0) == pytest.approx(TANGENT_POWER.sum())
    # B2's axles stop at 290 m and 288 m: at 295 m only B1's wheels passed
    assert at(295.0) == pytest.approx(TANGENT_POWER[:4].sum())
    assert at(289.0) == pytest.approx(TANGENT_POWER[:6].sum())


def test_segments_from_curvature_for_routes_without_a_segment_list():
    s = np.arange(0.0, 301.0)
    curvature = np.where((s >= 100) & (s <= 200), 1 / 80.0, 0.0)
    curvature[250:] = -1 / 40.0
    segments = report.segments_from_curvature(s, curvature)
    assert [g.kind for g in segments] == ["tangent", "curve", "tangent", "curve"]
    assert segments[1].radius == pytest.approx(80.0)
    assert segments[1].direction == "left" and segments[3].direction == "right"
    assert segments[0].start == 0.0 and segments[-1].end == 300.0
    assert all(a.end == b.start for a, b in zip(segments, segments[1:], strict=False))


def test_a_failed_run_reports_its_status_and_the_part_computed(tmp_path):
    data = synthetic(duration=15.0)
    data.attrs["status"] = "failed: Y/Q above the limit"
    # a streamed file cut short: the last samples never written
    for name in ("time",):
        t = data[name].values.copy()
        t[-50:] = np.nan
        data = data.assign_coords(time=t)
    data["vehicle_position"].values[-50:] = np.nan
    table = report.segment_table(data)
    for bogie in ("B1", "B2"):
        assert np.all(np.isfinite(table.columns[f"frictional_energy_{bogie}_J"]))
    written = report_page.write_report(data, tmp_path)
    page = (tmp_path / report.REPORT_FILE).read_text()
    assert 'class="status failed"' in page
    assert "failed: Y/Q above the limit" in page
    assert {p.name for p in written} >= {name for name, _ in report_page.FIGURES}


def test_a_run_without_samples_still_gets_a_report(tmp_path):
    data = synthetic().isel(time=slice(0, 0))
    data.attrs["status"] = "failed: no contact found at the start"
    table = report.segment_table(data)
    assert table.columns["frictional_energy_B1_J"] == [0.0] * 5
    report_page.write_report(data, tmp_path)
    assert (tmp_path / report.REPORT_FILE).exists()


def test_a_dataset_without_the_results_variables_is_refused():
    data = synthetic().drop_vars("wear_number")
    with pytest.raises(InputError, match="wear_number"):
        report.segment_table(data)


def test_sample_weights_integrate_by_the_trapezoidal_rule():
    t = np.array([0.0, 0.5, 2.0, 2.5])
    f = np.array([1.0, 3.0, -2.0, 4.0])
    assert float(report.sample_weights(t) @ f) == pytest.approx(np.trapezoid(f, t))
    assert math.isclose(report.sample_weights(t).sum(), 2.5)
