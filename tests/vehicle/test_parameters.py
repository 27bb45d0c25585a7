"""Vehicle parameter sets: the packaged files, the mass arithmetic and the loader's refusals."""

from __future__ import annotations

import copy
import re
from pathlib import Path

import numpy as np
import pytest
import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from tramdyn.errors import InputError
from tramdyn.vehicle.parameters import (
    DEFAULT_VEHICLE,
    GRAVITY,
    LOAD_CASES,
    VehicleParameters,
    _expected_units,
    load_vehicle,
    parameter_table,
    vehicle_from_mapping,
    vehicle_names,
)

PARAMS = Path(__file__).resolve().parents[2] / "src" / "tramdyn" / "params"
DOC = Path(__file__).resolve().parents[2] / "docs" / "vehicle_parameters.md"


def _raw(name: str) -> dict:
    """The YAML tree as written (for building bad inputs and for hand arithmetic)."""
    return yaml.safe_load((PARAMS / f"{name}.yaml").read_text(encoding="utf-8"))


RAW = {name: _raw(name) for name in ("tram35", "module-a")}


def _bad(name: str = "tram35") -> dict:
    return copy.deepcopy(RAW[name])


def _error(data: dict) -> InputError:
    with pytest.raises(InputError) as info:
        vehicle_from_mapping(data)
    message = str(info.value)
    assert "\n" not in message and message.startswith(info.value.field)
    return info.value


def _v(leaf: dict) -> float:
    return float(leaf["value"])


# ----------------------------------------------------------------------------------------------
# the packaged sets
# ----------------------------------------------------------------------------------------------
def test_names_are_the_contract():
    names = vehicle_names()
    assert names[0] == DEFAULT_VEHICLE == "tram35"
    assert set(names) == {"tram35", "module-a"}


@pytest.mark.parametrize("name", ["tram35", "module-a"])
def test_packaged_sets_load(name):
    vehicle = load_vehicle(name)
    assert isinstance(vehicle, VehicleParameters)
    assert vehicle.name == name
    assert vehicle.axles == "irw"
    assert vehicle.profiles.wheel == "tram-wheel" and vehicle.profiles.rail == "60r2"


@pytest.mark.parametrize("name", ["tram35", "module-a"])
def test_every_leaf_has_its_unit_and_a_source(name):
    vehicle = load_vehicle(name)
    expected = _expected_units()
    leaves = vehicle.leaves()
    optional = {"bodies.carbody_b", "loads.tare.payload_b", "loads.full.payload_b",
                "bodies.carbody_end", "loads.tare.payload_end", "loads.full.payload_end"}
    missing = {k for k in expected if k not in leaves}
    if name == "tram35":  # tram35 has every key, the end modules' included
        assert missing == set()
    else:
        assert all(any(k.startswith(o) for o in optional) for k in missing)
    for key, quantity in leaves.items():
        assert quantity.unit == expected[key], key
        assert quantity.source.strip(), key
        first = re.match(r"[\w\-]+:?", quantity.source).group(0).rstrip(":")
        assert first == "assumption" or first in vehicle.sources, key


def test_tram35_structure_and_length():
    tram = load_vehicle("tram35")
    assert tram.layout == ("A", "B", "A", "B", "A", "B", "A")
    assert (tram.n_carbodies, tram.n_bogies, tram.n_axles, tram.n_wheels) == (7, 4, 8, 16)
    raw = RAW["tram35"]["bodies"]
    by_hand = (2 * _v(raw["carbody_end"]["length"]) + 2 * _v(raw["carbody_a"]["length"])
               + 3 * _v(raw["carbody_b"]["length"]))
    assert tram.length == pytest.approx(by_hand, rel=1e-12)
    assert abs(tram.length - 35.35) < 0.01  # ATM 7100: 35.350 m; the paper: 35 m
    assert 34.5 < tram.length < 36.0


def _total_mass_by_hand(raw: dict, load: str) -> float:
    b = raw["bodies"]
    case = raw["loads"][load]
    running_gear = _v(b["bogie"]["mass"]) + 2 * _v(b["axle"]["mass"]) + 4 * _v(b["wheel"]["mass"])
    total = 0.0
    last = len(raw["layout"]) - 1
    for k, module in enumerate(raw["layout"]):
        key = "a" if module == "A" else "b"
        if "carbody_end" in b and k in (0, last):
            key = "end"
        total += _v(b[f"carbody_{key}"]["mass"]) + _v(case[f"payload_{key}"])
        total += running_gear if module == "A" else 0.0
    return total


