"""Patches are the separate minima of the gap: several tread patches, tread + flange two-point
contact (S1002/UIC60 and the non-conformal tram pairs), continuity of the tables between
nodes."""

from __future__ import annotations

import os
from pathlib import Path

import numba
import numpy as np
import pytest
from scipy.optimize import brentq

from tramdyn.contact import geometry as geometry_module
from tramdyn.contact.creep_force import CREEP_LAW_SHE
from tramdyn.contact.geometry import (
    FAR_CLEARANCE,
    N_QUANTITIES,
    N_SLOTS,
    Q_CLEARANCE,
    Q_RIDGE_RISE,
    Q_RIDGE_SHARE,
    ContactGeometry,
    GridSetup,
    TrackSetup,
    WheelsetSetup,
    lookup,
)
from tramdyn.contact.hertz import combined_modulus
from tramdyn.contact.normal import (
    N_PATCH_FIELDS,
    P_CONTACT_ANGLE,
    P_NORMAL_FORCE,
    P_PENETRATION_SLOPE,
    capped_penetration,
    normal_contact,
)
from tramdyn.contact.quasistatic import contact_case
from tramdyn.contact.wheel import wheel_forces, work_arrays
from tramdyn.profiles import Profile, centre_rail_head, incline, read_simpack
from tramdyn.profiles.grooved import grooved_rail
from tramdyn.profiles.library import MANCHESTER_SETUP, TRAM_SETUP, load_profile
from tramdyn.profiles.tram_wheel import tram_wheel

#: ../shared/profiles next to the repository (absent in a user's clone), as tests/profiles;
#: TRAMDYN_SHARED_PROFILES points elsewhere (a git worktree has no ../shared)
SHARED_PROFILES = Path(
    os.environ.get(
        "TRAMDYN_SHARED_PROFILES",
        Path(__file__).resolve().parents[2] / ".." / "shared" / "profiles",
    )
)

E_STAR = combined_modulus(82e9, 0.28)
R0 = 0.46
GAUGE = 1.435
FLANGE_BACK = 1.36


def cylinder_wheel() -> Profile:
    """A cylindrical tread, no flange: every crown below it is touched at the same height."""
    y = np.linspace(-0.07, 0.07, 700)
    return Profile(y, 0.0 * y, "wheel", "cylinder", flange_back_y=-0.07, tread_start_y=-0.0695)


def crowned_rail(centres: tuple[float, ...], radius: float) -> Profile:
    """A rail head made of equal circular crowns side by side (a worn head with several
    running bands, exaggerated): the gap under a flat wheel has one valley per crown."""
    y = np.linspace(-0.02, 0.02, 4001)
    z = np.max([np.sqrt(radius**2 - (y - c) ** 2) - radius for c in centres], axis=0)
    return Profile(y, z, "rail", "crowns")


def crowned(centres: tuple[float, ...], radius: float) -> ContactGeometry:
    return ContactGeometry.build(
        WheelsetSetup(cylinder_wheel(), FLANGE_BACK, R0),
        TrackSetup(crowned_rail(centres, radius), GAUGE, 0.0003, 0.0),
        GridSetup(lateral_range=0.003, roll_steps=3),
    )


@pytest.mark.parametrize(
    "centres, radius", [((-0.008, 0.008), 0.1), ((-0.012, -0.004, 0.004, 0.012), 0.05)]
)
def test_every_crown_under_a_flat_wheel_is_its_own_patch(centres, radius):
    """Two (four) separate valleys of the gap on the tread: one patch each, up to four."""
    geometry = crowned(centres, radius)
    rigid = geometry.rigid(0.0)
    assert rigid.left.n_patches == len(centres)
    assert rigid.right.n_patches == len(centres)
    touching = rigid.left.candidates[rigid.left.candidates[:, Q_CLEARANCE] < 1e-7]
    assert len(touching) == len(centres)
    # one patch under each crown (table coordinates: the gauge point is at y = 0)
    offset = geometry.left.rail_y_offset
    positions = np.sort(touching[:, geometry_module.Q_RAIL_Y] + offset)
    np.testing.assert_allclose(positions, np.sort(centres), atol=2e-4)


