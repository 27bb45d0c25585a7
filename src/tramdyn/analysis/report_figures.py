"""The figures of a run report (``tramdyn report``), one PNG each.

Each function takes the run's Dataset, its :class:`tramdyn.analysis.report.SegmentTable` and
a PNG path, and returns the path. Quantities along the route are drawn against each wheel's
or bogie's own route position (the curves line up for every bogie); curves are shaded grey,
transitions light grey. A run that did not complete is marked where it stopped. matplotlib is
imported inside the functions only.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tramdyn.analysis import report

#: Resolution of the PNGs [dots per inch] (the page scales them to its width).
DPI = 90
WIDTH = 10.0  # [in]
WHEEL_STYLE = (("tab:blue", "-"), ("tab:red", "-"), ("tab:cyan", "--"), ("tab:orange", "--"))
BOGIE_COLORS = ("tab:blue", "tab:red", "tab:green", "tab:purple", "tab:brown", "tab:olive")
EVENT_COLOR = {"off": "tab:red", "on": "tab:green"}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    fig.savefig(path, dpi=DPI, format="png", bbox_inches="tight")
    _pyplot().close(fig)
    return Path(path)


def _empty(ax, text: str = "no samples in this run") -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color="0.4")


def _shade_segments(ax, table) -> None:
    for segment in table.segments:
        if segment.kind == "curve":
            ax.axvspan(segment.start, segment.end, color="0.88", zorder=0, lw=0)
        elif segment.kind == "transition":
            ax.axvspan(segment.start, segment.end, color="0.95", zorder=0, lw=0)


def _failed(data) -> bool:
    return report.status(data) != "ok"


def _time(data) -> np.ndarray:
    valid = report._valid_samples(data)
    return np.asarray(data["time"].values, dtype=float)[valid]


def _values(data, name: str) -> np.ndarray:
    valid = report._valid_samples(data)
    return np.asarray(data[name].values, dtype=float)[valid]


def _mark_stop(ax, data, where: float | None) -> None:
    if _failed(data) and where is not None and np.isfinite(where):
        ax.axvline(where, color="k", lw=1.5, ls=":")
        ax.text(where, 0.98, " run stopped", transform=ax.get_xaxis_transform(),
                ha="left", va="top", fontsize=8)


def _last_position(data) -> float | None:
    s = _values(data, "vehicle_position")
    if s.size == 0:
        return None
    return float(report.axle_positions(data)[-1].max())


def route_map(data, table, path: Path) -> Path:
    """Plan view of the route (x, y), coloured by :func:`tramdyn.analysis.report.route_power`."""
    plt = _pyplot()
    from matplotlib.collections import LineCollection
    from matplotlib.colors import Normalize

    fig, ax = plt.subplots(figsize=(WIDTH, 6.0))
    if "route_x" not in data.variables:
        _empty(ax, "this results file has no route geometry")
        return _save(fig, path)
    x = np.asarray(data["route_x"].values, dtype=float)
    y = np.asarray(data["route_y"].values, dtype=float)
    s, power = report.route_power(data)
    ax.plot(x, y, color="0.8", lw=5, zorder=1, solid_capstyle="round")  # not run over: grey
    points = np.column_stack([x, y])
    pieces = np.stack([points[:-1], points[1:]], axis=1)
    mid_power = 0.5 * (power[:-1] + power[1:])
    run = np.isfinite(mid_power)
    if np.any(run):
        high = float(np.nanpercentile(mid_power[run], 99.5)) or 1.0
        lines = LineCollection(pieces[run], array=mid_power[run], cmap="inferno_r",
                               norm=Normalize(0.0, high), linewidths=4, zorder=2,
                               capstyle="round")
        ax.add_collection(lines)
        bar = fig.colorbar(lines, ax=ax, shrink=0.8, extend="max")
        bar.set_label("frictional power of the passing wheels [W]")
    else:
        _empty(ax, "no wheel ran on the route")
    curves = [(n, g) for n, g in enumerate(table.segments, start=1) if g.kind == "curve"]
    for k, (number, segment) in enumerate(curves):
        middle = 0.5 * (segment.start + segment.end)
        px, py = np.interp(middle, s, x), np.interp(middle, s, y)
        # labels of neighbouring curves on alternate sides, so that close curves stay legible
        ax.annotate(f"{number}: R {segment.radius:.0f}", (px, py),
                    xytext=(6, 8 if k % 2 == 0 else -14), textcoords="offset points",
                    fontsize=7, color="0.2")
    ax.plot(x[0], y[0], "o", color="tab:green", zorder=3, label="start")
    ax.plot(x[-1], y[-1], "s", color="k", zorder=3, label="end")
    stops = (np.asarray(data["stop_position"].values, dtype=float)
             if "stop_position" in data.variables else np.zeros(0))
    for k, where in enumerate(stops):
        ax.plot(np.interp(where, s, x), np.interp(where, s, y), "D", color="tab:blue",
                zorder=3, ms=6, label="stops" if k == 0 else None)
    last = _last_position(data)
    if _failed(data) and last is not None:
        ax.plot(np.interp(last, s, x), np.interp(last, s, y), "X", color="red", ms=12,
                zorder=4, label="run stopped")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title("route, plan view (numbers: segment, radius in m)", fontsize=10)
    return _save(fig, path)


def _wheel_positions(data) -> np.ndarray:
    return report.axle_positions(data)[:, report.wheel_axle_index(data)]


def forces(data, table, path: Path) -> Path:
    """Lateral and vertical force of the leading bogie's wheels against their position."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(WIDTH, 6.0), sharex=True)
    wheel_s = _wheel_positions(data)
    first = report.bogie_members(data, "wheel")[str(data["bogie"].values[0])]
    names = [str(w) for w in data["wheel"].values]
    for ax, variable, label in (
        (axes[0], "lateral_force", "lateral force [kN] (+ left)"),
        (axes[1], "vertical_force", "vertical force [kN]"),
    ):
        _shade_segments(ax, table)
        values = _values(data, variable)
        if values.shape[0] == 0:
            _empty(ax)
        for k, j in enumerate(first):
            color, style = WHEEL_STYLE[k % len(WHEEL_STYLE)]
            ax.plot(wheel_s[:, j], values[:, j] / 1e3, color=color, ls=style, lw=0.7,
                    label=names[j])
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        _mark_stop(ax, data, _last_position(data))
    axes[0].legend(loc="upper right", fontsize=8, ncol=4)
    axes[-1].set_xlabel("route position of the wheel's axle [m] (grey: curves)")
    return _save(fig, path)


