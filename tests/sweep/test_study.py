"""Study files: expansion of grid, cases and seeds; stable case ids; fingerprints; bad input."""

from __future__ import annotations

import itertools
import json

import pytest

from tramdyn.errors import InputError
from tramdyn.sweep.study import SEED_KEY, case_hash, load_study, study_preset_names

CONTRACT = """
base: edcs
set: {vehicle.name: module-a, duration: 8}
grid:
  track.curve.radius: [50, 100]
  vehicle.load: [tare, full]
cases:
  - {speed: 5.0}
seeds: [1, 2]
metrics: [frictional_energy, edcs_off_delay, edcs_on_delay, edcs_switch_count]
"""


def _study(tmp_path, text):
    path = tmp_path / "study.yaml"
    path.write_text(text, encoding="utf-8")
    return load_study(path)


def test_contract_expands_to_the_product_plus_cases_times_seeds(tmp_path):
    cases = _study(tmp_path, CONTRACT).expand()
    assert len(cases) == (2 * 2 + 1) * 2
    points = {
        (
            c.overrides.get("track.curve.radius"),
            c.overrides.get("vehicle.load"),
            c.overrides.get("speed"),
            c.overrides[SEED_KEY],
        )
        for c in cases
    }
    expected = {(r, load, None, s) for r in (50, 100) for load in ("tare", "full") for s in (1, 2)}
    expected |= {(None, None, 5.0, s) for s in (1, 2)}
    assert points == expected
    for case in cases:
        assert case.overrides["vehicle.name"] == "module-a"
        assert case.overrides["duration"] == 8
    assert len({c.case_id for c in cases}) == len(cases)


def test_case_ids_are_stable_and_order_independent(tmp_path):
    reordered = CONTRACT.replace(
        "  track.curve.radius: [50, 100]\n  vehicle.load: [tare, full]\n",
        "  vehicle.load: [full, tare]\n  track.curve.radius: [100, 50]\n",
    )
    first = {c.case_id for c in _study(tmp_path, CONTRACT).expand()}
    second = {c.case_id for c in _study(tmp_path, reordered).expand()}
    assert first == second
    assert case_hash("edcs", {"a": 1, "b": 2}) == case_hash("edcs", {"b": 2, "a": 1})
    assert case_hash("edcs", {"a": 1}) != case_hash("edcs", {"a": 2})
    assert case_hash("edcs", {"a": 1}) != case_hash("curve", {"a": 1})


def test_fingerprint_changes_with_the_definition_only(tmp_path):
    study = _study(tmp_path, CONTRACT)
    renamed = _study(tmp_path, CONTRACT + "name: other\n")
    changed = _study(tmp_path, CONTRACT.replace("duration: 8", "duration: 9"))
    fewer_metrics = _study(tmp_path, CONTRACT.replace(", edcs_switch_count", ""))
    assert study.fingerprint() == renamed.fingerprint()
    assert study.fingerprint() != changed.fingerprint()
    assert study.fingerprint() != fewer_metrics.fingerprint()


def test_case_overrides_round_trip_through_set_arguments(tmp_path):
    from tramdyn.scenarios.schema import load_scenario

    case = _study(tmp_path, CONTRACT).expand()[0]
    scenario = load_scenario("edcs", case.set_args())
    assert scenario.vehicle.name == "module-a"
    assert scenario.duration == 8
    assert scenario.track.curve.radius == case.overrides["track.curve.radius"]
    assert scenario.track.irregularity.seed == case.overrides[SEED_KEY]


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("set: {duration: 1}\n", "study base"),
        ("base: curve\nbogus: 1\n", "study key"),
        ("base: curve\ngrid: {speed: 5}\n", "study grid.speed"),
        ("base: curve\ngrid: {speed: []}\n", "study grid.speed"),
        ("base: curve\ncases: [5]\n", "study cases"),
        ("base: curve\nseeds: [1.5]\n", "study seeds"),
        ("base: curve\nlinked: {op: [5]}\n", "study linked.op"),
        ("base: curve\nlinked: {op: []}\n", "study linked.op"),
        ("base: curve\nlinked: {op: [{}]}\n", "study linked.op"),
        ("base: curve\ngrid: {speed: [1]}\nlinked: {op: [{speed: 2}]}\n", "study linked.op"),
        ("base: curve\nlinked: {a: [{track.curve: null}], b: [{track.curve.radius: 50}]}\n",
         "study linked.b"),
        ("base: curve\nmetrics: [no_such_metric]\n", "study metric"),
        ("- just a list\n", "study file"),
    ],
)
def test_bad_study_is_an_input_error_naming_the_field(tmp_path, text, field):
    with pytest.raises(InputError) as info:
        _study(tmp_path, text)
    assert info.value.field == field


