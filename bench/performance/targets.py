"""Each target of issues 8 and 19 with the measured value and pass / fail."""

from __future__ import annotations

from bench.performance.common import target
from bench.performance.sections import TARGET_ORDER


def section_targets(module, section: dict | None) -> list[dict]:
    """A section's target rows; one 'not measured' row for results in an older format."""
    try:
        return module.targets(section)
    except (KeyError, TypeError, IndexError, ValueError):  # written by an older script
        return [target(module.TITLE, "see issues 8 and 19", "–", None,
                       "results in an older format: measure this section again")]


def targets(report: dict) -> list[dict]:
    """The targets table's rows (``pass`` None: not measured). The real-time and accuracy
    targets are issue 19's (they replace issue 8's 5x, 50x and 1 %)."""
    sections = report.get("sections", {})
    return [row for module in TARGET_ORDER
            for row in section_targets(module, sections.get(module.NAME))]


def verdict(passed: bool | None) -> str:
    return {True: "pass", False: "**fail**", None: "not measured"}[passed]
