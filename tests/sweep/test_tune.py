"""EDCS threshold margins: the tuning metrics against brute-force loops, and the intervals."""

from __future__ import annotations

import math

import numpy as np
import pytest
import xarray as xr

from tramdyn.sweep.metrics import (
    AVERAGE_WINDOW,
    HOLD_TIME,
    ON_ALLOWANCE,
    compute_metrics,
)
from tramdyn.sweep.tune import margins_from_rows, plot_tuning

STEP = 0.01


def _dataset(seed: int = 0) -> xr.Dataset:
    """One bogie; trailing axle in the curve from 2 to 6 s; random differences."""
    rng = np.random.default_rng(seed)
    time = np.round(np.arange(0.0, 10.0 + 1e-9, STEP), 10)
    wheels = ["B1A1L", "B1A1R", "B1A2L", "B1A2R"]
    curvature = np.zeros((time.size, 2))
    curvature[(time >= 1.8) & (time <= 5.8), 0] = 0.02
    curvature[(time >= 2.0) & (time <= 6.0), 1] = 0.02
    torque = np.zeros((time.size, 4))
    torque[:, 2] = rng.uniform(0.0, 5000.0, time.size)
    speed = np.full((time.size, 4), 30.0)
    speed[:, 3] += rng.normal(0.0, 0.1, time.size) + 0.4 * ((time >= 2.0) & (time <= 6.0))
    return xr.Dataset(
        {
            "torque_reference": (("time", "wheel"), torque),
            "wheel_speed": (("time", "wheel"), speed),
            "axle_curvature": (("time", "axle"), curvature),
            "shaft_active": (("time", "bogie"), np.ones((time.size, 1))),
        },
        coords={"time": time, "wheel": wheels, "axle": ["B1A1", "B1A2"], "bogie": ["B1"]},
    )


def test_sustained_torque_difference_against_a_loop():
    data = _dataset()
    values = compute_metrics(data, ["torque_difference_sustained", "run_kind"])
    torque = data["torque_reference"].values
    difference = np.abs(torque[:, 2] - torque[:, 3])
    width = int(round(HOLD_TIME / STEP)) + 1
    best = max(min(difference[i : i + width]) for i in range(difference.size - width + 1))
    assert values["torque_difference_sustained_B1"] == pytest.approx(best)
    assert values["curve_run"] == 1.0
    assert values["shaft_active_fraction"] == 1.0


def test_speed_difference_averages_against_a_loop():
    data = _dataset(seed=3)
    values = compute_metrics(data, ["speed_difference_average"])
    time = data["time"].values
    difference = np.abs(data["wheel_speed"].values[:, 2] - data["wheel_speed"].values[:, 3])
    width = int(round(AVERAGE_WINDOW / STEP)) + 1
    in_curve, after, soon = [], [], []
    for i in range(difference.size - width + 1):
        average = sum(difference[i : i + width]) / width
        if time[i] >= 2.0 - 1e-9 and time[i + width - 1] <= 6.0 + 1e-9:
            in_curve.append(average)
        if time[i] > 6.0 + 1e-9:
            after.append(average)
        if 6.0 + 1e-9 < time[i + width - 1] <= 6.0 + ON_ALLOWANCE + 1e-9:
            soon.append(average)
    assert values["speed_difference_average_curve_B1"] == pytest.approx(min(in_curve))
    assert values["speed_difference_average_after_exit_B1"] == pytest.approx(min(after))
    assert values["speed_difference_average_by_allowance_B1"] == pytest.approx(min(soon))
    # the 0.4 rad/s offset in the curve: the in-curve average is far above the after-exit one
    assert values["speed_difference_average_curve_B1"] > 0.3 > (
        values["speed_difference_average_after_exit_B1"]
    )


def _row(case_id, curve, shaft, **columns):
    return {"case_id": case_id, "status": "ok", "curve_run": float(curve),
            "shaft_active_fraction": float(shaft), **columns}


