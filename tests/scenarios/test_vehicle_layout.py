"""Scenario key ``vehicle.layout``: modules A/B replacing those of the chosen parameter set.

Counts of carbodies, bogies, axles and wheels follow the layout; masses and the mean axle load
follow the parameter set's carbody A/B/end data (checked against a sum written out here, and the
full tram against the paper's 57 kN); bad layouts give one InputError naming ``vehicle.layout``;
without the key nothing changes.
"""

from __future__ import annotations

import contextlib
import io

import numpy as np
import pytest

from tramdyn.errors import InputError
from tramdyn.scenarios.build import build_simulation, vehicle_tree
from tramdyn.scenarios.schema import load_scenario
from tramdyn.vehicle.model import BODY_AXLE, BODY_BOGIE, BODY_CARBODY, build_vehicle
from tramdyn.vehicle.parameters import GRAVITY, load_vehicle

LAYOUTS = ["A", "ABA", "ABABA", "ABABABA"]


def scenario_vehicle(layout, name="tram35", load="full"):
    """The VehicleModel ``build_simulation`` assembles for these scenario keys."""
    overrides = [f"vehicle.name={name}", f"vehicle.load={load}"]
    if layout is not None:
        overrides.append(f"vehicle.layout={layout}")
    scenario = load_scenario("edcs", overrides)
    return build_vehicle(vehicle_tree(scenario.vehicle.name, scenario.vehicle.layout), load)


def hand_mass(layout: str, load: str = "full") -> float:
    """[kg] the vehicle's mass summed by hand from tram35's parameter values: the first and
    the last module are tram35's end modules (carbody_end), the others A or B."""
    values = load_vehicle("tram35").values()
    carbody = {
        kind: values[f"bodies.carbody_{kind.lower()}.mass"]
        + values[f"loads.{load}.payload_{kind.lower()}"]
        for kind in ("A", "B", "end")
    }
    running_gear = (
        values["bodies.bogie.mass"] + 2 * values["bodies.axle.mass"]
        + 4 * values["bodies.wheel.mass"]
    )
    kinds = ["end" if k in (0, len(layout) - 1) else m for k, m in enumerate(layout)]
    return sum(carbody[m] for m in kinds) + layout.count("A") * running_gear


@pytest.mark.parametrize("layout", LAYOUTS)
def test_counts_follow_the_layout(layout):
    vehicle = scenario_vehicle(layout)
    n_a = layout.count("A")
    assert int(np.sum(vehicle.body_kind == BODY_CARBODY)) == len(layout)
    assert int(np.sum(vehicle.body_kind == BODY_BOGIE)) == n_a == len(vehicle.bogie_names)
    assert int(np.sum(vehicle.body_kind == BODY_AXLE)) == 2 * n_a == vehicle.n_axles
    assert len(vehicle.wheel_names) == 4 * n_a
    assert vehicle.extra["layout"] == list(layout)


@pytest.mark.parametrize("layout", LAYOUTS)
def test_mass_and_mean_axle_load(layout):
    vehicle = scenario_vehicle(layout)
    mass = hand_mass(layout)
    assert vehicle.total_mass == pytest.approx(mass, rel=1e-12)
    mean_axle_load = vehicle.total_mass * GRAVITY / vehicle.n_axles
    # a tram axle carries 30-80 kN (tram35's lone module A about 40 kN: no B carbody to share)
    assert 30e3 < mean_axle_load < 80e3
    # the static loads of the modified parameter set add up to the weight
    from tramdyn.vehicle.parameters import vehicle_from_mapping

    parameters = vehicle_from_mapping(vehicle_tree("tram35", layout))
    assert sum(parameters.axle_loads("full")) == pytest.approx(mass * GRAVITY, rel=1e-12)


def test_mean_axle_load_grows_with_the_share_of_b_carbodies():
    # each bogie of A(BA)^n carries one A carbody plus n/(n+1) B carbodies
    loads = [scenario_vehicle(layout).total_mass / (2 * layout.count("A")) for layout in LAYOUTS]
    assert all(later > earlier for earlier, later in zip(loads, loads[1:], strict=False))


def test_full_tram_matches_the_paper_axle_load():
    vehicle = scenario_vehicle("ABABABA")
    assert vehicle.total_mass * GRAVITY / vehicle.n_axles == pytest.approx(57.0e3, rel=0.01)


def test_default_is_the_parameter_sets_own_layout():
    assert load_scenario("edcs").vehicle.layout is None
    for name in ("tram35", "module-a"):
        own = build_vehicle(load_vehicle(name).model_dump(), "full")
        for layout in (None, "".join(load_vehicle(name).layout)):
            vehicle = scenario_vehicle(layout, name)
            assert vehicle.body_names == own.body_names
            np.testing.assert_array_equal(vehicle.body_mass, own.body_mass)
            np.testing.assert_array_equal(vehicle.body_x0, own.body_x0)
            np.testing.assert_array_equal(vehicle.element_stiffness, own.element_stiffness)