@pytest.mark.parametrize("name", ["tram35", "module-a"])
@pytest.mark.parametrize("load", LOAD_CASES)
def test_total_mass_and_axle_loads_add_up(name, load):
    vehicle = load_vehicle(name)
    assert vehicle.total_mass(load) == pytest.approx(_total_mass_by_hand(RAW[name], load),
                                                     rel=1e-12)
    weight = vehicle.total_mass(load) * GRAVITY
    assert sum(vehicle.axle_loads(load)) == pytest.approx(weight, rel=1e-12)
    assert sum(vehicle.bogie_loads(load)) == pytest.approx(weight, rel=1e-12)
    assert vehicle.mean_axle_load(load) == pytest.approx(weight / vehicle.n_axles, rel=1e-12)
    assert len(vehicle.axle_loads(load)) == vehicle.n_axles


def test_tram35_full_mean_axle_load_is_the_papers_57_kN():
    tram = load_vehicle("tram35")
    assert abs(tram.mean_axle_load("full") - 57.0e3) / 57.0e3 < 0.005


def test_tram35_tare_is_the_public_tare_and_lighter():
    tram = load_vehicle("tram35")
    assert tram.total_mass("tare") == pytest.approx(41.6e3, rel=1e-6)  # ATM 7100 tare
    assert tram.total_mass("tare") < tram.total_mass("full")
    assert tram.mean_axle_load("tare") < tram.mean_axle_load("full")


def test_tram35_bogie_loads_follow_the_modules():
    """End bogies carry an end carbody and half a B; middle bogies an A and two half Bs."""
    tram = load_vehicle("tram35")
    raw = RAW["tram35"]
    b = raw["bodies"]
    assert tram.carbody_keys == ("carbody_end", "carbody_b", "carbody_a", "carbody_b",
                                 "carbody_a", "carbody_b", "carbody_end")
    for load in LOAD_CASES:
        case = raw["loads"][load]
        car_end = _v(b["carbody_end"]["mass"]) + _v(case["payload_end"])
        car_a = _v(b["carbody_a"]["mass"]) + _v(case["payload_a"])
        car_b = _v(b["carbody_b"]["mass"]) + _v(case["payload_b"])
        gear = _v(b["bogie"]["mass"]) + 2 * _v(b["axle"]["mass"]) + 4 * _v(b["wheel"]["mass"])
        end = (car_end + car_b / 2 + gear) * GRAVITY
        middle = (car_a + car_b + gear) * GRAVITY
        assert tram.bogie_loads(load) == pytest.approx((end, middle, middle, end), rel=1e-12)
        assert tram.axle_loads(load)[:2] == pytest.approx((end / 2, end / 2), rel=1e-12)


def test_tram35_end_modules_split():
    """Issue 16: the end modules carry their end equipment, the carbodies still sum to the
    tare less the running gear, and the end bogies come closer to the middle ones (one
    carbody A for every module left them 17-18 % lighter)."""
    tram = load_vehicle("tram35")
    b = tram.bodies
    assert b.carbody_end.mass.value > b.carbody_a.mass.value
    assert sum(body.mass.value for body in tram.carbodies()) == pytest.approx(
        41600.0 - tram.n_bogies * tram.running_gear_mass, rel=1e-12)
    # the middle modules keep equal mass per metre (A and B), only the ends carry more
    per_metre_a = b.carbody_a.mass.value / b.carbody_a.length.value
    assert b.carbody_b.mass.value / b.carbody_b.length.value == pytest.approx(per_metre_a,
                                                                            rel=1e-3)
    for load in LOAD_CASES:
        end, middle = tram.bogie_loads(load)[:2]
        assert 0.85 < end / middle < 0.95


def test_end_carbody_and_end_payload_go_together():
    data = _bad()
    del data["bodies"]["carbody_end"]
    assert _error(data).field == "loads.tare.payload_end"
    data = _bad()
    del data["loads"]["full"]["payload_end"]
    assert _error(data).field == "loads.full.payload_end"
    data = _bad()
    del data["bodies"]["carbody_end"]
    for case in ("tare", "full"):
        del data["loads"][case]["payload_end"]
    plain = vehicle_from_mapping(data)  # without them every module A is a carbody_a
    assert plain.carbody_keys == ("carbody_a", "carbody_b") * 3 + ("carbody_a",)


