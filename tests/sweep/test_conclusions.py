"""Conclusion studies (issue 16): expansion into the reproduction's runs and the C1-C4 verdicts."""

from __future__ import annotations

import math

import pytest

from tramdyn.analysis import reproduce as rp
from tramdyn.errors import InputError
from tramdyn.sweep.conclusions import evaluate, shares
from tramdyn.sweep.study import load_study


def write_study(tmp_path, body: str):
    path = tmp_path / "study.yaml"
    path.write_text(body, encoding="utf-8")
    return load_study(path)


STUDY = """
name: tiny
base: edcs
conclusions: paper
seeds: [1, 2, 3]
set: {vehicle.name: module-a}
grid:
  contact.friction: [0.3, 0.5]
"""


def test_each_point_expands_into_the_runs_of_its_conclusions(tmp_path):
    study = write_study(tmp_path, STUDY)
    cases = study.expand()
    per_point = len(rp.runs_for(["fig2", "fig5", "fig11"], [1, 2, 3]))
    # 2 tangent x 3 seeds, 2 x 12 radii, 3 EDCS modes x 3 seeds
    assert per_point == 6 + 2 * len(rp.STEADY_RADII) + 9
    assert len(cases) == 2 * per_point
    assert len({c.case_id for c in cases}) == len(cases)
    assert {c.base for c in cases} == {"tangent", "curve", "edcs"}
    tangent = next(c for c in cases if c.run == "tangent-irw-seed2")
    assert tangent.overrides["track.irregularity.seed"] == 2
    assert tangent.overrides["drive.mode"] == "irw"
    assert tangent.overrides["vehicle.name"] == "module-a"
    # the point's values win over the run's own (extra overrides of the reproduction)
    edcs = next(c for c in cases if c.run == "edcs-full-solid-seed1")
    assert edcs.overrides["vehicle.load"] == "full"
    assert {c.overrides["contact.friction"] for c in cases} == {0.3, 0.5}
    assert study.metrics == ["frictional_energy", "steady_state"]


def test_metrics_are_implied_and_the_set_is_checked(tmp_path):
    with pytest.raises(InputError, match="study metrics"):
        write_study(tmp_path, STUDY + "metrics: [frictional_energy]\n")
    with pytest.raises(InputError, match="study conclusions"):
        write_study(tmp_path, STUDY.replace("conclusions: paper", "conclusions: mine"))


def synthetic_rows(study, tangent_irw=2.0, power_cross=150.0, force_cross=300.0, edcs=1.0):
    """Rows as a finished study would give, with known answers: B1 energies per run, steady
    force and power that cross at the given radii (solid larger below)."""
    rows = []
    for case in study.expand():
        run = case.run
        metrics = {}
        if run.startswith("tangent"):
            metrics["frictional_energy_B1"] = tangent_irw if "irw" in run else 1.0
        elif run.startswith("edcs-full"):
            mode = run.split("-")[2]
            metrics["frictional_energy_B1"] = {"edcs": edcs, "irw": 1.0, "solid": 1.3}[mode]
        else:
            radius = case.overrides["track.curve.radius"]
            solid = "solid" in run
            force = 1000.0 * (force_cross - radius) if solid else 0.0
            power = 10.0 * (power_cross - radius) if solid else 0.0
            metrics["steady_front_outer_lateral_force"] = -(5000.0 + force)  # sign: a right pull
            metrics["steady_frictional_power_B1"] = 2000.0 + power
        rows.append({"case_id": case.case_id, "status": "ok", **metrics})
    return rows


def test_the_verdicts_follow_known_answers(tmp_path):
    study = write_study(tmp_path, STUDY)
    records = evaluate(study, synthetic_rows(study))
    assert len(records) == 2
    for record in records:
        assert record["C1"] and record["tangent_energy_ratio"] == pytest.approx(2.0)
        assert record["C2"] and record["force_crossover_radius_m"] == pytest.approx(300.0)
        assert record["C3"] and record["power_crossover_radius_m"] == pytest.approx(150.0)
        assert record["C4"] and record["solid_to_edcs_ratio"] == pytest.approx(1.3)
    assert shares(records)["C1"] == (2, 2)


def test_the_verdicts_fail_where_the_paper_would(tmp_path):
    study = write_study(tmp_path, STUDY)
    # IRW dissipate less, power crosses above the force, EDCS 10 % above IRW
    records = evaluate(
        study, synthetic_rows(study, tangent_irw=0.8, power_cross=400.0, edcs=1.1)
    )
    record = records[0]
    assert record["C1"] is False and record["C2"] and record["C3"] is False
    assert record["C4"] is False
    # no force crossover in the sweep: solid exceeds IRW everywhere, power crossing inside
    records = evaluate(study, synthetic_rows(study, force_cross=1e4, power_cross=200.0))
    assert records[0]["force_crossover_radius_m"] == "> sweep"
    assert records[0]["C3"]
    # both crossovers beyond the sweep: their order, hence C3, is undecided
    records = evaluate(study, synthetic_rows(study, force_cross=1e4, power_cross=2e4))
    assert records[0]["power_crossover_radius_m"] == "> sweep" and records[0]["C3"] is None
    assert records[0]["C2"] and shares(records)["C3"] == (0, 0)
    # the power crossover inside the sweep, the force crossover beyond it: C3 holds
    records = evaluate(study, synthetic_rows(study, force_cross=1e4, power_cross=300.0))
    assert records[0]["C3"]
    # the force crossover inside, the power crossover beyond: C3 fails
    records = evaluate(study, synthetic_rows(study, force_cross=300.0, power_cross=2e4))
    assert records[0]["C3"] is False
    # a failed run leaves its conclusion undecided, not false
    rows = synthetic_rows(study)
    cases = {c.case_id: c for c in study.expand()}
    for row in rows:
        if cases[row["case_id"]].run == "tangent-irw-seed2":
            row["status"] = "failed"
    records = evaluate(study, rows)
    assert records[0]["C1"] is None and shares(records)["C1"] == (0, 0)
    assert not math.isnan(records[0]["solid_to_edcs_ratio"])


def test_the_table_and_figure_are_written(tmp_path):
    from tramdyn.sweep.conclusions import write_conclusions

    study = write_study(tmp_path, STUDY)
    records = evaluate(study, synthetic_rows(study, tangent_irw=0.8))
    paths = write_conclusions(study, tmp_path, records)
    csv_path, md_path, png_path = paths
    text = md_path.read_text(encoding="utf-8")
    assert "| C1: IRW dissipate more" in text and "0 of 2 points | 0 %" in text
    assert "| C2: solid axles' front-outer" in text and "2 of 2 points | 100 %" in text
    assert csv_path.read_text(encoding="utf-8").count("\n") == 3  # header + 2 points
    assert png_path.stat().st_size > 10_000


def test_the_robustness_study_of_the_docs_loads():
    """docs/studies/robustness.yaml: every point's overrides validate for every run."""
    from pathlib import Path

    from tramdyn.scenarios.build import vehicle_tree
    from tramdyn.scenarios.schema import load_scenario

    path = Path(__file__).resolve().parents[2] / "docs" / "studies" / "robustness.yaml"
    study = load_study(path)
    cases = study.expand()
    points = {c.point for c in cases}
    assert len(points) >= 16
    seen = set()
    for case in cases:
        if case.point in seen:
            continue
        seen.add(case.point)
        scenario = load_scenario(case.base, case.set_args())
        vehicle_tree(scenario.vehicle.name, None, scenario.vehicle.overrides)
