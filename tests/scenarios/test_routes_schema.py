"""Scenario keys track.route / track.polyline / drive.speed_profile: --set with YAML flow syntax
on every preset, one geometry only, relative route files, and the preset ``line``."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from tramdyn.drive.speed_profile import limits_for_route
from tramdyn.errors import InputError
from tramdyn.scenarios.schema import PRESET_DIR, load_scenario, preset_names
from tramdyn.track.route import route_from_items, route_from_spec

ROUTE = "[{tangent: 50}, {curve: {radius: 60, length: 30, direction: right, transition: 10}}, " \
        "{tangent: 8}, {curve: {radius: 60, length: 30, transition: 10}}, {tangent: 40}]"


@pytest.mark.parametrize("preset", preset_names())
def test_route_with_set_on_every_preset(preset):
    scenario = load_scenario(preset, ["track.curve=null", f"track.route={ROUTE}"])
    assert scenario.track.curve is None
    route = route_from_spec(scenario.track)
    assert route.length == pytest.approx(50 + 10 + 30 + 10 + 8 + 10 + 30 + 10 + 40)
    assert [g.kind for g in route.segments].count("curve") == 2


def test_a_route_and_a_curve_together_are_refused():
    with pytest.raises(InputError, match="track.curve and track.route"):
        load_scenario("curve", [f"track.route={ROUTE}"])
    with pytest.raises(InputError, match="track.route and track.polyline"):
        load_scenario("tangent", [f"track.route={ROUTE}", "track.polyline=x.csv"])


def test_route_files_are_taken_from_the_scenario_file_folder(tmp_path, monkeypatch):
    folder = tmp_path / "study"
    folder.mkdir()
    (folder / "route.csv").write_text("s,curvature\n0,0\n30,0.01\n60,0.01\n")
    (folder / "run.yaml").write_text(yaml.safe_dump({
        "speed": 5.0, "duration": 2.0, "track": {"route": "route.csv"},
    }))
    monkeypatch.chdir(tmp_path)  # not the scenario's folder
    scenario = load_scenario(str(folder / "run.yaml"))
    assert scenario.track.route == str(folder / "route.csv")
    # given with --set, a relative path is the current folder's
    with pytest.raises(InputError, match="existing CSV file"):
        load_scenario(str(folder / "run.yaml"), ["track.route=route.csv"])


def test_the_leading_axle_starts_at_the_route_start_and_the_run_ends_at_its_end():
    from tramdyn.scenarios.build import build_simulation

    sim = build_simulation(load_scenario(
        "curve", ["vehicle.name=module-a", "track.curve=null", f"track.route={ROUTE}"]))
    assert sim.start + sim.front_axle_x == pytest.approx(0.0)
    assert sim.end_position == pytest.approx(198.0)
    assert sim.layout.end == pytest.approx(198.0)
    assert sim.route.source == "segments"


# -- the preset line ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def line():
    scenario = load_scenario("line")
    return scenario, route_from_spec(scenario.track)


def test_line_is_a_two_to_three_km_line_with_the_contract_features(line):
    scenario, route = line
    assert 2000.0 <= route.length <= 3000.0
    curves = [g for g in route.segments if g.kind == "curve"]
    radii = [g.radius for g in curves]
    assert min(radii) == 25.0 and max(radii) == 500.0
    # an S-curve and a reverse curve: opposite curves with 6-15 m of tangent between
    pieces = list(route.segments)
    reversals = []
    for i, piece in enumerate(pieces):
        if piece.kind != "tangent" or not 6.0 <= piece.end - piece.start <= 15.0:
            continue
        before = [g for g in pieces[:i] if g.kind == "curve"][-1]
        after = [g for g in pieces[i + 1 :] if g.kind == "curve"][0]
        if before.direction != after.direction:
            reversals.append((before.radius, piece.end - piece.start, after.radius))
    assert len(reversals) == 2, reversals
    # transitions and cant on the larger radii, none on the street corners
    for curve in curves:
        i = pieces.index(curve)
        has_transition = pieces[i - 1].kind == "transition"
        assert has_transition == (curve.radius >= 150.0), curve
        assert (curve.cant > 0.0) == (curve.radius >= 150.0), curve
    stops = scenario.drive.speed_profile.stops
    assert len(stops) == 2
    for s, dwell in stops:  # at stops on tangents, well away from the curves
        piece = next(g for g in pieces if g.start <= s < g.end)
        assert piece.kind == "tangent" and min(s - piece.start, piece.end - s) > 40.0
        assert dwell > 0.0


def test_line_speed_limits_follow_the_radius_rule(line):
    scenario, route = line
    expected = limits_for_route(route, line_speed=50.0 / 3.6)
    given = scenario.drive.speed_profile.limits
    assert len(given) == len(expected)
    np.testing.assert_allclose(np.array(given, dtype=float), np.array(expected), rtol=1e-12)
    # uncompensated lateral acceleration at each curve's limit: at most 0.8 m/s²
    for curve in (g for g in route.segments if g.kind == "curve"):
        limit = [v for s, v in given if s <= curve.start + 1.0][-1]
        uncompensated = limit**2 / curve.radius - 9.80665 * curve.cant / 1.5
        assert uncompensated <= 0.8 + 1e-9, (curve, limit)


def test_line_preset_file_documents_its_rule():
    text = (PRESET_DIR / "line.yaml").read_text()
    assert "limits_for_route" in text and "0.8 m/s^2" in text
    assert route_from_items(yaml.safe_load(text)["track"]["route"]).length == pytest.approx(
        2365.0)
    assert math.isclose(yaml.safe_load(text)["drive"]["speed_profile"]["deceleration"], 0.9)
