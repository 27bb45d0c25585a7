"""The plot function and the default tread/flange boundary rule."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.profiles import (
    TRAM_SETUP,
    WheelRailSetup,
    default_tread_start_y,
    load_profile,
    plot_profiles,
    s1002,
    tread_flange_jump,
    uic60,
)


def test_plot_profiles_in_mm_with_equal_aspect():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rail, wheel = uic60(), s1002()
    ax = plot_profiles([rail, wheel], offsets=[(0.0, 0.0), (0.001, 0.002)], title="t")
    lines = ax.get_lines()
    assert len(lines) == 2
    np.testing.assert_allclose(lines[0].get_xdata(), rail.y * 1e3)
    np.testing.assert_allclose(lines[1].get_ydata(), (wheel.z + 0.002) * 1e3)
    assert ax.get_aspect() == 1.0
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["UIC60", "S1002"]
    fig, axes = plt.subplots()
    assert plot_profiles(rail, ax=axes, labels=["r"]) is axes
    plt.close("all")


def cone_and_flank(flank_angle_deg, n=400):
    """A 1:40 cone with a straight flank meeting it at y = -0.03 (canonical wheel)."""
    y = np.linspace(-0.05, 0.05, n)
    t = np.tan(np.radians(flank_angle_deg))
    z = np.where(y >= -0.03, 0.025 * y, 0.025 * -0.03 + t * (y + 0.03))
    z = np.maximum(z, -0.02)  # flat tip
    return y, z


def test_default_rule_finds_the_flank_start():
    y, z = cone_and_flank(70.0)
    boundary = default_tread_start_y(y, z)
    # the first segment steeper than 0.5 going from the taping line is the one at y = -0.03
    assert boundary == pytest.approx(-0.03, abs=(y[1] - y[0]) * 1.01)
    assert default_tread_start_y(y, z, slope=10.0) is None  # 70° flank is less than 84°
    flat = np.zeros_like(y)
    assert default_tread_start_y(y, flat) is None
    assert default_tread_start_y(y, z, slope=0.5) == pytest.approx(-0.03, abs=3e-4)
    assert -0.0245 < default_tread_start_y(s1002().y, s1002().z) < -0.023  # S1002: -23.8 mm


@pytest.mark.parametrize(
    ("wheel", "rail", "setup", "rule_near_ridge"),
    [
        ("s1002", "uic60", WheelRailSetup(1.435, 0.014, 1.360, 0.025, 0.46), True),
        ("s1002", "uic60", WheelRailSetup(1.435, 0.014, 1.360, 0.05, 0.46), True),
        # the tram wheels set the boundary in the middle of the root arc; the root fillet R10
        # of the new wheel is tighter than the rail's R13 gauge corner, so the contact jumps
        # from the tread straight onto the flank and the whole root lies between the valleys
        # (the slope-0.2 rule lands at its tread end, 5 mm from the ridge)
        ("tram-wheel", "60r2", TRAM_SETUP, False),
    ],
)
def test_tread_start_lies_between_tread_and_root_contacts(wheel, rail, setup, rule_near_ridge):
    """At the jump of the contact point onto the flange root, the built-in boundary sits 2 mm
    inside both contact valleys and near the gap ridge; the default rule does the same for
    S1002 and at least separates the valleys for the tram wheel."""
    wheel_profile, rail_profile = load_profile(wheel, "wheel"), load_profile(rail, "rail")
    jump = tread_flange_jump(wheel_profile, rail_profile, setup)
    assert jump is not None
    rule = default_tread_start_y(wheel_profile.y, wheel_profile.z)
    boundaries = [wheel_profile.tread_start_y]
    if rule_near_ridge:
        boundaries.append(rule)
    else:  # the rule still separates the two valleys
        assert jump.root_y < rule < jump.tread_y
    for boundary in boundaries:
        assert jump.root_y + 0.002 < boundary < jump.tread_y - 0.002
        assert abs(boundary - jump.ridge_y) < 0.0025
    if wheel == "s1002":
        # a steeper rule (slope 0.5) would land on the root valley
        steep = default_tread_start_y(wheel_profile.y, wheel_profile.z, slope=0.5)
        assert steep < jump.root_y + 0.0015


def test_worn_tram_wheel_rolls_onto_its_root_without_a_jump():
    """The worn root, just wider than the rail's gauge corner, takes the corner conformally:
    the contact point runs from the tread over the root to the flank without jumping, and the
    boundary (the middle of the root arc) is passed on the way."""
    from tramdyn.profiles import TRAM_WHEEL_WORN
    from tramdyn.profiles.tram_wheel import tram_wheel_geometry

    wheel, rail = load_profile("tram-wheel-worn", "wheel"), load_profile("60r2", "rail")
    assert tread_flange_jump(wheel, rail, TRAM_SETUP) is None
    geometry = tram_wheel_geometry(TRAM_WHEEL_WORN)
    assert geometry["flank_top"][0] < wheel.tread_start_y < geometry["root_tread_joint"][0]
    # the same test finds the new wheel's jump (R10 root, tighter than the R13 corner)
    assert tread_flange_jump(load_profile("tram-wheel", "wheel"), rail, TRAM_SETUP) is not None
