"""CLI command ``contact-case``: the quasi-static contact case of a solid wheelset."""

from __future__ import annotations

import json

import numpy as np
import typer

from tramdyn.cli._app import app
from tramdyn.cli._common import console
from tramdyn.cli.geometry import (
    FLANGE_BACK_OPTION,
    GAUGE_HEIGHT_OPTION,
    GAUGE_OPTION,
    INCLINATION_OPTION,
    RADIUS_OPTION,
    RAIL_OPTION,
    WHEEL_OPTION,
    build_geometry,
)


@app.command("contact-case")
def contact_case_command(
    wheel: str = WHEEL_OPTION,
    rail: str = RAIL_OPTION,
    inclination: float = INCLINATION_OPTION,
    gauge: float = GAUGE_OPTION,
    gauge_height: float = GAUGE_HEIGHT_OPTION,
    flange_back: float = FLANGE_BACK_OPTION,
    radius: float = RADIUS_OPTION,
    ymax: float = typer.Option(0.012, help="Lateral range of the geometry tables [m]."),
    y: float = typer.Option(..., "--y", help="Wheelset lateral shift [m] (+ left)."),
    yaw: float = typer.Option(..., "--yaw", help="Wheelset yaw [rad] (+ nose to the left)."),
    wheel_load: float = typer.Option(..., help="Vertical load on each wheel [N]."),
    speed: float = typer.Option(..., help="Forward speed [m/s]."),
    omega: float | None = typer.Option(
        None, help="Wheel spin [rad/s]; default: free rolling (no net rolling moment)."
    ),
    mu: float = typer.Option(0.3, help="Friction coefficient."),
    poisson: float = typer.Option(0.28, help="Poisson's ratio."),
    shear_modulus: float = typer.Option(82e9, help="Shear modulus [Pa]."),
    creep_law: str = typer.Option("she", help="Creep law: she (Shen-Hedrick-Elkins) or fastsim."),
    as_json: bool = typer.Option(False, "--json", help="Print one JSON object instead."),
) -> None:
    """Normal and creep forces of a solid wheelset at a lateral shift and yaw angle."""
    from tramdyn.contact.quasistatic import ContactMaterial, contact_case

    # validate the cheap values before the tables are built
    material = ContactMaterial(
        shear_modulus=shear_modulus, poisson=poisson, friction=mu, creep_law=creep_law.lower()
    )
    geometry = build_geometry(
        wheel, rail, inclination, gauge, gauge_height, flange_back, radius, ymax
    )
    result = contact_case(geometry, y, yaw, wheel_load, speed, omega, material)
    data = result.to_dict()
    if as_json:
        print(json.dumps(data))
        return
    from rich.table import Table

    console.print(
        f"wheelset y = {1e3 * y:.2f} mm, yaw = {1e3 * yaw:.2f} mrad: roll {1e3 * result.roll:.4f} "
        f"mrad, z {1e3 * result.z:.4f} mm, spin {result.omega:.5f} rad/s "
        f"({'free rolling' if omega is None else 'imposed'})"
    )
    table = Table(header_style="bold")
    for name in (
        "wheel",
        "patch",
        "N [N]",
        "Fx [N]",
        "Fy [N]",
        "Fz [N]",
        "γ [°]",
        "rail y [mm]",
        "a [mm]",
        "b [mm]",
        "ξ",
        "η",
        "φ [1/m]",
        "P [W]",
    ):
        table.add_column(name, justify="right")
    for side in ("left", "right"):
        wheel_data = data[side]
        for patch in wheel_data["patches"]:
            table.add_row(
                side,
                patch["part"],
                f"{patch['normal_force']:.0f}",
                f"{patch['fx']:.0f}",
                f"{patch['fy']:.0f}",
                f"{patch['fz']:.0f}",
                f"{np.degrees(patch['contact_angle']):.2f}",
                f"{1e3 * patch['rail_contact_y']:.2f}",
                f"{1e3 * patch['a']:.2f}",
                f"{1e3 * patch['b']:.2f}",
                f"{patch['creepage_longitudinal']:.2e}",
                f"{patch['creepage_lateral']:.2e}",
                f"{patch['spin']:.3f}",
                f"{patch['frictional_power']:.2f}",
            )
        total = wheel_data["total"]
        table.add_row(
            side,
            "total",
            "",
            f"{total['fx']:.0f}",
            f"{total['fy']:.0f}",
            f"{total['fz']:.0f}",
            *([""] * 8),
        )
    console.print(table)
