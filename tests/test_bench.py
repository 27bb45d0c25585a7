"""The bench package's writers (issue 20, item 4): docs/performance.md from a small made-up
results dict and from the committed JSON, the targets' verdicts, the shared JSON and Markdown
writer, and the command line. Nothing here measures anything."""

from __future__ import annotations

import copy
import json
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:  # bench/ is a package at the repository root, not installed
    sys.path.insert(0, str(ROOT))

from bench import report  # noqa: E402
from bench.performance import cli, common, ivp, page, scaling, sections  # noqa: E402
from bench.performance.targets import targets, verdict  # noqa: E402

MACHINE = {"cpu_model": "Test CPU", "cores_online": 2, "pinned_core": 1, "cores_allowed": [0, 1],
           "commit": "abc1234",
           "modified_sources": [], "system": "Linux 6", "python": "3.11.0", "numpy": "2",
           "scipy": "1", "numba": "0.6"}


def stamp(section: dict) -> dict:
    """What cli.run_section adds to every section's results."""
    return {**section, "machine": MACHINE, "measured_at": "2030-01-01T00:00:00+00:00",
            "load_average_start": [0.5, 0.5, 0.5], "load_average_end": [1.25, 1.0, 1.0],
            "command": "python bench/bench_performance.py --test", "quick": False}


def realtime_row(vehicle: str, median: float, layout: str | None = None) -> dict:
    return {"vehicle": vehicle, "layout": layout, "method": "ros2", "status": "ok",
            "realtime_factor_best": median + 1.0, "realtime_factor_median": median,
            "realtime_factor_cpu_median": median, "cpu_share_min": 1.0, "wall_s_median": 0.5,
            "n_steps": 1000, "n_rejected": 3, "n_rhs": 2500, "n_rhs_estimated": False,
            "n_jacobians": 12, "time_step_ms": 0.5, "min_step_ms": 0.01, "max_step_ms": 2.0,
            "us_per_step_best": 12.5, "us_per_rhs_best": 5.0,
            "compile_or_cache_load_s_first": 0.25, "equilibrium_s_median": 0.75,
            "build_s_median": 0.125}


def accuracy_row(case: str, preset: str, energy_b1: float, peak: float) -> dict:
    return {
        "vehicle": "tram35", "case": case, "preset": preset, "method": "ros2",
        "time_step_ms": 0.5, "counters": {"n_accepted": 900, "n_rejected": 4},
        "errors": {"frictional_energy": {"B1": energy_b1, "B2": -energy_b1 / 2},
                   "frictional_energy_total": energy_b1 / 4,
                   "frictional_energy_max_abs": abs(energy_b1),
                   "peak_lateral_force": {"B1A1L": peak}, "peak_lateral_force_max_abs": peak,
                   "peak_yq": 0.001},
        "reference_check": {"frictional_energy_max_abs": 1e-5,
                            "peak_lateral_force_max_abs": 2e-5},
        "reference_metrics": {"frictional_energy_J": {"B1": 1234.5, "B2": 600.0},
                              "peak_lateral_force_N": {"B1A1L": 25_000.0}, "peak_yq": 0.4567,
                              "peak_yq_wheel": "B1A1L", "peak_yq_time_s": 3.25},
        "reference": {"stale": False, "computed_at": "2029-12-31T00:00:00+00:00"},
    }


