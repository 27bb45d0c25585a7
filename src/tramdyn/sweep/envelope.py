"""The EDCS envelope's pass table (issue 18): per case and bogie, over the seeds.

Reads the rows of a study that computed the ``edcs_timing`` metric
(``docs/studies/edcs-envelope.yaml``) and groups them by case: every override of a row except
its irregularity seed (and its duration, which follows the speed). For each case and bogie:
how many seeds ran, how many passed the targets of :func:`tramdyn.sweep.metrics.edcs_timing`,
the worst (largest) 'off' delay after the trailing axle's entry and 'on' delay after its exit
over the seeds, and the events on tangent track. ``python -m tramdyn.sweep.envelope DIR``
prints the markdown table of a study's output folder.
"""

from __future__ import annotations

import math
import sys
from typing import Any

#: override columns that do not make a different case
NOT_A_FACTOR = ("track.irregularity.seed", "duration")


def _is_override(key: str) -> bool:
    """Override columns are the scenario's dotted keys and its top-level fields; metric
    columns have no dot (``edcs_pass_B1``)."""
    from tramdyn.scenarios.schema import Scenario

    if key in NOT_A_FACTOR:
        return False
    return "." in key or key in Scenario.model_fields


def case_label(row: dict[str, Any], omit: frozenset[str] = frozenset()) -> str:
    """The case's overrides (without seed, duration and the keys ``omit``) as ``key=value``
    text, sorted."""
    parts = [f"{k}={row[k]}" for k in sorted(row)
             if _is_override(k) and k not in omit and row[k] is not None]
    return ", ".join(parts) or "(the base scenario)"


def _constant_keys(rows: list[dict[str, Any]]) -> frozenset[str]:
    """Override keys with one value in every row (the study's ``set``): left out of labels."""
    if len(rows) < 2:
        return frozenset()
    keys = {k for r in rows for k in r if _is_override(k)}
    return frozenset(k for k in keys if len({str(r.get(k)) for r in rows}) == 1)


def bogies_of(rows: list[dict[str, Any]]) -> list[str]:
    names = {k[len("edcs_pass_"):] for r in rows for k in r if k.startswith("edcs_pass_")}
    return sorted(names, key=lambda name: (len(name), name))


def envelope_table(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """One entry per case (in the rows' order of first appearance) and bogie: ``case``,
    ``bogie``, ``seeds`` (rows that ran ok), ``passed``, ``strict`` (passes of the strict
    reading: one pair per reverse curve), ``failed_runs`` (rows that did not
    run), ``off_worst`` and ``on_worst`` [s] (NaN when some seed had no such event),
    ``tangent_events``."""
    cases: dict[str, list[dict[str, Any]]] = {}
    constant = _constant_keys(rows)
    for row in rows:
        cases.setdefault(case_label(row, constant), []).append(row)
    bogies = bogies_of(rows)
    table = []
    for label, members in cases.items():
        ok = [r for r in members if r.get("status") == "ok"]
        for bogie in bogies:
            offs = [float(r.get(f"edcs_off_after_entry_{bogie}", math.nan)) for r in ok]
            ons = [float(r.get(f"edcs_on_after_exit_{bogie}", math.nan)) for r in ok]
            table.append({
                "case": label,
                "bogie": bogie,
                "seeds": len(ok),
                "passed": sum(1 for r in ok if r.get(f"edcs_pass_{bogie}") == 1.0),
                "strict": sum(1 for r in ok if r.get(f"edcs_strict_pass_{bogie}") == 1.0),
                "failed_runs": len(members) - len(ok),
                "off_worst": _worst(offs),
                "on_worst": _worst(ons),
                "tangent_events": sum(float(r.get(f"edcs_tangent_events_{bogie}", 0.0))
                                      for r in ok),
            })
    return table


def _worst(values: list[float]) -> float:
    if not values or any(math.isnan(v) for v in values):
        return math.nan
    return max(values)


def _seconds(value: float) -> str:
    return "–" if math.isnan(value) else f"{value:.2f}"


def envelope_markdown(rows: list[dict[str, Any]]) -> str:
    """The pass table as markdown: one line per case, per bogie 'passed/seeds (off, on)', with
    the strict passes in brackets where they differ."""
    table = envelope_table(rows)
    bogies = bogies_of(rows)
    by_case: dict[str, dict[str, dict]] = {}
    for entry in table:
        by_case.setdefault(entry["case"], {})[entry["bogie"]] = entry
    header = "| case | " + " | ".join(f"{b}: pass (off, on) [s]" for b in bogies) + " |"
    lines = [header, "|---|" + "---|" * len(bogies)]
    total = passed = strict_passed = 0
    for label, entries in by_case.items():
        cells = []
        for bogie in bogies:
            e = entries[bogie]
            total += e["seeds"] + e["failed_runs"]
            passed += e["passed"]
            strict_passed += e["strict"]
            note = f", {e['failed_runs']} not run" if e["failed_runs"] else ""
            note += f", {e['tangent_events']:g} on tangent" if e["tangent_events"] else ""
            strict = f" [strict {e['strict']}]" if e["strict"] != e["passed"] else ""
            cells.append(f"{e['passed']}/{e['seeds']}{strict} ({_seconds(e['off_worst'])}, "
                         f"{_seconds(e['on_worst'])}){note}")
        lines.append(f"| {label} | " + " | ".join(cells) + " |")
    share = 100.0 * passed / total if total else math.nan
    lines.append("")
    strict_share = 100.0 * strict_passed / total if total else math.nan
    lines.append(f"{passed} of {total} case-bogie-seed runs pass ({share:.1f} %); "
                 f"{strict_passed} ({strict_share:.1f} %) in the strict reading (one off/on pair "
                 "per reverse curve).")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    from tramdyn.sweep.run import read_results

    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python -m tramdyn.sweep.envelope STUDY_OUTPUT_DIR", file=sys.stderr)
        return 2
    print(envelope_markdown(read_results(args[0])), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
