"""`tramdyn report`: the files of a real (short) route run, bad input, no half-written output,
and the page looked at in headless Chromium (Debian's ``chromium``; .ci/run installs it)."""

from __future__ import annotations

import csv
import shutil
import subprocess

import numpy as np
import pytest
import xarray as xr

from tramdyn.analysis import report, report_page
from tramdyn.cli import main
from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario
from tramdyn.sim.results import write_dataset

#: a short S-curve route (R 50 m, transitions, 6 m between) with the EDCS and the
#: speed-profile driver: about 15 s simulated with module A, a few EDCS events
ROUTE_RUN = [
    "vehicle.name=module-a",
    "track.curve=null",
    "track.route=[{tangent: 10}, {curve: {radius: 50, length: 15, direction: left, "
    "transition: 8}}, {tangent: 6}, {curve: {radius: 50, length: 15, direction: right, "
    "transition: 8}}, {tangent: 10}]",
    "drive.mode=edcs",
    "speed=6.0",
    "duration=30",
    "drive.speed_profile={limits: [[0, 6.0]], acceleration: 0.9, deceleration: 0.9, stops: []}",
    "solver.output_rate=100",
]


@pytest.fixture(scope="module")
def run_file(tmp_path_factory):
    data = build_simulation(load_scenario("curve", ROUTE_RUN)).run()
    assert data.attrs["status"] == "ok" and data.sizes["event"] >= 1
    path = tmp_path_factory.mktemp("run") / "run.nc"
    write_dataset(data, path)
    return path


