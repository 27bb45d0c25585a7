"""SIMPACK and CSV readers: conversions to canonical coordinates and rejection of bad input."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.errors import InputError
from tramdyn.profiles import (
    Profile,
    grooved_rail,
    read_csv_profile,
    read_simpack,
    s1002,
    tram_wheel,
    tram_wheel_worn,
    uic60,
    write_csv_profile,
)


def simpack_text(points, kind_code=0, **options) -> str:
    """A SIMPACK profile file with the given processing options (values as written)."""
    spline = {
        "shift.y": 0.0, "shift.z": 0.0, "rotate": 0.0, "mirror.y": 0, "mirror.z": 0,
        "inversion": 0, "units.len.f": 1000.0, "units.ang.f": 1.0,
        "bound.y.min": 1.0, "bound.y.max": 0.0, "bound.z.min": 1.0, "bound.z.max": 0.0,
    }
    spline.update({k.replace("_", "."): v for k, v in options.items()})
    lines = ["! test file", "  header.begin", "    version = 1 ! comment",
             f"    type = {kind_code}  ! 0=rail, 1=wheel", "  header.end", "  spline.begin",
             "    comment = 'made by the test'"]
    lines += [f"    {k} = {v}   ! option" for k, v in spline.items()]
    lines += ["    point.begin", "    ! y z", "!1.0 2.0"]
    lines += [f"{y:.9E}\t{z:.9E}" for y, z in points]
    lines += ["    point.end", "  spline.end", "! end"]
    return "\n".join(lines) + "\n"


def rail_points_mm():
    """A simple rail head (z down, mm): 12 points, increasing y."""
    y = np.linspace(-30.0, 30.0, 13)
    z_down = (y / 40.0) ** 2 * 10.0
    return list(zip(y, z_down, strict=True))


def test_simpack_rail_conversion(tmp_path):
    path = tmp_path / "rail.prr"
    path.write_text(simpack_text(rail_points_mm()))
    rail = read_simpack(path)
    y, z_down = np.array(rail_points_mm()).T
    assert rail.kind == "rail" and rail.name == "rail"
    np.testing.assert_allclose(rail.y, y / 1000)
    np.testing.assert_allclose(rail.z, -z_down / 1000)  # SIMPACK z is down


def test_simpack_options_in_order(tmp_path):
    pts = rail_points_mm()
    path = tmp_path / "w.prw"
    # shift, then rotate, then mirror y and z, then inversion, then units (mm)
    angle = 0.01
    path.write_text(
        simpack_text(pts, 1, shift_y=2.0, shift_z=-1.0, rotate=angle * 1000.0, units_ang_f=1000.0,
                     mirror_y=1, mirror_z=1, inversion=1)
    )
    y, z = np.array(pts).T
    y, z = y + 2.0, z - 1.0
    c, s = np.cos(angle), np.sin(angle)
    y, z = c * y - s * z, s * y + c * z
    y, z = -y, -z  # mirrors
    y, z = y[::-1], z[::-1]  # inversion
    expected_y, expected_z = y / 1000, -z / 1000  # canonical: z up
    order = np.argsort(expected_y)
    wheel = read_simpack(path)
    assert wheel.kind == "wheel"
    np.testing.assert_allclose(wheel.y, expected_y[order], atol=1e-15)
    np.testing.assert_allclose(wheel.z, expected_z[order], atol=1e-15)
    assert wheel.flange_back_y == pytest.approx(expected_y.min())


def test_simpack_bounds_and_min_distance(tmp_path):
    pts = rail_points_mm()
    path = tmp_path / "b.prr"
    path.write_text(simpack_text(pts, bound_y_min=-20.0, bound_y_max=25.0, bound_z_min=0.0,
                                 bound_z_max=3.0))
    rail = read_simpack(path)
    assert rail.y.min() >= -0.020 and rail.y.max() <= 0.025
    assert rail.z.min() >= -0.003  # clipped at 3 mm below
    dense = [(y, z) for y, z in pts] + [(30.000001, pts[-1][1])]
    path.write_text(simpack_text(dense, point_dist_min=0.001))
    assert read_simpack(path).y.size == len(pts)


def test_simpack_kind_and_header_errors(tmp_path):
    path = tmp_path / "r.prr"
    path.write_text(simpack_text(rail_points_mm(), 0))
    with pytest.raises(InputError, match="header type"):
        read_simpack(path, "wheel")
    path.write_text(simpack_text(rail_points_mm(), 7))
    with pytest.raises(InputError, match="header type"):
        read_simpack(path)
    path.write_text(simpack_text(rail_points_mm()).replace("point.end", ""))
    with pytest.raises(InputError, match="block"):
        read_simpack(path)
    bad = simpack_text(rail_points_mm()).replace("-3.000000000E+01", "abc")
    path.write_text(bad)
    with pytest.raises(InputError, match="line"):
        read_simpack(path)


@pytest.mark.parametrize("units", ["mm", "m"])
def test_csv_round_trip(tmp_path, units):
    for profile in (s1002(), uic60(), grooved_rail(), tram_wheel(), tram_wheel_worn()):
        path = tmp_path / f"p_{units}.csv"
        write_csv_profile(profile, path, units=units)
        assert f"# units: {units}" in path.read_text()
        back = read_csv_profile(path, profile.kind)  # units from the header comment
        np.testing.assert_allclose(back.y, profile.y, atol=1e-12)
        np.testing.assert_allclose(back.z, profile.z, atol=1e-12)
        explicit = read_csv_profile(path, profile.kind, units=units)
        np.testing.assert_allclose(explicit.y, profile.y, atol=1e-12)
        if profile.kind == "wheel":
            assert back.flange_back_y == pytest.approx(profile.y[0])
            assert back.tread_start_y is not None and -0.04 < back.tread_start_y < -0.02


def test_csv_side_and_z_direction(tmp_path):
    profile = uic60().shifted(dy=0.002)  # not symmetric about y = 0 any more
    right = tmp_path / "right.csv"
    # a right-hand profile in track coordinates: mirrored, given with z down
    lines = ["y;z"] + [f"{-y * 1e3};{-z * 1e3}" for y, z in zip(profile.y, profile.z,
                                                                 strict=True)]
    right.write_text("\n".join(lines))
    back = read_csv_profile(right, "rail", units="mm", side="right", z_direction="down")
    np.testing.assert_allclose(back.y, profile.y, atol=1e-12)
    np.testing.assert_allclose(back.z, profile.z, atol=1e-12)


def test_mirroring_twice_is_identity():
    for profile in (s1002(), grooved_rail(), tram_wheel(), tram_wheel_worn()):
        twice = profile.mirrored().mirrored()
        np.testing.assert_array_equal(twice.y, profile.y)
        np.testing.assert_array_equal(twice.z, profile.z)
        assert twice.flange_back_y == profile.flange_back_y
        assert twice.tread_start_y == profile.tread_start_y
    once = s1002().mirrored()
    assert once.flange_back_y == 0.070 and np.all(np.diff(once.y) >= 0)


# ---- bad input: one InputError naming the field ---------------------------------------------
def write(tmp_path, name, content):
    path = tmp_path / name
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content)
    return path


def good_rows(n=12, scale=1.0):
    y = np.linspace(-30, 30, n) * scale
    return [f"{a}, {-(a / 40) ** 2}" for a in y]


@pytest.mark.parametrize(
    ("content", "field"),
    [
        ("", "file"),
        ("   \n\n", "file"),
        (b"\x00\x01\x02binary\xff\xfe" * 20, "file"),
        (b"\x89PNG\r\n\x1a\n" + bytes(range(1, 9)) * 30, "file"),
        ("# units: mm\n1, 2\n3, 4\n", "points"),  # too few
        ("# units: mm\n" + "\n".join(good_rows()[::-1][:6] + good_rows()[:6]), "point order"),
        ("# units: mm\n" + "\n".join(good_rows()[:5] + ["0, nan"] + good_rows()[6:]), "NaN"),
        ("# units: mm\n" + "\n".join(good_rows()[:5] + ["0, inf"] + good_rows()[6:]), "NaN"),
        ("# units: m\n" + "\n".join(good_rows()), "lateral extent"),  # mm data said to be m
        ("# units: mm\n" + "\n".join(good_rows(scale=1e-3)), "lateral extent"),  # m said mm
        ("\n".join(good_rows()), "units"),  # no unit stated
        ("# units: inch\n" + "\n".join(good_rows()), "units"),
        ("# units: mm\n" + "\n".join(good_rows()[:5] + ["1, 2, 3"] + good_rows()[6:]), "line"),
        ("# units: mm\ny, z\n" + "\n".join(good_rows()[:5] + ["a, b"]), "line"),
    ],
)
def test_csv_bad_input(tmp_path, content, field):
    path = write(tmp_path, "bad.csv", content)
    with pytest.raises(InputError, match=field) as info:
        read_csv_profile(path, "rail")
    assert "\n" not in str(info.value)


def test_bad_reader_arguments(tmp_path):
    path = write(tmp_path, "ok.csv", "# units: mm\n" + "\n".join(good_rows()))
    assert isinstance(read_csv_profile(path, "rail"), Profile)
    with pytest.raises(InputError, match="file"):
        read_csv_profile(tmp_path / "missing.csv", "rail")
    with pytest.raises(InputError, match="file"):
        read_simpack(tmp_path / "missing.prw")
    with pytest.raises(InputError, match="side"):
        read_csv_profile(path, "rail", side="up")
    with pytest.raises(InputError, match="z direction"):
        read_csv_profile(path, "rail", z_direction="left")
    with pytest.raises(InputError, match="units"):
        read_csv_profile(path, "rail", units="m")  # contradicts the file
    with pytest.raises(InputError, match="kind"):
        read_csv_profile(path, "sleeper")
    with pytest.raises(InputError, match="file"):
        read_simpack(write(tmp_path, "garbage.prr", b"\x00\x00\x00"))
    with pytest.raises(InputError, match="points"):
        read_simpack(write(tmp_path, "empty.prr", "header.begin\ntype = 0\nheader.end\n"))
