"""Finding the packaged parameter sets and reading a set's YAML file (vehicle and drive loaders).

Errors are one :class:`~tramdyn.errors.InputError` line whose field is ``what`` (``vehicle
file``, ``drive file``): the file is missing, unreadable, not YAML (with the line and column of
the problem) or not a mapping.
"""

from __future__ import annotations

from collections.abc import Callable
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from tramdyn.errors import InputError

#: the endings of a parameter file
YAML_SUFFIXES = (".yaml", ".yml")


def packaged_folder():
    """The folder of the packaged sets (``tramdyn/params``), as an importlib resource."""
    return resources.files("tramdyn") / "params"


def packaged_names(accept: Callable[[str], bool], first: str) -> list[str]:
    """Stems of the packaged YAML files whose name ``accept`` takes, sorted, ``first`` first."""
    names = sorted(
        Path(entry.name).stem
        for entry in packaged_folder().iterdir()
        if entry.name.endswith(YAML_SUFFIXES) and accept(entry.name)
    )
    return sorted(names, key=lambda n: n != first)


def packaged_text(name: str) -> str:
    """The text of the packaged set ``name`` (a stem of :func:`packaged_names`)."""
    entry = next(
        e for e in packaged_folder().iterdir() if e.name in (name + s for s in YAML_SUFFIXES)
    )
    return entry.read_text(encoding="utf-8")


def read_text(path: Path, spec: str, what: str) -> str:
    """The text of the parameter file at ``path`` (``spec``: as the user wrote it)."""
    if not path.is_file():
        raise InputError(what, spec, "an existing file")
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(what, spec, f"a readable UTF-8 text file ({exc})") from None


def safe_load(text: str) -> Any:
    """``yaml.safe_load`` with libyaml's C parser where PyYAML has it (the parameter files took
    0.09 s of every start with the Python one, 0.01 s with it); a document it rejects is parsed
    again by the Python parser, so that the error, and its message, are the same as without."""
    loader = getattr(yaml, "CSafeLoader", None)
    if loader is not None:
        try:
            return yaml.load(text, Loader=loader)  # noqa: S506 (a safe loader)
        except yaml.YAMLError:
            pass
    return yaml.safe_load(text)


def yaml_mapping(text: str, origin: str, what: str) -> dict[str, Any]:
    """The mapping a parameter file holds (``origin`` names the file in errors)."""
    try:
        data = safe_load(text)
    except yaml.YAMLError as exc:
        raise InputError(what, origin, f"valid YAML ({_yaml_problem(exc)})") from None
    if not isinstance(data, dict):
        raise InputError(
            what, origin,
            f"a YAML mapping of parameter names to values (it holds {_kind(data)})",
        )
    return data


def _yaml_problem(exc: yaml.YAMLError) -> str:
    problem = getattr(exc, "problem", None) or str(exc)
    mark = getattr(exc, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    return " ".join(problem.split()) + where


def _kind(data: object) -> str:
    if data is None:
        return "nothing"
    return {list: "a list", str: "a text"}.get(type(data), f"a {type(data).__name__}")