def derailment_quotient(data, table, path: Path) -> Path:
    """Y/Q: per bogie the largest of its wheels, against the bogie centre's position."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(WIDTH, 3.6))
    _shade_segments(ax, table)
    yq = _values(data, "derailment_quotient")
    axle_s = report.axle_positions(data)
    centres = report.bogie_positions(data, axle_s)
    if yq.shape[0] == 0:
        _empty(ax)
    for k, (bogie, wheels) in enumerate(report.bogie_members(data, "wheel").items()):
        ax.plot(centres[bogie], yq[:, wheels].max(axis=1), lw=0.7,
                color=BOGIE_COLORS[k % len(BOGIE_COLORS)], label=bogie)
    limit = (report.config(data).get("solver") or {}).get("yq_limit")
    if limit:
        ax.axhline(float(limit), color="k", ls="--", lw=1.0, label=f"run's limit {limit}")
    _mark_stop(ax, data, _last_position(data))
    ax.set_ylabel("Y/Q (largest of the bogie's wheels)")
    ax.set_xlabel("route position of the bogie centre [m] (grey: curves)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.2), fontsize=8, ncol=7)
    return _save(fig, path)


def speed(data, table, path: Path) -> Path:
    """Speed against the leading axle's position (with the limit) and against time."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(WIDTH, 5.6))
    t = _time(data)
    v = _values(data, "vehicle_speed") * 3.6
    lead = report.axle_positions(data).max(axis=1) if t.size else np.zeros(0)
    _shade_segments(axes[0], table)
    axes[0].plot(lead, v, color="tab:blue", lw=1.0, label="speed")
    if "speed_limit" in data.variables:
        axes[0].plot(lead, _values(data, "speed_limit") * 3.6, color="tab:red", lw=0.9,
                     ls="--", label="limit in force")
    if "stop_position" in data.variables:
        for k, where in enumerate(np.asarray(data["stop_position"].values, dtype=float)):
            axes[0].axvline(where, color="tab:blue", ls=":", lw=1.0,
                            label="stop" if k == 0 else None)
    axes[0].set_xlabel("route position of the leading axle [m] (grey: curves)")
    axes[1].plot(t, v, color="tab:blue", lw=1.0, label="speed")
    if "speed_command" in data.variables:
        axes[1].plot(t, _values(data, "speed_command") * 3.6, color="tab:green", lw=0.8,
                     ls="--", label="commanded")
    axes[1].set_xlabel("time [s]")
    for ax in axes:
        if t.size == 0:
            _empty(ax)
        ax.set_ylabel("speed [km/h]")
        ax.grid(alpha=0.3)
        ax.legend(loc="lower right", fontsize=8)
    _mark_stop(axes[0], data, _last_position(data))
    fig.tight_layout()
    return _save(fig, path)


def edcs(data, table, path: Path) -> Path:
    """Electric-shaft authority of each bogie against its centre's position, with the EDCS
    events (red: shaft off, green: on)."""
    plt = _pyplot()
    bogies = [str(b) for b in data["bogie"].values]
    fig, ax = plt.subplots(figsize=(WIDTH, 1.0 + 0.9 * len(bogies)))
    _shade_segments(ax, table)
    axle_s = report.axle_positions(data)
    centres = report.bogie_positions(data, axle_s)
    t = _time(data)
    events = report.edcs_events(data)
    authority = _values(data, "shaft_active") if "shaft_active" in data.variables else None
    for k, bogie in enumerate(bogies):
        level = -1.4 * k
        if authority is not None and t.size:
            ax.plot(centres[bogie], level + authority[:, k], color="k", lw=0.9)
        ax.axhline(level, color="0.7", lw=0.5)
        for when, who, kind in events:
            if who == bogie and t.size:
                where = float(np.interp(when, t, centres[bogie]))
                ax.plot([where, where], [level - 0.15, level + 1.15], color=EVENT_COLOR.get(
                    kind, "k"), lw=1.0)
    ax.set_yticks([-1.4 * k + 0.5 for k in range(len(bogies))], bogies)
    ax.set_xlabel("route position of the bogie centre [m] (grey: curves)")
    mode = (report.config(data).get("drive") or {}).get("mode", "?")
    count = len(events)
    ax.set_title(f"electric shaft on (high) / off (low) per bogie; drive mode {mode}, "
                 f"{count} EDCS event{'s' if count != 1 else ''} (red: off, green: on)",
                 fontsize=9)
    if t.size == 0:
        _empty(ax)
    _mark_stop(ax, data, _last_position(data))
    ax.grid(alpha=0.3, axis="x")
    return _save(fig, path)
