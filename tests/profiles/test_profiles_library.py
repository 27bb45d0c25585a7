"""Built-in names, file specs, inclination, gauge point and placement helpers."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.errors import InputError
from tramdyn.profiles import (
    MANCHESTER_SETUP,
    centre_rail_head,
    distances_to_profile,
    gauge_point_y,
    incline,
    load_profile,
    profile_names,
    s1002,
    uic60,
    write_csv_profile,
)


@pytest.mark.parametrize(
    ("spec", "kind", "name"),
    [
        ("s1002", "wheel", "S1002"),
        ("S1002", "wheel", "S1002"),
        (" UIC60 ", "rail", "UIC60"),
        ("60E1", "rail", "UIC60"),
        ("60r2", "rail", "60R2"),
        ("Ri60N", "rail", "60R2"),
        ("tram-wheel", "wheel", "tram wheel"),
        ("TRAM", "wheel", "tram wheel"),
        ("tram-wheel-worn", "wheel", "tram wheel worn"),
        ("tram_wheel_worn", "wheel", "tram wheel worn"),
    ],
)
def test_built_in_names(spec, kind, name):
    profile = load_profile(spec, kind)
    assert profile.kind == kind and profile.name == name


def test_names_listed_by_kind():
    assert profile_names("wheel") == ["s1002", "tram-wheel", "tram-wheel-worn"]
    assert profile_names("rail") == ["uic60", "60r2"]


def test_unknown_and_mismatched_names():
    with pytest.raises(InputError, match="did you mean 's1002'") as info:
        load_profile("s1020", "wheel")
    assert "s1002, tram-wheel, tram-wheel-worn" in str(info.value)
    with pytest.raises(InputError, match="did you mean '60r2'"):
        load_profile("ri60", "rail")
    with pytest.raises(InputError, match="is a wheel"):
        load_profile("s1002", "rail")
    with pytest.raises(InputError, match="file"):
        load_profile("no/such/profile.prw", "wheel")
    with pytest.raises(InputError, match="kind"):
        load_profile("s1002", "axle")
    with pytest.raises(InputError, match="flange back"):
        load_profile("uic60", "rail", flange_back_y=-0.07)
    assert load_profile("s1002", "wheel", flange_back_y=-0.0705).flange_back_y == -0.0705


def test_csv_spec(tmp_path):
    path = tmp_path / "wheel.csv"
    write_csv_profile(s1002(), path, units="m")
    profile = load_profile(str(path), "wheel")
    np.testing.assert_allclose(profile.y, s1002().y, atol=1e-12)
    bare = tmp_path / "bare.csv"
    bare.write_text("\n".join(path.read_text().splitlines()[3:]))  # header comments removed
    with pytest.raises(InputError, match="units"):
        load_profile(bare, "wheel")
    assert load_profile(bare, "wheel", units="m").y.size == profile.y.size


@pytest.mark.parametrize("inclination", [0.025, 0.05, 0.0, -0.025])
def test_inclination_rotates_about_the_top_and_rereferences(inclination):
    rail = uic60()
    inclined = incline(rail, inclination)
    assert inclined.z.max() == pytest.approx(0.0, abs=1e-15)
    # the former crown centre point now has slope = inclination (head rises to the field side)
    samples = inclined.sample(5e-5)
    i = int(np.argmin(np.hypot(samples.y - 0.0, samples.z - samples.z[np.argmin(
        np.abs(samples.y))])))
    slope = samples.tangent_z[i] / samples.tangent_y[i]
    assert slope == pytest.approx(inclination, abs=2e-4)
    # the new top is the head point whose normal was tilted by -angle: on the R300 crown
    # (|y| < 10.2 mm) for 1:40, on the R80 arc for 1:20; then rotated with the rail
    angle = np.arctan(inclination)
    centre_y, centre_z, radius = 0.0, -0.300, 0.300
    if 0.300 * np.sin(abs(angle)) > 0.010228:
        fi1 = np.arcsin(10.228 / 300)
        centre_y = np.sign(angle) * 0.220 * np.sin(fi1)
        centre_z, radius = -0.300 + 0.220 * np.cos(fi1), 0.080
    y0 = centre_y + radius * np.sin(angle)
    z0 = centre_z + radius * np.cos(angle)
    top_y = inclined.y[np.argmax(inclined.z)]
    assert top_y == pytest.approx(np.cos(angle) * y0 - np.sin(angle) * z0, abs=5e-5)
    if inclination:
        # back again: the same head up to a lateral shift (the rotation centres differ by the
        # re-referencing), which centre_rail_head removes
        back = centre_rail_head(incline(inclined, -inclination))
        assert distances_to_profile(rail, back.y, back.z).max() < 1e-9


def test_incline_rejects_bad_input():
    with pytest.raises(InputError, match="inclination"):
        incline(uic60(), 1.0)
    with pytest.raises(InputError, match="rail"):
        incline(s1002(), 0.025)


def test_gauge_point_of_uic60():
    # on the R13 gauge corner: centre from the drawing construction, 14 mm below the top
    fi1 = np.arcsin(10.228 / 300)
    x2, z2 = 220 * np.sin(fi1), -300 + 220 * np.cos(fi1)
    fi2 = np.arcsin((26.0265 - x2) / 80)
    x3, z3 = x2 + 67 * np.sin(fi2), z2 + 67 * np.cos(fi2)
    expected = -(x3 + np.sqrt(13**2 - (-14 - z3) ** 2)) * 1e-3
    assert gauge_point_y(uic60(), 0.014) == pytest.approx(expected, abs=2e-7)
    with pytest.raises(InputError, match="gauge height"):
        gauge_point_y(uic60(), 0.2)


def test_centre_rail_head_undoes_a_shift():
    shifted = uic60().shifted(dy=0.0042)
    assert centre_rail_head(shifted).y[0] == pytest.approx(uic60().y[0], abs=1e-9)


def test_manchester_setup_constants():
    assert MANCHESTER_SETUP.gauge == 1.435 and MANCHESTER_SETUP.gauge_height == 0.014
    assert MANCHESTER_SETUP.flange_back_distance == 1.360
    assert MANCHESTER_SETUP.inclination == 0.025 and MANCHESTER_SETUP.nominal_radius == 0.46