def fake_report() -> dict:
    """Every section, small, with numbers chosen on both sides of the targets."""
    time_rows = [{"duration_s": d, "wall_s": 0.1 * d, "cpu_s": 0.1 * d + 0.2, "cpu_share": 1.0,
                  "realtime_factor": 10.0, "n_steps": 100, "n_rhs": 250, "status": "ok"}
                 for d in (2.0, 4.0, 8.0)]
    size_rows = [{"layout": layout, "n_carbodies": len(layout), "n_bogies": layout.count("A"),
                  "n_bodies": 10 * len(layout), "n_wheels": 8 * len(layout),
                  "n_state": 100 * len(layout), "wall_per_simulated_s": 0.05 * len(layout),
                  "cpu_per_simulated_s": 0.05 * len(layout), "cpu_share": 1.0, "n_rhs": 250,
                  "us_per_rhs": 2.0 + 3.0 * len(layout), "status": "ok"}
                 for layout in ("A", "ABA", "ABABA")]
    solve_ivp = [{"method": "RK45", "finished": True, "message": "ok", "wall_s": 4.0,
                  "wall_per_simulated_s": 20.0, "nfev": 5000, "njev": None,
                  "frictional_energy_J": {"B1": 101.0}},
                 {"method": "BDF", "finished": False, "message": "did not finish",
                  "wall_s": 30.0, "wall_per_simulated_s": 300.0, "nfev": 800, "njev": 3}]
    own = [{"method": "ros2", "status": "ok", "wall_s": 0.2, "wall_per_simulated_s": 1.0,
            "n_rhs": 600, "n_jacobians": 5, "frictional_energy_J": {"B1": 100.0}}]
    ivp.compare(solve_ivp, own[0])
    breakdown = dict.fromkeys(("interpreter_s", "import_s", "scenario_s", "build_s",
                               "cache_load_s", "equilibrium_s", "upper_bound_s"), 0.125)
    breakdown["to_first_step_s"] = 2.0
    cold = {"wall_s": 70.0, "exit_code": 0, "max_rss_MB": 800.0,
            "attrs": {"compile_time_s": 50.0, "setup_time_s": 1.0, "wall_time_s": 5.0}}
    return {"machine": MACHINE, "sections": {
        "realtime": stamp({"duration_s": 15.0, "repeat": 3, "default_method": "ros2",
                           "rows": [realtime_row("tram35", 31.0),
                                    realtime_row("module-a", 120.0),
                                    realtime_row("tram35", 40.0, "A")]}),
        "accuracy": stamp({"duration_s": 15.0, "default_method": "ros2",
                           "reference_time_step_s": 1 / 24000, "reference_check_time_step_s":
                           1 / 12000, "rows": [accuracy_row("tram35", "edcs", 0.001, 0.05),
                                               accuracy_row("tangent IRW seed 1", "tangent",
                                                            -0.01, 0.01)]}),
        "scaling": stamp({"method": "ros2", "repeat": 1, "size_duration_s": 2.0,
                          "time_rows": time_rows, "size_rows": size_rows,
                          "fits": scaling.fits_of(time_rows, size_rows)}),
        "ivp": stamp({"window_s": 0.2, "rtol": 1e-6, "cap_s": 30.0, "cases": [
            {"vehicle": "module-a", "solve_ivp": solve_ivp, "tramdyn": own,
             "python_rhs_call_us": 7.25, "n_state": 78}]}),
        "startup": stamp({"tramdyn_command": "tramdyn run edcs", "cold": cold,
                          "warm_cli": [{**cold, "wall_s": 3.0, "max_rss_MB": 300.0}],
                          "warm_instrumented": [breakdown], "warm_breakdown": breakdown,
                          "warm_overhead_s": 2.0}),
        "memory": stamp({"tramdyn_command": "tramdyn run edcs --out m.nc", "run": {
            "max_rss_MB": 600.0, "wall_s": 4.5, "exit_code": 0, "file_MB": 12.25,
            "attrs": {"wall_time_s": 1.5}}}),
        "kernels": stamp({"wheel_contact": {"results": {"she": {"ns_per_call": 1500.0}}},
                          "drive": {"failed": "exit code 1: boom"}}),
    }}


ENGINE = {"machine": "Test CPU, 2 cores, Linux", "python": "3.11.0", "runs": [
    {"vehicle": "module-a", "preset": "curve", "mode": "irw", "simulated_s": 10.0,
     "realtime_factor": 12.5, "us_per_step": 40.0, "us_per_rhs": 10.0, "time_step_ms": 0.3333}]}