def test_model_puts_the_end_carbodies_first_and_last():
    from tramdyn.scenarios.build import vehicle_tree
    from tramdyn.vehicle.model import BODY_CARBODY, build_vehicle

    tram = load_vehicle("tram35")
    for load in LOAD_CASES:
        model = build_vehicle(vehicle_tree("tram35"), load, "irw")
        masses = model.body_mass[model.body_kind == BODY_CARBODY]
        np.testing.assert_allclose(masses, tram.carbody_masses(load), rtol=1e-12)
        assert masses[0] == masses[-1] > masses[2]
    # a shorter layout keeps its ends: ABA is end - B - end
    three = build_vehicle(vehicle_tree("tram35", "ABA"), "tare", "irw")
    masses = three.body_mass[three.body_kind == BODY_CARBODY]
    assert masses[0] == masses[2] == tram.bodies.carbody_end.mass.value


@pytest.mark.parametrize("load", LOAD_CASES)
def test_module_a_axle_loads_equal_tram35_mean(load):
    tram, module = load_vehicle("tram35"), load_vehicle("module-a")
    assert module.layout == ("A",)
    for axle_load in module.axle_loads(load):
        assert axle_load == pytest.approx(tram.mean_axle_load(load), rel=0.01)
    assert module.length == pytest.approx(tram.length / 4, abs=0.01)


def test_module_a_shares_tram35_running_gear_and_suspension():
    tram, module = load_vehicle("tram35").values(), load_vehicle("module-a").values()
    shared = ("contact.", "geometry.", "suspension.", "bodies.bogie.", "bodies.axle.",
              "bodies.wheel.")
    keys = [k for k in tram if k.startswith(shared)]
    assert len(keys) > 40
    for key in keys:
        assert module[key] == tram[key], key


def test_static_deflections_and_joint_stiffness_are_plausible():
    """Design checks: primary 5-20 mm, secondary 30-70 mm, joints < 0.5 mm under load."""
    tram = load_vehicle("tram35")
    b, s = tram.bodies, tram.suspension
    unsprung = (b.axle.mass.value + 2 * b.wheel.mass.value) * GRAVITY
    primary = (tram.mean_axle_load("full") - unsprung) / 2 / s.primary.kz.value
    carbody_per_bogie = sum(tram.carbody_masses("full")) / tram.n_bogies * GRAVITY
    secondary = carbody_per_bogie / 2 / s.secondary.kz.value
    assert 0.005 < primary < 0.020
    assert 0.030 < secondary < 0.070
    half_b = tram.carbody_masses("full")[1] / 2 * GRAVITY
    assert half_b / s.articulation.translational_stiffness.value < 0.5e-3
    assert 0.030 <= s.bump_stop.clearance.value <= 0.040


@pytest.mark.parametrize("name", ["tram35", "module-a"])
def test_wheel_rail_setup_is_the_library_tram_setup_on_the_milan_gauge(name):
    """Milan's 1445 mm gauge (issue 16) with the library set-up's lateral play: gauge minus
    back-to-back stays what it is in TRAM_SETUP (1435 - 1380 mm), everything else is equal."""
    import dataclasses

    from tramdyn.profiles.library import TRAM_SETUP

    setup = load_vehicle(name).wheel_rail_setup()
    assert setup.gauge == pytest.approx(1.445, abs=1e-12)
    play = TRAM_SETUP.gauge - TRAM_SETUP.flange_back_distance
    assert setup.gauge - setup.flange_back_distance == pytest.approx(play, abs=1e-12)
    assert setup == dataclasses.replace(
        TRAM_SETUP, gauge=setup.gauge, flange_back_distance=setup.flange_back_distance
    )


def test_load_by_path_equals_packaged(tmp_path):
    path = tmp_path / "my_tram.yaml"
    path.write_text((PARAMS / "tram35.yaml").read_text(encoding="utf-8"), encoding="utf-8")
    assert load_vehicle(path).values() == load_vehicle("tram35").values()
    assert load_vehicle(str(path)).values() == load_vehicle("tram35").values()


def test_numeric_text_from_pyyaml_is_a_number():
    data = _bad()
    data["suspension"]["articulation"]["translational_stiffness"]["value"] = "1e8"  # PyYAML
    vehicle = vehicle_from_mapping(data)
    assert vehicle.suspension.articulation.translational_stiffness.value == 1e8


def test_docs_table_is_current():
    if not DOC.is_file():
        pytest.skip("docs/ not present")
    text = DOC.read_text(encoding="utf-8")
    for name in ("tram35", "module-a"):
        assert parameter_table(load_vehicle(name)) in text, f"regenerate the {name} table"


