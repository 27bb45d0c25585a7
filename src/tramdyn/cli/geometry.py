"""CLI command ``contact-geometry``: the contact-geometry tables and their report."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import typer

from tramdyn.cli._app import app
from tramdyn.cli._common import check_output_path, console
from tramdyn.errors import InputError

WHEEL_OPTION = typer.Option(..., "--wheel", help="Built-in wheel profile name or a file.")
RAIL_OPTION = typer.Option(..., "--rail", help="Built-in rail profile name or a file.")
# the wheelset and track of a geometry (contact-geometry and contact-case)
INCLINATION_OPTION = typer.Option(0.025, help="Rail inclination as a tangent (1:40 = 0.025).")
GAUGE_OPTION = typer.Option(1.435, help="Track gauge [m].")
GAUGE_HEIGHT_OPTION = typer.Option(0.014, help="Gauge measuring height below rail top [m].")
FLANGE_BACK_OPTION = typer.Option(1.360, help="Flange-back (back-to-back) distance [m].")
RADIUS_OPTION = typer.Option(0.46, help="Nominal rolling radius [m].")


def build_geometry(
    wheel: str,
    rail: str,
    inclination: float,
    gauge: float,
    gauge_height: float,
    flange_back: float,
    radius: float,
    lateral_range: float,
):
    """Load the profiles and build the contact geometry (shared with ``contact-case``)."""
    from tramdyn.contact.geometry import ContactGeometry, GridSetup, TrackSetup, WheelsetSetup
    from tramdyn.profiles.library import load_profile

    wheel_profile = load_profile(wheel, "wheel")
    rail_profile = load_profile(rail, "rail")
    return ContactGeometry.build(
        WheelsetSetup(wheel_profile, flange_back=flange_back, nominal_radius=radius),
        TrackSetup(rail_profile, gauge=gauge, gauge_height=gauge_height, inclination=inclination),
        # both commands evaluate the geometry directly (any yaw): yaw nodes of the tables would
        # only cost build time
        GridSetup(lateral_range=lateral_range, yaw_range=0.0, yaw_steps=1),
    )


def geometry_report(geometry, ymax: float, dy: float, amplitude: float) -> dict:
    """The report as a JSON-ready dict (SI units)."""
    from tramdyn.contact.geometry import equivalent_conicity

    n = int(round(ymax / dy))
    if n < 1 or n > 10000:
        raise InputError("dy", dy, f"between ymax/10000 and ymax ({ymax} m)")
    y = dy * np.arange(-n, n + 1)
    sweep = geometry.sweep(y)
    fine_step = min(dy, 1e-4)
    n_fine = int(np.ceil(amplitude / fine_step)) + 1
    y_fine = fine_step * np.arange(-n_fine, n_fine + 1)
    if y_fine[-1] > geometry.grid.lateral_range + 1e-12:
        raise InputError(
            "conicity amplitude",
            amplitude,
            f"below ymax ({geometry.grid.lateral_range} m) so that Δr is known over ±amplitude",
        )
    fine = geometry.sweep(y_fine)
    conicity = equivalent_conicity(fine.y, fine.delta_r, amplitude)
    onset_left, onset_right = sweep.flange_contact_onset()
    root_left, root_right = sweep.flange_zone_onset()

    def side(values: dict) -> dict:
        return {key: values[key].tolist() for key in sweep.KEYS}

    return {
        "y": sweep.y.tolist(),
        "roll": sweep.roll.tolist(),
        "z": sweep.z.tolist(),
        "delta_r": sweep.delta_r.tolist(),
        "left": side(sweep.left),
        "right": side(sweep.right),
        "equivalent_conicity": {"amplitude": amplitude, "value": conicity},
        "flange_contact_onset": {"left": onset_left, "right": onset_right},
        "flange_zone_onset": {"left": root_left, "right": root_right},
        "table_build_time_s": geometry.build_time_s,
        "_sweep": sweep,
    }


@app.command("contact-geometry")
def contact_geometry(
    wheel: str = WHEEL_OPTION,
    rail: str = RAIL_OPTION,
    inclination: float = INCLINATION_OPTION,
    gauge: float = GAUGE_OPTION,
    gauge_height: float = GAUGE_HEIGHT_OPTION,
    flange_back: float = FLANGE_BACK_OPTION,
    radius: float = RADIUS_OPTION,
    ymax: float = typer.Option(0.012, help="Largest wheelset lateral displacement [m]."),
    dy: float = typer.Option(0.0005, help="Step of the reported lateral displacements [m]."),
    amplitude: float = typer.Option(0.003, help="Amplitude of the equivalent conicity [m]."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object instead."),
    plot: Path | None = typer.Option(None, "--plot", help="Write a PNG of Δr and contact points."),
    overwrite: bool = typer.Option(False, help="Replace an existing --plot file."),
) -> None:
    """Contact geometry of a wheelset on a track: rigid contact, Δr, roll, patches, conicity."""
    if plot is not None:
        check_output_path(plot, "--plot", overwrite, suffix=".png")
    geometry = build_geometry(
        wheel, rail, inclination, gauge, gauge_height, flange_back, radius, ymax
    )
    report = geometry_report(geometry, ymax, dy, amplitude)
    sweep = report.pop("_sweep")
    if plot is not None:
        from tramdyn.contact.plotting import plot_contact_geometry

        plot_contact_geometry(geometry, sweep, plot, title=f"{wheel} on {rail}")
    if as_json:
        print(json.dumps(report))
        return
    _print_table(report, wheel, rail, geometry)


def _print_table(report: dict, wheel: str, rail: str, geometry) -> None:
    from rich.table import Table

    table = Table(title=f"Contact geometry: {wheel} on {rail}", header_style="bold")
    for name in ("y [mm]", "roll [mrad]", "z [mm]", "Δr [mm]"):
        table.add_column(name, justify="right")
    for side in ("L", "R"):
        for name in ("r [mm]", "γ [°]", "rail y [mm]", "wheel y [mm]", "patches"):
            table.add_column(f"{side} {name}", justify="right")
    for i, y in enumerate(report["y"]):
        row = [
            f"{1e3 * y:.1f}",
            f"{1e3 * report['roll'][i]:.3f}",
            f"{1e3 * report['z'][i]:.3f}",
            f"{1e3 * report['delta_r'][i]:.3f}",
        ]
        for side in ("left", "right"):
            s = report[side]
            row += [
                f"{1e3 * s['rolling_radius'][i]:.2f}",
                f"{np.degrees(s['contact_angle'][i]):.2f}",
                f"{1e3 * s['rail_contact_y'][i]:.2f}",
                f"{1e3 * s['wheel_contact_y'][i]:.2f}",
                str(s["n_patches"][i]),
            ]
        table.add_row(*row)
    console.print(table)
    conicity = report["equivalent_conicity"]
    onset = report["flange_contact_onset"]

    def mm(value: float | None) -> str:
        return "beyond ±ymax" if value is None else f"{1e3 * value:.1f} mm"

    console.print(
        f"equivalent conicity at {1e3 * conicity['amplitude']:.1f} mm: {conicity['value']:.4f}\n"
        f"flange contact (contact angle > 45°): left wheel at y = +{mm(onset['left'])}, "
        f"right wheel at y = −{mm(onset['right'])}\n"
        f"jump from the tread to the flange zone: left wheel at y = "
        f"+{mm(report['flange_zone_onset']['left'])}, right wheel at y = "
        f"−{mm(report['flange_zone_onset']['right'])}\n"
        f"set-up: gauge {geometry.track.gauge} m at {geometry.track.gauge_height} m, "
        f"inclination {geometry.track.inclination}, flange back {geometry.wheelset.flange_back} m, "
        f"r0 {geometry.wheelset.nominal_radius} m; "
        f"tables built in {report['table_build_time_s']:.3f} s"
    )
