"""CLI command ``docs``: regenerate every generated page and figure of a source checkout."""

from __future__ import annotations

from pathlib import Path

import typer

from tramdyn.cli._app import app
from tramdyn.cli._common import console


@app.command("docs")
def docs_command(
    only: list[str] = typer.Argument(
        None, help="Generators to run (default: all; `--list` names them)."
    ),
    inputs: list[str] = typer.Option(
        [], "--input", help="NAME=DIR: the input folder of a generator that needs one."
    ),
    jobs: int = typer.Option(None, "--jobs", help="Parallel runs of the reproduction."),
    list_only: bool = typer.Option(False, "--list", help="List the generators and stop."),
) -> None:
    """Regenerate the docs: validation pages and figures, the README's figures and headline
    block from the reproduction (tramdyn.docs)."""
    from tramdyn import docs
    from tramdyn.errors import InputError

    if list_only:
        for generator in docs.GENERATORS:
            needs = f" (needs --input {generator.name}=DIR)" if generator.needs else ""
            console.print(f"{generator.name:18s} {generator.what}{needs}")
        return
    folders = {}
    for item in inputs:
        name, sep, folder = item.partition("=")
        if not sep:
            raise InputError("--input", item, "NAME=DIR")
        folders[name] = Path(folder).resolve()
    outcome = docs.regenerate(docs.find_checkout(), only or None, folders, jobs,
                              echo=console.print)
    failed = [name for name, state in outcome.items() if state.startswith("failed")]
    if failed:
        console.print(f"failed: {', '.join(failed)}")
        raise typer.Exit(1)