def verdicts(report_: dict) -> dict[str, str]:
    return {t["name"]: verdict(t["pass"]) for t in targets(report_)}


def test_the_targets_follow_the_numbers():
    result = verdicts(fake_report())
    assert result == {
        "full tram (tram35), edcs 15 s, warm, one core": "pass",  # 31x >= 30x
        "single module (module-a), edcs 15 s, warm, one core": "**fail**",  # 120x < 150x
        "frictional energy per bogie against rk4 at 1/24 ms, edcs": "pass",  # 0.1 % <= 0.2 %
        "B1's single-wheel peak lateral forces against rk4 at 1/24 ms, edcs": "**fail**",  # 5 %
        "IRW tangent frictional energy (B1, the reproduction's number) against rk4 at 1/24 ms":
            "pass",  # |-1 %| <= 2 %
        "cold start of `tramdyn run edcs` (empty numba cache)": "**fail**",  # 70 s >= 60 s
        "warm start overhead (process start to the first time step)": "pass",  # 2 s < 3 s
        # issue 19's bounds on the same numbers: 70 s > 15 s, 2 s > 1.5 s
        "cold start of `tramdyn run edcs` (empty numba cache), issue 19": "**fail**",
        "warm start overhead (process start to the first time step), issue 19": "**fail**",
        "linear scaling in simulated time (2, 4, 8 s)": "pass",  # exactly linear
        "linear scaling in vehicle size (1, 3, 5 carbodies)": "pass",
        "ratio to scipy solve_ivp on the same RHS (cost per simulated s)": "pass",  # 20x, 300x
        "peak memory, tram35 edcs 15 s, default recording": "**fail**",  # 600 MB >= 500 MB
    }
    slow = fake_report()
    slow["sections"]["realtime"]["rows"][0]["status"] = "failed: diverged"
    assert verdicts(slow)["full tram (tram35), edcs 15 s, warm, one core"] == "**fail**"
    assert set(verdicts({}).values()) == {"not measured"}


def test_the_page_from_a_small_results_dict(tmp_path):
    path = tmp_path / "performance.md"
    engine_json = tmp_path / "engine.json"
    report.write_json(engine_json, ENGINE)
    page.write_docs(fake_report(), path, engine_json)
    text = path.read_text(encoding="utf-8")
    assert text.startswith("# Performance\n") and text.endswith(" |\n")  # the kernels table
    headings = [line for line in text.splitlines() if line.startswith("## ")]
    assert headings == [
        "## Targets (issues 8 and 19)", "## a. Real-time factor",
        "## b. Accuracy against a tight reference", "## c. Scaling",
        "## d. Baseline: scipy `solve_ivp` on the same right-hand side", "## e. Start-up",
        "## f. Peak memory", "## Engine by preset (bench/bench_engine.py)", "## Kernels"]
    assert "Machine: **Test CPU**, 2 cores" in text
    assert ("_Measured 2030-01-01T00:00:00+00:00, core 1 of Test CPU (2 cores), load average "
            "0.50 at start, 1.25 at end; commit abc1234; "
            "`python bench/bench_performance.py --test`._") in text
    # a row of each part, as the writers format it
    assert ("| tram35 | ros2 | 32.00 | 31.00 | 31.00 | 1.00 | 0.500 | 1000 | 3 | 2500 | 12 | "
            "0.5000 | 0.01 / 2 | 12.5 | 5.0 | 0.25 | 0.75 | 0.12 | ok |") in text
    assert "| tram35 layout A | ros2 | 41.00 |" in text
    assert ("| tram35 | ros2 | B1 +0.100 %, B2 -0.050 % | +0.025 % | B1A1L +5.000 % | "
            "+0.100 % | 0.5000 | 900 / 4 | 0.0010 % | 0.0020 % |") in text
    assert "| tram35 | B1 1.2345, B2 0.6000 | B1A1L 25.00 | 0.457 (B1A1L, 3.25 s) |" in text
    assert "| module-a | solve_ivp RK45 | yes | 4.00 | 20.00 | 5000 | – | 20.0 | B1 +1.000 % |" \
        in text
    assert "| module-a | solve_ivp BDF | did not finish | 30.00 | 300.00 | 800 | 3 | 300.0 | – |" \
        in text
    assert "module-a 7.2 µs (78 states)" in text
    assert "| cold (empty cache) | 70.0 | 50.00 | 1.00 | 5.00 | 65.00 | 800 |" in text
    assert "**600 MB**" in text and "peaks at 800 MB" in text
    assert "| module-a | curve | irw | 12.50 | 40.0 | 10.0 | 0.3333 |" in text
    assert "| `bench/bench_drive.py` | failed (exit code 1: boom) |  |" in text
    assert "| wheel_contact (she): geometry lookup" in text and "| 1.50 |" in text
    # the fits of exactly linear data
    assert "Linear fit, CPU time: 0.1000 s per simulated s + 0.200 s, R² = 1.00000." in text
    assert "| rhs cost vs carbodies | 3.00000 | 2.0000 | 1.00000 |" in text


