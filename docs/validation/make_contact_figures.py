"""Figures and tables of docs/validation/contact_geometry.md (run from the repository root).

    python docs/validation/make_contact_figures.py

Everything in the page below the hand-written introduction is generated here: the numbers are
computed by tramdyn at the time of the run, never typed in.
"""

from __future__ import annotations

import dataclasses
import os
import time
from pathlib import Path

import numpy as np

from tramdyn.contact.geometry import (
    PART_NAMES,
    ContactGeometry,
    GridSetup,
    TrackSetup,
    WheelsetSetup,
    equivalent_conicity,
)
from tramdyn.contact.plotting import plot_contact_geometry
from tramdyn.contact.quasistatic import ContactMaterial, contact_case
from tramdyn.profiles.library import MANCHESTER_SETUP, TRAM_SETUP, load_profile

HERE = Path(__file__).resolve().parent
#: ../shared/profiles next to the repository; TRAMDYN_SHARED_PROFILES points elsewhere (a git
#: worktree has no ../shared), as for the tests
SHARED = Path(os.environ.get("TRAMDYN_SHARED_PROFILES", HERE.parents[2] / "shared" / "profiles"))


def build(wheel, rail, setup, lateral_range=0.012):
    return ContactGeometry.build(
        WheelsetSetup(wheel, setup.flange_back_distance, setup.nominal_radius),
        TrackSetup(rail, setup.gauge, setup.gauge_height, setup.inclination),
        GridSetup(lateral_range=lateral_range),
    )


def timed_build(wheel, rail, setup):
    build(wheel, rail, setup, 0.002)  # compile / load the numba cache first
    best = np.inf
    for _ in range(3):
        start = time.perf_counter()
        geometry = build(wheel, rail, setup)
        best = min(best, time.perf_counter() - start)
    return geometry, best


