"""The report page of a run: ``report.html`` with its figures and ``segments.csv``.

:func:`write_report` puts together the numbers of :mod:`tramdyn.analysis.report` (the segment
table and the totals) and the figures of :mod:`tramdyn.analysis.report_figures`; the page is
one self-contained HTML file that shows the PNG files next to it.
"""

from __future__ import annotations

import html
import math
import string
from pathlib import Path

import numpy as np

from tramdyn.analysis import report_figures
from tramdyn.analysis.report import (
    REPORT_FILE,
    SEGMENTS_FILE,
    SegmentTable,
    check_results,
    config,
    run_totals,
    segment_table,
    status,
    write_segments_csv,
)

#: The figures of the page: (file, caption).
FIGURES = (
    ("route_map.png", "Plan view of the route, coloured by the frictional power of the wheels "
                      "passing each point"),
    ("forces.png", "Lateral and vertical wheel–rail forces of the leading bogie"),
    ("yq.png", "Y/Q: the largest of each bogie's wheels"),
    ("speed.png", "Speed against position and time"),
    ("edcs.png", "Electric-shaft authority and EDCS events per bogie"),
)


def write_report(data, out_dir: str | Path, source: str = "") -> list[Path]:
    """Write the report's files into the folder ``out_dir`` (which must exist): the figures,
    ``segments.csv`` and ``report.html``. Returns the paths written."""
    out_dir = Path(out_dir)
    check_results(data)
    table = segment_table(data)
    totals = run_totals(data, table)
    written = [write_segments_csv(table, out_dir / SEGMENTS_FILE)]
    drawers = {
        "route_map.png": report_figures.route_map,
        "forces.png": report_figures.forces,
        "yq.png": report_figures.derailment_quotient,
        "speed.png": report_figures.speed,
        "edcs.png": report_figures.edcs,
    }
    for name, _caption in FIGURES:
        written.append(drawers[name](data, table, out_dir / name))
    page = report_html(data, table, totals, source)
    path = out_dir / REPORT_FILE
    path.write_text(page, encoding="utf-8")
    written.append(path)
    return written


def _e(value) -> str:
    return html.escape(str(value))


def _kj(value) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    return f"{1e-3 * value:.2f}"


def _num(value, digits: int = 2) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    return f"{value:.{digits}f}"


def what_ran(data) -> list[tuple[str, str]]:
    """(label, text) rows describing the run, for the page's first table."""
    scenario = config(data)
    drive = scenario.get("drive") or {}
    track = scenario.get("track") or {}
    t = np.asarray(data["time"].values, dtype=float)
    t = t[np.isfinite(t)]
    simulated = float(t[-1] - t[0]) if t.size else 0.0
    if track.get("route") is not None:
        route = track["route"]
        geometry = (f"route CSV {route}" if isinstance(route, str)
                    else f"route of {len(route)} items")
    elif track.get("polyline") is not None:
        geometry = f"polyline {track['polyline']}"
    elif track.get("curve"):
        curve = track["curve"]
        geometry = (f"one curve: R {curve.get('radius')} m, {curve.get('length')} m "
                    f"{curve.get('direction', '')}, transition {curve.get('transition', 0)} m, "
                    f"cant {curve.get('cant', 0)} m, after {track.get('approach')} m")
    else:
        geometry = "tangent"
    if "route_start_m" in data.attrs:
        geometry += (f"; s {data.attrs['route_start_m']:.0f}–{data.attrs['route_end_m']:.0f} m "
                     f"({data.attrs.get('route_source', '')})")
    irregularity = track.get("irregularity") or {}
    level = irregularity.get("level", "none")
    irregularity_text = "none (smooth track)" if level == "none" else (
        f"ERRI B176 {level}, seed {irregularity.get('seed')}, band {irregularity.get('band')} m")
    if drive.get("speed_profile"):
        profile = drive["speed_profile"]
        driving = (f"speed profile: {len(profile.get('limits', []))} limits, "
                   f"{len(profile.get('stops', []))} stops, acceleration "
                   f"{profile.get('acceleration')} m/s², deceleration "
                   f"{profile.get('deceleration')} m/s²")
    else:
        driving = f"start speed {3.6 * float(scenario.get('speed', 0.0)):.1f} km/h"
    rows = [
        ("scenario", f"{data.attrs.get('scenario', '?')} — {scenario.get('description', '')}"),
        ("vehicle", f"{data.attrs.get('vehicle', '?')} ({data.attrs.get('load', '?')}), "
                    f"bogies {', '.join(str(b) for b in data['bogie'].values)}"),
        ("drive mode", str(drive.get("mode", "?"))),
        ("driver", driving),
        ("track", geometry),
        ("irregularity", irregularity_text),
        ("contact", f"creep law {(scenario.get('contact') or {}).get('creep_law', '?')}"),
        ("simulated", f"{simulated:.2f} s of {float(scenario.get('duration', 0.0)):.2f} s "
                      f"asked; ended by {data.attrs.get('run_end', '?')}"),
        ("solver", f"{data.attrs.get('integrator', '?')}, {data.attrs.get('n_steps', '?')} "
                   f"steps, output {float(data.attrs.get('output_rate_hz', math.nan)):g} Hz, "
                   f"wall time {float(data.attrs.get('wall_time_s', math.nan)):.1f} s"),
        ("tramdyn", str(data.attrs.get("tramdyn_version", "?"))),
    ]
    return rows


