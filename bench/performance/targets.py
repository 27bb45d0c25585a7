"""Each target of issues 8 and 19 with the measured value and pass / fail."""

from __future__ import annotations

from bench.performance.sections import TARGET_ORDER


def targets(report: dict) -> list[dict]:
    """The targets table's rows (``pass`` None: not measured). The real-time and accuracy
    targets are issue 19's (they replace issue 8's 5x, 50x and 1 %)."""
    sections = report.get("sections", {})
    return [row for module in TARGET_ORDER for row in module.targets(sections.get(module.NAME))]


def verdict(passed: bool | None) -> str:
    return {True: "pass", False: "**fail**", None: "not measured"}[passed]