def test_a_low_ridge_does_not_split_a_patch():
    """Two crowns whose ridge is lower than PATCH_RIDGE are one valley: one patch."""
    # crowns 2 mm apart on R 0.1 m: the dip between them is 5 µm deep
    geometry = crowned((-0.001, 0.001), 0.1)
    assert geometry.rigid(0.0).left.n_patches == 1


@pytest.fixture(scope="module")
def s1002_uic60() -> ContactGeometry:
    s = MANCHESTER_SETUP
    return ContactGeometry.build(
        WheelsetSetup(load_profile("s1002", "wheel"), s.flange_back_distance, s.nominal_radius),
        TrackSetup(load_profile("uic60", "rail"), s.gauge, s.gauge_height, s.inclination),
        GridSetup(lateral_range=0.011),
    )


def _flange_share(geometry: ContactGeometry, y: float, yaw: float):
    """Share of the left wheel's normal load on patches on its flange (root, flank, tip)."""
    case = contact_case(geometry, y, yaw, 10e3, 2.0)
    total = sum(p.normal_force for p in case.left.patches)
    flange = sum(p.normal_force for p in case.left.patches if p.part == "flange")
    return flange / total, case


def _two_point(geometry, lo, hi, yaw_per_y):
    """The two-point case half-way through the transfer of the load to the flange."""
    y = brentq(lambda y: _flange_share(geometry, y, yaw_per_y * y)[0] - 0.5, lo, hi, xtol=1e-7)
    return _flange_share(geometry, y, yaw_per_y * y)[1]


def _check_tread_and_flange(case):
    patches = case.left.patches
    tread = [p for p in patches if p.part == "tread"]
    flange = [p for p in patches if p.part == "flange"]
    assert len(tread) == 1 and len(flange) == 1
    (t,), (f,) = tread, flange
    assert t.normal_force > 2e3 and f.normal_force > 2e3
    assert f.contact_angle > t.contact_angle + np.radians(5)
    # the flange patch slides laterally (its creepage and force are those of a flange patch)
    assert abs(f.creepage_lateral) > 1e-3
    assert abs(f.creep_force_lateral) > 200.0
    # two separate places on the wheel, millimetres apart
    assert t.wheel_contact_y - f.wheel_contact_y > 0.004
    return t, f


def test_s1002_on_uic60_two_point_contact_of_tread_and_flange_root(s1002_uic60):
    """A-2.2 kinematics (yaw 2.4 mrad/mm): where the contact jumps from the tread to the
    flange root / gauge corner (CONTACT: two patches at 5 mm), both patches carry load at the
    same time. Further out the root and flank contacts (24° to 70°, 6.0 to 6.5 mm) form one
    flat conformal valley (ridge below PATCH_RIDGE): one patch, as one CONTACT region."""
    case = _two_point(s1002_uic60, 0.0045, 0.0055, 2.4)
    t, f = _check_tread_and_flange(case)
    assert np.degrees(t.contact_angle) < 10 and np.degrees(f.contact_angle) > 12
    assert case.left.fz == pytest.approx(10e3, rel=1e-5)


def test_tram_pair_separates_tread_and_flange():
    """The built-in tram wheel's root fillet (R10, UNI 3332) is tighter than the grooved rail's
    gauge corner (R13): the corner cannot fill the root, so tread and flank touch apart, both
    loaded, where the contact goes over to the flange."""
    s = TRAM_SETUP
    wheel = load_profile("tram-wheel", "wheel")
    geometry = ContactGeometry.build(
        WheelsetSetup(wheel, s.flange_back_distance, s.nominal_radius),
        TrackSetup(load_profile("60r2", "rail"), s.gauge, s.gauge_height, s.inclination),
        GridSetup(lateral_range=0.008),
    )
    case = _two_point(geometry, 0.0058, 0.0066, 2.4)
    t, f = _check_tread_and_flange(case)
    assert np.degrees(t.contact_angle) < 10 and np.degrees(f.contact_angle) > 60
    assert f.wheel_contact_y < wheel.tread_start_y < t.wheel_contact_y


