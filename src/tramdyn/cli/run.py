"""CLI command ``run``: one scenario, NetCDF results and a short summary."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import typer

from tramdyn.cli._app import app
from tramdyn.cli._common import check_output_path, console
from tramdyn.errors import ComputationError, InputError
from tramdyn.io import partial_path


@app.command("run")
def run_command(
    scenario: str = typer.Argument(..., help="Preset name (tangent, curve, ...) or YAML file."),
    set_: list[str] = typer.Option(
        [], "--set", help="Override a scenario key: dotted.key=value (value parsed as YAML)."
    ),
    out: Path | None = typer.Option(None, "--out", help="Write the results (NetCDF, .nc)."),
    overwrite: bool = typer.Option(False, help="Replace an existing --out file."),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
) -> None:
    """Run a scenario: tram dynamics in the time domain, results as NetCDF."""
    from tramdyn.scenarios.build import build_simulation
    from tramdyn.scenarios.schema import load_scenario

    if out is not None:
        check_output_path(out, "--out", overwrite, suffix=".nc")
        partial = partial_path(out)
        if partial.exists() and not overwrite:
            raise InputError(
                "--out", str(out),
                f"a name no other run is writing ({partial} exists: remove it if that run was "
                "killed, or add --overwrite)",
            )
    spec = load_scenario(scenario, set_)
    simulation = build_simulation(spec)
    # with --out the results stream to the file while the run goes on (memory bounded)
    if progress:
        from rich.progress import BarColumn, Progress, TextColumn, TimeRemainingColumn

        with Progress(
            TextColumn(f"{spec.name}"),
            BarColumn(),
            TextColumn("{task.fields[t]:.2f} s"),
            TimeRemainingColumn(),
            console=console,
            transient=True,
        ) as bar:
            task = bar.add_task("run", total=spec.duration, t=0.0)
            data = simulation.run(lambda t, total: bar.update(task, completed=t, t=t), out=out)
    else:
        data = simulation.run(out=out)
    with data:
        _summary(data, spec, out)
        status = data.attrs["status"]
    if status != "ok":
        raise ComputationError(
            f"run {status} (results so far kept{' in ' + str(out) if out else ''})"
        )


def _summary(data, spec, out) -> None:
    wall = data.attrs["wall_time_s"]
    simulated = float(data["time"].values[-1]) if data.sizes["time"] else 0.0
    energy = bogie_energy_text(data)
    peaks = np.abs(data["lateral_force"]).max("time")
    first_bogie = [w for w in data["wheel"].values if str(w).startswith("B1")]
    console.print(
        f"{spec.name}: {data.attrs['vehicle']} ({data.attrs['load']}), {spec.drive.mode}, "
        f"{spec.speed * 3.6:.1f} km/h, {simulated:.2f} s simulated — status {data.attrs['status']}"
    )
    console.print(f"frictional energy per bogie: {energy}")
    if "electrical_energy" in data:  # hub motors
        console.print(f"electrical energy per bogie: {bogie_energy_text(data, 'electrical_energy')}"
                      f"; copper losses {bogie_energy_text(data, 'copper_loss_energy')}")
    console.print(
        "peak |lateral force| B1: "
        + ", ".join(f"{w} {1e-3 * float(peaks.sel(wheel=w)):.1f} kN" for w in first_bogie)
    )
    rate = simulated / wall if wall > 0 else float("inf")
    console.print(
        f"wall time {wall:.2f} s ({rate:.1f} simulated s per wall s; compile/load "
        f"{data.attrs['compile_time_s']:.1f} s, set-up {data.attrs['setup_time_s']:.1f} s apart), "
        + _steps_text(data.attrs)
        + (f"; results in {out}" if out else "")
    )


def _steps_text(attrs) -> str:
    step_ms = 1e3 * attrs["time_step_s"]
    if "adaptive" in str(attrs.get("integrator", "")):
        return (f"{attrs['n_steps']} steps of {step_ms:.3f} ms on average "
                f"({1e3 * attrs['min_step_s']:.2g}-{1e3 * attrs['max_step_s']:.2g} ms, "
                f"{attrs['n_rejected']} rejected)")
    return f"{attrs['n_steps']} steps of {step_ms:.3f} ms"


def bogie_energy_text(data, variable: str = "frictional_energy") -> str:
    from tramdyn.sim.results import bogie_energy

    return ", ".join(f"{b} {1e-3 * e:.2f} kJ" for b, e in bogie_energy(data, variable).items())