def test_missing_study_file(tmp_path):
    with pytest.raises(InputError, match="study"):
        load_study(tmp_path / "absent.yaml")


def test_presets_load():
    for name in study_preset_names():
        assert load_study(name).expand()


LINKED = """
base: curve
set: {vehicle.name: module-a}
grid:
  vehicle.load: [tare, full]
linked:
  operating_point:
    - {track.curve.radius: 25, speed: 3.5}
    - {track.curve.radius: 100, speed: 7.1, duration: 9}
cases:
  - {speed: 5.0}
"""


def test_linked_axes_are_crossed_with_the_grid_and_keep_their_keys_together(tmp_path):
    study = _study(tmp_path, LINKED)
    cases = study.expand()
    assert len(cases) == 2 * 2 + 1
    points = sorted(
        (c.overrides.get("vehicle.load") or "", c.overrides.get("track.curve.radius") or 0,
         c.overrides["speed"], c.overrides.get("duration"))
        for c in cases
    )
    assert points == sorted([
        ("tare", 25, 3.5, None), ("full", 25, 3.5, None),
        ("tare", 100, 7.1, 9), ("full", 100, 7.1, 9),
        ("", 0, 5.0, None),
    ])
    assert "linked" in study.definition()
    # a study without linked axes keeps the definition (and fingerprint) it had before
    assert "linked" not in _study(tmp_path, CONTRACT).definition()
    reordered = _study(tmp_path, LINKED.replace(
        "    - {track.curve.radius: 25, speed: 3.5}\n", "").replace(
        "duration: 9}\n", "duration: 9}\n    - {track.curve.radius: 25, speed: 3.5}\n"))
    assert {c.case_id for c in reordered.expand()} == {c.case_id for c in cases}


# ---- the section 4.3 presets -------------------------------------------------------------

BRAKING_DECELERATION = 0.9  # [m/s^2] Barbera et al. 2014, section 4.3.1
RADII = (25, 50, 100, 200)  # [m] "from 25 to 200 m"
LATERAL_ACCELERATIONS = (0.5, 0.8)  # [m/s^2]


def _vehicle(name, load):
    from tramdyn.scenarios.build import vehicle_tree
    from tramdyn.vehicle.model import build_vehicle

    return build_vehicle(vehicle_tree(name), load, "irw")


def _torque_for_deceleration(name, load):
    """Driver torque per wheel [N m] for 0.9 m/s^2: F = m a on every (motored) wheel."""
    vehicle = _vehicle(name, load)
    wheels = 2 * vehicle.n_axles  # a hub motor on every wheel
    return vehicle.total_mass * BRAKING_DECELERATION * vehicle.nominal_radius / wheels


def _scenarios(preset):
    from tramdyn.scenarios.schema import load_scenario

    study = load_study(preset)
    return study, [(c, load_scenario(study.base, c.set_args())) for c in study.expand()]


def _torque_kind(scenario):
    from tramdyn.drive.torque_program import torque_program_from_spec

    torque = torque_program_from_spec(scenario.drive.driver_torque)(3.0)
    expected = _torque_for_deceleration(scenario.vehicle.name, scenario.vehicle.load)
    if torque == 0.0:
        return "coasting"
    assert abs(abs(torque) - expected) < 0.1, (torque, expected)  # [N m]
    return "traction" if torque > 0 else "braking"


@pytest.mark.parametrize(("preset", "mode"), [
    ("sensitivity-entrance", "escs"), ("sensitivity-exit", "irw"),
])
def test_sensitivity_preset_is_the_papers_grid(preset, mode):
    """Radius 25-200 m x lateral acceleration 0.5/0.8 m/s^2 x tare/full x irregularity
    none/ERRI high x coasting/traction/braking at 0.9 m/s^2, every combination once."""
    _, runs = _scenarios(preset)
    curve = [(c, s) for c, s in runs if s.track.curve is not None]
    found = []
    for _, scenario in curve:
        radius = scenario.track.curve.radius
        acceleration = scenario.speed**2 / radius
        nearest = min(LATERAL_ACCELERATIONS, key=lambda a: abs(a - acceleration))
        assert acceleration == pytest.approx(nearest, rel=2e-3)
        assert scenario.drive.mode == mode
        assert not scenario.variable_speed  # the speed (and so the acceleration) is held
        found.append((radius, nearest, scenario.vehicle.load, scenario.track.irregularity.level,
                      _torque_kind(scenario)))
    expected = itertools.product(
        RADII, LATERAL_ACCELERATIONS, ("tare", "full"), ("none", "high"),
        ("coasting", "traction", "braking"),
    )
    assert sorted(found) == sorted(expected)  # each combination exactly once


