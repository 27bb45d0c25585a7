"""A study's cases: one run each, its id a stable hash of its base and overrides.

Apart from :mod:`tramdyn.sweep.study` so that the study's loader and the conclusion studies
(:mod:`tramdyn.sweep.conclusions`), which the loader expands, both build cases without
importing each other.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Case:
    """One run of a study: its id and the dotted-key overrides applied to the base scenario."""

    case_id: str
    overrides: dict[str, Any]
    #: the scenario this case starts from (None: the study's ``base``)
    base: str | None = None
    #: conclusion studies: the factor point (its id) and the reproduction run this case is
    point: str | None = None
    run: str | None = None

    def set_args(self) -> list[str]:
        """The overrides as ``--set`` items (values as JSON, which YAML reads back unchanged)."""
        return [f"{key}={json.dumps(value)}" for key, value in self.overrides.items()]


def case_hash(base: str, overrides: dict[str, Any]) -> str:
    """Stable id of a case: 12 hex digits of SHA-256 of the base and the sorted overrides."""
    return _hash({"base": base, "overrides": overrides})[:12]


def _hash(data: Any) -> str:
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
