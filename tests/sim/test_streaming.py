"""Streamed results (Simulation.run(out=...)): the same file as the in-memory run, re-checks
respected, memory that does not grow with the run's length."""

from __future__ import annotations

import tracemalloc

import numpy as np
import pytest
import xarray as xr

from tramdyn.io import partial_path
from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario
from tramdyn.sim.results import write_dataset

#: attributes that measure the machine, not the run
TIMING = ("wall_time_s", "compile_time_s", "setup_time_s")


def simulation(preset: str, *overrides: str):
    return build_simulation(load_scenario(preset, list(overrides)))


def read(path) -> xr.Dataset:
    with xr.open_dataset(path, engine="h5netcdf") as data:
        data = data.load()
    for name in TIMING:
        data.attrs.pop(name)
    return data


#: the hub motors' side: per record (streamed window by window) and per wheel (from the final
#: state, at the end), and the ESCS request the EDCS watches
ELECTRICAL = ("electrical_power", "copper_loss_power", "motor_power", "motor_current_d",
              "motor_current_q", "torque_request", "electrical_energy", "copper_loss_energy",
              "motor_energy")


@pytest.mark.parametrize(
    ("preset", "overrides", "expected"),
    [
        # EDCS events (string variables on the event dimension), the electrical side
        ("edcs", ("vehicle.name=module-a", "duration=2.5"),
         ("edcs_event_time", "edcs_events_lost", *ELECTRICAL)),
        # a route (route_s, segments), the speed-profile driver's records and its stops, the
        # electrical side (line runs edcs)
        ("line", ("vehicle.name=module-a", "duration=3"),
         ("route_x", "segment_kind", "speed_command", "stop_arrival_time", *ELECTRICAL)),
    ],
)
def test_streamed_file_equals_the_in_memory_results(tmp_path, preset, overrides, expected):
    """Windows of 0.3 s (several appends, none aligned with the chunks) give the file that the
    in-memory Dataset gives written whole, and the Dataset returned reads that file."""
    in_memory = simulation(preset, *overrides).run()
    assert in_memory.attrs["status"] == "ok"
    for name in expected:  # what the comparison below must cover
        assert name in in_memory.variables or name in in_memory.attrs, name
    if "edcs_event_time" in expected:
        assert in_memory.sizes["event"] >= 1
    assert float(np.abs(in_memory["electrical_power"]).max()) > 0.0
    whole = tmp_path / "whole.nc"
    write_dataset(in_memory, whole)
    streamed = tmp_path / "streamed.nc"
    returned = simulation(preset, *overrides).run(out=streamed, window=0.3)
    with returned:
        assert returned.encoding["unlimited_dims"] >= {"time"}
        xr.testing.assert_identical(returned.load(), xr.open_dataset(streamed).load())
    xr.testing.assert_identical(read(streamed), read(whole))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["streamed.nc", "whole.nc"]


def test_a_recheck_rewinds_only_records_not_yet_written(tmp_path, monkeypatch):
    """A re-check rewinds to the oldest checkpoint (the start of the chunk before the failed
    one): a streamed run with windows of one record must not have written those records yet,
    or the file would hold them twice. The streamed run equals the in-memory one, re-check
    and all."""
    import tramdyn.sim.simulation as simulation_module

    # the re-check belongs to the fixed-step Rosenbrock path (the error-controlled methods
    # reject and shrink instead)
    overrides = ("vehicle.name=module-a", "track.irregularity.level=none", "duration=1.5",
                 "solver.method=ros2")
    real_run_chunk = simulation_module.run_chunk

    def failing_once(calls):
        def run_chunk(*args):
            result = real_run_chunk(*args)
            calls["n"] += 1
            if calls["n"] == 4:  # the fourth chunk "derails" at its end
                return (*result[:3], 2)
            return result
        return run_chunk

    monkeypatch.setattr(simulation_module, "run_chunk", failing_once({"n": 0}))
    in_memory = simulation("edcs", *overrides).run()
    monkeypatch.setattr(simulation_module, "run_chunk", failing_once({"n": 0}))
    path = tmp_path / "rechecked.nc"
    simulation("edcs", *overrides).run(out=path, window=1e-3).close()
    assert in_memory.attrs["n_rechecks"] == 1
    streamed = read(path)
    assert streamed.attrs["n_rechecks"] == 1
    assert np.all(np.diff(streamed["time"].values) > 0)
    whole = tmp_path / "whole.nc"
    write_dataset(in_memory, whole)
    xr.testing.assert_identical(streamed, read(whole))


