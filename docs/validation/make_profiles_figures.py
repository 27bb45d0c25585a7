"""Figures and numbers of docs/validation/profiles.md.

Run: ``python docs/validation/make_profiles_figures.py``.

Writes the PNGs next to this script and regenerates profiles.md with the measured numbers.
The Manchester benchmark files are read from ../shared/profiles next to the repository when
present; without them the file comparisons are reported as not run.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tramdyn.contact.characteristics import (  # noqa: E402
    TREAD_CONTACT_ANGLE,
    pair_characteristics,
)
from tramdyn.contact.geometry import (  # noqa: E402
    ContactGeometry,
    GridSetup,
    TrackSetup,
    WheelsetSetup,
)
from tramdyn.io import atomic_path, write_text_atomic  # noqa: E402
from tramdyn.profiles import (  # noqa: E402
    MANCHESTER_SETUP,
    RI60N,
    TRAM_SETUP,
    TRAM_WHEEL,
    TRAM_WHEEL_WORN,
    WheelRailSetup,
    centre_rail_head,
    distances_to_profile,
    flange_clearances,
    gauge_point_y,
    grooved_rail,
    incline,
    plot_profiles,
    rail_in_track,
    read_simpack,
    s1002,
    tram_wheel,
    tram_wheel_worn,
    tread_flange_jump,
    uic60,
    wheel_in_track,
    wheel_rest_height,
)
from tramdyn.profiles.standard import (  # noqa: E402
    S1002_BOUNDS,
    UIC60_HEAD_HALF_WIDTH_CHECK,
    s1002_piece,
    s1002_z,
)
from tramdyn.profiles.tram_wheel import (  # noqa: E402
    WORN_BAND_WIDTH,
    hollow_wear,
    tram_wheel_geometry,
)
from tramdyn.profiles.zones import default_tread_start_y  # noqa: E402

HERE = Path(__file__).resolve().parent
#: ../shared/profiles next to the repository; TRAMDYN_SHARED_PROFILES points elsewhere (a git
#: worktree has no ../shared), as for the tests
SHARED = Path(os.environ.get("TRAMDYN_SHARED_PROFILES",
                             HERE.parents[1] / ".." / "shared" / "profiles"))


def save(fig, name: str) -> None:
    with atomic_path(HERE / name) as tmp:
        fig.savefig(tmp, dpi=130, bbox_inches="tight", format="png")
    plt.close(fig)


def rested_wheel(wheel, rail_y, rail_z, setup, shift):
    wy, wz = wheel_in_track(wheel, setup, shift)
    lift, y_contact = wheel_rest_height(wy, wz, rail_y, rail_z)
    return wy, wz + lift, y_contact, float(np.interp(y_contact, wy, wz + lift))


def figure_builtin(profiles, new, worn) -> None:
    fig, axes = plt.subplots(2, 3, figsize=(15, 6.5), layout="constrained")
    for ax, profile in zip(axes.ravel()[:5], profiles, strict=True):
        plot_profiles(profile, ax=ax, title=f"{profile.name} (canonical)")
        if profile.kind == "wheel":
            ax.axvline(profile.flange_back_y * 1e3, color="grey", lw=0.6, ls="--")
            ax.axvline(profile.tread_start_y * 1e3, color="tab:red", lw=0.6, ls=":")
            ax.text(profile.tread_start_y * 1e3, 2, " tread_start_y", color="tab:red",
                    fontsize=7)
            ax.text(profile.flange_back_y * 1e3, 2, " flange_back_y", color="grey", fontsize=7)
    ax = axes.ravel()[5]
    ax.plot(new.y * 1e3, new.z * 1e3, color="tab:blue", lw=0.9, label=new.name)
    ax.plot(worn.y * 1e3, worn.z * 1e3, color="tab:red", lw=0.9, label=worn.name)
    # wear (material removed, normal to the cone: here vertical) magnified 20 times
    start = tram_wheel_geometry(TRAM_WHEEL_WORN)["root_tread_joint"][0]
    d = TRAM_WHEEL_WORN
    y = np.linspace(start, start + d.hollow_width, 200)
    ax.plot(y * 1e3, (-0.004 + 20 * hollow_wear(y, start, d.hollow_width, d.hollow_depth))
            * 1e3, color="tab:red", lw=0.7, ls=":", label="hollow depth × 20 (from -4 mm)")
    ax.set_xlim(-50, 20)
    ax.set_ylim(-22, 3)
    ax.set_aspect("equal")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=7, loc="lower right")
    ax.set_title("new and worn tram wheel (flange, root, hollow)", fontsize=9)
    ax.set_xlabel("y [mm]")
    fig.suptitle("Built-in profiles: y towards the field side, z up (wheels: from the taping "
                 "line)", fontsize=10)
    save(fig, "profiles_builtin.png")


def pair_geometry(wheel, rail, setup) -> ContactGeometry:
    # the rigid sweep without yaw needs no yaw nodes and few roll nodes (the candidates are
    # evaluated exactly; tests/contact/test_pair_characteristics.py builds them the same way)
    return ContactGeometry.build(
        WheelsetSetup(wheel, setup.flange_back_distance, setup.nominal_radius),
        TrackSetup(rail, setup.gauge, setup.gauge_height, setup.inclination),
        GridSetup(lateral_range=0.0105, roll_steps=3, yaw_steps=1),
    )


def figure_delta_r(rows) -> None:
    fig, ax = plt.subplots(figsize=(8, 4.8), layout="constrained")
    for label, geometry, c, colour in rows:
        y = np.arange(-0.0100, 0.01000001, 0.0001)
        sweep = geometry.sweep(y)
        ax.plot(y * 1e3, sweep.delta_r * 1e3, lw=1.0, color=colour, label=label)
        ax.plot(c.tread_limit * 1e3, c.max_tread_delta_r * 1e3, "o", color=colour, ms=4)
        ax.plot(c.flank_onset * 1e3, c.max_root_delta_r * 1e3, "s", color=colour, ms=4,
                mfc="none")
    e = 0.5 * TRAM_SETUP.flange_back_distance - TRAM_WHEEL.flange_back_y
    for radius in (300, 100, 50):
        need = 2 * e * TRAM_SETUP.nominal_radius / radius
        ax.axhline(need * 1e3, color="grey", lw=0.6, ls="--")
        ax.text(-9.8, need * 1e3 + 0.15, f"pure rolling, tram, R {radius} m", fontsize=7,
                color="grey")
    ax.set_xlim(-10, 10)
    ax.set_ylim(-2, 17)
    ax.set_xlabel("wheelset lateral displacement y [mm] (+ left)")
    ax.set_ylabel("rolling-radius difference Δr [mm]")
    ax.grid(True, lw=0.3)
    ax.legend(fontsize=8, loc="upper left")
    ax.set_title("Δr of the rigid contact (roll solved); dots: last tread contact, squares: "
                 "last contact before the flank", fontsize=9)
    save(fig, "profiles_delta_r.png")


def figure_setup(wheel, rail, setup, shifts, name, title, labels, zoom) -> list[tuple]:
    rail_y, rail_z = rail_in_track(rail, setup)
    fig, (ax_right, ax_left, ax_zoom) = plt.subplots(
        1, 3, figsize=(13, 4.2), layout="constrained", gridspec_kw={"width_ratios": [1, 1, 1.3]}
    )
    # centred wheelset: left side as computed, right side its mirror image
    wy, wz, _, _ = rested_wheel(wheel, rail_y, rail_z, setup, 0.0)
    half = 0.5 * setup.flange_back_distance
    for ax, sign, side in ((ax_right, -1, "right"), (ax_left, 1, "left")):
        ax.plot(sign * rail_y * 1e3, rail_z * 1e3, color="k", lw=0.9, label=f"{rail.name}")
        ax.plot(sign * wy * 1e3, wz * 1e3, color="tab:blue", lw=0.9, label=wheel.name)
        ax.axvline(sign * half * 1e3, color="tab:blue", lw=0.5, ls="--")
        ax.plot(sign * 0.5 * setup.gauge * 1e3, -setup.gauge_height * 1e3, "x", color="tab:red",
                ms=6)
        centre = sign * (0.5 * setup.gauge + 0.03)
        ax.set_xlim((centre - 0.07) * 1e3, (centre + 0.07) * 1e3)
        ax.set_ylim(zoom[1])
        ax.set_aspect("equal")
        ax.grid(True, lw=0.3)
        ax.set_xlabel("track y [mm] (+ left)")
        ax.set_title(f"{side} side, wheelset centred", fontsize=9)
    ax_right.set_ylabel("z [mm]")
    ax_left.legend(fontsize=7, loc="upper right")
    contacts = []
    ax_zoom.plot(rail_y * 1e3, rail_z * 1e3, color="k", lw=1.0, label=rail.name)
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(shifts)))
    for shift, label, color in zip(shifts, labels, colors, strict=True):
        wy, wz, yc, zc = rested_wheel(wheel, rail_y, rail_z, setup, shift)
        ax_zoom.plot(wy * 1e3, wz * 1e3, color=color, lw=0.9, label=label)
        ax_zoom.plot(yc * 1e3, zc * 1e3, "o", color=color, ms=4)
        contacts.append((shift, yc, zc))
    ax_zoom.plot(0.5 * setup.gauge * 1e3, -setup.gauge_height * 1e3, "x", color="tab:red",
                 ms=7, label="gauge point")
    ax_zoom.set_xlim(*zoom[0])
    ax_zoom.set_ylim(*zoom[1])
    ax_zoom.set_aspect("equal")
    ax_zoom.set_xlabel("track y [mm]")
    ax_zoom.grid(True, lw=0.3)
    ax_zoom.legend(fontsize=7, loc="upper right")
    ax_zoom.set_title("left wheel at lateral shifts (rested, no roll); dots: contact",
                      fontsize=9)
    fig.suptitle(title, fontsize=10)
    save(fig, name)
    return contacts


def figure_file_deviation(rows) -> None:
    fig, axes = plt.subplots(1, len(rows), figsize=(11, 3.5))
    for ax, (title, y, d) in zip(np.atleast_1d(axes), rows, strict=True):
        ax.semilogy(y * 1e3, np.maximum(d, 1e-12) * 1e3, ".", ms=2)
        ax.set_xlabel("y [mm]")
        ax.set_ylabel("distance to analytic [mm]")
        ax.set_title(title, fontsize=9)
        ax.grid(True, which="both", lw=0.3)
    save(fig, "profiles_file_deviation.png")


def pair_row(label, c) -> str:
    lam = " / ".join(f"{c.conicity[a]:.4f}" for a in (0.002, 0.003, 0.004))
    if c.two_point:
        first = c.two_point[0]
        angles = " + ".join(f"{np.degrees(a):.0f}°" for a in first.contact_angle)
        lo, hi = c.two_point_range
        two = f"{lo * 1e3:.2f}–{hi * 1e3:.2f} mm ({angles})"
    else:
        two = "none (one patch throughout)"
    return (
        f"| {label} | {lam} | {c.tread_limit * 1e3:.1f} mm | "
        f"{c.max_tread_delta_r * 1e3:.2f} mm ({c.pure_rolling_radius:.0f} m) | "
        f"{c.flank_onset * 1e3:.1f} mm | {c.max_root_delta_r * 1e3:.2f} mm "
        f"({c.root_pure_rolling_radius:.0f} m) | {c.delta_r_at_flank * 1e3:.1f} mm | {two} |"
    )


def s1002_joint_table() -> list[str]:
    rows = ["| joint S [mm] | pieces | step in z_S [mm] (published) | slope left | slope right |",
            "|---|---|---|---|---|"]
    names = list(S1002_BOUNDS)
    for left, right in zip(names[:-1], names[1:], strict=True):
        s = S1002_BOUNDS[left][1]
        zl, zr = s1002_piece(left), s1002_piece(right)
        h = 1e-5
        # published coefficients (piece C uncorrected) for the step
        from tramdyn.profiles.standard import _s1002_c_raw

        def raw(piece, x):
            return float(_s1002_c_raw(np.array(x))) if piece == "C" else float(
                s1002_piece(piece)(np.array(x)))

        step = raw(right, s) - raw(left, s)
        slope_l = (float(zl(np.array(s))) - float(zl(np.array(s - h)))) / h
        slope_r = (float(zr(np.array(s + h))) - float(zr(np.array(s)))) / h
        rows.append(f"| {s:.6f} | {left}/{right} | {step:+.2e} | {slope_l:.5f} | {slope_r:.5f} |")
    return rows


def main() -> None:
    start = time.perf_counter()
    wheel, rail, groove, tram = s1002(), uic60(), grooved_rail(), tram_wheel()
    worn = tram_wheel_worn()
    build_ms = (time.perf_counter() - start) * 1e3
    figure_builtin([wheel, rail, groove, tram, worn], tram, worn)

    jumps = {
        "S1002 / UIC60 1:40": (wheel, tread_flange_jump(wheel, rail, MANCHESTER_SETUP)),
        "S1002 / UIC60 1:20": (wheel, tread_flange_jump(
            wheel, rail, WheelRailSetup(1.435, 0.014, 1.360, 0.05, 0.46))),
        "tram wheel / 60R2": (tram, tread_flange_jump(tram, groove, TRAM_SETUP)),
    }
    onset = jumps["S1002 / UIC60 1:40"][1].shift
    shifts = [0.0, 0.002, 0.004, onset - 1e-5, onset]
    contacts_s1002 = figure_setup(
        wheel, rail, MANCHESTER_SETUP, shifts, "profiles_manchester_setup.png",
        "S1002 on UIC60 1:40, Manchester set-up (gauge 1435 mm at 14 mm, back-to-back 1360 mm)",
        [f"y = {s * 1e3:.2f} mm" for s in shifts], ((700, 790), (-40, 25)),
    )
    play_s1002 = flange_clearances(wheel, rail, MANCHESTER_SETUP, limit=0.012)
    play = flange_clearances(tram, groove, TRAM_SETUP)
    wide_setup = WheelRailSetup(1.445, TRAM_SETUP.gauge_height, TRAM_SETUP.flange_back_distance,
                                0.0, TRAM_SETUP.nominal_radius)
    play_wide = flange_clearances(tram, groove, wide_setup)
    play_worn = flange_clearances(worn, groove, TRAM_SETUP)
    worn_jump = tread_flange_jump(worn, groove, TRAM_SETUP)
    pairs = [
        ("tram wheel (new) / 60R2, TRAM_SETUP", pair_geometry(tram, groove, TRAM_SETUP),
         "tab:blue"),
        ("tram wheel worn / 60R2, TRAM_SETUP", pair_geometry(worn, groove, TRAM_SETUP),
         "tab:red"),
        ("S1002 / UIC60 1:40, Manchester set-up", pair_geometry(wheel, rail, MANCHESTER_SETUP),
         "tab:green"),
    ]
    characteristics = [(label, g, pair_characteristics(g), colour) for label, g, colour in pairs]
    figure_delta_r(characteristics)
    figure_setup(
        tram, groove, TRAM_SETUP, [0.0, play.front, -play.back],
        "profiles_tram_groove.png",
        "Tram wheel in the 60R2-like grooved rail, recommended set-up (gauge 1435 mm at 14 mm,"
        " back-to-back 1380 mm, rails vertical)",
        ["centred", f"+{play.front * 1e3:.2f} mm: flange on the gauge corner",
         f"-{play.back * 1e3:.2f} mm: flange back on the guard"],
        ((650, 790), (-55, 25)),
    )

    file_rows, file_text = [], []
    wheel_file, rail_file = SHARED / "MBench_S1002_v3.prw", SHARED / "MBench_UIC60_v3.prr"
    if wheel_file.is_file() and rail_file.is_file():
        fw = read_simpack(wheel_file)
        dw = distances_to_profile(wheel, fw.y, fw.z)
        s_file = fw.y * 1e3
        dz_formula = np.abs(-fw.z * 1e3 - s1002_z(s_file))
        in_c = (s_file >= -35) & (s_file < -26)
        fr = read_simpack(rail_file)
        uncanted = incline(fr, -0.025)
        straight = centre_rail_head(uncanted)
        head_shift = float(straight.y[0] - uncanted.y[0])
        dr = distances_to_profile(rail, straight.y, straight.z)
        worst = int(np.argmax(dr))
        canted = incline(rail, 0.025).shifted(dy=-head_shift)
        dc = distances_to_profile(canted, fr.y, fr.z)
        file_rows = [("S1002: file points vs analytic", fw.y, dw),
                     ("UIC60: file (un-canted, centred) vs analytic", straight.y, dr)]
        figure_file_deviation(file_rows)
        file_text = [
            "| check | points | max distance | RMS | tolerance (test) |",
            "|---|---|---|---|---|",
            f"| S1002 file vs the built-in S1002 (its 0.1 mm polyline) | {fw.y.size} | "
            f"{dw.max() * 1e3:.2e} mm | {np.sqrt(np.mean(dw**2)) * 1e3:.2e} mm | 1e-3 mm |",
            f"| S1002 file vs the piece formulas, vertical, outside piece C | "
            f"{int((~in_c).sum())} | {dz_formula[~in_c].max():.2e} mm | "
            f"{np.sqrt(np.mean(dz_formula[~in_c] ** 2)):.2e} mm | "
            "not a test (REFERENCE: 2e-6 mm) |",
            f"| S1002 file vs the piece formulas, vertical, piece C (corrected) | "
            f"{int(in_c.sum())} | {dz_formula[in_c].max():.2e} mm | "
            f"{np.sqrt(np.mean(dz_formula[in_c] ** 2)):.2e} mm | not a test |",
            f"| UIC60 file un-canted by atan(1/40), z = 0 at top, head centred, vs analytic "
            f"UIC60 | {fr.y.size} | {dr.max() * 1e3:.4f} mm | "
            f"{np.sqrt(np.mean(dr**2)) * 1e3:.4f} mm | 0.05 mm |",
            f"| analytic UIC60 canted 1:40 vs the file as read | {fr.y.size} | "
            f"{dc.max() * 1e3:.4f} mm | {np.sqrt(np.mean(dc**2)) * 1e3:.4f} mm | 0.05 mm |",
            "",
            "The S1002 polyline distances are dominated by the chord sag of the 0.1 mm "
            "sampling on the 12–20 mm flange arcs (h²/8R ≈ 1e-4 mm); against the formulas the "
            "file agrees to the rounding of its 8 digits except in piece C, where the "
            "built-in profile closes the published coefficients' 0.12 µm gaps.",
            "",
            f"The file's highest point (its origin) lies {head_shift * 1e3:.3f} mm on the field "
            "side of the head centre line; a 1:40 cant of the R300 crown puts it at "
            f"300 sin(atan(1/40)) = {300 * np.sin(np.arctan(1 / 40)):.3f} mm. The largest UIC60 "
            f"difference is at y = {straight.y[worst] * 1e3:.2f} mm, "
            f"z = {straight.z[worst] * 1e3:.2f} mm (the R80/R13 junction): from |y| = 10 mm "
            "outwards the file's R80 arc falls 0.04 mm less than the tangent construction from "
            "the GENSYS breakpoints, and its R13 arc and flank are 0.04 mm higher (2 µm "
            "laterally on the 1:20 flank), the same on both sides. A small difference between "
            "two constructions of the drawing, well inside rail rolling tolerances.",
        ]
    else:
        file_text = ["The Manchester files (../shared/profiles) were not available: not run."]

    d = TRAM_WHEEL
    dw = TRAM_WHEEL_WORN
    gb = (TRAM_SETUP.gauge - TRAM_SETUP.flange_back_distance) * 1e3  # G - B [mm]
    # 2 e r0 of the tram pair: Δr = 2 e r0 / R for pure rolling in a curve of radius R
    tram_e_r0 = 2 * characteristics[0][1].taping_half_distance * TRAM_SETUP.nominal_radius
    numbers = {"tram_tread_start": tram.tread_start_y}
    lines = [
        "# Validation: wheel and rail profiles",
        "",
        "Generated by `docs/validation/make_profiles_figures.py` (do not edit by hand). "
        "Tests: `tests/profiles/`. Conventions: `src/tramdyn/profiles/base.py`; assumed "
        "dimensions of the grooved rail and the tram wheel: [../profiles.md](../profiles.md).",
        "",
        "## Built-in profiles",
        "",
        "![built-in profiles](profiles_builtin.png)",
        "",
        "| profile | points | y range [mm] | z range [mm] | flange_back_y | tread_start_y |",
        "|---|---|---|---|---|---|",
    ]
    for p in (wheel, rail, groove, tram, worn):
        fb = "" if p.flange_back_y is None else f"{p.flange_back_y * 1e3:.1f} mm"
        ts = "" if p.tread_start_y is None else f"{p.tread_start_y * 1e3:.2f} mm"
        lines.append(f"| {p.name} | {p.y.size} | {p.y[0] * 1e3:.2f} … {p.y[-1] * 1e3:.2f} | "
                     f"{p.z.min() * 1e3:.2f} … {p.z.max() * 1e3:.2f} | {fb} | {ts} |")
    lines += [
        "",
        f"All five are built in {build_ms:.0f} ms; points are at most 0.1 mm apart in arc length.",
        "",
        "## S1002 against EN 13715",
        "",
        "Compared: the profile's points with the eight piece formulas of REFERENCE.md §4 "
        "(test `test_s1002_points_lie_on_the_standard_pieces`). Every joint and the taping "
        "line are sample points. Pieces other than C agree to < 1e-6 mm (tolerance 1e-6 mm); "
        "piece C is corrected by a linear term of at most 1.2e-4 mm that closes the published "
        "coefficients' steps at S = -26 and -35 mm (tolerance 1.3e-4 mm), because on a 0.1 mm "
        "sampling those steps would put curvature spikes of the order of the root curvature "
        "into the spline. Joints of the published pieces:",
        "",
        *s1002_joint_table(),
        "",
        "All joints are C1 within 2e-4 in slope (test tolerance 5e-4). Flange height "
        f"{-wheel.z.min() * 1e3:.6f} mm (28 mm), flange thickness at 10 mm below the taping "
        "line 32.5 mm (test, tolerance 0.02 mm), tip curvature 1/12 mm and root curvature "
        "-1/13 mm (convex +) from the spline within 3 % and 5 %.",
        "",
        "## Tread/flange boundary `tread_start_y`",
        "",
        "It belongs on the gap ridge between the tread and the root contact at the moment "
        "the contact point jumps onto the flange root (`tread_flange_jump`: left wheel alone, "
        "rigid, no roll, shifted towards the field side in 0.01 mm steps; test "
        "`test_tread_start_lies_between_tread_and_root_contacts` requires the built-in "
        "value, and for S1002 the default rule too, to lie 2 mm inside the two contact points "
        "and within 2.5 mm of the ridge, and the default rule to separate the two contacts "
        "for the tram wheel):",
        "",
        "| wheel / rail | jump at shift | tread contact before | root contact after | gap "
        "ridge | `tread_start_y` | default rule (slope 0.2) | slope-0.5 rule |",
        "|---|---|---|---|---|---|---|---|",
        *[
            f"| {label} | {j.shift * 1e3:.2f} mm | {j.tread_y * 1e3:.2f} mm | "
            f"{j.root_y * 1e3:.2f} mm | {j.ridge_y * 1e3:.2f} mm | "
            f"{p.tread_start_y * 1e3:.2f} mm | "
            f"{default_tread_start_y(p.y, p.z) * 1e3:.2f} mm | "
            f"{default_tread_start_y(p.y, p.z, slope=0.5) * 1e3:.2f} mm |"
            for label, (p, j) in jumps.items()
        ],
        "",
        "S1002 uses S = -26 mm, the joint of the standard's tread piece B and root piece C "
        "(slope 13.6°), where the gap is within 3 µm of the ridge on 1:40 and on the ridge on "
        "1:20; a slope-0.5 rule (26.6°) would put it on the root contact itself. The tram "
        "wheels use the middle of the root arc (by angle): the new wheel's R10 root is tighter "
        "than the rail's R13 gauge corner, so the contact jumps from the tread (root/tread "
        "joint at "
        f"{tram_wheel_geometry(TRAM_WHEEL)['root_tread_joint'][0] * 1e3:.2f} mm) straight "
        "onto the flank and the whole root lies between the two valleys; the slope-0.2 rule "
        "would land at its tread end, 5 mm from the ridge. The worn wheel's root (R"
        f"{TRAM_WHEEL_WORN.flange_root_radius * 1e3:.1f}, just wider than the corner) takes "
        "the corner conformally: "
        + ("its contact runs from the tread over the root to the flank without a jump "
           "(`tread_flange_jump` finds none; test "
           "`test_worn_tram_wheel_rolls_onto_its_root_without_a_jump`), and the boundary is "
           "passed on the way."
           if worn_jump is None else
           f"it jumps at {worn_jump.shift * 1e3:.2f} mm from {worn_jump.tread_y * 1e3:.2f} to "
           f"{worn_jump.root_y * 1e3:.2f} mm."),
        "",
        "## UIC60 (60E1)",
        "",
        "R300 / R80 / R13 / 1:20 flank made tangent to each other from the drawing breakpoints "
        "(GENSYS KPF manual). Head width where R13 meets the flank: "
        f"{2 * UIC60_HEAD_HALF_WIDTH_CHECK * 1e3:.5f} mm (drawing 72 mm). The points lie on "
        "arcs with the drawing's centres (test `test_uic60_points_lie_on_the_arcs`, 1e-6 mm "
        "for R300, 1e-4 mm for R80, 2e-4 mm for R13); spline curvature at the centre "
        f"{rail.sample(1e-4).convex_curvature[np.argmin(np.abs(rail.sample(1e-4).y))]:.4f} 1/m "
        "(1/0.3 = 3.3333, tolerance 0.1 %). Gauge point 14 mm below the top at "
        f"y = {gauge_point_y(rail, 0.014) * 1e3:.3f} mm.",
        "",
        "## Manchester benchmark files",
        "",
        "Read with `read_simpack` (SIMPACK z down → canonical z up; the wheel file's "
        "`mirror.y = 1` and `inversion = 1` applied). Compared by the shortest distance of "
        "each file point to the analytic profile's polyline.",
        "",
        *file_text,
        "",
        "![file deviations](profiles_file_deviation.png)" if file_rows else "",
        "",
        "## S1002 on UIC60 1:40 in the Manchester set-up",
        "",
        "![Manchester set-up](profiles_manchester_setup.png)",
        "",
        "Left wheel alone, rested on its rail without roll (the wheelset's roll is the "
        "contact-geometry code's job), at lateral shifts (the benchmark's range is 0–10 mm) "
        "up to the jump of the contact onto the flange root:",
        "",
        "| shift [mm] | contact track y [mm] | contact z [mm] |",
        "|---|---|---|",
        *[f"| {s * 1e3:.2f} | {yc * 1e3:.2f} | {zc * 1e3:.2f} |" for s, yc, zc in contacts_s1002],
        "",
        "The contact jumps from the tread to the flange root at a shift of "
        f"{onset * 1e3:.2f} mm; the contact point passes `tread_start_y` from "
        f"{play_s1002.front * 1e3:.2f} mm on, at track y = "
        f"{play_s1002.front_contact_y * 1e3:.2f} mm. Beyond that the wheelset is held by the "
        "flange (elastic penetration and roll: the contact-geometry page).",
        "",
        "## Tram wheel in the grooved rail",
        "",
        "![tram wheel in the groove](profiles_tram_groove.png)",
        "",
        "Recommended set-up `TRAM_SETUP`: gauge 1435 mm measured 14 mm below the top, "
        "back-to-back 1380 mm, rails vertical, r0 = 0.33 m. Lateral play of the left wheel "
        "(rigid, no roll) from the centred position (`flange_clearances`; test "
        "`test_flange_fits_the_groove_with_play_and_reaches_the_guard` checks the values to "
        "0.3 mm and confirms the touching independently with point-to-polyline distances):",
        "",
        "| set-up | to flange contact (gauge corner) | to flange-back contact (guard) |",
        "|---|---|---|",
        f"| gauge 1435 mm | {play.front * 1e3:.2f} mm (contact at track y "
        f"{play.front_contact_y * 1e3:.2f} mm) | {play.back * 1e3:.2f} mm (contact at track y "
        f"{play.back_contact_y * 1e3:.2f} mm) |",
        f"| gauge 1445 mm (widened) | {play_wide.front * 1e3:.2f} mm | "
        f"{play_wide.back * 1e3:.2f} mm |",
        "",
        "On straight track at 1435 mm a wheelset is guided by the flange on the running "
        "head's gauge corner (the opposite wheel's flange back stays "
        f"{(play.back - play.front) * 1e3:.1f} mm from its guard); with the gauge widened by "
        f"more than {(play.back - play.front) * 1e3:.1f} mm the guard guides first.",
        "",
        "The fit depends on the gauge G minus the back-to-back distance B only (both "
        "clearances move by half of any change of G − B, rigid, no roll; the widened row "
        f"above shows it); {gb:.0f} mm at `TRAM_SETUP`. Windows of G − B for the tram wheels "
        "in the 60R2 groove:",
        "",
        f"| wheel | to gauge corner at G − B = {gb:.0f} mm | to guard | flange fits the groove "
        "centred (both > 0) | gauge corner guides before the guard |",
        "|---|---|---|---|---|",
        *[
            f"| {p.name} | {c.front * 1e3:.2f} mm | {c.back * 1e3:.2f} mm | "
            f"{gb - 2 * c.front * 1e3:.1f} < G − B < {gb + 2 * c.back * 1e3:.1f} mm | "
            f"G − B < {gb + (c.back - c.front) * 1e3:.1f} mm |"
            for p, c in ((tram, play), (worn, play_worn))
        ],
        "",
        f"For the Milan gauge 1445 mm the same fit as `TRAM_SETUP` needs B = {1445 - gb:.0f} "
        f"mm; with B = {TRAM_SETUP.flange_back_distance * 1e3:.0f} mm (G − B = "
        f"{1445 - TRAM_SETUP.flange_back_distance * 1e3:.0f} mm) the wheelset is centred by "
        "the guards (flange backs), not by the gauge corners.",
        "",
        f"Tram wheel defaults: flange height {d.flange_height * 1e3:.0f} mm, thickness "
        f"{d.flange_thickness * 1e3:.0f} mm at {d.flange_thickness_height * 1e3:.0f} mm below "
        f"the taping line, flank {np.degrees(d.flange_angle):.0f}°, tip R"
        f"{d.flange_tip_radius * 1e3:.0f}, root R{d.flange_root_radius * 1e3:.0f}, tread 1:"
        f"{1 / d.conicity:.0f}, back face {d.flange_back_y * 1e3:.0f} mm, width "
        f"{d.wheel_width * 1e3:.0f} mm; `tread_start_y` = "
        f"{numbers['tram_tread_start'] * 1e3:.2f} mm (middle of the root arc). Worn: thickness "
        f"{dw.flange_thickness * 1e3:.0f} mm, root R{dw.flange_root_radius * 1e3:.1f}, hollow "
        f"{dw.hollow_depth * 1e3:.3f} mm deep over {WORN_BAND_WIDTH * 1e3:.0f} mm from the root, "
        f"flange tip {-worn.z.min() * 1e3:.2f} mm below the worn taping line, `tread_start_y` = "
        f"{worn.tread_start_y * 1e3:.2f} mm. Grooved rail: groove "
        f"{RI60N.groove_width * 1e3:.0f} mm wide at 14 mm, {RI60N.groove_depth * 1e3:.0f} mm "
        f"deep, guard {RI60N.guard_drop * 1e3:.0f} mm below the head.",
        "",
        "## What the pairs give a wheelset",
        "",
        "![Δr of the pairs](profiles_delta_r.png)",
        "",
        "Rigid contact of the wheelset (both wheels touching, roll and height solved, no yaw; "
        "`tramdyn.contact.characteristics.pair_characteristics` on the contact tables' "
        "patches, 0.1 mm steps, 0.01 mm around the tread limit; test "
        "`tests/contact/test_pair_characteristics.py` checks each against the bound the "
        "profiles' geometry sets). Tread: both contact angles below "
        f"{np.degrees(TREAD_CONTACT_ANGLE):.0f}°; before the flank: both at most 45° (tread and "
        "root). Pure-rolling radius R = 2 e r0 / Δr (e = half the taping-line distance, "
        f"{characteristics[0][1].taping_half_distance:.3f} m for the tram wheels, "
        f"{characteristics[2][1].taping_half_distance:.3f} m for S1002; r0 "
        f"{TRAM_SETUP.nominal_radius:.2f} / {MANCHESTER_SETUP.nominal_radius:.2f} m): the "
        "tightest curve "
        "a solid axle can roll through without longitudinal creep on that Δr. Two-point: "
        "lateral displacements at which the flanging wheel has a second separate patch within "
        "0.1 mm (`PATCH_GAP`).",
        "",
        "| pair | λe at 2 / 3 / 4 mm | tread up to | largest Δr on the tread (R) | flank "
        "from | largest Δr before the flank (R) | Δr on the flank | two-point |",
        "|---|---|---|---|---|---|---|---|",
        *[pair_row(label, c) for label, _, c, _ in characteristics],
        "",
        "For comparison, a solid tram axle needs for pure rolling Δr = "
        + ", ".join(f"{tram_e_r0 / r * 1e3:.2f} mm in R {r} m" for r in (300, 100, 25))
        + ".",
        "",
    ]
    write_text_atomic(HERE / "profiles.md", "\n".join(lines))
    print(f"wrote {HERE / 'profiles.md'} and figures in {time.perf_counter() - start:.1f} s")


if __name__ == "__main__":
    main()