@pytest.fixture(scope="module")
def report_dir(run_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "report"
    assert main(["report", str(run_file), "--out", str(out)]) == 0
    return out


def cli(capsys, *args: str) -> tuple[int, str, str]:
    code = main(list(args))
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_report_writes_the_page_its_figures_and_one_csv_row_per_segment(run_file, report_dir):
    names = {p.name for p in report_dir.iterdir()}
    assert names == {report.REPORT_FILE, report.SEGMENTS_FILE,
                     *(name for name, _ in report_page.FIGURES)}
    with xr.open_dataset(run_file, engine="h5netcdf") as data:
        n_segments = data.sizes["segment"]
        kinds = [str(k) for k in data["segment_kind"].values]
        solver_energy = float(data["frictional_energy"].sum())
    rows = list(csv.DictReader((report_dir / report.SEGMENTS_FILE).open()))
    assert len(rows) == n_segments == 9
    assert [r["kind"] for r in rows] == kinds
    # the table's energies plus what was dissipated off the segments: the run's, to the
    # output sampling (100 Hz) the table integrates over
    table_energy = sum(float(r["frictional_energy_B1_J"]) for r in rows)
    assert table_energy == pytest.approx(solver_energy, rel=0.02)
    assert sum(int(r["edcs_switchings_B1"]) for r in rows) >= 1
    page = (report_dir / report.REPORT_FILE).read_text()
    assert "run status: ok" in page and "segments.csv" in page
    for name, _ in report_page.FIGURES:
        assert f'src="{name}"' in page


def test_a_failed_run_is_reported_with_its_status_on_the_part_computed(capsys, tmp_path):
    # the same route with a Y/Q limit the first curve exceeds: the run stops early
    data = build_simulation(load_scenario(
        "curve", [*ROUTE_RUN, "solver.yq_limit=0.3", "solver.yq_distance=0.5"])).run()
    assert data.attrs["status"].startswith("failed")
    run = tmp_path / "failed.nc"
    write_dataset(data, run)
    code, out, err = cli(capsys, "report", str(run), "--out", str(tmp_path / "r"))
    assert code == 0, err
    assert "run status failed" in " ".join(out.split())
    page = (tmp_path / "r" / report.REPORT_FILE).read_text()
    assert f"run status: {data.attrs['status']}" in page
    assert 'class="status failed"' in page
    rows = list(csv.DictReader((tmp_path / "r" / report.SEGMENTS_FILE).open()))
    assert len(rows) == data.sizes["segment"]
    # the part computed: the bogie got only into the first few segments
    ran = [float(r["distance_B1_m"]) for r in rows]
    assert 0 < sum(ran) < 0.5 * sum(float(r["length_m"]) for r in rows)
    assert ran[-1] == 0.0


def test_a_streamed_file_gives_the_report_of_the_in_memory_run(run_file, report_dir, tmp_path):
    """The same run streamed to disk (windows of 2 s) gives the same segments.csv as the file
    of the in-memory run, and the same page but for the source and the timing attributes."""
    streamed = tmp_path / "streamed.nc"
    build_simulation(load_scenario("curve", ROUTE_RUN)).run(out=streamed, window=2.0).close()
    out = tmp_path / "r"
    assert main(["report", str(streamed), "--out", str(out)]) == 0
    assert (out / report.SEGMENTS_FILE).read_text() == (
        report_dir / report.SEGMENTS_FILE).read_text()
    page = (out / report.REPORT_FILE).read_text()
    assert "run status: ok" in page and 'id="partial"' not in page
    with xr.open_dataset(streamed, engine="h5netcdf") as data:
        assert "electrical_power" in data and data.sizes["event"] >= 1


def test_a_file_left_by_a_killed_streamed_run_is_reported_failed(capsys, monkeypatch,
                                                                 tmp_path):
    """A streamed run killed outright leaves RUN.partial.nc: its windows of records, the route
    and segments (written at the start), no run-level variables, status failed (incomplete).
    Here the kill comes after the last window was synced, before the run-level parts (finish
    only closes the file); a real SIGKILL: tests/cli/test_run_cli.py. The report says failed,
    says what is missing and tables the segments the vehicle got to."""
    from tramdyn.sim.results import RUNNING_STATUS, ResultsStream

    def killed(self, meta, stop_times=None):  # noqa: ARG001
        self._file.close()
        return self.partial

    monkeypatch.setattr(ResultsStream, "finish", killed)
    path = tmp_path / "run.nc"
    build_simulation(load_scenario("curve", [*ROUTE_RUN, "duration=8"])).run(
        out=path, window=2.0).close()
    partial = tmp_path / "run.partial.nc"
    assert not path.exists() and partial.exists()
    with xr.open_dataset(partial, engine="h5netcdf") as data:
        assert "frictional_energy" not in data and "edcs_event_time" not in data
        n_segments = data.sizes["segment"]
    code, out, err = cli(capsys, "report", str(partial), "--out", str(tmp_path / "r"))
    assert code == 0, err
    assert "run status failed: incomplete" in " ".join(out.split())
    page = (tmp_path / "r" / report.REPORT_FILE).read_text()
    assert f"run status: {RUNNING_STATUS}" in page and 'class="status failed"' in page
    assert 'id="partial"' in page and "no EDCS events" in page
    rows = list(csv.DictReader((tmp_path / "r" / report.SEGMENTS_FILE).open()))
    assert len(rows) == n_segments == 9  # the route's, not one tangent rebuilt from the config
    ran = [float(r["distance_B1_m"]) for r in rows]
    assert ran[0] == pytest.approx(float(rows[0]["length_m"]), abs=0.1)  # 8 s at 6 m/s: 48 m
    assert ran[-1] == 0.0
    assert {name for name, _ in report_page.FIGURES} <= {p.name for p in (tmp_path / "r").iterdir()}


def test_older_files_get_their_segments_and_axle_positions_from_the_config(run_file):
    """Files written before the route geometry (and axle_offset) were stored: the same
    segments from ``track.curve`` and the same axle offsets from the vehicle."""
    data = build_simulation(load_scenario("curve", ["vehicle.name=module-a", "duration=0.2",
                                                    "drive.mode=solid"])).run()
    stored = report.route_segments(data)
    offsets = report.axle_offsets(data)
    route_names = [n for n in data.variables if str(n).startswith(("route_", "segment_"))]
    old = data.drop_vars([*route_names, "axle_offset"])
    assert "route_s" not in old.coords and "axle_offset" not in old.variables
    assert report.axle_offsets(old) == pytest.approx(offsets)
    rebuilt = report.route_segments(old)
    assert [g.kind for g in rebuilt] == [g.kind for g in stored]
    for a, b in zip(rebuilt, stored, strict=True):
        assert (a.start, a.end) == pytest.approx((b.start, b.end), abs=1e-9)
        assert a.radius == b.radius


def test_a_missing_file_is_one_line_naming_run(capsys, tmp_path):
    code, _, err = cli(capsys, "report", str(tmp_path / "none.nc"), "--out", str(tmp_path / "r"))
    assert code == 2 and err.count("\n") == 1 and err.startswith("error: RUN = ")
    assert not (tmp_path / "r").exists()


def test_a_file_that_is_not_netcdf_is_refused(capsys, tmp_path):
    bad = tmp_path / "run.nc"
    bad.write_text("not a NetCDF file\n")
    code, _, err = cli(capsys, "report", str(bad), "--out", str(tmp_path / "r"))
    assert code == 2 and err.count("\n") == 1 and "RUN" in err and "tramdyn run" in err
    assert not (tmp_path / "r").exists()


def test_a_netcdf_without_the_results_variables_names_the_missing_one(capsys, tmp_path):
    other = tmp_path / "other.nc"
    xr.Dataset({"x": ("t", np.arange(3.0))}).to_netcdf(other, engine="h5netcdf")
    code, _, err = cli(capsys, "report", str(other), "--out", str(tmp_path / "r"))
    assert code == 2 and err.count("\n") == 1 and "frictional_power" in err
    assert not (tmp_path / "r").exists()


def test_an_existing_folder_is_kept_unless_overwrite(capsys, run_file, tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "mine.txt").write_text("keep me")
    code, _, err = cli(capsys, "report", str(run_file), "--out", str(out))
    assert code == 2 and "--overwrite" in err
    assert [p.name for p in out.iterdir()] == ["mine.txt"]
    code, _, err = cli(capsys, "report", str(run_file), "--out", str(out), "--overwrite")
    assert code == 0, err
    assert (out / report.REPORT_FILE).exists() and not (out / "mine.txt").exists()
    assert [p.name for p in tmp_path.iterdir()] == ["r"]  # no temporary folders left


def test_a_failure_while_writing_leaves_no_output(capsys, monkeypatch, run_file, tmp_path):
    from tramdyn.analysis import report_figures

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(report_figures, "edcs", broken)
    out = tmp_path / "r"
    code, _, err = cli(capsys, "report", str(run_file), "--out", str(out))
    assert code == 1 and err.count("\n") == 1 and "disk full" in err
    assert list(tmp_path.iterdir()) == []  # neither the folder nor a temporary one


# -- the page in a browser ---------------------------------------------------------------


def chromium() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


needs_chromium = pytest.mark.skipif(
    chromium() is None,
    reason="Debian's chromium is not installed here (.ci/run installs it: apt-get install "
    "chromium)",
)
#: flags of a quiet, offline, throw-away headless browser (CI runs as root: no sandbox)
CHROMIUM_FLAGS = (
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-extensions", "--hide-scrollbars", "--virtual-time-budget=15000",
)


def browse(page, profile, *args: str) -> str:
    result = subprocess.run(
        [chromium(), *CHROMIUM_FLAGS, f"--user-data-dir={profile}", *args, page.as_uri()],
        capture_output=True, text=True, timeout=180, check=False,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    return result.stdout


def figures_state(page, profile) -> tuple[str, str]:
    """(data-figures, data-figures-loaded) of the page's body after the load event: the
    page's own script sets them from every <img>'s naturalWidth."""
    import re

    dom = browse(page, profile, "--dump-dom")
    body = re.search(r"<body[^>]*>", dom).group(0)
    state = re.search(r'data-figures="([^"]*)"', body).group(1)
    counts = re.search(r'data-figures-loaded="([^"]*)"', body)
    return state, counts.group(1) if counts else ""


@needs_chromium
def test_the_page_in_headless_chromium_shows_every_figure(report_dir, tmp_path):
    from PIL import Image

    page = report_dir / report.REPORT_FILE
    n = len(report_page.FIGURES)
    assert figures_state(page, tmp_path / "profile") == ("loaded", f"{n}/{n}")
    shot = tmp_path / "report.png"
    browse(page, tmp_path / "profile", f"--screenshot={shot}", "--window-size=1200,2600")
    image = np.asarray(Image.open(shot).convert("RGB"), dtype=float)
    assert image.shape[:2] == (2600, 1200)
    ink = np.any(image < 200, axis=2)  # not white or the light greys of the page
    assert ink.mean() > 0.03
    colours = np.unique(image.reshape(-1, 3)[::7].astype(int), axis=0)
    assert len(colours) > 200  # the figures' colour maps, lines and text antialiasing
    # the figures are drawn in the page: the middle third, where the route map and the
    # force plots sit, has ink in most of its rows
    rows = ink[900:1800].any(axis=1)
    assert rows.mean() > 0.5


@needs_chromium
def test_the_browser_check_sees_a_missing_figure(report_dir, tmp_path):
    """The check above can fail: the same page with one PNG gone reports it missing."""
    copy = tmp_path / "report"
    shutil.copytree(report_dir, copy)
    (copy / "yq.png").unlink()
    n = len(report_page.FIGURES)
    assert figures_state(copy / report.REPORT_FILE, tmp_path / "profile") == (
        "missing", f"{n - 1}/{n}")