def _peak_during_run(duration: float, out) -> int:
    """Peak traced memory [bytes] of a module-a run recording at 2000 Hz (800 B a record),
    above what was allocated when it started stepping (set-up and compile excluded)."""
    sim = simulation("tangent", "vehicle.name=module-a", "track.irregularity.level=none",
                     f"duration={duration}", "solver.output_rate=2000")
    # compiled or loaded, tables built, the modules of the way it writes imported
    (sim.run(out=out) if out is not None else sim.run()).close()
    tracemalloc.start()
    try:
        before = tracemalloc.get_traced_memory()[0]
        data = sim.run(out=out, window=0.05) if out is not None else sim.run()
        peak = tracemalloc.get_traced_memory()[1] - before
    finally:
        tracemalloc.stop()
    data.close()
    return peak


def test_memory_does_not_grow_with_the_run_length(tmp_path):
    """Three more seconds at 2000 Hz are 6000 more records (4.8 MB): the in-memory run's peak
    grows by more than that; the streamed run's stays within 10 % of it (its buffers are the
    window and two chunks, whatever the duration)."""
    extra_records_bytes = 6000 * 800
    in_memory = _peak_during_run(4.0, None) - _peak_during_run(1.0, None)
    streamed = (_peak_during_run(4.0, tmp_path / "long.nc")
                - _peak_during_run(1.0, tmp_path / "short.nc"))
    assert in_memory > extra_records_bytes, (in_memory, streamed)
    assert abs(streamed) < 0.1 * extra_records_bytes, (in_memory, streamed)


def test_an_error_while_streaming_leaves_the_partial_file_marked_failed(tmp_path, monkeypatch):
    """An unexpected error (here: the disk filling up at the writer's third append) stops the
    run; the partial file keeps the records appended before, marked failed with the error."""
    from tramdyn.sim.results import ResultsStream

    real_append = ResultsStream.append
    calls = {"n": 0}

    def append(self, *records):
        calls["n"] += 1
        if calls["n"] == 3:
            raise OSError(28, "No space left on device")
        real_append(self, *records)

    monkeypatch.setattr(ResultsStream, "append", append)
    path = tmp_path / "full.nc"
    sim = simulation("edcs", "vehicle.name=module-a", "duration=1.5")
    with pytest.raises(OSError, match="No space"):
        sim.run(out=path, window=0.2)
    assert not path.exists()
    with xr.open_dataset(partial_path(path)) as data:
        assert data.attrs["status"].startswith("failed: OSError")
        assert 0.0 < float(data["time"][-1]) < 1.0
        assert np.all(np.diff(data["time"].values) > 0)


def test_ctrl_c_stops_a_streamed_run_between_chunks(tmp_path):
    """Ctrl-C (SIGINT, here sent by the progress report at 0.5 s) is noted, not raised: the
    run stops before its next chunk, returns its results marked failed: interrupted and
    leaves the finished file; the Python handler is back afterwards."""
    import os
    import signal

    def progress(t, total):  # noqa: ARG001
        if t >= 0.5 and not sent:
            sent.append(t)
            os.kill(os.getpid(), signal.SIGINT)

    sent: list[float] = []
    path = tmp_path / "stopped.nc"
    sim = simulation("edcs", "vehicle.name=module-a", "duration=3")
    with sim.run(progress, out=path, window=0.2) as data:
        assert data.attrs["status"] == f"failed: interrupted at t = {sent[0]:.3f} s"
        assert float(data["time"][-1]) == pytest.approx(sent[0], abs=0.0051)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
    assert [p.name for p in tmp_path.iterdir()] == ["stopped.nc"]