def test_non_conformal_tram_pair_separates_tread_and_flange():
    """The same with a still tighter root (8 mm): tread and flange touch apart."""
    s = TRAM_SETUP
    geometry = ContactGeometry.build(
        WheelsetSetup(
            tram_wheel(flange_root_radius=0.008), s.flange_back_distance, s.nominal_radius
        ),
        TrackSetup(grooved_rail(), s.gauge, s.gauge_height, s.inclination),
        GridSetup(lateral_range=0.008),
    )
    case = _two_point(geometry, 0.0055, 0.0070, 2.4)
    t, f = _check_tread_and_flange(case)
    assert np.degrees(t.contact_angle) < 10 and np.degrees(f.contact_angle) > 60


def _slot_jumps(values: np.ndarray, axis: int) -> np.ndarray:
    """Wheel y of every slot that goes between a patch that could take load and empty
    (FAR_CLEARANCE) from one table node to the next along ``axis`` of (slot, u, tilt, yaw):
    one whose penetration at a 30 µm approach would reach 5 µm, capped at its ridge as the
    run-time merge does (``capped_penetration``: a valley about to merge carries nothing)."""
    clearance = np.moveaxis(values[:, Q_CLEARANCE], axis, -1)
    reach = np.vectorize(lambda c, r, s: capped_penetration(3e-5 - c, r, s)[0])(
        clearance,
        np.moveaxis(values[:, Q_RIDGE_RISE], axis, -1),
        np.moveaxis(values[:, Q_RIDGE_SHARE], axis, -1),
    )
    wheel_y = np.moveaxis(values[:, geometry_module.Q_WHEEL_Y], axis, -1)
    high = np.maximum(clearance[..., 1:], clearance[..., :-1])
    loaded = clearance[..., 1:] < clearance[..., :-1]
    jumps = (high >= FAR_CLEARANCE) & (np.where(loaded, reach[..., 1:], reach[..., :-1]) >= 5e-6)
    return np.where(loaded, wheel_y[..., 1:], wheel_y[..., :-1])[jumps]


def test_slots_keep_their_patch_between_nodes(s1002_uic60):
    """Slot assignment follows each valley from node to node along u, tilt and yaw, so the
    trilinear lookup does not drop a loaded patch mid-cell. A slot goes between a patch that
    could take load and empty mostly where the tread, root and flank valleys merge (wheel y
    -39 to -17 mm, the tread -> root -> flank transfer): where two floors about level merge
    between two nodes, and, at yaw nodes 3-6 (15-30 mrad, where the yaw moves that merge in
    u), the labels the merge leaves, which one cell of (u, yaw) cannot keep along both axes;
    along tilt also on the flat tread (wheel y -11.5 and +3.7 to +4.7 mm, floors 16 mm apart
    and level within micrometres). Measured: along u 72 (at yaw nodes 0-2: 1, 1, 1), along
    tilt 80, along yaw 5. Before the merge was decided at run time the count was 51, 83, 8 for
    slots within 30 µm of touching: the build-time fade had raised a merging valley's clearance
    beyond that before its slot emptied, while now a valley keeps its own clearance and lets
    go of its load through its ridge rise and share, so the count takes the penetration it
    could reach instead; the forces are what counts (test_table_forces_do_not_drop_in_a_cell:
    fewer cells lose their force than before)."""
    for table in (s1002_uic60.left, s1002_uic60.right):
        values = table.values
        assert values.shape[0] == N_SLOTS == 4
        assert values.ndim == 5  # (slot, quantity, u, tilt, yaw)
        for axis, measured in ((1, 72), (2, 80), (3, 5)):
            where = _slot_jumps(values, axis)
            assert where.size <= measured, (axis, where.size)
            merge = (where > -0.040) & (where < -0.017)
            tread = ((where > -0.012) & (where < -0.011)) | ((where > 0.0035) & (where < 0.005))
            assert np.all(merge | tread), (axis, where)
        # the yaw planes up to 10 mrad keep their patches along u, but for one cell each
        for m in range(3):
            assert _slot_jumps(values[..., m : m + 1], 1).size <= 1


