"""A small study on a LocalCluster of 2 workers: table, files, resume, failures, CLI."""

from __future__ import annotations

import json
import os

import pytest

from tramdyn.errors import InputError
from tramdyn.sweep.run import read_results, run_study
from tramdyn.sweep.study import load_study

pytestmark = pytest.mark.slow  # worker processes load the numba caches: ~10-20 s per cluster

STUDY = """
base: curve
set: {{vehicle.name: module-a, duration: {duration}}}
grid:
  track.curve.radius: [50, 100]
  vehicle.load: [tare, full]
cases:
  - {{speed: 5.0}}
  - {{track.curve.radius: 5}}        # below the allowed 10 m: must fail, the others go on
metrics: [frictional_energy, lateral_force_peak, max_derailment_quotient]
"""


class Interrupt(Exception):
    pass


@pytest.fixture(scope="module")
def client(tmp_path_factory):
    from distributed import Client

    from tramdyn.sweep.run import local_cluster, warm_up

    # compiled (or loaded) here first, so that the two workers load it rather than both
    # compiling it at once
    warm_up(_write_study(tmp_path_factory.mktemp("warm")))
    with local_cluster(2, 1) as cluster, Client(cluster) as dask_client:
        yield dask_client


def _write_study(tmp_path, duration=1.0):
    path = tmp_path / "study.yaml"
    path.write_text(STUDY.format(duration=duration), encoding="utf-8")
    return load_study(path)


def test_study_table_files_failure_and_resume(tmp_path, client):
    study = _write_study(tmp_path)
    out = tmp_path / "out"
    cases = study.expand()
    assert len(cases) == 6
    seen = []

    def stop_after_two(row):
        seen.append(row["case_id"])
        if len(seen) == 2:
            raise Interrupt

    with pytest.raises(Interrupt):
        run_study(study, out, client=client, progress=False, on_row=stop_after_two)
    first_rows = read_results(out)
    assert sorted(r["case_id"] for r in first_rows) == sorted(seen)  # nothing lost
    stamps = {
        r["case_id"]: os.stat(out / r["netcdf"]).st_mtime_ns for r in first_rows if r["netcdf"]
    }

    summary = run_study(study, out, client=client, progress=False)
    assert summary.skipped == 2
    assert summary.computed == 4
    assert not set(summary.computed_ids) & set(seen)  # nothing recomputed
    for case_id, stamp in stamps.items():
        assert os.stat(out / "runs" / f"{case_id}.nc").st_mtime_ns == stamp

    rows = {r["case_id"]: r for r in read_results(out)}
    assert set(rows) == {c.case_id for c in cases}
    bad = [c.case_id for c in cases if c.overrides.get("track.curve.radius") == 5]
    assert len(bad) == 1
    assert rows[bad[0]]["status"] == "failed"
    assert "track.curve.radius" in rows[bad[0]]["error"]
    assert rows[bad[0]]["netcdf"] is None
    ok = [r for r in rows.values() if r["status"] == "ok"]
    assert len(ok) == 5
    for row in ok:
        assert (out / row["netcdf"]).is_file()
        assert row["error"] == ""
        assert row["frictional_energy_B1"] > 0.0
        assert row["lateral_force_peak"] > 0.0
        assert row["wall_time_s"] > 0.0
        assert row["vehicle.name"] == "module-a"
    # the override columns: the grid point of every grid case, None where a case leaves it
    grid_rows = [r for r in ok if r["speed"] is None]
    assert sorted((r["track.curve.radius"], r["vehicle.load"]) for r in grid_rows) == sorted(
        [(50, "tare"), (50, "full"), (100, "tare"), (100, "full")]
    )
    # a smaller radius gives a larger peak lateral force on the front outer wheel
    by_point = {(r["track.curve.radius"], r["vehicle.load"]): r for r in grid_rows}
    assert by_point[(50, "full")]["lateral_force_peak"] > by_point[(100, "full")][
        "lateral_force_peak"
    ]
    # the NetCDF holds the case's scenario
    import xarray as xr

    with xr.open_dataset(out / by_point[(50, "tare")]["netcdf"]) as data:
        config = json.loads(data.attrs["config"])
    assert config["track"]["curve"]["radius"] == 50
    assert (config["vehicle"]["name"], config["vehicle"]["load"]) == ("module-a", "tare")

    # done: nothing runs; failed cases only with retry_failed
    again = run_study(study, out, client=client, progress=False)
    assert (again.computed, again.skipped, again.failed_in_table) == (0, 6, 1)
    retried = run_study(study, out, client=client, progress=False, retry_failed=True)
    assert retried.computed_ids == bad
    assert retried.failed == 1

    # a changed study is refused, then run with force (every case id changes with the duration)
    changed = _write_study(tmp_path, duration=0.5)
    with pytest.raises(InputError, match="--force"):
        run_study(changed, out, client=client, progress=False)
    forced = run_study(changed, out, client=client, progress=False, force=True)
    assert forced.computed == 6
    assert {r["duration"] for r in read_results(out)} == {0.5}


