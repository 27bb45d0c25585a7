"""Parametric grooved rail and tram wheel: their dimensions and the fit at the tram set-up."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.errors import InputError
from tramdyn.profiles import (
    RI60N,
    TRAM_SETUP,
    TRAM_WHEEL,
    GroovedRailDimensions,
    WheelRailSetup,
    distances_to_profile,
    flange_clearances,
    gauge_point_y,
    grooved_rail,
    rail_in_track,
    tram_wheel,
    wheel_in_track,
    wheel_rest_height,
)


@pytest.fixture(scope="module")
def rail():
    return grooved_rail()


@pytest.fixture(scope="module")
def wheel():
    return tram_wheel()


def crossings(y, z, level):
    """Lateral positions where the polyline crosses z = level (slow reference)."""
    out = []
    for i in range(y.size - 1):
        if (z[i] - level) * (z[i + 1] - level) < 0:
            t = (level - z[i]) / (z[i + 1] - z[i])
            out.append(y[i] + t * (y[i + 1] - y[i]))
    return np.array(out)


def turning_angles(profile):
    direction = np.arctan2(np.diff(profile.z), np.diff(profile.y))
    return np.abs(np.diff(np.unwrap(direction)))


def test_grooved_rail_dimensions(rail):
    d = RI60N
    assert rail.kind == "rail" and np.all(np.diff(rail.y) > 0)  # strictly: no vertical faces
    assert rail.z.max() == pytest.approx(0.0, abs=1e-8)
    assert abs(rail.y[np.argmax(rail.z)]) < 2e-4  # top on the head centre line
    # at the gauge height: guard outer face, guard groove face, head gauge face, field face
    at_ref = crossings(rail.y, rail.z, -d.reference_depth)
    assert at_ref.size == 4
    outer, guard, gauge, field = at_ref
    assert gauge == pytest.approx(-d.head_width / 2, abs=1e-9)
    assert field == pytest.approx(d.head_width / 2, abs=1e-9)
    assert gauge - guard == pytest.approx(d.groove_width, abs=1e-9)  # 36 mm groove
    assert guard - outer == pytest.approx(
        d.guard_width + (d.guard_face_slope + d.outer_face_slope) * (d.reference_depth
                                                                    - d.guard_drop), abs=1e-9)
    assert rail.z.min() == pytest.approx(-d.groove_depth, abs=1e-12)
    bottom = rail.y[np.isclose(rail.z, -d.groove_depth, atol=1e-12)]
    assert guard < bottom.min() and bottom.max() < gauge
    guard_top = (rail.y > outer) & (rail.y < guard)
    assert rail.z[guard_top].max() == pytest.approx(-d.guard_drop, abs=1e-12)  # lower than head
    assert gauge_point_y(rail, 0.014) == pytest.approx(gauge, abs=1e-9)
    # smooth: tangent continuous everywhere (no corner sharper than the sampling allows)
    assert turning_angles(rail).max() < 1e-4 / d.guard_corner_radius * 1.01
    samples = rail.sample(1e-4)
    k = samples.convex_curvature[np.argmin(np.abs(samples.y))]
    assert k == pytest.approx(1 / d.crown_radius, rel=1e-3)


def test_grooved_rail_rejects_inconsistent_dimensions():
    with pytest.raises(InputError, match="groove_width"):
        grooved_rail(GroovedRailDimensions(groove_width=-0.01))
    with pytest.raises(InputError, match="grooved rail"):
        grooved_rail(GroovedRailDimensions(groove_width=0.012, groove_bottom_radius=0.008))
    with pytest.raises(InputError, match="guard_drop"):
        grooved_rail(GroovedRailDimensions(guard_drop=0.046))


def test_tram_wheel_dimensions(wheel):
    d = TRAM_WHEEL
    assert wheel.kind == "wheel" and np.all(np.diff(wheel.y) > 0)
    assert wheel.flange_back_y == d.flange_back_y == wheel.y[0]
    assert wheel.z.min() == pytest.approx(-d.flange_height, abs=1e-9)
    # flange thickness at 10 mm below the taping line, measured from the back face
    front = crossings(wheel.y, wheel.z, -d.flange_thickness_height)
    assert front.size == 2  # flange back, flange front
    assert front[1] - d.flange_back_y == pytest.approx(d.flange_thickness, abs=1e-9)
    # flank angle between the tip and root arcs
    flank = (wheel.y > front[1] - 0.001) & (wheel.y < front[1] + 0.0001)
    slope = np.diff(wheel.z[flank]) / np.diff(wheel.y[flank])
    np.testing.assert_allclose(np.degrees(np.arctan(slope)), 70.0, atol=1e-6)
    # tread cone 1:20 (UNI 3332), taping line at z = 0
    tread = wheel.y > -0.015
    np.testing.assert_allclose(wheel.z[tread], d.conicity * wheel.y[tread], atol=1e-12)
    assert wheel.y[-1] - wheel.y[0] == pytest.approx(d.wheel_width)
    # flange back tangent to the back face plane at the taping-line height
    assert wheel.z[0] == pytest.approx(d.back_tangent_height)
    assert wheel.y[1] - wheel.y[0] < 1e-6  # vertical tangent there
    # tangent continuous everywhere
    assert turning_angles(wheel).max() < 1e-4 / d.flange_tip_radius * 1.01
    samples = wheel.sample(1e-4)

    def curvature_at(y):
        return samples.convex_curvature[np.argmin(np.abs(samples.y - y))]

    tip_y = wheel.y[np.argmin(wheel.z)]
    assert curvature_at(tip_y) == pytest.approx(1 / d.flange_tip_radius, rel=0.02)
    assert curvature_at(-0.026) == pytest.approx(-1 / d.flange_root_radius, rel=0.02)
    # tread/flange boundary: the middle of the root arc (R10, UNI 3332)
    assert -0.030 < wheel.tread_start_y < -0.021
    samples_root = samples.convex_curvature[np.argmin(np.abs(samples.y - wheel.tread_start_y))]
    assert samples_root == pytest.approx(-1 / d.flange_root_radius, rel=0.02)
    assert d.conicity == pytest.approx(1 / 20) and d.flange_root_radius == pytest.approx(0.010)


def test_tram_wheel_parameters():
    steep = tram_wheel(
        conicity=0.05, flange_height=0.024, flange_thickness=0.024, flange_root_radius=0.012
    )
    assert steep.z.min() == pytest.approx(-0.024, abs=1e-9)
    np.testing.assert_allclose(steep.z[steep.y > -0.01], 0.05 * steep.y[steep.y > -0.01])
    assert np.all(np.diff(tram_wheel(conicity=0.0).z[-50:]) == 0)  # cylindrical tread
    with pytest.raises(InputError, match="tram wheel parameter"):
        tram_wheel(flange_hight=0.02)
    with pytest.raises(InputError, match="flange_height"):
        tram_wheel(flange_height=0.1)
    with pytest.raises(InputError, match="tram wheel"):
        tram_wheel(flange_root_radius=0.030)  # root swallows the flank


def test_tram_setup_constants():
    assert TRAM_SETUP == WheelRailSetup(
        gauge=1.435, gauge_height=0.014, flange_back_distance=1.380, inclination=0.0,
        nominal_radius=0.33,
    )


def touching_distance(wheel, rail_y, rail_z, shift, setup, zone):
    """Smallest distance between a zone of the resting wheel and the rail (exact geometry)."""
    wy, wz = wheel_in_track(wheel, setup, shift)
    lift, _ = wheel_rest_height(wy, wz, rail_y, rail_z)
    offset = wy[0] - wheel.y[0]
    from tramdyn.profiles import Profile

    rail_track = Profile(rail_y, rail_z, kind="rail", name="placed")
    keep = zone(wheel.y)
    return distances_to_profile(rail_track, wy[keep], wz[keep] + lift), offset


def test_flange_fits_the_groove_with_play_and_reaches_the_guard(wheel, rail):
    setup = TRAM_SETUP
    play = flange_clearances(wheel, rail, setup)
    # documented values: 6.2 mm towards the gauge corner, 9.5 mm towards the guard
    assert play.front == pytest.approx(0.0062, abs=3e-4)
    assert play.back == pytest.approx(0.0095, abs=3e-4)
    rail_y, rail_z = rail_in_track(rail, setup)
    gauge_y = 0.5 * setup.gauge
    # the flange contact is on the running head's gauge corner (above the gauge point) ...
    assert gauge_y < play.front_contact_y < gauge_y + 0.013
    # ... and the flange-back contact on the guard's groove-side corner
    guard_face = gauge_y - RI60N.groove_width
    assert guard_face - 0.003 < play.back_contact_y < guard_face + 0.0005
    # independent check with exact point-to-polyline distances: just before the found shift the
    # flange does not touch, at it it does
    tread_start, tip_y = wheel.tread_start_y, wheel.y[np.argmin(wheel.z)]

    def front_zone(y):
        return (y < tread_start) & (y > tip_y)

    def back_zone(y):
        return y < tip_y

    before, _ = touching_distance(wheel, rail_y, rail_z, play.front - 2e-4, setup, front_zone)
    at, _ = touching_distance(wheel, rail_y, rail_z, play.front + 2e-5, setup, front_zone)
    assert before.min() > 2e-5 and at.min() < 2e-5
    before, _ = touching_distance(wheel, rail_y, rail_z, -(play.back - 2e-4), setup, back_zone)
    at, _ = touching_distance(wheel, rail_y, rail_z, -(play.back + 2e-5), setup, back_zone)
    assert before.min() > 2e-5 and at.min() < 2e-5
    # with the gauge widened by 5 mm each side the guard is reached first
    wide = WheelRailSetup(1.445, 0.014, 1.380, 0.0, 0.33)
    widened = flange_clearances(wheel, rail, wide)
    assert widened.front == pytest.approx(play.front + 0.005, abs=1e-4)
    assert widened.back == pytest.approx(play.back - 0.005, abs=1e-4)
    assert widened.back < widened.front


def test_worn_tram_wheel_is_the_new_one_thinned_conformed_and_hollowed(wheel):
    """tram-wheel-worn: flange 1 mm thinner, root worn just wider than the rail's gauge
    corner, a hollow over the running band no tighter than the rail crown that wears it; still
    a smooth strict function of y with the taping line at z = 0."""
    from tramdyn.profiles import TRAM_WHEEL_WORN, load_profile, tram_wheel_worn
    from tramdyn.profiles.tram_wheel import WORN_BAND_WIDTH, hollow_wear, tram_wheel_geometry

    worn = load_profile("tram-wheel-worn", "wheel")
    d = TRAM_WHEEL_WORN
    assert worn.kind == "wheel" and np.all(np.diff(worn.y) > 0)
    assert worn.flange_back_y == wheel.flange_back_y == worn.y[0]
    np.testing.assert_allclose(worn.y, tram_wheel_worn().y)
    assert worn.z[np.argmin(np.abs(worn.y))] == pytest.approx(0.0, abs=1e-6)  # taping line
    assert d.flange_thickness == pytest.approx(TRAM_WHEEL.flange_thickness - 0.001)
    assert 0 < d.flange_root_radius - RI60N.gauge_corner_radius <= 0.0005 + 1e-12
    geometry = tram_wheel_geometry(d)
    start = geometry["root_tread_joint"][0]
    lift = hollow_wear(np.array([0.0]), start, d.hollow_width, d.hollow_depth)[0]
    # the flange 1 mm thinner at 10 mm below the (new) taping line, on the straight flank
    front = crossings(worn.y, worn.z, -d.flange_thickness_height - lift)
    assert front[1] - d.flange_back_y == pytest.approx(d.flange_thickness, abs=1e-9)
    assert geometry["flank_top"][1] > -d.flange_thickness_height
    # flange and root as built, only shifted by the hollow's lift at the taping line
    assert worn.z.min() == pytest.approx(-d.flange_height - lift, abs=1e-9)
    samples = worn.sample(1e-4)

    def curvature_at(y):
        return samples.convex_curvature[np.argmin(np.abs(samples.y - y))]

    assert curvature_at(worn.tread_start_y) == pytest.approx(-1 / d.flange_root_radius, rel=0.02)
    # the hollow: worn material only (the tread is higher than the new cone), from the
    # root/tread joint over the running band, and nowhere tighter than the rail crown
    # (concave curvature <= 1 / crown radius, reached at its bottom)
    assert d.hollow_width == WORN_BAND_WIDTH
    assert d.hollow_depth == pytest.approx((0.5 * d.hollow_width) ** 2 / 6 / RI60N.crown_radius)
    band = (worn.y > start) & (worn.y < start + d.hollow_width)
    wear = worn.z + lift - d.conicity * worn.y
    assert wear[band].max() == pytest.approx(d.hollow_depth, rel=1e-3)
    assert wear[worn.y > start].min() > -1e-12
    np.testing.assert_allclose(wear[worn.y > start + d.hollow_width], 0.0, atol=1e-12)
    tread = (samples.y > start + 0.002) & (samples.y < start + d.hollow_width - 0.002)
    assert samples.convex_curvature[tread].min() > -1.02 / RI60N.crown_radius
    assert samples.convex_curvature[tread].min() < -0.95 / RI60N.crown_radius
    # tangent continuous everywhere, also where the hollow begins and ends
    assert turning_angles(worn).max() < 1e-4 / d.flange_tip_radius * 1.01
    # the worn wheel still fits the groove, with about 1 mm more play towards the gauge corner
    rail = grooved_rail()
    new_play = flange_clearances(wheel, rail, TRAM_SETUP)
    worn_play = flange_clearances(worn, rail, TRAM_SETUP)
    assert worn_play.front == pytest.approx(new_play.front + 0.001, abs=2e-4)
    assert 0.0 < worn_play.back < new_play.back


def test_hollow_wear_is_smooth_and_bounded():
    from tramdyn.profiles.tram_wheel import hollow_wear

    y = np.linspace(-0.03, 0.05, 80001)
    wear = hollow_wear(y, -0.02, 0.05, 0.001)
    assert wear.max() == pytest.approx(0.001, rel=1e-6) and wear.min() == 0.0
    assert y[np.argmax(wear)] == pytest.approx(0.005, abs=2e-6)
    slope = np.gradient(wear, y)
    curvature = np.gradient(slope, y)
    # C2: slope and curvature go to zero at the band ends
    ends = (np.abs(y + 0.02) < 2e-5) | (np.abs(y - 0.03) < 2e-5)
    assert np.abs(slope[ends]).max() < 1e-6 and np.abs(curvature[ends]).max() < 0.1
    # the largest concave curvature is 6 d / h^2 at the bottom
    assert -curvature.min() == pytest.approx(6 * 0.001 / 0.025**2, rel=1e-3)
    np.testing.assert_array_equal(hollow_wear(y, -0.02, 0.05, 0.0), 0.0)
    with pytest.raises(InputError, match="hollow_width"):
        tram_wheel(hollow_depth=0.001, hollow_width=0.2)
    with pytest.raises(InputError, match="hollow_depth"):
        tram_wheel(hollow_depth=-0.001, hollow_width=0.05)
