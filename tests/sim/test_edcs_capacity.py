"""The EDCS event buffer of a run: sized from the run's length, so that a long run keeps every
switching; an overflow (only past :data:`tramdyn.drive.edcs.MAX_EVENTS`) is reported."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.drive.edcs import EdcsBuffers, edcs_parameter_array, event_capacity
from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario

#: a shaft that switches as fast as the logic allows: off at once whenever the trailing
#: axle's requests differ (1 N m), on again once the 5 ms window is full (every average is
#: below 1000 rad/s), no hold, no ramps: a cycle of N + 1 = 11 steps at 0.5 ms, about 360
#: events in 1 s, where the former fixed buffer kept the first 64 (up to 0.25 s) and said nothing
CHATTERING = (
    "vehicle.name=module-a", "duration=1.0", "drive.edcs.torque_threshold=1",
    "drive.edcs.hold_time=0", "drive.edcs.switch_off_time=0", "drive.edcs.switch_on_time=0",
    "drive.edcs.average_window=0.005", "drive.edcs.speed_threshold=1000",
    "drive.edcs.criterion=paper",
)


def chattering_run(*overrides: str, out=None):
    sim = build_simulation(load_scenario("edcs", [*CHATTERING, *overrides]))
    return sim.run(out=out, window=0.2) if out is not None else sim.run()


def test_the_capacity_bounds_the_fastest_switching():
    """The bound (offs at least N + 1 updates apart, N the window's samples) holds on the logic
    alone fed the signals that switch it fastest, and is reached there within one cycle."""
    dt = 1e-3
    params = edcs_parameter_array(dt, torque_threshold=1.0, hold_time=0.0,
                                  switch_off_time=0.0, switch_on_time=0.0,
                                  average_window=0.003, speed_threshold=1e3)
    n_updates, n_bogies = 1000, 2
    capacity = event_capacity(params, n_bogies, n_updates)
    buffers = EdcsBuffers.allocate(params, n_bogies, max_events=10 * capacity)
    request = np.array([0.0, 10.0, 0.0, 10.0])  # trailing axles' requests differ
    speed = np.zeros(4)
    trailing = np.array([[0, 1], [2, 3]], dtype=np.int64)
    axle_bogie = np.array([0, 1], dtype=np.int64)
    authority = np.ones(2)
    for k in range(n_updates):
        buffers.update(k * dt, request, speed, trailing, axle_bogie, authority)
    count = int(buffers.event_count[0])
    assert count <= capacity
    assert count >= capacity - 2 * n_bogies  # the bound is tight: not sized wastefully


@pytest.fixture(scope="module")
def full_run():
    return chattering_run()


def test_a_long_edcs_run_keeps_every_event(full_run):
    data = full_run
    assert data.attrs["status"] == "ok"
    assert data.attrs["edcs_events_lost"] == 0
    times = data["edcs_event_time"].values
    kinds = data["edcs_event_kind"].values.astype(str)
    n = times.size
    assert n > 300  # far past the former 64
    assert times[-1] > 0.98  # up to the run's end
    assert np.all(np.diff(times) > 0)
    assert list(kinds) == ["off", "on"] * (n // 2) + ["off"] * (n % 2)
    # each cycle: on 10 steps after its off, the next off one step later
    np.testing.assert_allclose(times[1::2] - times[0:-1:2][: n // 2], 0.005, atol=1e-9)


def test_a_streamed_long_run_keeps_every_event(tmp_path, full_run):
    import xarray as xr

    in_memory = full_run
    with chattering_run(out=tmp_path / "run.nc") as streamed:
        xr.testing.assert_equal(streamed["edcs_event_time"].load(),
                                in_memory["edcs_event_time"])
        assert streamed.attrs["edcs_events_lost"] == 0


def test_an_overflow_is_reported(monkeypatch, full_run):
    """Past the cap (here lowered to 40) the events after it are lost: the run says how many, in
    its attributes and as a warning, and keeps the first ones."""
    import tramdyn.drive.edcs as edcs_module

    monkeypatch.setattr(edcs_module, "MAX_EVENTS", 40)
    with pytest.warns(RuntimeWarning, match="EDCS events"):
        data = chattering_run()
    assert data.sizes["event"] == 40
    assert data.attrs["edcs_events_lost"] == full_run.sizes["event"] - 40
    np.testing.assert_array_equal(data["edcs_event_time"].values,
                                  full_run["edcs_event_time"].values[:40])