def geometry_section(name, geometry, build_time, figure, lines):
    y = np.round(np.arange(-0.012, 0.0120001, 0.0001), 7)
    sweep = geometry.sweep(y)
    plot_contact_geometry(geometry, sweep, HERE / figure, title=name)
    fine = geometry.sweep(np.round(np.arange(-0.004, 0.0040001, 0.0001), 7))
    conicity = {a: equivalent_conicity(fine.y, fine.delta_r, a) for a in (0.002, 0.003, 0.004)}
    onset_left, onset_right = sweep.flange_contact_onset()
    root_left, root_right = sweep.flange_zone_onset()
    two = sweep.y[(sweep.left["n_patches"] > 1)]
    lines += [
        f"### {name}",
        "",
        f"![{name}]({figure})",
        "",
        f"- table build (both wheels, {geometry.left.values.shape[2]} lateral × "
        f"{geometry.left.values.shape[3]} roll × {geometry.left.values.shape[4]} yaw nodes): "
        f"**{build_time:.3f} s** (best of 3, warm)",
        f"- flange contact onset (rigid, contact angle > 45°): left wheel at y = "
        f"+{1e3 * onset_left:.1f} mm, right wheel at y = −{1e3 * onset_right:.1f} mm "
        "(0.1 mm steps)"
        if onset_left and onset_right
        else "- no flange contact within ±12 mm",
        f"- jump of the rigid contact from the tread to the flange zone (root / gauge corner): "
        f"+{1e3 * root_left:.1f} / −{1e3 * root_right:.1f} mm"
        if root_left and root_right
        else "- the rigid contact stays on the tread within ±12 mm",
        "- equivalent conicity (first-harmonic regression of Δr): "
        + ", ".join(f"{v:.4f} at {1e3 * a:.0f} mm" for a, v in conicity.items()),
        "- left wheel has two patches within 0.1 mm at y [mm]: "
        + (", ".join(f"{1e3 * v:.1f}" for v in two) if two.size else "none"),
        "",
        "| y [mm] | roll [mrad] | z [mm] | Δr [mm] | left part | left γ [°] | left rail y [mm] "
        "| left wheel y [mm] | right part | right γ [°] | patches L/R |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for target in (-12, -10, -8, -7, -6, -5, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 10, 12):
        i = int(np.argmin(np.abs(sweep.y - target * 1e-3)))
        lines.append(
            f"| {1e3 * sweep.y[i]:.0f} | {1e3 * sweep.roll[i]:.3f} | {1e3 * sweep.z[i]:.3f} | "
            f"{1e3 * sweep.delta_r[i]:.3f} | {PART_NAMES[sweep.left['part'][i]]} | "
            f"{np.degrees(sweep.left['contact_angle'][i]):.1f} | "
            f"{1e3 * sweep.left['rail_contact_y'][i]:.2f} | "
            f"{1e3 * sweep.left['wheel_contact_y'][i]:.2f} | "
            f"{PART_NAMES[sweep.right['part'][i]]} | "
            f"{np.degrees(sweep.right['contact_angle'][i]):.1f} | "
            f"{sweep.left['n_patches'][i]}/{sweep.right['n_patches'][i]} |"
        )
    lines.append("")
    return sweep


def file_cross_check(sweep_builtin, lines):
    wheel_file = SHARED / "MBench_S1002_v3.prw"
    rail_file = SHARED / "MBench_UIC60_v3.prr"
    lines += ["### Built-in profiles against the benchmark files", ""]
    if not (wheel_file.exists() and rail_file.exists()):
        lines += ["(../shared/profiles not available: skipped)", ""]
        return
    # the file's points stop 0.39 mm short of the flange back face; the benchmark puts the
    # back face at y = -70 mm (NOTICE.md), so the file wheel is placed by that
    wheel = dataclasses.replace(load_profile(str(wheel_file), "wheel"), flange_back_y=-0.070)
    rail = load_profile(str(rail_file), "rail")
    # the benchmark rail file is already canted 1:40: no further inclination
    setup = MANCHESTER_SETUP.__class__(**{**MANCHESTER_SETUP.__dict__, "inclination": 0.0})
    geometry = build(wheel, rail, setup)
    sweep = geometry.sweep(sweep_builtin.y)
    diff = np.abs(sweep.delta_r - sweep_builtin.delta_r)
    onset = sweep.flange_contact_onset()
    lines += [
        "The same sweep with the SIMPACK files of the Manchester benchmark (read by "
        "`tramdyn.profiles.readers`, rail file used as canted):",
        "",
        f"- flange contact onset: +{1e3 * onset[0]:.1f} / −{1e3 * onset[1]:.1f} mm",
        f"- |Δr(file) − Δr(built-in)| over ±12 mm (0.1 mm steps): median "
        f"{1e6 * np.median(diff):.1f} µm, 90th percentile {1e6 * np.percentile(diff, 90):.0f} µm, "
        f"max {1e6 * diff.max():.0f} µm (where a contact jump falls 0.1 mm earlier or later)",
        "",
    ]


def load_reference() -> dict[str, np.ndarray]:
    rows = [
        line.split(",")
        for line in (HERE.parents[1] / "tests" / "data" / "contact_mbench_a22.csv")
        .read_text()
        .splitlines()
        if line and not line.startswith("#")
    ]
    header, values = rows[0], np.array(rows[1:], dtype=float)
    return {name: values[:, i] for i, name in enumerate(header)}


def manchester_a22(geometry, lines, rigid):
    """Case A-2.2: 21 shifts 0..10 mm, yaw 2.4 mrad per mm, 10 kN per wheel, mu 0.3, 2 m/s.

    Compared with CONTACT's reference solution (tests/data/contact_mbench_a22.csv). CONTACT shifts
    the
    wheelset towards the right rail with the nose yawed the same way; tramdyn's y is to the left:
    the mirror image, so tramdyn's left wheel flanges. Mirroring and the rail-to-wheel change of
    sign together make: tramdyn force on the wheel = -(CONTACT force on the rail), component by
    component, and |roll|, |contact angle| compare directly.
    """
    reference = load_reference()
    shifts = reference["shift_mm"] * 1e-3
    runs = {}
    for law in ("she", "fastsim"):
        material = ContactMaterial(shear_modulus=82e9, poisson=0.28, friction=0.3, creep_law=law)
        runs[law] = [
            contact_case(geometry, float(y), float(2.4 * y), 10e3, 2.0, None, material)
            for y in shifts
        ]
    she = runs["she"]
    lines += [
        "### Manchester benchmark case A-2.2 through `contact-case`",
        "",
        "S1002 on UIC60 1:40 (built-in profiles, Manchester set-up), 10 kN per wheel, μ = 0.3, "
        "G = 82 GPa, ν = 0.28, 2 m/s, free rolling. Reference: the CONTACT program's solution of "
        "the same case (E.A.H. Vollebregt, `eve70a/CONTACT`, examples `mbench_a22_*.ref_out`, "
        "rev. 2447; transcribed in `tests/data/contact_mbench_a22.csv`). No numbers of the "
        "original "
        "benchmark paper (Shackleton & Iwnicki 2008) were available; CONTACT is an exact "
        "(non-Hertzian, Coulomb) contact solver, so differences in the creep forces measure the "
        "simplification of Hertz + SHE / FASTSIM.",
        "",
        "![A-2.2](manchester_a22.png)",
        "",
        "Flanging wheel (tramdyn left, CONTACT right) and the other wheel; forces on the wheel "
        "[N], tramdyn SHE / FASTSIM / CONTACT:",
        "",
        "| shift [mm] | roll [mrad] ours / ref | γ flanging [°] ours / ref | N flanging [kN] "
        "ours / ref | Fx flanging SHE / FASTSIM / ref | Fy flanging SHE / FASTSIM / ref "
        "| Fx other SHE / ref | Fy other SHE / ref | spin [rad/s] ours / ref |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for i, case in enumerate(she):
        fast = runs["fastsim"][i]
        flange = max(case.left.patches, key=lambda p: p.normal_force)
        lines.append(
            f"| {1e3 * case.y:.1f} | {1e3 * abs(case.roll):.3f} / "
            f"{1e3 * abs(reference['roll_rad'][i]):.3f} | "
            f"{np.degrees(abs(flange.contact_angle)):.1f} / "
            f"{np.degrees(abs(reference['flanging_contact_angle_rad'][i])):.1f} | "
            f"{1e-3 * sum(p.normal_force for p in case.left.patches):.2f} / "
            f"{1e-3 * reference['flanging_normal_N'][i]:.2f} | "
            f"{case.left.fx:.0f} / {fast.left.fx:.0f} / {-reference['flanging_FX_TR_N'][i]:.0f} | "
            f"{case.left.fy:.0f} / {fast.left.fy:.0f} / {-reference['flanging_FY_TR_N'][i]:.0f} | "
            f"{case.right.fx:.0f} / {-reference['other_FX_TR_N'][i]:.0f} | "
            f"{case.right.fy:.0f} / {-reference['other_FY_TR_N'][i]:.0f} | "
            f"{case.omega:.4f} / {abs(reference['vpitch_rad_s'][i]):.4f} |"
        )
    roll_ours = np.array([abs(c.roll) for c in she])
    roll_err = np.abs(roll_ours - np.abs(reference["roll_rad"]))
    fy_err = np.array(
        [abs(c.left.fy + reference["flanging_FY_TR_N"][i]) for i, c in enumerate(she)]
    )
    flanged = reference["shift_mm"] >= 6.5
    ref_angle = np.degrees(np.abs(reference["flanging_contact_angle_rad"]))
    our_angle = np.array(
        [
            np.degrees(abs(max(c.left.patches, key=lambda p: p.normal_force).contact_angle))
            for c in she
        ]
    )
    shift = reference["shift_mm"]

    def first(angle, limit):
        return float(shift[np.argmax(angle > limit)])

    lines += [
        "",
        f"- jump of the flanging wheel's contact to the gauge corner (contact angle > 10°): "
        f"CONTACT between {first(ref_angle, 10) - 0.5:.1f} and {first(ref_angle, 10):.1f} mm, "
        f"tramdyn contact-case at {first(our_angle, 10):.1f} mm (rigid geometry above: "
        f"{1e3 * rigid.flange_zone_onset()[0]:.1f} mm)",
        f"- flange contact (contact angle > 45°): CONTACT between {first(ref_angle, 45) - 0.5:.1f}"
        f" and {first(ref_angle, 45):.1f} mm, tramdyn contact-case at "
        f"{first(our_angle, 45):.1f} mm (rigid geometry above, no yaw: "
        f"{1e3 * rigid.flange_contact_onset()[0]:.1f} mm)",
        f"- roll: largest difference {1e3 * roll_err.max():.3f} mrad (at "
        f"{reference['shift_mm'][int(np.argmax(roll_err))]:.1f} mm); "
        f"{1e3 * np.median(roll_err):.4f} mrad median",
        f"- flanging-wheel lateral force in flange contact (6.5–10 mm): SHE within "
        f"{100 * np.max(fy_err[flanged] / np.abs(reference['flanging_FY_TR_N'][flanged])):.0f} % "
        "of CONTACT",
        "- the tramdyn patch count is that of the Hertzian patches carrying load; CONTACT "
        "combines regions closer than 4 mm into one patch",
        "",
    ]
    _plot_a22(runs, reference)


def _plot_a22(runs, reference):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    she = runs["she"]
    y = np.array([1e3 * r.y for r in she])
    ref_y = reference["shift_mm"]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), layout="constrained")
    axes[0, 0].plot(y, [1e3 * abs(r.roll) for r in she], "o-", label="tramdyn")
    axes[0, 0].plot(ref_y, 1e3 * np.abs(reference["roll_rad"]), "k+", ms=9, label="CONTACT")
    axes[0, 0].set_ylabel("|roll| [mrad]")
    axes[0, 0].legend()
    flange_angle = [
        np.degrees(abs(max(r.left.patches, key=lambda p: p.normal_force).contact_angle))
        for r in she
    ]
    axes[0, 1].plot(y, flange_angle, "o-", label="tramdyn")
    axes[0, 1].plot(
        ref_y,
        np.degrees(np.abs(reference["flanging_contact_angle_rad"])),
        "k+",
        ms=9,
        label="CONTACT",
    )
    axes[0, 1].set_ylabel("contact angle, flanging wheel [°]")
    axes[0, 1].legend()
    for law, style in (("she", "o-"), ("fastsim", "s--")):
        axes[1, 0].plot(y, [r.left.fy for r in runs[law]], style, label=f"Fy {law}")
        axes[1, 0].plot(y, [r.left.fx for r in runs[law]], style, label=f"Fx {law}")
    axes[1, 0].plot(ref_y, -reference["flanging_FY_TR_N"], "k+", ms=9, label="Fy CONTACT")
    axes[1, 0].plot(ref_y, -reference["flanging_FX_TR_N"], "kx", ms=7, label="Fx CONTACT")
    axes[1, 0].set_ylabel("force on the flanging wheel [N]")
    axes[1, 0].legend(fontsize=8)
    for law, style in (("she", "o-"), ("fastsim", "s--")):
        axes[1, 1].plot(y, [r.right.fy for r in runs[law]], style, label=f"Fy {law}")
        axes[1, 1].plot(y, [r.right.fx for r in runs[law]], style, label=f"Fx {law}")
    axes[1, 1].plot(ref_y, -reference["other_FY_TR_N"], "k+", ms=9, label="Fy CONTACT")
    axes[1, 1].plot(ref_y, -reference["other_FX_TR_N"], "kx", ms=7, label="Fx CONTACT")
    axes[1, 1].set_ylabel("force on the other wheel [N]")
    axes[1, 1].legend(fontsize=8)
    for ax in axes.flat:
        ax.set_xlabel("lateral shift [mm] (yaw 2.4 mrad/mm)")
        ax.grid(True, alpha=0.3)
    fig.suptitle("Manchester benchmark A-2.2: tramdyn contact-case vs CONTACT")
    fig.savefig(HERE / "manchester_a22.png", dpi=110)
    plt.close(fig)