def test_a_section_missing_or_in_an_older_format_and_no_engine_json():
    results = fake_report()
    del results["sections"]["memory"]
    del results["sections"]["accuracy"]["rows"][0]["errors"]
    text = "\n".join(page.page_lines(results, None))
    assert "## f. Peak memory\n\nNot measured yet (`--memory`).\n" in text
    assert ("## b. Accuracy against a tight reference\n\nThe stored results are in an older "
            "format: measure this section again.") in text
    assert "`bench/results/engine.json` not found." in text
    assert "| peak memory, tram35 edcs 15 s | < 500 MB | – | not measured |  |" in text
    assert ("| b. Accuracy against a tight reference | see issues 8 and 19 | – | not measured | "
            "results in an older format: measure this section again |") in text


def test_the_committed_page_is_the_rendering_of_the_committed_results():
    """docs/performance.md is generated: re-measuring a section means regenerating the page
    (``python bench/bench_performance.py --docs``)."""
    lines = page.page_lines(report.read_json(common.RESULTS), report.read_json(common.ENGINE_JSON))
    expected = "\n".join(lines).rstrip() + "\n"
    assert (ROOT / "docs" / "performance.md").read_text(encoding="utf-8") == expected


def test_the_route_memory_table_in_the_docs_is_the_writers():
    from bench import bench_route_memory

    result = report.read_json(report.RESULTS / "route_memory_edcs.json")
    assert bench_route_memory.markdown(result) in (ROOT / "docs" / "routes.md").read_text(
        encoding="utf-8")


def test_report_writers(tmp_path):
    assert report.table(["a", "b"], [[1, "x"], [2.5, None]]) == [
        "| a | b |", "|---|---|", "| 1 | x |", "| 2.5 | None |", ""]
    assert (report.fmt(None), report.fmt(1.23456, 3), report.fmt(7)) == ("–", "1.235", "7")
    assert (report.pct(None), report.pct(-0.0123)) == ("–", "-1.230 %")
    data = {"x": [1.5, 2], "nested": {"y": "z"}}
    path = tmp_path / "sub" / "r.json"
    report.write_json(path, data)
    assert path.read_text() == json.dumps(data, indent=2) + "\n"
    assert report.read_json(path) == data and report.read_json(tmp_path / "none.json") == {}
    # the committed results come back byte for byte through the writer
    committed = common.RESULTS.read_text(encoding="utf-8")
    assert report.json_text(json.loads(committed)) == committed