@numba.njit(cache=True)
def _edge_forces(u0, du, t0, dt, dyaw, values, height, axis, approach, points, e_star, out):
    """Vertical normal force of one wheel at ``points`` even steps along every cell edge of the
    table along ``axis`` (0 u, 1 tilt, 2 yaw), both nodes included, at a fixed approach."""
    nu, nt, ny = height.shape
    candidates = np.empty((N_SLOTS, N_QUANTITIES))
    patches = np.zeros((N_SLOTS, N_PATCH_FIELDS))
    n = 0
    for i in range(1, nu - 2):
        for k in range(nt - (1 if axis == 1 else 0)):
            for m in range(ny - (1 if axis == 2 else 0)):
                for p in range(points):
                    f = p / (points - 1)
                    u = u0 + (i + (f if axis == 0 else 0.0)) * du
                    tilt = t0 + (k + (f if axis == 1 else 0.0)) * dt
                    yaw = (m + (f if axis == 2 else 0.0)) * dyaw
                    h0 = lookup(u0, du, t0, dt, dyaw, values, height, u, tilt, yaw, candidates)
                    normal_contact(candidates, h0, h0 - approach, e_star, patches)
                    total = 0.0
                    for slot in range(N_SLOTS):
                        angle = patches[slot, P_CONTACT_ANGLE]
                        total += patches[slot, P_NORMAL_FORCE] * np.cos(angle)
                    out[n, p] = total
                n += 1
    return n


def test_table_forces_do_not_drop_in_a_cell(s1002_uic60):
    """The wheel's normal force at a fixed approach, along every cell edge of the S1002/UIC60
    tables: the cells inside which it falls below half the smaller node's force (a slot that
    loses its patch between the nodes while no other takes it over), and no cell in which it
    rises 30 % above the larger node's (two floors counting the joined region twice). Measured
    with the run-time merge at 20 / 50 µm approach: along u 47 / 40, along tilt 37 / 19, along
    yaw 20 / 13 (largest rise 1.08 x the larger node); with the former build-time fade 43 / 32,
    111 / 92, 18 / 14. All but one of the u cells (the tread, 3.4 mm off centre) lie 6.0-6.6 mm
    off centre, where the root and flank floors merge on the flange."""
    table = s1002_uic60.left
    args = table.arrays()
    cells = table.height.size
    for approach, measured in ((20e-6, (47, 37, 20)), (50e-6, (40, 19, 13))):
        for axis in (0, 1, 2):
            forces = np.zeros((cells, 11))
            n = _edge_forces(*args, axis, approach, 11, E_STAR, forces)
            forces = forces[:n]
            ends = forces[:, [0, -1]]
            dips = np.min(forces, axis=1) < 0.5 * np.min(ends, axis=1)
            assert dips.sum() <= measured[axis], (approach, axis, dips.sum())
            assert np.all(np.max(forces, axis=1) <= 1.3 * np.max(ends, axis=1) + 1.0)


@pytest.fixture
def manchester_files() -> tuple[Path, Path]:
    wheel, rail = SHARED_PROFILES / "MBench_S1002_v3.prw", SHARED_PROFILES / "MBench_UIC60_v3.prr"
    if not (wheel.is_file() and rail.is_file()):
        pytest.skip("../shared/profiles (Manchester benchmark files) not available")
    return wheel, rail


def test_two_point_onset_agrees_with_the_manchester_files(s1002_uic60, manchester_files):
    """The rigid two-point onset (a second patch within PATCH_GAP) of the built-in S1002/UIC60
    and of the Manchester benchmark's own profile files agree, and lies just before 5 mm,
    where CONTACT finds two patches on A-2.2."""
    wheel_file, rail_file = manchester_files
    rail = centre_rail_head(incline(read_simpack(rail_file), -0.025))
    s = MANCHESTER_SETUP
    from_files = ContactGeometry.build(
        WheelsetSetup(
            load_profile(wheel_file, "wheel", flange_back_y=-0.070),
            s.flange_back_distance,
            s.nominal_radius,
        ),
        TrackSetup(rail, s.gauge, s.gauge_height, s.inclination),
        GridSetup(lateral_range=0.008),
    )
    y = np.arange(0.0040, 0.0060, 0.00002)
    onsets = []
    for geometry in (s1002_uic60, from_files):
        two = geometry.sweep(y).left["n_patches"] >= 2
        assert two.any()
        onsets.append(float(y[np.argmax(two)]))
    # measured: 4.90 mm (built-in), 4.76 mm (files); the files differ by up to 40 µm in the
    # R80/R13 region (tests/profiles/test_profiles_manchester.py)
    assert onsets[1] == pytest.approx(onsets[0], abs=2e-4)
    assert 0.0040 < onsets[0] <= 0.0050


