"""Contact geometry: analytic cases, mirror symmetry, continuity, the flange jump."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import fsolve

from tramdyn.contact.geometry import (
    N_SLOTS,
    Q_CLEARANCE,
    Q_CONTACT_ANGLE,
    Q_RAIL_Y,
    Q_ROLLING_RADIUS,
    Q_WHEEL_Y,
    ContactGeometry,
    GridSetup,
    TrackSetup,
    WheelsetSetup,
    equivalent_conicity,
)
from tramdyn.errors import InputError
from tramdyn.profiles import Profile

CONICITY = 0.05
R0 = 0.46
FLANGE_BACK = 1.36
GAUGE = 1.435


def cone_wheel(conicity: float = CONICITY) -> Profile:
    """A purely conical tread (no flange): radius r0 - λ y, so canonical z = λ y."""
    y = np.linspace(-0.07, 0.07, 600)
    return Profile(y, conicity * y, "wheel", "cone", flange_back_y=-0.07, tread_start_y=-0.0695)


def knife_rail(crown_radius: float = 0.002) -> Profile:
    """A knife-edge rail: 45° flanks joined by a tiny crown radius at y = 0."""
    y = np.linspace(-0.02, 0.02, 4001)
    edge = crown_radius * np.sqrt(0.5)
    crown = np.sqrt(np.maximum(crown_radius**2 - y**2, 0.0)) - crown_radius
    flank = -(np.abs(y) - edge) + (crown_radius * np.sqrt(0.5) - crown_radius)
    return Profile(y, np.where(np.abs(y) < edge, crown, flank), "rail", "knife edge")


def build(wheel: Profile, rail: Profile, **grid) -> ContactGeometry:
    return ContactGeometry.build(
        WheelsetSetup(wheel, FLANGE_BACK, R0),
        TrackSetup(rail, GAUGE, 0.0003, 0.0),
        GridSetup(**({"lateral_range": 0.008} | grid)),
    )


@pytest.fixture(scope="module")
def cone_on_knife() -> ContactGeometry:
    return build(cone_wheel(), knife_rail())


@pytest.mark.parametrize("y", [-0.006, -0.003, -0.0005, 0.0, 0.001, 0.004, 0.0075])
def test_cone_on_knife_edge_gives_two_lambda_y_without_roll(cone_on_knife, y):
    rigid = cone_on_knife.rigid(y, include_roll=False)
    # 50 nm (< 1e-4 of Δr): contact points on a 2 mm knife-edge crown sampled every 0.1 mm
    assert rigid.delta_r == pytest.approx(2 * CONICITY * y, abs=5e-8)


def test_cone_on_knife_edge_with_roll_matches_independent_solution():
    """Both contacts at the knife edges; solve the 4 equations of the rolled wheelset directly
    and compare roll and Δr. A sharper edge (0.5 mm crown) and finer samples than elsewhere, so
    that the contact offsets on the crown (which differ by the roll between the two sides) stay
    below the tolerance."""
    cone_on_knife = ContactGeometry.build(
        WheelsetSetup(cone_wheel(), FLANGE_BACK, R0),
        TrackSetup(knife_rail(0.0005), GAUGE, 0.0003, 0.0),
        GridSetup(lateral_range=0.008, roll_steps=3, rail_sample_step=2e-5, wheel_sample_step=5e-5),
    )
    d = cone_on_knife.taping_half_distance
    lam = CONICITY
    # the knife edge (crown top) stands field-side of the gauge point by -rail_y_offset
    edge = GAUGE / 2 - cone_on_knife.left.rail_y_offset
    for y in (-0.006, 0.002, 0.005):
        # unknowns: profile coordinates s_l, s_r of the contact on each wheel, axle height z, roll
        def equations(x, y=y):
            s_l, s_r, z, phi = x
            r_l, r_r = R0 - lam * s_l, R0 - lam * s_r
            c, s = np.cos(phi), np.sin(phi)
            # point (d + s_l, -r_l) of the left wheel in the axle frame lands on the knife edge
            return [
                y + (d + s_l) * c + r_l * s - edge,
                z + (d + s_l) * s - r_l * c,
                y - (d + s_r) * c + r_r * s + edge,
                z - (d + s_r) * s - r_r * c,
            ]

        s_l, s_r, z, phi = fsolve(equations, [-0.03, -0.03, R0, 0.0], xtol=1e-13)
        rigid = cone_on_knife.rigid(y)
        assert rigid.roll == pytest.approx(phi, abs=5e-8)  # roll itself ~ 4e-4 rad
        assert rigid.delta_r == pytest.approx(-lam * (s_l - s_r), abs=5e-8)


def test_two_circular_arcs_give_the_analytic_contact_point():
    """Convex wheel arc on a convex rail crown: contact on the line joining the centres."""
    wheel_radius, rail_radius = 0.08, 0.3
    yw = np.linspace(-0.03, 0.03, 1201)
    wheel = Profile(
        yw,
        wheel_radius - np.sqrt(wheel_radius**2 - yw**2),
        "wheel",
        "arc",
        flange_back_y=-0.07,
        tread_start_y=-0.0299,
    )
    yr = np.linspace(-0.05, 0.05, 2001)
    rail = Profile(yr, np.sqrt(rail_radius**2 - yr**2) - rail_radius, "rail", "crown")
    geometry = ContactGeometry.build(
        WheelsetSetup(wheel, FLANGE_BACK, R0),
        TrackSetup(rail, GAUGE, 0.0015, 0.0),
        GridSetup(lateral_range=0.004, roll_steps=1, roll_range=0.0),
    )
    offset = geometry.left.rail_y_offset  # rail crown centre at -offset in table coordinates
    for shift in (-0.004, -0.001, 0.0, 0.002, 0.005):
        u = shift - offset
        h0, candidates = geometry.exact("left", u, 0.0)
        tread = candidates[np.argmin(candidates[:, Q_CLEARANCE])]
        # centres: wheel (shift, R_w + h0), rail (0, -R_r); they are R_w + R_r apart
        angle = np.arcsin(shift / (wheel_radius + rail_radius))
        assert tread[Q_CLEARANCE] == pytest.approx(0.0, abs=1e-12)
        assert tread[Q_RAIL_Y] + offset == pytest.approx(rail_radius * np.sin(angle), abs=2e-6)
        assert tread[Q_WHEEL_Y] == pytest.approx(-wheel_radius * np.sin(angle), abs=2e-6)
        assert tread[Q_CONTACT_ANGLE] == pytest.approx(-angle, abs=1e-5)
        expected_h0 = (wheel_radius + rail_radius) * np.cos(angle) - rail_radius - wheel_radius
        assert h0 == pytest.approx(expected_h0, abs=5e-8)


def test_mirror_symmetry_swaps_left_and_right(cone_on_knife):
    y = np.linspace(-0.006, 0.006, 13)
    sweep = cone_on_knife.sweep(y)
    mirror = cone_on_knife.sweep(-y)
    np.testing.assert_allclose(sweep.roll, -mirror.roll, atol=1e-12)
    np.testing.assert_allclose(sweep.delta_r, -mirror.delta_r, atol=1e-12)
    np.testing.assert_allclose(sweep.z, mirror.z, atol=1e-12)
    for key in ("rolling_radius", "contact_angle", "rail_contact_y", "wheel_contact_y"):
        np.testing.assert_allclose(sweep.left[key], mirror.right[key], atol=1e-10)


def test_equivalent_conicity_of_a_cone_is_its_conicity():
    y = np.linspace(-0.01, 0.01, 201)
    assert equivalent_conicity(y, 2 * 0.13 * y, 0.003) == pytest.approx(0.13, rel=1e-12)
    # a saturating Δr gives a smaller conicity at a larger amplitude
    dr = 2 * 0.1 * np.clip(y, -0.004, 0.004)
    assert equivalent_conicity(y, dr, 0.008) < equivalent_conicity(y, dr, 0.003)
    with pytest.raises(InputError, match="amplitude"):
        equivalent_conicity(y, dr, 0.02)


def test_table_lookup_matches_direct_evaluation_between_nodes(cone_on_knife):
    table = cone_on_knife.left
    rng = np.random.default_rng(3)
    lo, hi = table.u_range
    for _ in range(20):
        u = rng.uniform(lo + 0.001, hi - 0.001)
        tilt = rng.uniform(-0.01, 0.01)
        h_table, cand_table = table.at(u, tilt)
        h_exact, cand_exact = cone_on_knife.exact("left", u, tilt)
        # 1 µm: well below the ~50-100 µm Hertzian approach the height feeds into
        assert h_table == pytest.approx(h_exact, abs=1e-6)
        # the exact evaluation puts the patch in the slot the table gives it
        slot = int(np.argmin(cand_exact[:, Q_CLEARANCE]))
        assert cand_table[slot, Q_ROLLING_RADIUS] == pytest.approx(
            cand_exact[slot, Q_ROLLING_RADIUS], abs=1e-6
        )


def flanged_wheel() -> Profile:
    """A 1:20 cone with a 70° flange: analytic pieces joined by arcs is not needed here,
    a polyline sampled densely is smooth enough for the spline at this scale."""
    # field side -> taping line -> flange root -> flank -> tip -> back (canonical, y increasing)
    y = np.concatenate(
        [
            np.linspace(-0.070, -0.055, 60),  # flange back side, rising towards the back face
            np.linspace(-0.055, -0.045, 60),  # flange tip (rounded below)
            np.linspace(-0.045, -0.030, 90),  # flank and root
            np.linspace(-0.030, 0.070, 400),  # tread
        ]
    )
    y = np.unique(y)
    tip_y = -0.050
    flange_height = 0.025
    tread = 0.05 * y
    # smooth flange: a raised cosine bump of height 25 mm centred at the tip
    width = 0.022
    bump = np.where(
        np.abs(y - tip_y) < width,
        flange_height * 0.5 * (1 + np.cos(np.pi * (y - tip_y) / width)),
        0.0,
    )
    return Profile(y, tread - bump, "wheel", "flanged cone", flange_back_y=-0.070)


def flat_head_rail() -> Profile:
    """A rail head: R300 crown joined to a rounded gauge corner (smooth polyline)."""
    y = np.linspace(-0.0377, 0.035, 1501)
    crown = np.sqrt(0.3**2 - y**2) - 0.3
    # gauge corner: a parabola (radius 4 mm at its start) down to slope 3, then a 71.6° face
    corner = np.where(y < -0.020, -((-0.020 - y) ** 2) / (2 * 0.004), 0.0)
    face = -0.018 - 3.0 * (-0.032 - y)
    corner = np.where(y < -0.032, face, corner)
    return Profile(y, crown + corner, "rail", "rounded head")


@pytest.fixture(scope="module")
def flanged() -> ContactGeometry:
    return ContactGeometry.build(
        WheelsetSetup(flanged_wheel(), FLANGE_BACK, R0),
        TrackSetup(flat_head_rail(), GAUGE, 0.014, 0.0),
        GridSetup(lateral_range=0.012),
    )


def test_flange_contact_is_a_jump_and_the_tables_are_continuous(flanged):
    y = np.arange(-0.012, 0.0120001, 0.0001)
    sweep = flanged.sweep(y)
    onset_left, onset_right = sweep.flange_zone_onset()
    assert onset_left is not None and onset_right is not None
    assert onset_left == pytest.approx(onset_right, abs=1e-9)
    # Δr jumps where the contact moves from the tread to the flange (another patch) ...
    jumps = np.abs(np.diff(sweep.left["rolling_radius"]))
    i = int(np.argmax(jumps))
    assert sweep.left["slot"][i] != sweep.left["slot"][i + 1]
    assert sweep.left["part"][i] != sweep.left["part"][i + 1]
    assert jumps[i] > 20 * np.median(jumps)
    # ... while every candidate of the table varies continuously with u
    table = flanged.left
    for slot in range(N_SLOTS):
        for q in (Q_CLEARANCE, Q_ROLLING_RADIUS):
            column = table.values[slot, q, :, table.tilt_grid.size // 2, 0]
            near = table.values[slot, Q_CLEARANCE, :, table.tilt_grid.size // 2, 0] < 0.003
            steps = np.abs(np.diff(column))[near[1:] & near[:-1]]
            assert steps.max(initial=0.0) < 0.002
    # the rigid contact height is continuous (a kink, not a jump, at the flange), at every yaw
    h = table.height[:, table.tilt_grid.size // 2, :]
    assert np.abs(np.diff(h, axis=0)).max() < 3.0 * table.u_grid[1] - 3.0 * table.u_grid[0]


def test_flange_contact_has_two_patches_near_onset(flanged):
    y = np.arange(0.0, 0.012, 0.0001)
    sweep = flanged.sweep(y)  # moving left: the left wheel's flange meets the left rail
    onset = sweep.flange_zone_onset()[0]
    at = int(np.argmin(np.abs(np.abs(sweep.y) - onset)))
    assert sweep.left["n_patches"][0] == 1
    assert sweep.left["contact_angle"][at + 1] > np.radians(30)
    # just before the jump the flange root already touches within PATCH_GAP: two patches
    # (finer steps than the table's, since that is 0.1 mm; the clearances are the valleys' own
    # since the merge is decided at run time)
    fine = flanged.sweep(np.arange(onset - 0.0003, onset + 0.00005, 0.00001))
    assert 2 in fine.left["n_patches"]


def test_gauge_too_small_for_the_flanges_is_refused():
    with pytest.raises(InputError, match="gauge"):
        ContactGeometry.build(
            WheelsetSetup(flanged_wheel(), FLANGE_BACK, R0),
            TrackSetup(flat_head_rail(), 1.37, 0.014, 0.0),
            GridSetup(lateral_range=0.004),
        )


@pytest.mark.parametrize(
    "field, kwargs",
    [
        ("flange back", {"flange_back": 1.5}),
        ("radius", {"nominal_radius": -0.3}),
    ],
)
def test_bad_wheelset_values_are_refused(field, kwargs):
    values = {"flange_back": FLANGE_BACK, "nominal_radius": R0} | kwargs
    with pytest.raises(InputError, match=field):
        ContactGeometry.build(
            WheelsetSetup(cone_wheel(), **values),
            TrackSetup(knife_rail(), GAUGE, 0.0003, 0.0),
            GridSetup(lateral_range=0.004),
        )


def test_slots_are_four(cone_on_knife):
    assert cone_on_knife.left.values.shape[0] == N_SLOTS == 4


# -- yaw (angle of attack) ---------------------------------------------------------------------
def test_yawed_cone_leads_by_r_tan_gamma_tan_yaw():
    """A cone of slope λ on a knife edge: the contact lies r λ tan ψ ahead of the axle's plane
    (r the radius there), and the wheel sits lower by the envelope's closed form (mostly the
    projected wheel moving inwards by d (1 - cos ψ): 7.5 µm of height at 20 mrad). Fine samples
    (the 2 mm crown otherwise costs 0.6 µm of contact height)."""
    from tramdyn.contact.geometry import Q_LEAD

    cone_on_knife = ContactGeometry.build(
        WheelsetSetup(cone_wheel(), FLANGE_BACK, R0),
        TrackSetup(knife_rail(), GAUGE, 0.0003, 0.0),
        GridSetup(
            lateral_range=0.004, roll_steps=1, roll_range=0.0, yaw_steps=1, yaw_range=0.0,
            rail_sample_step=1e-5, wheel_sample_step=5e-5,
        ),
    )  # fmt: skip

    d = cone_on_knife.taping_half_distance
    for yaw in (-0.02, 0.01, 0.03):
        for u in (-0.002, 0.001):
            h_flat, flat = cone_on_knife.exact("left", u, 0.0, 0.0)
            h0, cand = cone_on_knife.exact("left", u, 0.0, yaw)
            tread = cand[np.argmin(cand[:, Q_CLEARANCE])]  # the touching patch
            radius = tread[Q_ROLLING_RADIUS]
            assert tread[Q_LEAD] == pytest.approx(radius * CONICITY * np.tan(yaw), rel=1e-3)
            # closed form: the cone's envelope is the line z' = λ c_θ / (cos ψ - λ² tan ψ sin ψ)
            # (y' - y'_0) + r0 (1 - c_θ), sin θ = λ tan ψ, y'_0 = -d (1 - cos ψ) + r0 λ tan ψ sin ψ:
            # the knife edge (at y = -u from the taping point) is touched at that height
            sin_t = CONICITY * np.tan(yaw)
            cos_t = np.sqrt(1 - sin_t**2)
            slope = CONICITY * cos_t / (np.cos(yaw) - CONICITY**2 * np.tan(yaw) * np.sin(yaw))
            y0 = -d * (1 - np.cos(yaw)) + R0 * sin_t * np.sin(yaw)
            # the knife edge, from the taping point (rail crown at -rail_y_offset)
            edge = -cone_on_knife.left.rail_y_offset - u
            z_flat = CONICITY * edge  # unyawed cone height above the taping point at the edge
            z_yawed = slope * (edge - y0) + R0 * (1 - cos_t)
            assert (h_flat - h0) == pytest.approx(z_yawed - z_flat, abs=1e-7)


def _brute_force_3d(geometry, side, u, yaw, x_span=0.06, n_x=1201):
    """Rigid contact height and lead of a yawed wheel over its prismatic rail, by brute force in
    3-D: for every rail sample and every point of the rail's length the height at which the
    wheel surface passes through it; the highest is the contact (independent of the envelope)."""
    model = geometry._sides[side]
    w, r = model.wheel_samples, model.rail_samples
    d = geometry.taping_half_distance
    r0 = geometry.wheelset.nominal_radius
    x = np.linspace(-x_span, x_span, n_x)[:, None]
    # rail point (x, Y, Z), Y from the unyawed taping point (so Y = rail y - u); wheel frame:
    # rotate by -yaw about the axle centre (which is at lateral -d from the taping point)
    lateral = (r.y - u)[None, :] + d
    x_w = x * np.cos(yaw) + lateral * np.sin(yaw)
    y_w = -x * np.sin(yaw) + lateral * np.cos(yaw) - d
    radius = r0 - np.interp(y_w, w.y, w.z, left=np.nan, right=np.nan)
    inside = radius**2 - x_w**2
    height = r.z[None, :] - r0 + np.sqrt(np.where(inside > 0, inside, np.nan))
    k = np.nanargmax(height)
    i, j = np.unravel_index(k, height.shape)
    return float(height[i, j]), float(x_w[i, j])


@pytest.mark.parametrize("y, yaw", [(0.004, 0.0096), (0.007, 0.0168), (0.009, -0.025)])
def test_yawed_s1002_contact_matches_a_3d_brute_force(y, yaw):
    """S1002 on UIC60: the envelope's contact height and lead against the 3-D search, on the
    tread and on the flange (the lead there is centimetres)."""
    from tramdyn.contact.geometry import Q_LEAD
    from tramdyn.profiles.library import MANCHESTER_SETUP as SETUP
    from tramdyn.profiles.library import load_profile

    geometry = ContactGeometry.build(
        WheelsetSetup(
            load_profile("s1002", "wheel"), SETUP.flange_back_distance, SETUP.nominal_radius
        ),
        TrackSetup(
            load_profile("uic60", "rail"), SETUP.gauge, SETUP.gauge_height, SETUP.inclination
        ),
        GridSetup(lateral_range=0.011, roll_steps=1, roll_range=0.0, yaw_steps=2),
    )
    u, _, _ = geometry.wheel_pose(y, 0.0, 0.0, "left")
    h0, cand = geometry.exact("left", u, 0.0, yaw)
    h3d, lead3d = _brute_force_3d(geometry, "left", u, yaw)
    touching = int(np.argmin(cand[:, Q_CLEARANCE]))
    assert h0 == pytest.approx(h3d, abs=2e-6)
    assert cand[touching, Q_LEAD] == pytest.approx(lead3d, abs=2e-4 + 0.02 * abs(lead3d))
    # and the unyawed wheel sits where the 3-D search at zero yaw puts it
    h_flat, _ = geometry.exact("left", u, 0.0, 0.0)
    assert h_flat == pytest.approx(_brute_force_3d(geometry, "left", u, 0.0)[0], abs=2e-6)


def test_yawed_wheelset_mirrors(flanged):
    """Yaw -ψ at -y equals +ψ at +y with the wheels swapped; the lead keeps its sign, so the
    table is even in the yaw but for the lead (what ``lookup`` uses)."""
    from tramdyn.contact.geometry import Q_LEAD

    for y, yaw in ((0.003, 0.012), (0.0065, 0.025)):
        ahead = flanged.rigid(y, yaw=yaw)
        mirror = flanged.rigid(-y, yaw=-yaw)
        assert mirror.roll == pytest.approx(-ahead.roll, abs=1e-12)
        np.testing.assert_allclose(mirror.right.candidates, ahead.left.candidates, atol=1e-12)
        np.testing.assert_allclose(mirror.left.candidates, ahead.right.candidates, atol=1e-12)
        assert abs(ahead.left.candidates[ahead.left.slot, Q_LEAD]) > 1e-4
        # the table: -ψ reads the +ψ node values with the lead negated
        u, tilt, _ = flanged.wheel_pose(y, 0.0, ahead.roll, "left")
        h_p, plus = flanged.left.at(u, tilt, yaw)
        h_m, minus = flanged.left.at(u, tilt, -yaw)
        assert h_m == h_p
        flip = np.ones(minus.shape[1])
        flip[Q_LEAD] = -1.0
        np.testing.assert_array_equal(minus, plus * flip)


def test_table_lookup_in_yaw_matches_direct_evaluation(flanged):
    """Between yaw nodes the trilinear lookup stays within a few µm of the direct geometry."""
    rng = np.random.default_rng(5)
    table = flanged.left
    lo, hi = table.u_range
    for _ in range(30):
        u = rng.uniform(lo + 0.001, hi - 0.001)
        tilt = rng.uniform(-0.01, 0.01)
        yaw = rng.uniform(-0.03, 0.03)
        h_table, _ = table.at(u, tilt, yaw)
        h_exact, _ = flanged.exact("left", u, tilt, yaw)
        assert h_table == pytest.approx(h_exact, abs=5e-6)


def test_each_side_gets_the_table_of_its_own_numbers(monkeypatch):
    """A symmetric wheelset builds one table for both sides (the right side's numbers are the
    left's in its canonical sense): each side's table is what building it gives, bit for bit;
    a different right wheel still gets a table of its own."""
    from tramdyn.contact import geometry as module

    calls = []
    real = module._build_table

    def counted(*arguments):
        calls.append(arguments)
        return real(*arguments)

    monkeypatch.setattr(module, "_build_table", counted)
    grid = {"lateral_range": 0.004, "roll_steps": 3, "yaw_steps": 2}
    symmetric = build(cone_wheel(), knife_rail(), **grid)
    assert len(calls) == 1
    left, right = symmetric.left, symmetric.right
    for a, b in zip(left.arrays(), right.arrays(), strict=True):
        np.testing.assert_array_equal(a, b)
    assert right.values is not left.values  # copies, not the same arrays
    again = real(*calls[0][:5], *symmetric._sides["right"].kernel_args())  # its own build
    np.testing.assert_array_equal(right.values, again[0])
    np.testing.assert_array_equal(right.height, again[1])
    np.testing.assert_array_equal(right.patch_centre, again[2])

    calls.clear()
    ContactGeometry.build(
        WheelsetSetup(cone_wheel(), FLANGE_BACK, R0, wheel_right=cone_wheel(1.2 * CONICITY)),
        TrackSetup(knife_rail(), GAUGE, 0.0003, 0.0),
        GridSetup(**grid),
    )
    assert len(calls) == 2