def main() -> None:
    lines = [
        "<!-- generated by docs/validation/make_contact_figures.py: do not edit by hand -->",
        "",
        "## Contact geometry and contact cases (generated)",
        "",
    ]
    s1002, uic60 = load_profile("s1002", "wheel"), load_profile("uic60", "rail")
    geometry, seconds = timed_build(s1002, uic60, MANCHESTER_SETUP)
    sweep = geometry_section(
        "S1002 on UIC60 1:40, gauge 1435 mm at 14 mm, flange back 1360 mm, r0 0.46 m",
        geometry,
        seconds,
        "geometry_s1002_uic60.png",
        lines,
    )
    file_cross_check(sweep, lines)
    tram, groove = load_profile("tram-wheel", "wheel"), load_profile("60r2", "rail")
    tram_geometry, tram_seconds = timed_build(tram, groove, TRAM_SETUP)
    geometry_section(
        "Tram wheel in the 60R2 grooved rail (vertical), gauge 1435 mm, flange back 1380 mm, "
        "r0 0.33 m",
        tram_geometry,
        tram_seconds,
        "geometry_tram_60r2.png",
        lines,
    )
    worn = load_profile("tram-wheel-worn", "wheel")
    worn_geometry, worn_seconds = timed_build(worn, groove, TRAM_SETUP)
    geometry_section(
        "Worn tram wheel in the 60R2 grooved rail (vertical), gauge 1435 mm, flange back "
        "1380 mm, r0 0.33 m",
        worn_geometry,
        worn_seconds,
        "geometry_tram_worn_60r2.png",
        lines,
    )
    manchester_a22(geometry, lines, sweep)
    (HERE / "contact_geometry.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