def _left_wheel(geometry: ContactGeometry, y: float, approach: float):
    """(vertical force, lateral force, patches) of the left wheel of the A-2.2 kinematics
    (yaw 2.4 mrad per mm, roll 0.35 mrad, free rolling at 2 m/s) at a fixed elastic approach,
    on the direct geometry (its valleys found anew at every y)."""
    u, tilt, _ = geometry.wheel_pose(y, 0.0, 0.00035, "left")
    yaw = 2.4 * y
    h0, candidates = geometry.exact("left", u, tilt, yaw)
    _, patches, force, patch_out = work_arrays()
    wheel_forces(
        candidates, h0, h0 - approach, 0.0, 1, geometry.taping_half_distance, R0, 2.0, 0.0,
        0.0, 0.0, 0.0, yaw, 0.0, 2.0 / R0 * (1 + 1e-3), 0.0, 0.0, E_STAR, 82e9, 0.28, 0.3,
        CREEP_LAW_SHE, 0.0, 0.0, 300.0, patches, force, patch_out,
    )  # fmt: skip
    return force[2], force[1], patches


def test_forces_are_continuous_when_the_approach_floods_a_ridge(s1002_uic60):
    """A-2.2 at 5 mm (tread and gauge corner): the approach swept in 0.1 µm steps to 100 µm
    floods the ridge between the two valleys (a patch's penetration then follows the approach
    only in part: its slope drops below 1). No step of the vertical force larger than 200 N
    (the Hertz stiffness 1.5 N / delta of the two patches stays below 1.4 kN/µm here: measured
    136 N), none of the lateral force larger than 40 N (measured 11 N)."""
    approach = np.arange(0.0, 100e-6, 0.1e-6)
    rows = [_left_wheel(s1002_uic60, 0.005, a) for a in approach]
    vertical = np.array([r[0] for r in rows])
    lateral = np.array([r[1] for r in rows])
    slopes = [r[2][r[2][:, P_NORMAL_FORCE] > 0, P_PENETRATION_SLOPE] for r in rows]
    # the sweep goes through the merge: two patches, one of them capped at the end
    assert np.all(slopes[300] == 1.0) and slopes[300].size == 2
    assert np.min(slopes[-1]) < 0.5
    assert np.max(np.abs(np.diff(vertical))) <= 200.0
    assert np.max(np.abs(np.diff(lateral))) <= 40.0


@pytest.mark.parametrize("approach", [26e-6, 60e-6])
def test_forces_are_continuous_when_the_shift_merges_the_valleys(s1002_uic60, approach):
    """A-2.2 from 4.5 to 5.8 mm in 1 µm steps at a fixed approach (A-2.2's 26 µm and a tread's
    60 µm): the load goes from the tread to the gauge corner through two patches, the tread
    valley's ridge sinking through the approach and the tread valley merging. No step of the
    vertical force larger than 250 N, none of the lateral force larger than 60 N (measured 122
    and 19 N at 26 µm, 114 and 24 N at 60 µm; the former build-time fade gave 313 and 48 N,
    703 and 109 N), and 100 times finer steps around the steepest one make it at least 20
    times smaller (a jump would not shrink; measured 100 times)."""
    shifts = np.arange(0.0045, 0.0058, 1e-6)
    rows = [_left_wheel(s1002_uic60, y, approach) for y in shifts]
    vertical = np.array([r[0] for r in rows])
    lateral = np.array([r[1] for r in rows])
    counts = {int(np.sum(r[2][:, P_NORMAL_FORCE] > 0)) for r in rows}
    assert counts == {1, 2}
    steps = np.abs(np.diff(vertical))
    assert steps.max() <= 250.0
    assert np.max(np.abs(np.diff(lateral))) <= 60.0
    steepest = shifts[np.argmax(steps)]
    fine = np.arange(steepest - 2e-6, steepest + 2e-6, 0.01e-6)
    fine_vertical = np.array([_left_wheel(s1002_uic60, y, approach)[0] for y in fine])
    assert np.max(np.abs(np.diff(fine_vertical))) <= steps.max() / 20
