"""Equivalent conicity, tread steering window and two-point contact of the built-in pairs
(docs/profiles.md, "What the pairs give a wheelset"; issue 16, build item 1).

The numbers are computed here from the contact tables; the tests check them against what the
profiles' geometry and the literature say they must be, not against stored values.
"""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.contact.characteristics import pair_characteristics
from tramdyn.contact.geometry import ContactGeometry, GridSetup, TrackSetup, WheelsetSetup
from tramdyn.errors import InputError
from tramdyn.profiles import (
    MANCHESTER_SETUP,
    RI60N,
    TRAM_SETUP,
    TRAM_WHEEL,
    TRAM_WHEEL_WORN,
    flange_clearances,
    load_profile,
)

STEP = 1e-4
PAIRS = {
    "new": ("tram-wheel", "60r2", TRAM_SETUP),
    "worn": ("tram-wheel-worn", "60r2", TRAM_SETUP),
    "s1002": ("s1002", "uic60", MANCHESTER_SETUP),
}


def geometry(wheel: str, rail: str, setup) -> ContactGeometry:
    # the rigid sweep without yaw needs no yaw nodes and few roll nodes: the candidates are
    # evaluated exactly, the nodes only lend their slot labels
    return ContactGeometry.build(
        WheelsetSetup(load_profile(wheel, "wheel"), setup.flange_back_distance,
                      setup.nominal_radius),
        TrackSetup(load_profile(rail, "rail"), setup.gauge, setup.gauge_height,
                   setup.inclination),
        GridSetup(lateral_range=0.0105, roll_steps=3, yaw_steps=1),
    )


@pytest.fixture(scope="module")
def pairs():
    built = {key: geometry(*spec) for key, spec in PAIRS.items()}
    return {key: (g, pair_characteristics(g, step=STEP)) for key, g in built.items()}


def test_new_tram_wheel_conicity_is_its_tread_cone(pairs):
    """The UNI 3332 tread is a 1:20 cone: on the convex crown Δr = 2 λ y (plus the few per
    cent of the wheelset's roll), so the equivalent conicity is 0.05 at every amplitude below
    flange contact (REFERENCE.md §5 takes λ = 0.05 for the tram), and the largest Δr on the
    tread is 2 λ times the lateral play to the flange."""
    _, c = pairs["new"]
    for lam in c.conicity.values():
        assert TRAM_WHEEL.conicity <= lam < 1.1 * TRAM_WHEEL.conicity
    play = flange_clearances(load_profile("tram-wheel", "wheel"), load_profile("60r2", "rail"),
                             TRAM_SETUP)
    # the wheelset leaves the tread where one wheel alone would (its roll is small), ±1 step
    assert c.tread_limit == pytest.approx(play.front, abs=1.5 * STEP)
    assert c.flange_zone_onset == pytest.approx(c.tread_limit, abs=1.5 * STEP)
    cone = 2 * c.conicity[0.003] * (c.tread_limit - STEP)
    assert c.max_tread_delta_r == pytest.approx(cone, rel=0.03)
    # a solid axle rolls purely on that Δr only in curves of R = 2 e r0 / Δr
    e, r0 = 0.5 * TRAM_SETUP.flange_back_distance - TRAM_WHEEL.flange_back_y, 0.33
    assert c.pure_rolling_radius == pytest.approx(2 * e * r0 / c.max_tread_delta_r)


def test_new_tram_wheel_touches_tread_and_flank_at_once_where_it_flanges(pairs):
    """The R10 root is tighter than the rail's R13 gauge corner: the corner cannot enter it,
    so the contact goes from the tread straight to the 70° flank, and across that jump the
    wheel touches at two places at once, tread and flank (the paper's Fig. 1b)."""
    geometry_new, c = pairs["new"]
    assert TRAM_WHEEL.flange_root_radius < RI60N.gauge_corner_radius
    assert c.two_point, "no two-point contact"
    lo, hi = c.two_point_range
    assert lo <= c.flange_zone_onset <= hi + STEP
    tread_start = geometry_new.wheelset.wheel.tread_start_y
    for point in c.two_point:
        angles = np.degrees(point.contact_angle)
        assert len(angles) == 2
        assert angles[0] > 60.0 and angles[1] < 10.0  # flank (lower wheel y) and tread
        assert point.wheel_y[0] < tread_start < point.wheel_y[1]
    # no root contact in between: the tread's Δr is all there is before the flank, and the
    # jump onto the flank multiplies it
    assert c.flank_onset == pytest.approx(c.tread_limit, abs=1.5 * STEP)
    assert c.max_root_delta_r == c.max_tread_delta_r
    assert c.delta_r_at_flank > 5 * c.max_tread_delta_r


def test_worn_tram_wheel_has_more_conicity_and_one_conformal_root_patch(pairs):
    """Wear makes the contact more conformal and the equivalent conicity higher (Polach and
    Nicklisch, Wear 2016): the hollow raises it above the new 1:20 cone (its slope reaches
    λ + 1.72 d / h, with d / h = h / (6 R) for the crown-bounded hollow); the root worn just
    wider than the corner takes it in one patch that runs along the root from the tread to the
    flank (no two-point contact), a window of a few tenths of a millimetre in which Δr grows
    several times over; the 1 mm thinner flange leaves about 1 mm more play before the flank."""
    _, new = pairs["new"]
    _, worn = pairs["worn"]
    _, s1002 = pairs["s1002"]
    d = TRAM_WHEEL_WORN
    assert RI60N.gauge_corner_radius < d.flange_root_radius
    steepest = d.conicity + 1.72 * d.hollow_depth / (0.5 * d.hollow_width)
    for amplitude, lam in worn.conicity.items():
        assert 1.1 * new.conicity[amplitude] < lam < s1002.conicity[amplitude]
        assert lam < 1.5 * steepest
    assert not worn.two_point
    assert worn.flank_onset == pytest.approx(new.flank_onset + 0.001, abs=3e-4)
    assert 0 < worn.flank_onset - worn.tread_limit < 5e-4
    assert worn.max_tread_delta_r > new.max_tread_delta_r
    assert worn.max_root_delta_r > 2 * worn.max_tread_delta_r


def test_s1002_on_uic60_reference(pairs):
    """The main-line reference: S1002 on UIC60 1:40 has the higher equivalent conicity of a
    curved tread on a curved head (0.1-0.3 at 3 mm, as the CLI test requires too) and two
    patches, tread and root, where the contact jumps, as CONTACT finds them at 5 mm on the
    Manchester case A-2.2."""
    _, c = pairs["s1002"]
    assert 0.1 < c.conicity[0.003] < 0.3
    # the conicity falls with amplitude: the tread's Δr grows less than linearly before 5 mm
    assert c.conicity[0.002] > c.conicity[0.003] > c.conicity[0.004]
    lo, hi = c.two_point_range
    assert lo < 0.005 < hi + STEP
    angles = np.degrees(c.two_point[0].contact_angle)
    assert angles[0] > 12.0 and angles[1] < 10.0  # root and tread


def test_bad_sweep_arguments(pairs):
    g, _ = pairs["s1002"]
    with pytest.raises(InputError, match="sweep step"):
        pair_characteristics(g, step=0.0)
    with pytest.raises(InputError, match="amplitude"):
        pair_characteristics(g, amplitudes=(0.012,))
    with pytest.raises(InputError, match="lateral range"):
        pair_characteristics(g, lateral_range=0.003)
