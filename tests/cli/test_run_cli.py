"""`tramdyn run`: NetCDF results contract, overrides, bad input, a derailing run."""

from __future__ import annotations

import json

import numpy as np
import pytest
import xarray as xr

from tramdyn.cli import main

CONTRACT = {
    "lateral_force": ("time", "wheel"),
    "longitudinal_force": ("time", "wheel"),
    "vertical_force": ("time", "wheel"),
    "frictional_power": ("time", "wheel"),
    "frictional_energy": ("wheel",),
    "wheel_speed": ("time", "wheel"),
    "torque_reference": ("time", "wheel"),
    "torque_motor": ("time", "wheel"),
    "shaft_active": ("time", "bogie"),
    "axle_lateral_displacement": ("time", "axle"),
    "axle_curvature": ("time", "axle"),
    "vehicle_speed": ("time",),
    "edcs_event_time": ("event",),
    "edcs_event_bogie": ("event",),
    "edcs_event_kind": ("event",),
}
ATTRS = {
    "scenario",
    "config",
    "tramdyn_version",
    "status",
    "wall_time_s",
    "compile_time_s",
    "n_steps",
}


def run(capsys, *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_run_writes_the_results_contract(capsys, tmp_path):
    out = tmp_path / "run.nc"
    code, stdout, err = run(
        capsys,
        "run",
        "curve",
        "--set",
        "vehicle.name=module-a",
        "--set",
        "duration=0.5",
        "--set",
        "drive.mode=solid",
        "--out",
        str(out),
        "--no-progress",
    )
    assert code == 0, err
    assert "frictional energy per bogie" in stdout and "simulated s per wall s" in stdout
    with xr.open_dataset(out, engine="h5netcdf") as data:
        for name, dims in CONTRACT.items():
            assert data[name].dims == dims, name
            assert "units" in data[name].attrs, name
        assert ATTRS <= set(data.attrs)
        assert data.attrs["status"] == "ok"
        config = json.loads(data.attrs["config"])
        assert config["vehicle"]["name"] == "module-a"
        assert list(data["wheel"].values) == ["B1A1L", "B1A1R", "B1A2L", "B1A2R"]
        assert float(data["time"][-1]) == pytest.approx(0.5, abs=1e-9)
        assert (data["frictional_energy"] > 0).all()
    # an existing output is kept unless --overwrite
    code, _, err = run(capsys, "run", "curve", "--out", str(out), "--no-progress")
    assert code == 2 and "--overwrite" in err


ELECTRICAL = {
    "electrical_power": (("time", "wheel"), "W"),
    "electrical_energy": (("wheel",), "J"),
    "copper_loss_power": (("time", "wheel"), "W"),
    "copper_loss_energy": (("wheel",), "J"),
    "motor_power": (("time", "wheel"), "W"),
    "motor_energy": (("wheel",), "J"),
}


def test_run_with_motors_writes_and_prints_the_electrical_side(capsys, tmp_path):
    out = tmp_path / "run.nc"
    code, stdout, err = run(
        capsys, "run", "curve", "--set", "vehicle.name=module-a", "--set", "duration=0.3",
        "--set", "drive.mode=escs", "--set", "drive.torque=500", "--out", str(out),
        "--no-progress",
    )
    assert code == 0, err
    assert "electrical energy per bogie: B1" in stdout and "copper losses B1" in stdout
    with xr.open_dataset(out, engine="h5netcdf") as data:
        for name, (dims, units) in ELECTRICAL.items():
            assert data[name].dims == dims, name
            assert data[name].attrs["units"] == units, name
        assert (data["electrical_energy"] > data["motor_energy"]).all()  # traction: losses
        assert (data["copper_loss_energy"] > 0).all()


@pytest.mark.parametrize(
    "args, needles",
    [
        (["run", "curv"], ["scenario", "curve"]),
        (["run", "curve", "--set", "track.curve.radiuss=50"], ["track.curve.radius"]),
        (["run", "curve", "--set", "track.curve.radius=-5"], ["track.curve.radius", "-5"]),
        (["run", "curve", "--set", "speed=fast"], ["speed"]),
        (["run", "curve", "--set", "drive.mode=warp"], ["drive.mode"]),
        (["run", "curve", "--set", "vehicle.load=heavy"], ["vehicle.load"]),
        (["run", "curve", "--set", "duration"], ["--set"]),
        (["run", "curve", "--set", "track.curve.cant=0.1"], ["cant", "transition"]),
        (["run", "curve", "--set", "vehicle.name=tram99"], ["tram99"]),
        (["run", "/no/such/scenario.yaml"], ["scenario file"]),
        (["run", "curve", "--out", "results.txt"], ["--out", ".nc"]),
        (["run", "edcs", "--set", "drive.edcs.torque_threshold=-5"],
         ["drive.edcs.torque_threshold", "positive"]),
        (["run", "edcs", "--set", "drive.edcs.hold_tim=1"], ["drive.edcs.hold_tim", "hold_time"]),
        (["run", "edcs", "--set", "drive.overrides.motor.torque_limit=0"],
         ["drive.motor.torque_limit"]),
        (["run", "edcs", "--set", "drive.driver_torque.kind=warp"], ["drive.driver_torque.kind"]),
        (["run", "edcs", "--set", "drive.overrides.escs.kp=-1"], ["drive.escs.kp"]),
    ],
)
def test_bad_scenario_input_is_one_line(capsys, tmp_path, args, needles):
    code, out, err = run(capsys, *args, "--no-progress")
    assert code == 2
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for needle in needles:
        assert needle in lines[0]


def test_bad_scenario_file(capsys, tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("speed: [1, 2\n")
    code, _, err = run(capsys, "run", str(path), "--no-progress")
    assert code == 2 and "scenario file" in err and len(err.strip().splitlines()) == 1
    path.write_text("speed: 5\nduration: 1\nwheels: 3\n")
    code, _, err = run(capsys, "run", str(path), "--no-progress")
    assert code == 2 and "wheels" in err


@pytest.mark.slow
def test_derailing_run_stops_and_keeps_its_results(capsys, tmp_path):
    out = tmp_path / "derail.nc"
    code, stdout, err = run(
        capsys,
        "run",
        "curve",
        "--set",
        "vehicle.name=module-a",
        "--set",
        "speed=30",
        "--set",
        "track.curve.radius=25",
        "--set",
        "track.curve.length=50",
        "--set",
        "duration=4",
        "--out",
        str(out),
        "--no-progress",
    )
    assert code == 1
    assert "derailment" in err and "at t =" in err and "Traceback" not in err
    with xr.open_dataset(out, engine="h5netcdf") as data:
        assert data.attrs["status"].startswith("failed: derailment")
        assert 0.0 < float(data["time"][-1]) < 4.0
        assert data.sizes["time"] > 10


def test_yq_criterion_stops_the_run(capsys, tmp_path):
    out = tmp_path / "yq.nc"
    code, _, err = run(
        capsys, "run", "curve", "--set", "vehicle.name=module-a", "--set", "duration=3",
        "--set", "solver.yq_limit=0.3", "--set", "solver.yq_distance=0.5", "--out", str(out),
        "--no-progress",
    )
    assert code == 1 and "Y/Q above the limit" in err and "Traceback" not in err
    with xr.open_dataset(out, engine="h5netcdf") as data:
        assert data.attrs["status"].startswith("failed: derailment: Y/Q")
        # the front outer wheel of the left curve is the one that climbs: Y/Q > 0.3 there
        assert float(data["derailment_quotient"].sel(wheel="B1A1R").max()) > 0.3


def _start_streaming_run(out):
    """A long module-A run streaming to ``out``, in a child process, once its partial file has
    grown past its first appended window (5 s simulated each)."""
    import subprocess
    import sys
    import time

    from tramdyn.io import partial_path

    # compile (numba caches to disk) in this process first, so that the child is running its
    # time steps, not compiling, when the signal comes
    assert main(["run", "curve", "--set", "vehicle.name=module-a", "--set", "duration=0.1",
                 "--no-progress"]) == 0
    process = subprocess.Popen(
        [sys.executable, "-c", "import sys; from tramdyn.cli import main; sys.exit(main())",
         "run", "curve", "--set", "vehicle.name=module-a", "--set", "duration=3600",
         "--out", str(out), "--no-progress"],
        stderr=subprocess.PIPE, text=True,
    )
    partial = partial_path(out)
    deadline = time.monotonic() + 120.0
    sizes = []
    while time.monotonic() < deadline and process.poll() is None:
        if partial.exists():
            sizes.append(partial.stat().st_size)
            if len(set(sizes)) >= 3:  # created, then grown twice: two windows appended
                return process, partial
        time.sleep(0.2)
    process.kill()
    raise AssertionError(f"the partial file did not grow: {sizes}, {process.communicate()}")


@pytest.mark.slow
def test_sigterm_keeps_a_complete_partial_result(tmp_path):
    """SIGTERM half-way through a streamed run: it stops between chunks, writes the records it
    holds and the run-level variables, marks the file failed: interrupted and renames it; the
    file ends at the chunk the signal stopped (the t of its status), and no partial or
    temporary file is left behind."""
    import re
    import signal

    out = tmp_path / "killed.nc"
    process, partial = _start_streaming_run(out)
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 1, err
    assert "interrupted" in err and "Traceback" not in err
    with xr.open_dataset(out, engine="h5netcdf") as data:
        status = data.attrs["status"]
        assert status.startswith("failed: interrupted at t = ")
        stopped = float(re.search(r"t = ([0-9.]+) s", status).group(1))
        time = data["time"].values
        # past the first window (5 s): the partial file's size changes more than once per
        # appended window (data, then the sync of its metadata), so three sizes seen may be
        # one window; on a loaded machine the signal then comes at about 6 s
        assert 5.0 < time[-1] < 3600.0
        # the stopping chunk's records: the last one record interval before its end
        interval = 1.0 / data.attrs["output_rate_hz"]
        assert stopped - interval - 1e-6 <= time[-1] < stopped
        assert np.diff(time).min() > 0
        assert data.sizes["route_s"] > 0 and data.sizes["wheel"] == 4  # run-level parts too
        assert float(data["frictional_energy"].sum()) > 0.0
    assert [p.name for p in tmp_path.iterdir()] == ["killed.nc"]


@pytest.mark.slow
def test_a_hard_kill_leaves_the_partial_file_readable(capsys, tmp_path):
    """SIGKILL (no chance to clean up): the partial file holds every window synced before,
    readable, marked failed (incomplete), and tramdyn report reads it; the final name never
    appears."""
    import signal

    from tramdyn.sim.results import RUNNING_STATUS

    out = tmp_path / "killed.nc"
    process, partial = _start_streaming_run(out)
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=60)
    assert not out.exists()
    with xr.open_dataset(partial, engine="h5netcdf") as data:
        assert data.attrs["status"] == RUNNING_STATUS
        time = data["time"].values
        assert time[-1] >= 5.0 and np.diff(time).min() > 0
        assert np.isfinite(data["lateral_force"].values).all()
        assert data.sizes["segment"] > 0  # the route, written at the start
    # tramdyn report reads it and says the run failed
    capsys.readouterr()
    code, stdout, err = run(capsys, "report", str(partial), "--out", str(tmp_path / "report"))
    assert code == 0, err
    assert "run status failed: incomplete" in " ".join(stdout.split())
    assert 'id="partial"' in (tmp_path / "report" / "report.html").read_text()
    # the next run to that name is refused until the leftover is dealt with
    code, _, err = run(capsys, "run", "curve", "--out", str(out), "--no-progress")
    assert code == 2 and "killed.partial.nc exists" in err and "--overwrite" in err
    assert not out.exists()
