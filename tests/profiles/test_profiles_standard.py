"""Built-in S1002 and UIC60 against independent transcriptions of their definitions."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.profiles import Profile, s1002, uic60

# ---- S1002, transcribed independently from ../shared/REFERENCE.md §4 (S, z_S in mm) ----------
JOINTS = [-62.764705882, -49.662510381, -39.764473993, -38.426669071, -35.0, -26.0, 32.15796]


def s1002_reference(S: np.ndarray) -> np.ndarray:
    """The published piece formulas, uncorrected (slow and obviously right)."""
    S = np.atleast_1d(np.asarray(S, dtype=float))
    out = np.empty_like(S)
    for k, s in enumerate(S):
        if 32.15796 <= s <= 60:
            z = 1.364323640 - 0.066666667 * s
        elif -26 <= s < 32.15796:
            z = (-3.358537058e-2 * s + 1.565681624e-3 * s**2 - 2.810427944e-5 * s**3
                 + 5.844240864e-8 * s**4 - 1.562379023e-8 * s**5 + 5.309217349e-15 * s**6
                 - 5.957839843e-12 * s**7 + 2.646656573e-13 * s**8)
        elif -35 <= s < -26:
            z = -(4.320221063e3 + 1.038384026e3 * s + 1.065501873e2 * s**2
                  + 6.051367875 * s**3 + 2.054332446e-1 * s**4 + 4.169739389e-3 * s**5
                  + 4.687195829e-5 * s**6 + 2.252755540e-7 * s**7)
        elif -38.426669071 <= s < -35:
            z = 16.446 - np.sqrt(13**2 - (s + 26.210665) ** 2)
        elif -39.764473993 <= s < -38.426669071:
            z = -93.576667419 - 2.747477419 * s
        elif -49.662510381 <= s < -39.764473993:
            z = 8.834924130 + np.sqrt(20**2 - (s + 58.558326413) ** 2)
        elif -62.764705882 <= s < -49.662510381:
            z = 16 + np.sqrt(12**2 - (s + 55) ** 2)
        elif -70 <= s < -62.764705882:
            z = 9.519259302 + np.sqrt(max(20.5**2 - (s + 49.5) ** 2, 0.0))
        else:
            z = np.nan
        out[k] = z
    return out


@pytest.fixture(scope="module")
def wheel() -> Profile:
    return s1002()


def test_s1002_points_lie_on_the_standard_pieces(wheel):
    S = wheel.y * 1e3
    z_standard = s1002_reference(S)
    deviation = np.abs(-wheel.z * 1e3 - z_standard)  # canonical z = -z_S
    in_c = (S >= -35) & (S < -26)
    # piece C is corrected by <= 0.12 µm to close the published gaps; elsewhere exact
    assert deviation[in_c].max() < 1.3e-4
    assert deviation[~in_c].max() < 1e-6


def test_s1002_joints_are_samples_and_the_standard_is_c0_and_c1_there(wheel):
    for joint in JOINTS:
        assert np.min(np.abs(wheel.y * 1e3 - joint)) < 1e-9
        left = s1002_reference(joint - 1e-9)[0]
        right = s1002_reference(joint + 1e-9)[0]
        assert abs(left - right) < 2e-4  # mm: the published gaps are <= 0.12 µm
        h = 1e-4
        slope_left = (s1002_reference(joint - 1e-9)[0] - s1002_reference(joint - h)[0]) / h
        slope_right = (s1002_reference(joint + h)[0] - s1002_reference(joint + 1e-9)[0]) / h
        assert abs(slope_left - slope_right) < 5e-4
    # the built profile is C0 at every joint within a nanometre: no steps, no spikes
    steps = np.abs(np.diff(wheel.z))
    assert steps.max() < 1.01e-4


def test_s1002_canonical_orientation_and_flange(wheel):
    assert wheel.kind == "wheel"
    assert np.all(np.diff(wheel.y) >= 0)
    tip = int(np.argmin(wheel.z))
    assert wheel.z[tip] == pytest.approx(-0.028, abs=1e-7)  # flange height 28 mm
    assert wheel.y[tip] == pytest.approx(-0.055, abs=1e-4)  # at S = -55 mm, flange side
    assert wheel.y[0] == pytest.approx(-0.070) and wheel.flange_back_y == -0.070
    assert np.min(np.abs(wheel.y)) == 0.0 and np.interp(0.0, wheel.y, wheel.z) == 0.0
    assert wheel.y[-1] == pytest.approx(0.060)
    spacing = np.hypot(np.diff(wheel.y), np.diff(wheel.z))
    assert spacing.max() <= 1.0001e-4


def test_s1002_flange_thickness_and_tread_boundary(wheel):
    # EN 15313 flange thickness: 10 mm below the taping line, from the back face: 32.5 mm
    flank = (wheel.y > -0.045) & (wheel.y < -0.030)
    y_at = np.interp(-0.010, wheel.z[flank], wheel.y[flank])  # z rises along the flank
    assert y_at - wheel.flange_back_y == pytest.approx(0.0325, abs=2e-5)
    # tread/flange boundary at the joint of the tread piece B and the root piece C (13.6°)
    assert wheel.tread_start_y == -0.026
    k = int(np.argmin(np.abs(wheel.y - wheel.tread_start_y)))
    slope = (wheel.z[k + 1] - wheel.z[k - 1]) / (wheel.y[k + 1] - wheel.y[k - 1])
    assert np.degrees(np.arctan(slope)) == pytest.approx(13.59, abs=0.05)


def test_s1002_curvature_signs(wheel):
    samples = wheel.sample(1e-4)

    def curvature_at(y):
        return samples.convex_curvature[np.argmin(np.abs(samples.y - y))]

    assert curvature_at(-0.055) == pytest.approx(1 / 0.012, rel=0.03)  # R12 tip, convex
    assert curvature_at(-0.0365) == pytest.approx(-1 / 0.013, rel=0.05)  # R13 root, concave


# ---- UIC60 ------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def rail() -> Profile:
    return uic60()


def gensys_centres():
    """Arc centres from the GENSYS KPF construction (z up, mm), computed here independently."""
    fi1 = np.arcsin(10.228 / 300)
    x2, z2 = 220 * np.sin(fi1), -(300 - 220 * np.cos(fi1))
    fi2 = np.arcsin((26.0265 - x2) / 80)
    x3, z3 = x2 + 67 * np.sin(fi2), z2 + 67 * np.cos(fi2)
    return (0.0, -300.0), (x2, z2), (x3, z3)


def test_uic60_shape(rail):
    assert rail.kind == "rail"
    assert np.all(np.diff(rail.y) > 0)
    assert rail.z.max() == pytest.approx(0.0, abs=1e-12)
    assert rail.y[np.argmax(rail.z)] == pytest.approx(0.0, abs=1e-4)
    # symmetric head: the mirror image is the same profile
    mirrored = rail.mirrored()
    np.testing.assert_allclose(mirrored.y, rail.y, atol=1e-12)
    np.testing.assert_allclose(mirrored.z, rail.z, atol=1e-12)
    assert rail.z.min() == pytest.approx(-0.0375)
    # the gauge face reaches far below the gauge point
    assert rail.z[0] < -0.020 and rail.y[0] < -0.036


def test_uic60_points_lie_on_the_arcs(rail):
    (c1y, c1z), (c2y, c2z), (c3y, c3z) = gensys_centres()
    y, z = np.abs(rail.y) * 1e3, rail.z * 1e3
    crown = y <= 10.228
    second = (y > 10.228) & (y <= 26.0265)
    corner = (y > 26.0265) & (z > -14.29)
    np.testing.assert_allclose(np.hypot(y[crown] - c1y, z[crown] - c1z), 300, atol=1e-6)
    # R80 and R13 centres here come from the drawing's breakpoints without forcing tangency to
    # the flank, so they match the built (exactly tangent) arcs to ~0.1 µm
    np.testing.assert_allclose(np.hypot(y[second] - c2y, z[second] - c2z), 80, atol=1e-4)
    np.testing.assert_allclose(np.hypot(y[corner] - c3y, z[corner] - c3z), 13, atol=2e-4)
    flank = z < -14.31
    slope = np.diff(y[flank][rail.y[flank] > 0]) / -np.diff(z[flank][rail.y[flank] > 0])
    np.testing.assert_allclose(slope, 1 / 20, rtol=1e-9)


def test_uic60_head_width_and_curvatures(rail):
    from tramdyn.profiles.standard import UIC60_HEAD_HALF_WIDTH_CHECK

    assert 2 * UIC60_HEAD_HALF_WIDTH_CHECK == pytest.approx(0.072, abs=1e-6)
    samples = rail.sample(1e-4)

    def curvature_at(y):
        return samples.convex_curvature[np.argmin(np.abs(samples.y - y))]

    assert curvature_at(0.0) == pytest.approx(1 / 0.3, rel=1e-3)  # crown R300 at the centre
    assert curvature_at(0.018) == pytest.approx(1 / 0.080, rel=1e-2)
    assert curvature_at(-0.018) == pytest.approx(1 / 0.080, rel=1e-2)
    assert curvature_at(-0.033) == pytest.approx(1 / 0.013, rel=2e-2)


def test_a_pickled_profile_leaves_its_splines_out_and_makes_them_again():
    """The splines are a cache: a cached contact geometry unpickles without scipy.interpolate
    (0.5 s of a warm start), and the profile samples the same after the round trip."""
    import pickle

    from tramdyn.profiles import s1002

    profile = s1002()
    before = profile.sample(2e-4)
    assert profile._spline is not None
    copy = pickle.loads(pickle.dumps(profile))
    assert copy._spline is None and profile._spline is not None
    after = copy.sample(2e-4)
    np.testing.assert_array_equal(after.y, before.y)
    np.testing.assert_array_equal(after.z, before.z)
    np.testing.assert_array_equal(copy.y, profile.y)
    assert copy.name == profile.name and copy.kind == profile.kind