def test_intervals_take_the_worst_case_of_each_side(tmp_path):
    rows = [
        # the tangent side is bounded by the sustained difference (the switching signal); the
        # instantaneous peak is only reported
        _row("tangent1", 0, 1, torque_reference_difference_max_B1=2500.0,
             torque_difference_sustained_B1=1200.0),
        _row("tangent2", 0, 1, torque_reference_difference_max_B1=1700.0,
             torque_difference_sustained_B1=1500.0, torque_difference_sustained_B2=900.0),
        _row("curve1", 1, 1, torque_difference_sustained_B1=4100.0,
             torque_difference_sustained_B2=4050.0),
        _row("curve2", 1, 1, torque_difference_sustained_B1=3900.0),
        _row("exit1", 1, 0, speed_difference_average_curve_B1=0.3,
             speed_difference_average_after_exit_B1=0.01),
        _row("exit2", 1, 0, speed_difference_average_curve_B1=0.2,
             speed_difference_average_after_exit_B1=math.nan),
        # the average falls to 0.01 only late: within the 'on' allowance it is still 0.04
        _row("exit3", 1, 0, speed_difference_average_after_exit_B1=0.01,
             speed_difference_average_by_allowance_B1=0.04),
        _row("switching", 1, 0.5, torque_difference_sustained_B1=10.0),  # neither side
        {"case_id": "bad", "status": "failed", "curve_run": None},
    ]
    tuning = margins_from_rows(rows)
    assert (tuning.torque.low, tuning.torque.low_case) == (1500.0, "tangent2")
    assert tuning.tangent_peak == ("tangent1", 2500.0)
    assert (tuning.torque.high, tuning.torque.high_case) == (3900.0, "curve2")
    assert tuning.torque.admissible
    assert not tuning.torque.contains(4000.0)
    assert tuning.torque.contains(2000.0)
    assert (tuning.speed.low, tuning.speed.high) == (0.04, 0.2)
    assert tuning.speed.low_case == "exit3"
    assert tuning.speed.contains(0.05) and not tuning.speed.contains(0.03)
    assert tuning.n_rows == 8
    empty = margins_from_rows([_row("c", 1, 1, torque_difference_sustained_B1=100.0),
                               _row("t", 0, 1, torque_difference_sustained_B1=200.0)])
    assert not empty.torque.admissible
    assert empty.tangent_peak[0] is None
    plot_tuning(tuning, tmp_path / "margins.png")
    assert (tmp_path / "margins.png").stat().st_size > 1000
    # a study with only one kind of case: the other panel says so instead of drawing a band
    plot_tuning(empty, tmp_path / "entrance-only.png")
    assert (tmp_path / "entrance-only.png").stat().st_size > 1000


def test_intervals_per_bogie_show_which_bogie_sets_a_bound():
    from tramdyn.sweep.tune import bogies_of

    rows = [
        _row("tangent", 0, 1, torque_difference_sustained_B1=1000.0,
             torque_difference_sustained_B2=1100.0, torque_difference_sustained_B10=50.0),
        # the end bogie B2 sustains less in the curve (adhesion-limited): it sets the upper bound
        _row("curve", 1, 1, torque_difference_sustained_B1=4100.0,
             torque_difference_sustained_B2=2300.0, torque_difference_sustained_B10=4100.0),
        _row("exit", 1, 0, speed_difference_average_curve_B1=0.3,
             speed_difference_average_after_exit_B1=0.02),
    ]
    assert bogies_of(rows) == ["B1", "B2", "B10"]
    every = margins_from_rows(rows)
    assert (every.torque.low, every.torque.high) == (1100.0, 2300.0)
    first = margins_from_rows(rows, "B1")
    assert (first.torque.low, first.torque.high) == (1000.0, 4100.0)
    assert first.torque.contains(4000.0) and not every.torque.contains(4000.0)
    assert (first.speed.low, first.speed.high) == (0.02, 0.3)
    second = margins_from_rows(rows, "B2")
    assert (second.torque.low, second.torque.high) == (1100.0, 2300.0)
    assert not second.speed.lower_values  # B2 has no exit columns
    assert second.torque.bounded and not second.speed.bounded
    assert margins_from_rows(rows, "B10").torque.low == 50.0  # B1 does not match B10
