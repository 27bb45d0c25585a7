"""Multi-Hertzian normal contact: one to four simultaneous patches."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.contact.creepage import SIDE_LEFT, SIDE_RIGHT, contact_frame, contact_point_velocity
from tramdyn.contact.geometry import (
    N_QUANTITIES,
    N_SLOTS,
    Q_CLEARANCE,
    Q_CONTACT_ANGLE,
    Q_RAIL_CURVATURE_Y,
    Q_RIDGE_RISE,
    Q_WHEEL_CURVATURE_X,
    Q_WHEEL_CURVATURE_Y,
)
from tramdyn.contact.hertz import combined_modulus, hertz_stiffness_coefficient
from tramdyn.contact.normal import (
    CAP_ROUNDING,
    P_NORMAL_FORCE,
    P_PENETRATION,
    approach_rate,
    capped_penetration,
    damped_normal_force,
    empty_patches,
    normal_contact,
    vertical_force,
)

E_STAR = combined_modulus(82e9, 0.28)
# slots are any separate valleys of the gap; these tests put tread, flange and back in three
SLOT_TREAD, SLOT_FLANGE, SLOT_BACK = 0, 1, 2


def candidates(rows: dict[int, tuple[float, float, float, float, float, float]]) -> np.ndarray:
    """rows: slot -> (clearance, angle, wheel kx, wheel ky, rail ky); separate valleys whose
    ridges stand above every approach here (ridge rise 20 mm)."""
    table = np.zeros((N_SLOTS, N_QUANTITIES))
    table[:, Q_CLEARANCE] = 0.02
    table[:, Q_RIDGE_RISE] = 0.02
    table[:, Q_WHEEL_CURVATURE_X] = 1 / 0.46
    for slot, (clearance, angle, kx, ky, rky) in rows.items():
        table[slot, Q_CLEARANCE] = clearance
        table[slot, Q_CONTACT_ANGLE] = angle
        table[slot, Q_WHEEL_CURVATURE_X] = kx
        table[slot, Q_WHEEL_CURVATURE_Y] = ky
        table[slot, Q_RAIL_CURVATURE_Y] = rky
    return table


def expected_force(penetration, kx, ky, rky):
    return hertz_stiffness_coefficient(0.5 * kx, 0.5 * (ky + rky), E_STAR) * penetration**1.5


def test_single_tread_patch_follows_hertz():
    table = candidates({SLOT_TREAD: (0.0, 0.025, 1 / 0.46, 0.0, 1 / 0.3)})
    patches = empty_patches()
    approach = 80e-6
    assert normal_contact(table, 0.0, -approach, E_STAR, patches) == 1
    penetration = approach * np.cos(0.025)
    assert patches[SLOT_TREAD, P_PENETRATION] == pytest.approx(penetration, rel=1e-12)
    assert patches[SLOT_TREAD, P_NORMAL_FORCE] == pytest.approx(
        expected_force(penetration, 1 / 0.46, 0.0, 1 / 0.3), rel=1e-12
    )
    fy, fz = vertical_force(patches, 1)
    force = patches[SLOT_TREAD, P_NORMAL_FORCE]
    assert fz == pytest.approx(force * np.cos(0.025))
    assert fy == pytest.approx(-force * np.sin(0.025))  # left wheel: pushed to the right


def test_no_contact_when_lifted():
    table = candidates({SLOT_TREAD: (0.0, 0.025, 1 / 0.46, 0.0, 1 / 0.3)})
    patches = empty_patches()
    assert normal_contact(table, 0.0, 1e-6, E_STAR, patches) == 0
    assert patches[:, P_NORMAL_FORCE].sum() == 0.0


def test_tread_and_flange_share_the_approach():
    # flange 20 µm away along its normal at 65°: it takes load once the approach exceeds
    # 20 µm / cos(65°) = 47 µm
    table = candidates(
        {
            SLOT_TREAD: (0.0, 0.03, 1 / 0.46, 0.0, 1 / 0.3),
            SLOT_FLANGE: (
                20e-6,
                np.radians(65),
                1 / 0.48 * np.cos(np.radians(65)),
                1 / 0.02,
                1 / 0.013,
            ),
        }
    )
    patches = empty_patches()
    assert normal_contact(table, 0.0, -40e-6, E_STAR, patches) == 1
    assert normal_contact(table, 0.0, -60e-6, E_STAR, patches) == 2
    pen = 60e-6 * np.cos(np.radians(65)) - 20e-6
    assert patches[SLOT_FLANGE, P_PENETRATION] == pytest.approx(pen, rel=1e-12)
    # the right wheel's flange pushes it to the left (towards the track centre)
    fy_right, _ = vertical_force(patches, -1)
    assert fy_right > 0


def test_three_patches_tread_flange_and_guard():
    table = candidates(
        {
            SLOT_TREAD: (0.0, 0.0, 1 / 0.33, 0.0, 1 / 0.2),
            SLOT_FLANGE: (
                5e-6,
                np.radians(70),
                1 / 0.35 * np.cos(np.radians(70)),
                1 / 0.01,
                1 / 0.013,
            ),
            SLOT_BACK: (
                2e-6,
                np.radians(-80),
                1 / 0.35 * np.cos(np.radians(80)),
                1 / 0.005,
                1 / 0.005,
            ),
        }
    )
    patches = empty_patches()
    assert normal_contact(table, 0.0, -100e-6, E_STAR, patches) == 3
    fy, fz = vertical_force(patches, 1)
    # flange (γ > 0) and guard (γ < 0) push in opposite lateral directions
    f_flange = patches[SLOT_FLANGE, P_NORMAL_FORCE] * np.sin(np.radians(70))
    f_guard = patches[SLOT_BACK, P_NORMAL_FORCE] * np.sin(np.radians(80))
    assert fy == pytest.approx(-f_flange + f_guard, rel=1e-12)
    assert fz > 0


def test_four_patches_each_carry_their_own_hertz_load():
    # four separate valleys (two tread bands, gauge corner, flange): every penetrating one
    # is a patch of its own, up to N_SLOTS = 4
    assert N_SLOTS == 4
    rows = {
        slot: (clearance, angle, 1 / 0.46, 0.0, 1 / 0.3)
        for slot, (clearance, angle) in enumerate(
            ((0.0, 0.02), (5e-6, -0.01), (10e-6, 0.4), (10e-6, 1.2))
        )
    }
    table = candidates(rows)
    patches = empty_patches()
    approach = 60e-6
    assert normal_contact(table, 0.0, -approach, E_STAR, patches) == 4
    for slot, (clearance, angle, kx, ky, rky) in rows.items():
        penetration = approach * np.cos(angle) - clearance
        assert patches[slot, P_NORMAL_FORCE] == pytest.approx(
            expected_force(penetration, kx, ky, rky), rel=1e-12
        )


# -- normal damping ------------------------------------------------------------------------------
C_H = 1.0e11  #: Hertz constant of a tread patch [N/m^1.5] (about 30 kN at 90 um)
ZETA = 0.2
MASS = 300.0  #: [kg]


def test_damping_is_zero_at_zero_rate():
    for penetration in (1e-6, 50e-6, 200e-6):
        elastic = C_H * penetration**1.5
        assert damped_normal_force(elastic, penetration, 0.0, ZETA, MASS) == elastic


def test_damping_opposes_the_approach_with_the_linearised_hertz_coefficient():
    penetration = 90e-6
    elastic = C_H * penetration**1.5
    stiffness = 1.5 * C_H * penetration**0.5  # dN/d delta
    coefficient = 2 * ZETA * np.sqrt(stiffness * MASS)
    for rate in (-0.02, -1e-3, 1e-3, 0.02):
        force = damped_normal_force(elastic, penetration, rate, ZETA, MASS)
        # approaching (rate > 0): pushes harder; separating: less
        assert (force - elastic) * rate > 0
        assert force - elastic == pytest.approx(coefficient * rate, rel=1e-12)
    # no damping ratio, no damping
    assert damped_normal_force(elastic, penetration, 0.05, 0.0, MASS) == elastic


def test_damped_force_never_pulls_and_never_adds_energy():
    rng = np.random.default_rng(7)
    penetration = rng.uniform(0.0, 300e-6, 2000)
    rate = rng.normal(0.0, 0.5, 2000)  # up to m/s: far beyond the spring's relaxation
    for delta, r in zip(penetration, rate, strict=True):
        elastic = C_H * delta**1.5
        force = damped_normal_force(elastic, delta, r, ZETA, MASS)
        assert force >= 0.0
        # power of the damping part on the wheel, -(N - N_e) d(delta)/dt, is never positive
        assert -(force - elastic) * r <= 0.0
    # lifting off fast: no adhesive pull
    assert damped_normal_force(C_H * 1e-6**1.5, 1e-6, -1.0, ZETA, MASS) == 0.0
    # no patch, no force, whatever the rate
    assert damped_normal_force(0.0, 0.0, 1.0, ZETA, MASS) == 0.0


def test_damping_vanishes_as_a_patch_touches_down():
    """c_n = 2 zeta sqrt(1.5 C_H delta^0.5 m) grows as delta^0.25: no force step when a patch
    first touches at a finite rate (it is continuous, if steep: 0.75 kN at 1 nm and 5 cm/s)."""
    rate = 0.05
    damping = [damped_normal_force(C_H * d**1.5, d, rate, ZETA, MASS) - C_H * d**1.5
               for d in (16e-9, 1e-9, 1e-12)]
    assert damping[0] / damping[1] == pytest.approx(2.0, rel=1e-9)
    assert damping[2] == pytest.approx(damping[1] * 1e-3**0.25, rel=1e-9)


@pytest.mark.parametrize("side", [SIDE_LEFT, SIDE_RIGHT])
@pytest.mark.parametrize("angle", [0.025, 0.6, 1.2])
def test_approach_rate_is_the_body_point_velocity_along_the_normal(side, angle):
    """Against the creepage kinematics (rigid wheel, no spin): d(delta)/dt = -(v . n)."""
    lateral, vertical, roll_rate, yaw, yaw_rate = 0.013, -0.021, 0.07, 0.02, 0.3
    y_c, z_c = side * 0.76, -0.33
    lead = -y_c * np.tan(yaw)  # the contact point in the vertical plane of the yawed axle
    rail_y, rail_z = 0.004, -0.006
    _, v_y, v_z, _, _, _ = contact_point_velocity(
        5.0, lateral, vertical, 0.0, roll_rate, yaw, yaw_rate, 0.0, lead, y_c, -z_c, rail_y,
        rail_z,
    )
    _, _, n_y, n_z = contact_frame(angle, side)
    expected = -(v_y * n_y + v_z * n_z)
    rate = approach_rate(
        lateral, vertical, roll_rate, yaw_rate, lead, y_c, z_c, rail_y, rail_z, angle, side
    )
    assert rate == pytest.approx(expected, rel=1e-12, abs=1e-15)


def test_approach_rate_signs():
    # a wheel moving down onto its tread approaches, the rail rising under it too
    assert approach_rate(0.0, -0.01, 0.0, 0.0, 0.0, 0.75, -0.33, 0.0, 0.0, 0.0, SIDE_LEFT) == 0.01
    assert approach_rate(0.0, 0.0, 0.0, 0.0, 0.0, 0.75, -0.33, 0.0, 0.01, 0.0, SIDE_LEFT) == 0.01
    # a left wheel moving left (outwards) drives its flange (angle 1.2) against the rail
    assert approach_rate(0.01, 0.0, 0.0, 0.0, 0.0, 0.75, -0.33, 0.0, 0.0, 1.2, SIDE_LEFT) > 0.009
    assert approach_rate(-0.01, 0.0, 0.0, 0.0, 0.0, -0.75, -0.33, 0.0, 0.0, 1.2, SIDE_RIGHT) > 0.009
    # so does a yaw rate turning a leading flange point (lead < 0 behind, > 0 ahead) outwards
    assert approach_rate(0.0, 0.0, 0.0, 0.5, 0.02, 0.75, -0.33, 0.0, 0.0, 1.2, SIDE_LEFT) > 0.009


def test_approach_rate_is_the_rate_of_the_penetration():
    """The approach rate is the rate of normal_contact's penetration: lower the wheel at 1 mm/s
    on a tread patch and difference the penetrations."""
    table = candidates({SLOT_TREAD: (0.0, 0.025, 1 / 0.46, 0.0, 1 / 0.3)})
    dt, speed = 1e-4, -1e-3  # the taping point moves down
    delta = []
    for h in (-80e-6, -80e-6 + speed * dt):
        patches = empty_patches()
        normal_contact(table, 0.0, h, E_STAR, patches)
        delta.append(patches[SLOT_TREAD, P_PENETRATION])
    rate = approach_rate(0.0, speed, 0.0, 0.0, 0.0, 0.75, -0.33, 0.0, 0.0, 0.025, SIDE_LEFT)
    assert (delta[1] - delta[0]) / dt == pytest.approx(rate, rel=1e-6)



# -- run-time merge of two valleys ---------------------------------------------------------------
def test_a_patch_takes_its_whole_penetration_while_its_ridge_stands_above_the_approach():
    """Regions apart (rigid penetration below the ridge rise, outside the rounding): in full."""
    for delta in (1e-6, 10e-6, 17.9e-6):
        assert capped_penetration(delta, 20e-6, 1.0) == (delta, 1.0)


def test_a_flooded_ridge_leaves_the_share_above_it_to_the_neighbour():
    """Beyond the ridge the part of the interpenetration above it is shared: a valley far above
    its neighbour keeps only its peak (the ridge rise), two level floors half each."""
    rise = 20e-6
    assert capped_penetration(80e-6, rise, 1.0) == (pytest.approx(rise), 0.0)
    penetration, slope = capped_penetration(80e-6, rise, 0.5)
    assert penetration == pytest.approx(rise + 0.5 * 60e-6)
    assert slope == 0.5
    # a pair's shares add up to one: the region above the ridge is counted once
    a, _ = capped_penetration(80e-6, rise, 0.3)
    b, _ = capped_penetration(80e-6, rise, 0.7)
    assert (a - rise) + (b - rise) == pytest.approx(60e-6)


def test_the_flooding_is_smooth_in_the_approach():
    """Penetration and slope continuous through the rounded corner (CAP_ROUNDING x the rise
    wide, centred on it); the rounding moves the penetration by at most CAP_ROUNDING rise / 8."""
    rise = 30e-6
    delta = np.linspace(20e-6, 40e-6, 20001)
    values = np.array([capped_penetration(d, rise, 0.8) for d in delta])
    assert np.max(np.abs(np.diff(values[:, 0]))) <= 1.0001 * (delta[1] - delta[0])
    assert np.max(np.abs(np.diff(values[:, 1]))) < 1e-3
    sharp = np.where(delta < rise, delta, delta - 0.8 * (delta - rise))
    assert np.max(np.abs(values[:, 0] - sharp)) == pytest.approx(0.8 * CAP_ROUNDING * rise / 8)
    # the slope is the derivative of the penetration
    numeric = np.gradient(values[:, 0], delta)
    np.testing.assert_allclose(numeric[1:-1], values[1:-1, 1], atol=2e-3)