def _axle_span(scenario):
    vehicle = _vehicle(scenario.vehicle.name, scenario.vehicle.load)
    axles = vehicle.body_x0[vehicle.axle_body]
    return float(axles.max() - axles.min())


def test_entrance_cases_last_until_the_last_bogie_has_held_the_threshold():
    from tramdyn.sweep.metrics import HOLD_TIME

    _, runs = _scenarios("sensitivity-entrance")
    for _, scenario in runs:
        if scenario.track.curve is None:
            continue
        # the last axle reaches the curve, then the torque difference must hold 0.5 s; 1 s spare
        entry = (scenario.track.approach + _axle_span(scenario)) / scenario.speed
        assert scenario.duration >= entry + HOLD_TIME + 1.0


def test_exit_cases_end_with_whole_averaging_windows_after_the_curve():
    from tramdyn.sweep.metrics import AVERAGE_WINDOW

    _, runs = _scenarios("sensitivity-exit")
    for _, scenario in runs:
        curve = scenario.track.curve
        exit_time = (scenario.track.approach + _axle_span(scenario) + curve.length) / (
            scenario.speed
        )
        assert scenario.duration >= exit_time + 2.0 * AVERAGE_WINDOW


def test_entrance_tangent_cases_bound_the_threshold_from_below():
    _, runs = _scenarios("sensitivity-entrance")
    curve_speeds = sorted({s.speed for _, s in runs if s.track.curve is not None})
    tangent = [s for _, s in runs if s.track.curve is None]
    found = sorted(
        (s.speed, s.track.irregularity.seed, s.vehicle.load, _torque_kind(s)) for s in tangent
    )
    expected = itertools.product(
        (curve_speeds[0], curve_speeds[-1]), (1, 2), ("tare", "full"),
        ("coasting", "traction", "braking"),
    )
    assert found == sorted(expected)
    for scenario in tangent:
        assert scenario.track.irregularity.level == "high"
        assert scenario.drive.mode == "escs"


def test_the_module_vehicle_needs_the_same_wheel_torques_as_the_tram():
    """The presets' torques hold for `vehicle.name: module-a` too (one bogie's share of mass)."""
    for load in ("tare", "full"):
        assert _torque_for_deceleration("module-a", load) == pytest.approx(
            _torque_for_deceleration("tram35", load), abs=0.1
        )


def test_the_documented_torque_limit_study_loads_and_validates():
    """docs/studies/torque-limit.yaml (docs/sweep.md, Results): 3 curves x 3 limits, and every
    case's overrides pass the scenario schema (a drive-set override it could not apply would
    be an InputError here, not a failed row later)."""
    from pathlib import Path

    from tramdyn.scenarios.schema import load_scenario

    study = load_study(Path(__file__).parents[2] / "docs" / "studies" / "torque-limit.yaml")
    cases = study.expand()
    assert len(cases) == 9
    limits = {c.overrides["drive.overrides"]["motor.torque_limit"] for c in cases}
    assert limits == {2050.0, 3000.0, 4000.0}
    from tramdyn.drive.escs import E_TORQUE_LIMIT
    from tramdyn.scenarios.build import build_simulation

    for case in cases:
        spec = load_scenario(study.base, case.set_args())
        if case.overrides["track.curve.radius"] == 50:  # one curve: the limit reaches the ESCS
            sim = build_simulation(spec)
            limit = case.overrides["drive.overrides"]["motor.torque_limit"]
            assert sim._escs_params[E_TORQUE_LIMIT] == limit