_PAGE = string.Template("""<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>tramdyn report: $title</title>
<style>
body { font-family: sans-serif; margin: 1.5em auto; padding: 0 1em; max-width: 1100px;
       color: #222; }
h1 { font-size: 1.5em; margin-bottom: 0.2em; }
h2 { font-size: 1.15em; margin-top: 1.6em; border-bottom: 1px solid #ccc; }
.status { padding: 0.6em 1em; font-size: 1.2em; font-weight: bold; border-radius: 4px; }
.status.ok { background: #dff3df; border: 2px solid #3a8a3a; }
.status.failed { background: #fbdcdc; border: 3px solid #c00; color: #900; }
table { border-collapse: collapse; font-size: 0.85em; }
td, th { border: 1px solid #ccc; padding: 2px 6px; text-align: right; }
th { background: #f2f2f2; }
td.l, th.l { text-align: left; }
table.about td { text-align: left; }
figure { margin: 1em 0; }
figure img { width: 100%; max-width: 960px; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #555; }
.note { font-size: 0.85em; color: #555; }
</style>
</head>
<body data-figures="pending">
<h1>tramdyn report: $title</h1>
<p class="note">$source</p>
<div class="status $status_class" id="status">run status: $status</div>
$status_note
<h2>What ran</h2>
<table class="about">
$about
</table>
<h2>Totals per bogie</h2>
<table>
$totals
</table>
<p class="note">Energies integrated over the output samples (trapezoidal rule), each wheel's
sample booked to the segment under its axle; "off the segments": axles before the route's
start or beyond its end. "solver" is the run's own integral of the frictional power, for
comparison. Per km: over the distance the bogie ran on the segments.</p>
<h2>Figures</h2>
$figures
<h2>Segments</h2>
<p class="note">One row per route segment (all columns, per bogie, in
<a href="segments.csv">segments.csv</a>). Frictional energy per bogie; wear number: frictional
energy per metre run and per wheel, mean over the vehicle's bogies; peak Y/Q over all wheels
and the wheel it was on; switchings: EDCS events of the bogies while their centre was on the
segment; traction and braking: mechanical work of the motors, all wheels.</p>
<table>
$segments
</table>
$off_note
<script>
// a check that the page is complete: every figure loaded (used by the tests)
function checkFigures() {
  var images = Array.prototype.slice.call(document.images);
  var loaded = images.filter(function (i) { return i.complete && i.naturalWidth > 0; });
  document.body.setAttribute("data-figures",
    loaded.length === images.length ? "loaded" : "missing");
  document.body.setAttribute("data-figures-loaded", loaded.length + "/" + images.length);
}
window.addEventListener("load", checkFigures);
</script>
</body>
</html>
""")


def report_html(data, table: SegmentTable, totals: dict, source: str = "") -> str:
    """The report page (the figures referenced by file name, next to it)."""
    run_status = status(data)
    ok = run_status == "ok"
    status_note = "" if ok else (
        '<p class="status failed">This run did not complete: the figures and tables cover '
        "only the part that was computed.</p>")
    if "frictional_energy" not in data.variables:
        # a streamed run's file gets its run-level variables at the end (sim.results
        # .ResultsStream): one killed outright (its RUN.partial.nc) has only the records
        status_note += (
            '<p class="status failed" id="partial">This file has no run-level results (a '
            "streamed run killed before its end leaves only its records): no EDCS events, "
            "no solver energies; the shaft authority is in the records.</p>")
    about = "\n".join(f'<tr><th class="l">{_e(k)}</th><td>{_e(v)}</td></tr>'
                      for k, v in what_ran(data))
    figures = "\n".join(
        f'<figure><img src="{_e(name)}" alt="{_e(caption)}">'
        f"<figcaption>{_e(caption)}</figcaption></figure>"
        for name, caption in FIGURES
    )
    return _PAGE.substitute(
        title=_e(data.attrs.get("scenario", "run")),
        source=_e(source),
        status=_e(run_status),
        status_class="ok" if ok else "failed",
        status_note=status_note,
        about=about,
        totals=_totals_html(totals),
        figures=figures,
        segments=_segments_html(table),
        off_note=_off_note(table),
    )


