"""The per-wheel contact kernel: a yawed wheel's flange contact at its lead."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.contact.creep_force import CREEP_LAW_SHE
from tramdyn.contact.creepage import SIDE_LEFT
from tramdyn.contact.geometry import (
    FAR_CLEARANCE,
    N_SLOTS,
    Q_CLEARANCE,
    Q_CONTACT_ANGLE,
    Q_LEAD,
    Q_RAIL_CURVATURE_Y,
    Q_RIDGE_RISE,
    Q_ROLLING_RADIUS,
    Q_WHEEL_CURVATURE_X,
    Q_WHEEL_CURVATURE_Y,
    Q_WHEEL_Y,
)
from tramdyn.contact.hertz import combined_modulus
from tramdyn.contact.wheel import W_ETA, W_NORMAL_FORCE, wheel_forces, work_arrays

GAMMA = 1.2  # flange flank [rad] (69°)
RADIUS = 0.49  # rolling radius at the flange contact [m]
SPEED = 2.0
FLANGE_SLOT = 1  # any slot: patches are the gap's valleys wherever they lie


def _flange_eta(yaw: float, lead: float) -> float:
    candidates, patches, force, patch_out = work_arrays()
    candidates[:, Q_CLEARANCE] = FAR_CLEARANCE
    candidates[:, Q_ROLLING_RADIUS] = 0.46
    row = candidates[FLANGE_SLOT]
    row[Q_CLEARANCE] = 0.0
    row[Q_RIDGE_RISE] = FAR_CLEARANCE  # the only valley: no ridge to flood
    row[Q_CONTACT_ANGLE] = GAMMA
    row[Q_ROLLING_RADIUS] = RADIUS
    row[Q_WHEEL_Y] = -0.035
    row[Q_WHEEL_CURVATURE_X] = np.cos(GAMMA) / RADIUS
    row[Q_WHEEL_CURVATURE_Y] = 1.0 / 0.05
    row[Q_RAIL_CURVATURE_Y] = 1.0 / 0.02
    row[Q_LEAD] = lead
    assert candidates.shape[0] == N_SLOTS
    wheel_forces(
        candidates, 5e-5, 0.0, 0.0, SIDE_LEFT, 0.75, 0.46, SPEED, 0.0, 0.0, 0.0, 0.0, yaw, 0.0,
        SPEED / RADIUS, 0.0, 0.0, combined_modulus(82e9, 0.28), 82e9, 0.28, 0.3, CREEP_LAW_SHE,
        0.0, 0.0, 300.0, patches, force, patch_out,
    )  # fmt: skip
    assert patch_out[FLANGE_SLOT, W_NORMAL_FORCE] > 0
    return float(patch_out[FLANGE_SLOT, W_ETA])


@pytest.mark.parametrize("yaw", [0.005, 0.012, -0.02])
def test_flange_contact_at_its_lead_slides_down_the_flank(yaw):
    """A flange contact r tan(γ) tan(ψ) ahead of the axle moves down the flank with the wheel's
    rotation (spin V / r): the lateral creepage in the contact plane is -ψ / cos(γ) (the flange
    creepage), not the -ψ cos(γ) of a contact under the axle (3x smaller at 69°)."""
    lead = RADIUS * np.tan(GAMMA) * np.tan(yaw)
    assert _flange_eta(yaw, lead) == pytest.approx(-yaw / np.cos(GAMMA), rel=0.02)
    # ... and without the lead, the contact in the axle's plane
    assert _flange_eta(yaw, 0.0) == pytest.approx(-yaw * np.cos(GAMMA), rel=0.05)


@pytest.mark.parametrize("side", [1, -1])
@pytest.mark.parametrize("yaw", [0.005, -0.02])
def test_normal_force_has_no_moment_about_the_axle(side, yaw):
    """The normal of a wheel of revolution meets its axis, so a normal force (no friction) has
    no moment about the axle — at the lead, where the wheel's normal is the rail's. Placing the
    contact under the axle instead gave ψ r sin(γ) N (7.5 N m at 5 mrad on a 1:10 cone), which
    spins independent wheels apart."""
    gamma, radius = 0.1, 0.46
    candidates, patches, force, patch_out = work_arrays()
    candidates[:, Q_CLEARANCE] = FAR_CLEARANCE
    candidates[:, Q_ROLLING_RADIUS] = radius
    row = candidates[0]
    row[Q_CLEARANCE] = 0.0
    row[Q_RIDGE_RISE] = FAR_CLEARANCE
    row[Q_CONTACT_ANGLE] = gamma
    row[Q_WHEEL_CURVATURE_X] = 1.0 / radius
    row[Q_RAIL_CURVATURE_Y] = 1.0 / 0.3
    # canonical yaw of the wheel is side * yaw; the lead r tan(γ) tan(ψ_canonical)
    row[Q_LEAD] = radius * np.tan(gamma) * np.tan(side * yaw)
    wheel_forces(
        candidates, 5e-5, 0.0, 0.0, side, 0.75, radius, SPEED, 0.0, 0.0, 0.0, 0.0, yaw, 0.0,
        SPEED / radius, 0.0, 0.0, combined_modulus(82e9, 0.28), 82e9, 0.28, 1e-9, CREEP_LAW_SHE,
        0.0, 0.0, 300.0, patches, force, patch_out,
    )  # fmt: skip
    normal = patch_out[0, W_NORMAL_FORCE]
    axis = np.array([-np.sin(yaw), np.cos(yaw), 0.0])
    spurious = abs(yaw) * radius * np.sin(gamma) * normal
    assert spurious > 1.0
    assert abs(force[3:6] @ axis) < 0.01 * spurious
