"""Quasi-static contact case: equilibrium, free rolling, mirror symmetry, Manchester A-2.2."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from tramdyn.contact.geometry import ContactGeometry, GridSetup, TrackSetup, WheelsetSetup
from tramdyn.contact.quasistatic import ContactMaterial, contact_case
from tramdyn.errors import InputError
from tramdyn.profiles.library import MANCHESTER_SETUP as SETUP
from tramdyn.profiles.library import load_profile
from tramdyn.profiles.readers import read_simpack

DATA = Path(__file__).resolve().parents[1] / "data"
#: ../shared/profiles next to the repository (absent in a user's clone);
#: TRAMDYN_SHARED_PROFILES points elsewhere (a git worktree has no ../shared)
SHARED_PROFILES = Path(
    os.environ.get(
        "TRAMDYN_SHARED_PROFILES",
        Path(__file__).resolve().parents[2] / ".." / "shared" / "profiles",
    )
)


@pytest.fixture(scope="module")
def manchester() -> ContactGeometry:
    return ContactGeometry.build(
        WheelsetSetup(
            load_profile("s1002", "wheel"), SETUP.flange_back_distance, SETUP.nominal_radius
        ),
        TrackSetup(
            load_profile("uic60", "rail"), SETUP.gauge, SETUP.gauge_height, SETUP.inclination
        ),
        GridSetup(lateral_range=0.011),
    )


@pytest.fixture(scope="module")
def benchmark_files() -> ContactGeometry:
    """A-2.2 as CONTACT solved it: the benchmark's own profile files (examples/
    mbench_a22_right.inp: MBench_S1002_v3.prw, MBench_UIC60_v3.prr, SMOOTH 0), the rail file
    already canted 1:40 and used as it is (CONTACT: CANT 0), flange back at -70 mm (FBPOS).

    The built-in UIC60 differs from the benchmark's rail in the R80/R13 region: placed at the
    same gauge point it lies 38.6 µm lower at the gauge-corner contact of 5 mm and 12.2 µm
    lower at the tread contact, which lifts the corner floor from 21.6 µm below the tread
    floor (files) to 5.3 µm above it (built-in) and reverses the load split at 5 mm. Profile
    sampling 4x finer moves those floors by 0.2 µm.
    """
    wheel = SHARED_PROFILES / "MBench_S1002_v3.prw"
    rail = SHARED_PROFILES / "MBench_UIC60_v3.prr"
    if not (wheel.is_file() and rail.is_file()):
        pytest.skip("../shared/profiles (Manchester benchmark files) not available")
    return ContactGeometry.build(
        WheelsetSetup(
            load_profile(wheel, "wheel", flange_back_y=-0.070),
            SETUP.flange_back_distance,
            SETUP.nominal_radius,
        ),
        TrackSetup(read_simpack(rail, "rail"), SETUP.gauge, SETUP.gauge_height, 0.0),
        GridSetup(lateral_range=0.011),
    )


def reference() -> dict[str, np.ndarray]:
    rows = [
        line.split(",")
        for line in (DATA / "contact_mbench_a22.csv").read_text().splitlines()
        if line and not line.startswith("#")
    ]
    values = np.array(rows[1:], dtype=float)
    return {name: values[:, i] for i, name in enumerate(rows[0])}


@pytest.mark.parametrize("y, yaw", [(0.0, 0.0), (0.003, 0.0072), (0.0065, 0.0156)])
def test_each_wheel_carries_its_load_and_rolls_freely(manchester, y, yaw):
    case = contact_case(manchester, y, yaw, 10e3, 2.0)
    assert case.left.fz == pytest.approx(10e3, rel=1e-5)
    assert case.right.fz == pytest.approx(10e3, rel=1e-5)
    # free rolling: the net moment about the axle vanishes
    assert abs(case.rolling_moment) < 1e-5 * 10e3 * 0.46
    # ... which, without yaw, makes the longitudinal forces cancel (up to the spin moments)
    if yaw == 0.0:
        assert abs(case.left.fx + case.right.fx) < 1.0


@pytest.mark.parametrize("y, yaw", [(0.002, 0.0048), (0.0068, 0.016)])
def test_mirror_case_mirrors_the_forces(manchester, y, yaw):
    case = contact_case(manchester, y, yaw, 10e3, 2.0)
    mirror = contact_case(manchester, -y, -yaw, 10e3, 2.0)
    assert mirror.roll == pytest.approx(-case.roll, abs=1e-9)
    assert mirror.omega == pytest.approx(case.omega, rel=1e-9)
    for a, b in ((case.left, mirror.right), (case.right, mirror.left)):
        assert b.fx == pytest.approx(a.fx, abs=0.5)
        assert b.fy == pytest.approx(-a.fy, abs=0.5)
        assert b.fz == pytest.approx(a.fz, abs=0.5)


def test_imposed_spin_drives_the_wheelset(manchester):
    free = contact_case(manchester, 0.0, 0.0, 10e3, 2.0)
    driven = contact_case(manchester, 0.0, 0.0, 10e3, 2.0, omega=free.omega * 1.002)
    # traction: both wheels pushed forward, bounded by friction
    assert driven.left.fx > 500 and driven.right.fx > 500
    assert driven.left.fx <= 0.3 * 10e3 * 1.001


def test_frictional_power_is_positive_in_creep(manchester):
    case = contact_case(manchester, 0.004, 0.0096, 10e3, 2.0)
    for patch in case.left.patches + case.right.patches:
        assert patch.frictional_power > 0


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"wheel_load": -5.0}, "wheel load"),
        ({"speed": 0.0}, "speed"),
        ({"y": 0.05}, "y"),
        ({"yaw": 0.5}, "yaw"),
    ],
)
def test_bad_case_input_is_refused(manchester, kwargs, field):
    values = {"y": 0.0, "yaw": 0.0, "wheel_load": 10e3, "speed": 2.0} | kwargs
    with pytest.raises(InputError, match=field):
        contact_case(manchester, values["y"], values["yaw"], values["wheel_load"], values["speed"])


@pytest.mark.parametrize(
    "kwargs, field",
    [({"friction": 0.0}, "mu"), ({"poisson": 0.6}, "poisson"), ({"creep_law": "x"}, "law")],
)
def test_bad_material_is_refused(kwargs, field):
    with pytest.raises(InputError, match=field):
        ContactMaterial(**kwargs)


def test_manchester_a22_agrees_with_the_contact_program(benchmark_files):
    """Against CONTACT's solution of A-2.2 (tests/data/contact_mbench_a22.csv, mirrored: CONTACT's
    wheelset moves to the right rail, ours to the left; force on the wheel = -force on the rail).

    Tolerances reflect the model difference (Hertz + SHE against CONTACT's exact half-space
    solution with Coulomb friction), and are what docs/validation/contact_geometry.md reports.
    """
    ref = reference()
    for i, shift in enumerate(ref["shift_mm"]):
        y = shift * 1e-3
        case = contact_case(benchmark_files, y, 2.4 * y, 10e3, 2.0)
        flanging = max(case.left.patches, key=lambda p: p.normal_force)
        normal = sum(p.normal_force for p in case.left.patches)
        if shift == 5.0:
            # CONTACT's one combined patch holds two areas (ref_out case 11): the gauge corner
            # (8.8 x 1.2 mm) carries most, the tread (3.4 x 2.6 mm) the rest; the combined
            # contact angle is 16.6 deg
            assert normal == pytest.approx(ref["flanging_normal_N"][i], rel=0.01)
            assert np.degrees(abs(flanging.contact_angle)) == pytest.approx(
                np.degrees(abs(ref["flanging_contact_angle_rad"][i])), abs=1.0
            )
            assert abs(case.roll) == pytest.approx(abs(ref["roll_rad"][i]), abs=3e-5)
        elif shift <= 6.0:  # tread and gauge-corner contact
            assert abs(case.roll) == pytest.approx(abs(ref["roll_rad"][i]), abs=3e-5)
            assert np.degrees(abs(flanging.contact_angle)) == pytest.approx(
                np.degrees(abs(ref["flanging_contact_angle_rad"][i])), abs=0.7
            )
            assert normal == pytest.approx(ref["flanging_normal_N"][i], rel=0.005)
            if shift >= 1.0:  # saturated tread: lateral force of the other wheel
                assert case.right.fy == pytest.approx(-ref["other_FY_TR_N"][i], rel=0.02)
        else:  # flange contact
            assert abs(case.roll) == pytest.approx(abs(ref["roll_rad"][i]), rel=0.12)
            assert normal == pytest.approx(ref["flanging_normal_N"][i], rel=0.08)
            assert case.left.fy == pytest.approx(-ref["flanging_FY_TR_N"][i], rel=0.12)
        assert case.omega == pytest.approx(abs(ref["vpitch_rad_s"][i]), rel=0.01)


_A22_SHIFTS = [float(v) for v in reference()["shift_mm"]]


def test_manchester_a22_two_patches_at_5_mm(benchmark_files):
    """Issue 15, must show: two patches at 5 mm on the flanging wheel, the tread and the gauge
    corner, as CONTACT's two areas (combined into one patch by its D_COMB = 4 mm): tread
    7.1 mm2, corner 8.5 mm2. Ours (measured): tread 1427 N, 7.3 mm2 at 7.6°; corner 8203 N,
    7.9 mm2 at 17.1°. The tread valley's floor lies 21.6 µm above the corner's and their ridge
    47 µm above it, while the approach at 10 kN is about 26 µm: the interpenetration regions
    are apart, so both are patches in full. Before the merge was decided at run time, the
    build-time fade (which assumed approaches of 40-100 µm) lifted the tread valley by 107 µm:
    one patch."""
    case = contact_case(benchmark_files, 0.005, 0.012, 10e3, 2.0)
    assert len(case.left.patches) == 2
    tread, corner = sorted(case.left.patches, key=lambda p: abs(p.contact_angle))
    assert (tread.part, corner.part) == ("tread", "flange")
    assert corner.normal_force > 4 * tread.normal_force > 0
    # the split of CONTACT's two areas, within a quarter (Hertz ellipses against its exact
    # half-space solution)
    assert np.pi * tread.a * tread.b == pytest.approx(7.1e-6, rel=0.25)
    assert np.pi * corner.a * corner.b == pytest.approx(8.5e-6, rel=0.25)


@pytest.mark.parametrize("shift", _A22_SHIFTS)
def test_manchester_a22_forces_within_the_benchmark_band(benchmark_files, shift):
    """Both wheels' track-frame forces within 15 % + 400 N of CONTACT at every shift 0-10 mm,
    and the roll within 10 % (+ 5 µrad: at 0.5 mm the roll is 23 µrad, under the resolution
    of the tread geometry). Before the yaw was in the contact, 6.5 mm failed too (flanging fx
    2754 N against 1987 N) and 5 mm gave flanging fy +828 N against -132 N.
    """
    _forces_within_the_band(benchmark_files, shift)


@pytest.mark.parametrize("shift", [s for s in _A22_SHIFTS if s != 5.0])
def test_manchester_a22_forces_with_the_built_in_profiles(manchester, shift):
    """The same band with the built-in S1002 and UIC60 (no benchmark files needed), every shift
    but 5 mm: there the built-in rail, 38.6 µm below the benchmark's at the gauge-corner contact
    (12.2 µm at the tread's), reverses which of the two valleys is the deeper, and the load split
    with it (see the ``benchmark_files`` fixture)."""
    _forces_within_the_band(manchester, shift)


def _forces_within_the_band(geometry: ContactGeometry, shift: float) -> None:
    ref = reference()
    i = _A22_SHIFTS.index(shift)
    y = shift * 1e-3
    case = contact_case(geometry, y, 2.4 * y, 10e3, 2.0)
    ours = {
        "flanging fx": case.left.fx,
        "flanging fy": case.left.fy,
        "other fx": case.right.fx,
        "other fy": case.right.fy,
    }
    contact = {
        "flanging fx": -ref["flanging_FX_TR_N"][i],
        "flanging fy": -ref["flanging_FY_TR_N"][i],
        "other fx": -ref["other_FX_TR_N"][i],
        "other fy": -ref["other_FY_TR_N"][i],
    }
    for name, value in contact.items():
        assert abs(ours[name] - value) <= 0.15 * abs(value) + 400.0, (shift, name, ours[name])
    roll = -ref["roll_rad"][i]
    assert abs(case.roll - roll) <= 0.10 * abs(roll) + 5e-6, (shift, case.roll, roll)
