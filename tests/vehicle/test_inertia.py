"""The axle bodies carry their wheels: roll and yaw inertia of axle + 2 wheels (issue 15, item 1).

Each wheel (with its hub-motor rotor) adds its own diametral inertia and its mass at its lateral
position, ``I = I_axle + 2 (I_wheel,diametral + m_wheel y_wheel^2)``: checked on the assembled
arrays and dynamically, as the yaw and roll accelerations the right-hand side gives under a known
moment.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tramdyn.scenarios.build import build_simulation, vehicle_tree
from tramdyn.scenarios.schema import load_scenario
from tramdyn.vehicle.model import BODY_AXLE, ELEMENT_ROTATIONAL, build_vehicle


def _leaf(tree: dict, *keys: str) -> float:
    for key in keys:
        tree = tree[key]
    return float(tree["value"])


def hand_axle_inertia(tree: dict) -> tuple[float, float]:
    """Roll and yaw inertia of an axle body with its two wheels, from the parameter tree."""
    bodies, geometry = tree["bodies"], tree["geometry"]
    wheels = 2.0 * (
        _leaf(bodies, "wheel", "diametral_inertia")
        + _leaf(bodies, "wheel", "mass") * _leaf(geometry, "wheel_semi_spacing") ** 2
    )
    return (
        _leaf(bodies, "axle", "roll_inertia") + wheels,
        _leaf(bodies, "axle", "yaw_inertia") + wheels,
    )


@pytest.mark.parametrize("name", ["tram35", "module-a"])
@pytest.mark.parametrize("axles", ["solid", "irw"])
def test_assembled_axle_inertia_includes_the_wheels(name, axles):
    tree = vehicle_tree(name)
    vehicle = build_vehicle(tree, "full", axles)
    roll, yaw = hand_axle_inertia(tree)
    axle_rows = vehicle.body_inertia[vehicle.body_kind == BODY_AXLE]
    np.testing.assert_allclose(axle_rows[:, 0], roll, rtol=1e-12)
    np.testing.assert_allclose(axle_rows[:, 2], yaw, rtol=1e-12)
    # the wheels' share is more than the axle body's own (about 2 x 280 kg x 0.750^2 m^2)
    assert roll > 2.0 * _leaf(tree["bodies"], "axle", "roll_inertia")


def _with_ground_spring(vehicle, body: int, stiffness: tuple[float, float, float]):
    """The vehicle plus a rotational spring from ``body`` to the ground (its track frame)."""
    return dataclasses.replace(
        vehicle,
        element_kind=np.append(vehicle.element_kind, ELEMENT_ROTATIONAL),
        element_bodies=np.vstack([vehicle.element_bodies, [[body, -1]]]),
        element_points=np.concatenate([vehicle.element_points, np.zeros((1, 2, 3))]),
        element_stiffness=np.vstack([vehicle.element_stiffness, [stiffness]]),
        element_damping=np.vstack([vehicle.element_damping, [[0.0, 0.0, 0.0]]]),
        element_clearance=np.append(vehicle.element_clearance, 0.0),
        element_names=[*vehicle.element_names, "test moment"],
    )


@pytest.mark.parametrize("mode", ["irw", "solid"])
def test_axle_roll_and_yaw_accelerations_under_a_known_moment(mode):
    """A ground spring of known stiffness on the leading axle, at a small roll and yaw: the
    change of the axle's roll and yaw accelerations is -k angle / I with I the hand formula
    (everything else in the state, the contact included, is the same in both evaluations)."""
    sim = build_simulation(
        load_scenario("curve", ["vehicle.name=module-a", f"drive.mode={mode}", "track.curve=null"])
    )
    state = sim.equilibrium()
    axle = int(sim.vehicle.axle_body[0])
    roll, yaw = 1e-4, 2e-3
    state[6 * axle + 3] += roll
    state[6 * axle + 5] += yaw
    k_roll, k_yaw = 3.0e5, 2.0e5
    with_spring = dataclasses.replace(
        sim, vehicle=_with_ground_spring(sim.vehicle, axle, (k_roll, 0.0, k_yaw))
    )
    nb = sim.vehicle.n_bodies
    plain, _, _ = sim.evaluate(state)
    loaded, _, _ = with_spring.evaluate(state)
    roll_acc = loaded[6 * nb + 6 * axle + 3] - plain[6 * nb + 6 * axle + 3]
    yaw_acc = loaded[6 * nb + 6 * axle + 5] - plain[6 * nb + 6 * axle + 5]
    roll_inertia, yaw_inertia = hand_axle_inertia(vehicle_tree("module-a"))
    # rel 1e-7: on the issue-16 data (the 1:20 tread) the perturbed state's own roll
    # acceleration is -123 rad/s², and the difference deviates from the closed form by 6.6e-9
    # (it was below 1e-9 on the 1:40 tread); the defect this guards against was a factor 2.3
    assert roll_acc == pytest.approx(-k_roll * roll / roll_inertia, rel=1e-7)
    assert yaw_acc == pytest.approx(-k_yaw * yaw / yaw_inertia, rel=1e-7)
