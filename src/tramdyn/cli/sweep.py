"""CLI commands ``sweep`` (a study on Dask) and ``tune-edcs`` (EDCS threshold margins)."""

from __future__ import annotations

from pathlib import Path

import typer

from tramdyn.cli._app import app
from tramdyn.cli._common import console
from tramdyn.errors import ComputationError


@app.command("sweep")
def sweep_command(
    study: str = typer.Argument(..., help="Study YAML file or study preset name."),
    out: Path = typer.Option(..., "--out", help="Output folder (results.parquet, runs/*.nc)."),
    scheduler: str | None = typer.Option(
        None, "--scheduler", help="Dask scheduler address tcp://HOST:PORT (default: local cluster)."
    ),
    workers: int = typer.Option(2, "--workers", help="Worker processes of the local cluster."),
    threads_per_worker: int = typer.Option(
        1, "--threads-per-worker", help="Threads per local worker."
    ),
    retry_failed: bool = typer.Option(False, "--retry-failed", help="Run failed cases again."),
    force: bool = typer.Option(
        False, "--force", help="Run a changed study into a folder that holds another one."
    ),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
) -> None:
    """Run every case of a parameter study on Dask; re-running resumes where it stopped."""
    from tramdyn.sweep.run import run_study
    from tramdyn.sweep.study import load_study

    definition = load_study(study)
    summary = run_study(
        definition,
        out,
        scheduler=scheduler,
        workers=workers,
        threads_per_worker=threads_per_worker,
        retry_failed=retry_failed,
        force=force,
        progress=progress,
    )
    console.print(
        f"{definition.name}: {summary.total} cases, {summary.computed} run now "
        f"({summary.failed} failed), {summary.skipped} already done "
        f"({summary.failed_in_table} failed in the table); "
        f"{summary.wall_time_s:.1f} s; table {summary.table}"
    )
    if definition.conclusions:
        from tramdyn.sweep.conclusions import CONCLUSIONS, evaluate, shares, write_conclusions
        from tramdyn.sweep.run import read_results

        records = evaluate(definition, read_results(out))
        paths = write_conclusions(definition, out, records)
        for name, (held, decided) in shares(records).items():
            console.print(f"{name} holds at {held} of {decided} points: {CONCLUSIONS[name]}")
        console.print("conclusions: " + ", ".join(str(p) for p in paths))
    if summary.failed_in_table:
        raise ComputationError(
            f"{summary.failed_in_table} case(s) failed (see the error column of {summary.table}; "
            "--retry-failed runs them again)"
        )


@app.command("tune-edcs")
def tune_edcs_command(
    study: str = typer.Argument(..., help="Study YAML file or preset (sensitivity-entrance, ...)."),
    out: Path = typer.Option(..., "--out", help="Output folder of the study runs (resumable)."),
    plot: Path | None = typer.Option(None, "--plot", help="Write the margins figure (PNG)."),
    scheduler: str | None = typer.Option(
        None, "--scheduler", help="Dask scheduler address tcp://HOST:PORT (default: local cluster)."
    ),
    workers: int = typer.Option(2, "--workers", help="Worker processes of the local cluster."),
    threads_per_worker: int = typer.Option(
        1, "--threads-per-worker", help="Threads per local worker."
    ),
    force: bool = typer.Option(
        False, "--force", help="Run a changed study into a folder that holds another one."
    ),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
) -> None:
    """Admissible EDCS thresholds from the worst cases of a study (paper, section 4.3)."""
    from tramdyn.errors import InputError
    from tramdyn.sweep.study import load_study
    from tramdyn.sweep.tune import (
        PAPER_SPEED_THRESHOLD,
        PAPER_TORQUE_THRESHOLD,
        plot_tuning,
        tune_edcs,
    )

    if plot is not None and plot.suffix.lower() != ".png":
        raise InputError("--plot", str(plot), "a file name ending in .png")
    tuning = tune_edcs(
        load_study(study), out, scheduler=scheduler, workers=workers,
        threads_per_worker=threads_per_worker, force=force, progress=progress,
    )
    for label, interval, paper, unit in (
        ("torque threshold (switch off)", tuning.torque, PAPER_TORQUE_THRESHOLD, "N m"),
        ("speed threshold (switch on)", tuning.speed, PAPER_SPEED_THRESHOLD, "rad/s"),
    ):
        if not interval.bounded:
            console.print(f"{label}: no case of this study bounds it")
            continue
        verdict = "contains" if interval.contains(paper) else "does NOT contain"
        state = "admissible" if interval.admissible else "EMPTY (no threshold fits every case)"
        console.print(
            f"{label}: ({interval.low:.4g}, {interval.high:.4g}) {unit}, {state}; "
            f"lower bound from case {interval.low_case}, upper from case {interval.high_case}; "
            f"{verdict} the paper's {paper:g} {unit}"
        )
    if len(tuning.by_bogie) > 1:  # which bogie sets each bound
        for bogie, one in tuning.by_bogie.items():
            parts = [
                f"{name} ({interval.low:.4g}, {interval.high:.4g}) {unit}"
                for name, interval, unit in (("torque", one.torque, "N m"),
                                             ("speed", one.speed, "rad/s"))
                if interval.bounded
            ]
            if parts:
                console.print(f"  {bogie} alone: " + ", ".join(parts))
    peak_case, peak = tuning.tangent_peak
    if peak_case is not None:
        console.print(
            f"largest instantaneous tangent torque difference: {peak:.4g} N m (case {peak_case}); "
            "a threshold above it keeps a margin against single excursions"
        )
    console.print(f"{tuning.n_rows} cases used; table {Path(out) / 'results.parquet'}")
    if plot is not None:
        plot_tuning(tuning, plot)
        console.print(f"figure {plot}")