def test_cli_sweep_on_a_given_scheduler(tmp_path, client, capsys):
    from tramdyn.cli import main
    from tramdyn.cli import sweep as _sweep  # noqa: F401  (registers the command)

    study_file = tmp_path / "s.yaml"
    study_file.write_text(
        "base: curve\nset: {vehicle.name: module-a, duration: 0.5}\n"
        "grid: {speed: [4.0, 6.0]}\nmetrics: [frictional_energy]\n",
        encoding="utf-8",
    )
    out = tmp_path / "out"
    args = ["sweep", str(study_file), "--out", str(out), "--no-progress",
            "--scheduler", client.scheduler.address]
    assert main(args) == 0
    assert "2 run now" in capsys.readouterr().out
    assert len(read_results(out)) == 2
    assert main(args) == 0
    assert "2 already done" in capsys.readouterr().out


def test_cli_tune_edcs_reports_both_thresholds(tmp_path, client, capsys):
    from tramdyn.cli import main
    from tramdyn.cli import sweep as _sweep  # noqa: F401

    study_file = tmp_path / "tune.yaml"
    study_file.write_text(
        "base: edcs\nset: {vehicle.name: module-a, drive.mode: escs}\n"
        "cases:\n"
        "  - {track.curve.radius: 50, speed: 5.0, duration: 3.0}\n"
        "  - {track.curve: null, speed: 5.0, duration: 1.5}\n",
        encoding="utf-8",
    )
    plot = tmp_path / "margins.png"
    args = ["tune-edcs", str(study_file), "--out", str(tmp_path / "out"), "--no-progress",
            "--scheduler", client.scheduler.address, "--plot", str(plot)]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "torque threshold (switch off): (" in text
    assert "speed threshold (switch on): no case of this study bounds it" in text
    assert plot.stat().st_size > 1000
    rows = read_results(tmp_path / "out")
    curve = next(r for r in rows if r["curve_run"] == 1.0)
    tangent = next(r for r in rows if r["curve_run"] == 0.0)
    assert curve["shaft_active_fraction"] == tangent["shaft_active_fraction"] == 1.0
    # in the curve the shaft must work much harder than on the straight
    assert curve["torque_difference_sustained_B1"] > tangent["torque_reference_difference_max_B1"]
    assert main(args[:-2] + ["--plot", str(tmp_path / "m.svg")]) == 2


def test_mixed_type_columns_survive_a_resume_unchanged(tmp_path):
    """A column of mixed types (the envelope study's driver torque: "coasting" or a number) is
    stored as JSON text; read back it must give the values, so that a resumed study, which
    rewrites the whole table, does not encode the text once more (it did: '"\\"coasting\\""'
    after one resume, splitting one case into two in the envelope table)."""
    from tramdyn.sweep.run import write_results

    rows = [{"case_id": "a", "drive.driver_torque": "coasting"},
            {"case_id": "b", "drive.driver_torque": 686.4},
            {"case_id": "c", "drive.driver_torque": None}]
    write_results(tmp_path, rows)
    for _ in range(3):  # three resumes
        write_results(tmp_path, read_results(tmp_path) + [])
    assert [r["drive.driver_torque"] for r in read_results(tmp_path)] == ["coasting", 686.4, None]
    # a column of one type is stored as it is
    write_results(tmp_path, [{"case_id": "a", "x": 1.5}, {"case_id": "b", "x": 2.5}])
    assert [r["x"] for r in read_results(tmp_path)] == [1.5, 2.5]