def test_the_edcs_envelope_study_is_the_issues_grid():
    """docs/studies/edcs-envelope.yaml (issue 18): R 25-300 m x 0.5/0.8 m/s^2 x tare/full x
    coasting / traction 0.8 m/s^2 / braking 0.9 m/s^2 x both criteria x seeds 1-5, every
    combination once; a = v^2/R within 0.2 %; the torques from the vehicle model's mass; every
    curve run lasts until 3.5 s after its last trailing axle left the curve (plus 1 s)."""
    from pathlib import Path

    from tramdyn.scenarios.schema import load_scenario
    from tramdyn.sweep.metrics import ON_ALLOWANCE

    study = load_study(Path(__file__).parents[2] / "docs" / "studies" / "edcs-envelope.yaml")
    runs = [(c, load_scenario(study.base, c.set_args())) for c in study.expand()]
    assert len(runs) == 960
    found = []
    for _, scenario in runs:
        assert scenario.drive.mode == "edcs" and not scenario.variable_speed
        assert scenario.track.irregularity.level == "high"
        curve = scenario.track.curve
        if curve is None or curve.transition > 0.0:
            continue
        acceleration = scenario.speed**2 / curve.radius
        nearest = min(LATERAL_ACCELERATIONS, key=lambda a: abs(a - acceleration))
        assert acceleration == pytest.approx(nearest, rel=2e-3)
        from tramdyn.drive.torque_program import torque_program_from_spec

        torque = torque_program_from_spec(scenario.drive.driver_torque)(3.0)
        vehicle = _vehicle(scenario.vehicle.name, scenario.vehicle.load)
        per_wheel = vehicle.total_mass * vehicle.nominal_radius / (2 * vehicle.n_axles)
        kind = "coasting" if torque == 0.0 else ("traction" if torque > 0 else "braking")
        if kind != "coasting":
            target = 0.8 if kind == "traction" else BRAKING_DECELERATION
            assert abs(torque) == pytest.approx(target * per_wheel, abs=0.1)
        exit_time = (scenario.track.approach + _axle_span(scenario) + curve.length) / (
            scenario.speed)
        assert scenario.duration >= exit_time + ON_ALLOWANCE + 1.0
        found.append((curve.radius, nearest, scenario.vehicle.load, kind,
                      scenario.drive.edcs["criterion"], scenario.track.irregularity.seed))
    expected = itertools.product((25, 50, 100, 200, 300), LATERAL_ACCELERATIONS,
                                 ("tare", "full"), ("coasting", "traction", "braking"),
                                 ("paper", "improved"), (1, 2, 3, 4, 5))
    assert sorted(found) == sorted(expected)


def test_the_edcs_strict_study_is_a_subset_of_the_envelope():
    """docs/studies/edcs-strict.yaml (issue 18): 27 cases x seeds 1-5 = 135 runs, all with
    criterion tolerant, each case one of the envelope's (same overrides but the criterion), so
    its results compare run for run with the envelope's."""
    from pathlib import Path

    studies = Path(__file__).parents[2] / "docs" / "studies"
    strict = load_study(studies / "edcs-strict.yaml")
    envelope = load_study(studies / "edcs-envelope.yaml")

    def key(case):
        args = {k: v for k, v in case.overrides.items() if v is not None}
        args.pop("drive.edcs.criterion", None)
        return json.dumps(args, sort_keys=True, default=str)

    cases = strict.expand()
    assert len(cases) == 135
    assert {c.overrides["drive.edcs.criterion"] for c in cases} == {"tolerant"}
    known = {key(c) for c in envelope.expand()
             if c.overrides.get("drive.edcs.criterion") == "improved"}
    assert all(key(c) in known for c in cases)


def test_the_tolerant_envelope_is_the_envelope_with_the_criterion_replaced():
    """docs/studies/edcs-envelope-tolerant.yaml (issue 18): the 480 cases of the envelope, each
    once, with criterion tolerant in place of paper and improved."""
    from pathlib import Path

    studies = Path(__file__).parents[2] / "docs" / "studies"
    tolerant = load_study(studies / "edcs-envelope-tolerant.yaml")
    envelope = load_study(studies / "edcs-envelope.yaml")

    def key(case):
        args = {k: v for k, v in case.overrides.items() if v is not None}
        args.pop("drive.edcs.criterion", None)
        return json.dumps(args, sort_keys=True, default=str)

    cases = tolerant.expand()
    assert len(cases) == 480
    assert {c.overrides["drive.edcs.criterion"] for c in cases} == {"tolerant"}
    assert sorted(key(c) for c in cases) == sorted(
        key(c) for c in envelope.expand() if c.overrides["drive.edcs.criterion"] == "paper")