def test_tram35_layout_a_against_module_a():
    # module-a is tram35's module A with the carbody share one bogie carries in tram35 (57 kN
    # axles); tram35 with layout A keeps its bare end carbody: same running gear, lighter
    # carbody
    alone = scenario_vehicle("A")
    module_a = scenario_vehicle(None, "module-a")
    assert alone.body_names == module_a.body_names
    running_gear = alone.body_kind != BODY_CARBODY
    np.testing.assert_allclose(
        alone.body_mass[running_gear], module_a.body_mass[running_gear], rtol=1e-12
    )
    assert alone.total_mass < module_a.total_mass


def test_yaml_list_is_accepted():
    scenario = load_scenario("edcs", ["vehicle.layout=[A, B, A]"])
    assert scenario.vehicle.layout == "ABA"


@pytest.mark.parametrize(
    "value", ["AB", "BA", "BAB", "ABBA", "AAB", "ACA", "aba", "A B A", "3", "[A, B]", "{A: 1}"]
)
def test_bad_layout_is_one_line_naming_the_key(value):
    with pytest.raises(InputError) as error:
        load_scenario("edcs", [f"vehicle.layout={value}"])
    message = str(error.value)
    assert "vehicle.layout" in message
    assert "\n" not in message


def test_layout_with_b_on_a_set_without_b_data():
    scenario = load_scenario("edcs", ["vehicle.name=module-a", "vehicle.layout=ABA"])
    with pytest.raises(InputError) as error:
        build_simulation(scenario)
    assert error.value.field == "vehicle.layout"
    assert "carbody_b" in str(error.value)
    assert "\n" not in str(error.value)


def test_cli_bad_layout_exit_code_2():
    from tramdyn.cli import main

    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["run", "edcs", "--set", "vehicle.layout=ABBA"])
    lines = [line for line in err.getvalue().splitlines() if line.strip()]
    assert code == 2
    assert len(lines) == 1 and "vehicle.layout" in lines[0]


@pytest.mark.slow  # the contact-geometry tables: 1 s compiled, minutes with NUMBA_DISABLE_JIT
@pytest.mark.parametrize("layout", ["A", "ABA"])
def test_layout_reaches_the_simulation_and_stands(layout):
    from tramdyn.sim.rhs import D_FZ

    simulation = build_simulation(load_scenario("edcs", [f"vehicle.layout={layout}"]))
    assert len(simulation.vehicle.bogie_names) == layout.count("A")
    assert simulation.config["vehicle"]["layout"] == layout
    # every axle starts on the track layout, as for the full tram
    axles = simulation.start + simulation.vehicle.body_x0[simulation.vehicle.axle_body]
    assert axles.min() > 0.0
    # the static equilibrium carries the weight (edcs preset: tare)
    state = simulation.equilibrium()
    dstate, diagnostics, status = simulation.evaluate(state)
    assert status == 0
    assert diagnostics[:, D_FZ].sum() == pytest.approx(hand_mass(layout, "tare") * GRAVITY,
                                                       rel=1e-3)
    nb = simulation.vehicle.n_bodies
    assert np.abs(dstate[6 * nb : 12 * nb]).max() < 2e-2


def test_vehicle_overrides_reach_the_model():
    """``vehicle.overrides`` replaces values of the parameter set (a quantity and a profile
    name), nested --set keys included, and names the key it refuses."""
    from tramdyn.scenarios.build import vehicle_tree
    from tramdyn.scenarios.schema import load_scenario

    scenario = load_scenario(
        "curve",
        ["vehicle.overrides.suspension.primary.kx=1.5e6",
         "vehicle.overrides={contact.gauge: 1.445, suspension.primary.kx: 1.5e6}"],
    )
    tree = vehicle_tree("tram35", None, scenario.vehicle.overrides)
    assert tree["suspension"]["primary"]["kx"]["value"] == 1.5e6
    assert "overridden" in tree["suspension"]["primary"]["kx"]["source"]
    assert tree["contact"]["gauge"]["value"] == 1.445
    tree = vehicle_tree("tram35", None, {"profiles": {"wheel": "s1002"}})
    assert tree["profiles"]["wheel"] == "s1002"
    with pytest.raises(InputError, match=r"vehicle\.overrides\.suspension\.primary\.kxx"):
        vehicle_tree("tram35", None, {"suspension.primary.kxx": 1.0})
    with pytest.raises(InputError, match=r"vehicle\.overrides\.bodies\.bogie\.mass"):
        vehicle_tree("tram35", None, {"bodies.bogie.mass": -1.0})
