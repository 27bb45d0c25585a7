"""CLI command ``reproduce``: the paper's figures, run files and a summary of its numbers."""

from __future__ import annotations

from pathlib import Path

import typer

from tramdyn.cli._app import app
from tramdyn.cli._common import console


@app.command("reproduce")
def reproduce_command(
    names: list[str] = typer.Argument(
        None, help="Figures: fig2 fig3 fig4 fig5 fig8 ... fig13, or all (the default)."
    ),
    out: Path = typer.Option(Path("reproduction"), "--out", help="Output folder."),
    jobs: int = typer.Option(None, "--jobs", help="Parallel runs (default: all cores)."),
    force: bool = typer.Option(False, "--force", help="Re-run even runs that are up to date."),
    progress: bool = typer.Option(True, "--progress/--no-progress", help="Show a progress bar."),
    seeds: str = typer.Option(
        "10",
        "--seeds",
        help="Irregularity seeds of the ensembles: N (1..N), A-B, or a comma list "
        "(default 10: seeds 1-10).",
    ),
) -> None:
    """Reproduce Barbera et al. (2014): runs, figures laid out like the paper's, summary."""
    from tramdyn.analysis.ensemble import parse_seeds, seeds_text
    from tramdyn.analysis.reproduce import figure_names, reproduce, runs_for
    from tramdyn.errors import ComputationError

    seed_list = parse_seeds(seeds, "--seeds")
    chosen = figure_names(names)
    total = len(runs_for(chosen, seed_list))
    console.print(
        f"reproducing {', '.join(chosen)}: {total} runs into {out} "
        f"(irregular-track runs over seeds {seeds_text(seed_list)})"
    )

    def report(outcome, done, total_runs, advance=None) -> None:
        state = "up to date, skipped" if outcome.skipped else f"{outcome.seconds:.1f} s"
        flag = "" if outcome.status == "ok" else f" — status {outcome.status}"
        console.print(f"  [{done}/{total_runs}] {outcome.name}: {state}{flag}")
        if advance is not None:
            advance()

    if progress:
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
        )

        with Progress(
            TextColumn("runs"),
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            console=console,
            transient=True,
        ) as bar:
            task = bar.add_task("runs", total=total)
            result = reproduce(
                chosen,
                out,
                jobs,
                force=force,
                on_run=lambda o, d, t: report(o, d, t, lambda: bar.advance(task)),
                seeds=seed_list,
            )
    else:
        result = reproduce(chosen, out, jobs, force=force, on_run=report, seeds=seed_list)
    for path in result.figure_files:
        console.print(f"figure {path}")
    for path in result.summary_files:
        console.print(f"summary {path}")
    ran = sum(not r.skipped for r in result.runs)
    console.print(
        f"{ran} runs made, {len(result.runs) - ran} up to date; total {result.seconds:.1f} s"
    )
    failed = [r.name for r in result.runs if r.status != "ok"]
    if failed:
        raise ComputationError(f"runs did not finish: {', '.join(failed)} (files kept in {out})")