def _totals_html(totals: dict) -> str:
    has = {key for row in totals.values() for key in row}
    columns = [
        ("distance_m", "distance on segments [m]", lambda v: _num(v, 1)),
        ("frictional_energy_J", "frictional energy [kJ]", _kj),
        ("frictional_energy_off_segments_J", "of which off the segments [kJ]", _kj),
        ("frictional_energy_solver_J", "solver [kJ]", _kj),
        ("frictional_energy_per_km_J_per_km", "per km [kJ/km]", _kj),
        ("traction_energy_J", "traction [kJ]", _kj),
        ("braking_energy_J", "braking [kJ]", _kj),
        ("electrical_energy_J", "electrical [kJ]", _kj),
        ("copper_loss_energy_J", "copper losses [kJ]", _kj),
        ("edcs_switchings", "EDCS switchings", str),
    ]
    columns = [c for c in columns if c[0] in has]
    head = '<tr><th class="l">bogie</th>' + "".join(f"<th>{_e(t)}</th>" for _, t, _ in columns)
    rows = [
        f'<tr><td class="l">{_e(b)}</td>'
        + "".join(f"<td>{f(row.get(k))}</td>" for k, _, f in columns) + "</tr>"
        for b, row in totals.items()
    ]
    return "\n".join([head + "</tr>", *rows])


def _segments_html(table: SegmentTable) -> str:
    bogies = table.bogies
    c = table.columns
    extra = [stem for stem in ("electrical_energy", "copper_loss_energy")
             if f"{stem}_{bogies[0]}_J" in c] if bogies else []
    head = (
        '<tr><th>#</th><th class="l">kind</th><th>s from [m]</th><th>to [m]</th>'
        "<th>R [m]</th><th class=\"l\">dir.</th>"
        + "".join(f"<th>friction {b} [kJ]</th>" for b in bogies)
        + "<th>wear number mean [N]</th><th>peak Y/Q</th><th class=\"l\">on</th>"
        + "<th>switchings</th><th>traction [kJ]</th><th>braking [kJ]</th>"
        + "".join(f"<th>{stem.replace('_', ' ').replace(' energy', '')} [kJ]</th>"
                  for stem in extra)
        + "</tr>"
    )
    rows = [head]
    for k in range(len(table.segments)):
        wear = [c[f"wear_number_mean_{b}_N"][k] for b in bogies]
        wear = [w for w in wear if w is not None and math.isfinite(w)]
        switchings = sum(c[f"edcs_switchings_{b}"][k] for b in bogies)
        cells = [
            str(c["segment"][k]), f'<td class="l">{_e(c["kind"][k])}</td>',
            _num(c["s_start_m"][k], 1), _num(c["s_end_m"][k], 1),
            _num(c["radius_m"][k], 0), f'<td class="l">{_e(c["direction"][k])}</td>',
            *(_kj(c[f"frictional_energy_{b}_J"][k]) for b in bogies),
            _num(float(np.mean(wear)) if wear else None, 1),
            _num(c["yq_peak"][k], 2), f'<td class="l">{_e(c["yq_peak_wheel"][k])}</td>',
            str(switchings),
            _kj(sum(c[f"traction_energy_{b}_J"][k] for b in bogies)),
            _kj(sum(c[f"braking_energy_{b}_J"][k] for b in bogies)),
            *(_kj(sum(c[f"{stem}_{b}_J"][k] for b in bogies)) for stem in extra),
        ]
        rows.append("<tr>" + "".join(x if x.startswith("<td") else f"<td>{x}</td>"
                                     for x in cells) + "</tr>")
    return "\n".join(rows)


def _off_note(table: SegmentTable) -> str:
    friction = sum(table.off[f"frictional_energy_{b}_J"] for b in table.bogies)
    return (f'<p class="note">Off the segments (axles before the route\'s start or beyond its '
            f"end): frictional energy {_kj(friction)} kJ, all bogies.</p>")
