"""Static equilibrium for every built-in wheel-rail pair, both vehicles, both loads (issue 15,
item 5).

The first guess used to sink every body by 0.08 mm: S1002 on UIC60 1:40 with the tram's
r0 = 0.33 m has its rigid contact 0.18 mm *below* the nominal height, so the wheels started in
the air and the solver stalled ("static equilibrium not found (largest residual acceleration
1.39 g)" on module-a at full load). The guess now starts from the tables' own contact height.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tramdyn.errors import InputError
from tramdyn.profiles.library import profile_names
from tramdyn.scenarios.build import build_simulation, vehicle_tree
from tramdyn.scenarios.schema import load_scenario
from tramdyn.sim.rhs import D_FZ
from tramdyn.vehicle.model import BODY_AXLE, DOF_Y, build_vehicle
from tramdyn.vehicle.parameters import GRAVITY, load_vehicle

#: the built-in pairs that go together, with the set-up of each (gauge, back-to-back,
#: inclination): the tram wheels (new and worn) on the vehicles' Milan gauge 1445 mm with its
#: 1390 mm back-to-back (issue 16), in the grooved 60R2 laid vertical (tram practice) or on
#: Vignole UIC60 inclined 1:40; S1002 on standard gauge with its standard 1360 mm
PAIRS = {
    ("tram-wheel", "60r2"): (1.445, 1.390, 0.0),
    ("tram-wheel-worn", "60r2"): (1.445, 1.390, 0.0),
    ("s1002", "uic60"): (1.435, 1.360, 0.025),
    ("tram-wheel", "uic60"): (1.445, 1.390, 0.025),
    ("tram-wheel-worn", "uic60"): (1.445, 1.390, 0.025),
}
#: S1002 does not fit the 60R2 groove: centred, its flange back already touches the guard
MISFITS = {("s1002", "60r2"): (1.435, 1.360, 0.0)}


def test_the_pairs_cover_every_built_in_wheel_and_rail():
    pairs = set(PAIRS) | set(MISFITS)
    assert pairs == {(w, r) for w in profile_names("wheel") for r in profile_names("rail")}


def pair_simulation(
    vehicle: str, load: str, wheel: str, rail: str, gauge, flange_back, inclination
):
    base = build_simulation(
        load_scenario("curve", [f"vehicle.name={vehicle}", f"vehicle.load={load}"])
    )
    tree = vehicle_tree(vehicle)
    tree["profiles"] = {"wheel": wheel, "rail": rail}
    tree["contact"]["gauge"]["value"] = gauge
    tree["contact"]["flange_back"]["value"] = flange_back
    tree["contact"]["inclination"]["value"] = inclination
    model = build_vehicle(tree, load, "irw")
    return dataclasses.replace(base, vehicle=model, geometry=None)


def test_s1002_in_the_grooved_rail_is_refused_by_the_geometry():
    with pytest.raises(InputError, match="flange"):
        pair_simulation("module-a", "full", "s1002", "60r2", *MISFITS[("s1002", "60r2")])


@pytest.mark.slow
@pytest.mark.parametrize("pair", list(PAIRS), ids=lambda p: f"{p[0]}-on-{p[1]}")
@pytest.mark.parametrize("vehicle", ["tram35", "module-a"])
@pytest.mark.parametrize("load", ["tare", "full"])
def test_static_equilibrium_for_every_pair(pair, vehicle, load):
    sim = pair_simulation(vehicle, load, *pair, *PAIRS[pair])
    weight = load_vehicle(vehicle).total_mass(load) * GRAVITY
    # the first guess already stands on every wheel with about its static load
    _, guess, _ = sim.evaluate(sim.static_first_guess(sim.initial_guess()))
    np.testing.assert_allclose(guess[:, D_FZ], weight / guess.shape[0], rtol=0.01)
    # The axles are held centred: on a conical tread (the tram wheels' 1:20, UNI 3332) an IRW
    # axle's contact angles stay equal when it moves sideways, so it has no gravitational
    # stiffness and the free solve may stop anywhere along that neutral lateral mode (tram35
    # on the new 60R2 pair: axles 0.33 mm off centre, loads 0.15 % apart left to right). The
    # centred state is the symmetric equilibrium; its lateral accelerations are checked below
    # with all the others.
    axles = np.flatnonzero(sim.vehicle.body_kind == BODY_AXLE)
    state = sim.equilibrium(fixed={6 * int(b) + DOF_Y: 0.0 for b in axles})  # raises > 1e-3 g
    dstate, diagnostics, status = sim.evaluate(state)
    assert status == 0
    nb = sim.vehicle.n_bodies
    accelerations = np.abs(dstate[6 * nb : 12 * nb])
    assert accelerations.max() < 1e-3 * GRAVITY
    assert diagnostics[:, D_FZ].sum() == pytest.approx(weight, rel=1e-3)
    # every wheel on its rail, on its tread, left and right alike
    loads = diagnostics[:, D_FZ]
    assert loads.min() > 0.5 * loads.mean()
    np.testing.assert_allclose(loads[0::2], loads[1::2], rtol=1e-3)


@pytest.mark.slow
def test_irw_equilibrium_on_a_cone_falls_back_to_centred_axles():
    """tram35 tare, IRW, μ 0.2, soft primaries (a point of docs/studies/robustness.yaml): the free
    solve stalls on the IRW axles' neutral lateral mode of the 1:20 cone (1.2e-3 g before the
    fall-back); the centred, symmetric equilibrium is accepted with every acceleration, the
    held axles' lateral ones included, below 1e-3 g."""
    sim = build_simulation(load_scenario("curve", [
        "drive.mode=irw", "contact.friction=0.2", "vehicle.load=tare", "track.curve.radius=500",
        "speed=15.811388300841896",
        "vehicle.overrides={suspension.primary.kx: 7.0e6, suspension.primary.ky: 5.0e6}",
    ]))
    state = sim.equilibrium()
    dstate, _, status = sim.evaluate(state)
    nb = sim.vehicle.n_bodies
    assert status == 0
    assert np.abs(dstate[6 * nb : 12 * nb]).max() < 1e-3 * GRAVITY
