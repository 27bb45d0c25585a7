"""CLI command ``report``: the report page and segment table of a run's results."""

from __future__ import annotations

from pathlib import Path

import typer

from tramdyn.cli._app import app
from tramdyn.cli._common import console
from tramdyn.errors import InputError

_ALLOWED_RUN = "a results file written by tramdyn run --out (NetCDF, .nc)"


@app.command("report")
def report_command(
    run: Path = typer.Argument(..., help="Results of tramdyn run (NetCDF, .nc)."),
    out: Path = typer.Option(..., "--out", help="Folder to write report.html, its figures "
                             "and segments.csv into (created; must not exist yet)."),
    overwrite: bool = typer.Option(False, help="Replace an existing --out folder."),
) -> None:
    """Report of a run: report.html (what ran, route map, forces, Y/Q, speed, EDCS events,
    per-segment table; figures as PNG next to it) and segments.csv (one row per segment)."""
    if not run.is_file():
        raise InputError("RUN", str(run), _ALLOWED_RUN + " that exists")
    if out.exists() and not out.is_dir():
        raise InputError("--out", str(out), "a folder, not a file")
    if out.exists() and any(out.iterdir()) and not overwrite:
        raise InputError("--out", str(out), "a folder that does not exist yet or is empty "
                         "(or add --overwrite)")
    data = _open(run)
    from tramdyn.analysis.report import REPORT_FILE, check_results, status
    from tramdyn.analysis.report_page import write_report
    from tramdyn.io import atomic_directory

    with data:
        check_results(data, "RUN", run)
        data.load()
        with atomic_directory(out, overwrite=True) as tmp:
            written = write_report(data, tmp, source=str(run))
        console.print(
            f"wrote {out / REPORT_FILE} and {len(written) - 1} more files in {out} "
            f"(run status {status(data)})"
        )


def _open(path: Path):
    import xarray as xr

    try:
        return xr.open_dataset(path, engine="h5netcdf")
    except Exception as exc:  # not NetCDF-4 / HDF5, truncated, ...
        raise InputError("RUN", f"{path} (unreadable: {type(exc).__name__})",
                         _ALLOWED_RUN) from None