def test_sections_are_registered_in_order_with_their_parts():
    assert list(sections.SECTIONS) == ["realtime", "accuracy", "scaling", "ivp", "startup",
                                       "memory", "kernels"]
    for name, module in sections.SECTIONS.items():
        assert module.NAME == name and callable(module.measure) and callable(module.document)
    assert {module for module, _ in page.PARTS} == set(sections.SECTIONS.values())
    changed = copy.deepcopy(fake_report())
    changed["sections"]["realtime"]["rows"][1]["realtime_factor_median"] = 151.0
    assert verdicts(changed)["single module (module-a), edcs 15 s, warm, one core"] == "pass"


def test_a_run_merges_its_sections_into_the_json_and_keeps_a_failed_ones(tmp_path,
                                                                         monkeypatch):
    """The command's orchestration with made-up sections: a measured section replaces its
    entry (stamped with when, where and how), a failing one keeps its previous results and
    makes the command fail, the page is written from the merged JSON."""
    previous = fake_report()
    json_path, doc = tmp_path / "performance.json", tmp_path / "performance.md"
    report.write_json(json_path, previous)
    measured = {k: v for k, v in previous["sections"]["realtime"].items()
                if k in ("duration_s", "repeat", "default_method", "rows")}
    measured["rows"] = [realtime_row("tram35", 29.0), realtime_row("module-a", 155.0)]

    def broken(options):
        raise ValueError("no such layout")

    monkeypatch.setitem(sections.SECTIONS, "realtime",
                        SimpleNamespace(measure=lambda options: copy.deepcopy(measured)))
    monkeypatch.setitem(sections.SECTIONS, "scaling", SimpleNamespace(measure=broken))
    argv = ["--realtime", "--scaling", "--docs", "--json", str(json_path), "--doc", str(doc)]
    with pytest.raises(SystemExit, match="failed sections: scaling"):
        cli.measure_and_report(cli.parse(argv), argv, lambda: MACHINE)
    merged = report.read_json(json_path)
    realtime = merged["sections"]["realtime"]
    assert realtime["rows"] == measured["rows"] and realtime["machine"] == MACHINE
    assert realtime["command"] == "python bench/bench_performance.py " + " ".join(argv)
    assert realtime["quick"] is False and realtime["section_wall_s"] >= 0.0
    for name in ("scaling", "accuracy", "ivp", "startup", "memory", "kernels"):
        assert merged["sections"][name] == previous["sections"][name]
    text = doc.read_text(encoding="utf-8")
    assert "| full tram (tram35), edcs 15 s, warm, one core | >= 30x real time (median) | " \
        "29.00x median, 30.00x best (ros2) | **fail** |" in text
    assert "| single module (module-a), edcs 15 s, warm, one core | >= 150x real time " \
        "(median) | 155.00x median, 156.00x best (ros2) | pass |" in text


def test_the_start_up_child_runs_without_pinning(monkeypatch):
    """Section e's instrumented child is this command with ``--child-startup OUT``: it runs
    the child's steps, not the sections, and leaves the affinity it inherited."""
    calls = []
    monkeypatch.setattr(cli, "child_startup", calls.append)
    monkeypatch.setattr(cli, "pin_to_one_core", lambda cpu: pytest.fail("pinned"))
    cli.main(["--child-startup", "out.nc"])
    assert calls == ["out.nc"]
    assert cli.parse([]).child_startup is None


@pytest.mark.parametrize("command", [["bench/bench_performance.py"], ["-m", "bench.performance"]])
def test_the_command_line_helps_without_importing_numba(command):
    """``--help`` exits 0; importing the package loads neither numba nor numpy (the benchmark
    pins its core and thread counts before they are imported)."""
    out = subprocess.run([sys.executable, *command, "--help"], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert "--realtime" in out.stdout and "--docs" in out.stdout
    probe = ("import sys; import bench.performance.cli; "
             "print(sorted(m for m in ('numba', 'numpy', 'tramdyn') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True,
                         text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"