# ----------------------------------------------------------------------------------------------
# refusals: one line naming the key
# ----------------------------------------------------------------------------------------------
def test_negative_mass():
    data = _bad()
    data["bodies"]["bogie"]["mass"]["value"] = -1500.0
    err = _error(data)
    assert err.field == "bodies.bogie.mass" and "positive" in str(err)


def test_wrong_unit():
    data = _bad()
    data["bodies"]["bogie"]["mass"]["unit"] = "t"
    err = _error(data)
    assert err.field == "bodies.bogie.mass.unit" and "'kg'" in str(err)
    data = _bad()
    data["suspension"]["primary"]["kz"]["unit"] = "kN/mm"
    assert _error(data).field == "suspension.primary.kz.unit"


@pytest.mark.parametrize(
    ("path", "wrong", "right"),
    [
        (("bodies", "bogie"), "mas", "mass"),
        ((), "suspenson", "suspension"),
        (("bodies", "bogie", "mass"), "units", "unit"),
        (("suspension",), "bumpstop", "bump_stop"),
    ],
)
def test_unknown_key_names_the_closest(path, wrong, right):
    data = _bad()
    node = data
    for part in path:
        node = node[part]
    node[wrong] = node.pop(right)  # a typo: one unknown key, one missing key
    err = _error(data)
    assert err.field == ".".join((*path, wrong))
    assert f"did you mean '{right}'" in str(err)


def test_unknown_key_without_missing_one():
    data = _bad()
    data["bodies"]["bogie"]["colour"] = "blue"
    err = _error(data)
    assert err.field == "bodies.bogie.colour"


def test_missing_key():
    data = _bad()
    del data["bodies"]["bogie"]["mass"]
    err = _error(data)
    assert err.field == "bodies.bogie.mass" and "missing" in str(err)


@pytest.mark.parametrize("layout", ["AB", ["A", "B"], "ABB A", ["A", "B", "B", "A"], "B",
                                    [], ["A", "C", "A"], "ABA ", 3, ["A", 1, "A"]])
def test_bad_layout(layout):
    data = _bad()
    data["layout"] = layout
    assert _error(data).field == "layout"


def test_compact_layout_text_is_accepted():
    data = _bad()
    data["layout"] = "ABABABA"
    assert vehicle_from_mapping(data).layout == load_vehicle("tram35").layout
    data["layout"] = ["A", "A"]  # two carbodies each on its bogie: allowed
    assert vehicle_from_mapping(data).n_bogies == 2


def test_b_modules_need_carbody_b_and_payload_b():
    data = _bad()
    del data["bodies"]["carbody_b"]
    assert _error(data).field == "bodies.carbody_b"
    data = _bad()
    del data["loads"]["full"]["payload_b"]
    assert _error(data).field == "loads.full.payload_b"


@pytest.mark.parametrize("source", ["", "   ", "wikipedia page 3", "assumption:", "assumption"])
def test_bad_source(source):
    data = _bad()
    data["bodies"]["wheel"]["mass"]["source"] = source
    assert _error(data).field == "bodies.wheel.mass.source"


@pytest.mark.parametrize("value", [True, "heavy", None, float("nan"), float("inf"), [1.0]])
def test_value_not_a_finite_number(value):
    data = _bad()
    data["bodies"]["wheel"]["mass"]["value"] = value
    assert _error(data).field == "bodies.wheel.mass"


def test_leaf_given_as_a_bare_number():
    data = _bad()
    data["bodies"]["wheel"]["mass"] = 280.0
    err = _error(data)
    assert err.field == "bodies.wheel.mass" and "value, unit, source" in str(err)


def test_other_ranges():
    cases = [
        (("contact", "friction"), 1.5),
        (("contact", "poisson"), 0.5),
        (("contact", "damping_ratio"), -0.1),
        (("contact", "damping_ratio"), 1.5),
        (("contact", "inclination"), -0.025),
        (("suspension", "primary", "cz"), -1.0),
        (("loads", "full", "payload_a"), -10.0),
        (("running_resistance", "a"), -1.0),
        (("geometry", "bogie_offset"), 3.0),
        (("contact", "flange_back"), 1.5),
    ]
    for path, value in cases:
        data = _bad()
        node = data
        for part in path:
            node = node[part]
        node["value"] = value
        assert _error(data).field == ".".join(path), path


def test_bad_enumerations_and_profiles():
    data = _bad()
    data["axles"] = "maglev"
    assert _error(data).field == "axles"
    data = _bad()
    data["profiles"]["wheel"] = "60r2"  # a rail, not a wheel
    assert _error(data).field == "profiles.wheel"
    data = _bad()
    data["profiles"]["rail"] = "missing_rail.prr"
    assert _error(data).field == "profiles.rail"


def test_profile_file_relative_to_the_yaml(tmp_path):
    (tmp_path / "rail.csv").write_text("0,0\n1,0\n", encoding="utf-8")
    data = _bad()
    data["profiles"]["rail"] = "rail.csv"
    vehicle = vehicle_from_mapping(data, base_folder=tmp_path)
    assert vehicle.profiles.rail == str((tmp_path / "rail.csv").resolve())


def test_unknown_load_case():
    with pytest.raises(InputError) as info:
        load_vehicle("tram35").total_mass("crush")
    assert info.value.field == "vehicle.load"


def test_unknown_vehicle_name():
    with pytest.raises(InputError) as info:
        load_vehicle("tram36")
    assert info.value.field == "vehicle.name" and "did you mean 'tram35'" in str(info.value)


def test_missing_file(tmp_path):
    with pytest.raises(InputError) as info:
        load_vehicle(tmp_path / "nothing.yaml")
    assert info.value.field == "vehicle file" and "existing file" in str(info.value)


@pytest.mark.parametrize(
    ("text", "expected"),
    [("- a\n- b\n", "mapping"), ("just text\n", "mapping"), ("", "mapping"),
     ("a: [1, 2\n", "valid YAML"), ("a: b: c\n", "valid YAML")],
)
def test_file_not_a_yaml_mapping(tmp_path, text, expected):
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(InputError) as info:
        load_vehicle(path)
    assert info.value.field == "vehicle file" and expected in str(info.value)
    assert "\n" not in str(info.value)


def test_with_values():
    tram = load_vehicle("tram35")
    stiffer = tram.with_values({"suspension.primary.kz": 2.5e6})
    assert stiffer.suspension.primary.kz.value == 2.5e6
    assert "overridden" in stiffer.suspension.primary.kz.source
    assert tram.suspension.primary.kz.value == 1.8e6  # the original is untouched
    with pytest.raises(InputError) as info:
        tram.with_values({"suspension.primary.kzz": 1.0})
    assert "did you mean 'suspension.primary.kz'" in str(info.value)
    with pytest.raises(InputError) as info:
        tram.with_values({"bodies.bogie.mass": 0.0})
    assert info.value.field == "bodies.bogie.mass"


# ----------------------------------------------------------------------------------------------
# fuzz: non-positive values of positive parameters are refused, positive ones accepted
# ----------------------------------------------------------------------------------------------
POSITIVE_LEAVES = [
    ("bodies", "bogie", "mass"),
    ("bodies", "wheel", "spin_inertia"),
    ("bodies", "carbody_b", "length"),
    ("suspension", "primary", "kz"),
    ("suspension", "articulation", "translational_stiffness"),
    ("geometry", "wheelbase"),
    ("contact", "nominal_radius"),
]
NON_POSITIVE = st.floats(max_value=0.0, allow_nan=False, allow_infinity=False) | st.integers(
    max_value=0
)


def _set(data: dict, path: tuple[str, ...], value) -> dict:
    node = data
    for part in path:
        node = node[part]
    node["value"] = value
    return data


@settings(max_examples=40, deadline=None)
@given(path=st.sampled_from(POSITIVE_LEAVES), value=NON_POSITIVE)
def test_fuzz_non_positive_refused(path, value):
    err = _error(_set(_bad(), path, value))
    assert err.field == ".".join(path)


@settings(max_examples=25, deadline=None)
@given(path=st.sampled_from(POSITIVE_LEAVES[:5]),
       value=st.floats(min_value=1e-6, max_value=1e12, allow_nan=False))
def test_fuzz_positive_accepted(path, value):
    vehicle = vehicle_from_mapping(_set(_bad(), path, value))
    assert vehicle.values()[".".join(path)] == value


@settings(max_examples=25, deadline=None)
@given(value=st.floats(max_value=-1e-12, allow_nan=False, allow_infinity=False))
def test_fuzz_negative_damping_refused(value):
    path = ("suspension", "secondary", "cz")
    assert _error(_set(_bad(), path, value)).field == ".".join(path)
