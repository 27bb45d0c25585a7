"""The paper's figures from the reproduction runs, panel for panel (Barbera et al. 2014).

Each ``figN`` function takes the run datasets (run name -> Dataset, see
:data:`tramdyn.analysis.runs.FIGURES`) and a PNG path. Conventions, as in
docs/validation: the four wheels of bogie B1, leading axle A1 solid lines and trailing A2
dashed, left wheels blue/cyan and right wheels red/orange; forces in kN, power in W, torque
in N m, angular speed in rad/s; lateral force positive towards the left of the track, speed
difference ω_L − ω_R (negative in a left curve, where the right wheel is the outer one).
Shaded bands: the trailing axle of B1 on the curve; dash-dotted lines: EDCS events.
A figure of runs on irregular track draws one sample, as the paper's do: the ensemble's first
irregularity seed, named in its title (the summary's numbers are over every seed).
matplotlib is imported inside the functions only.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tramdyn.analysis.measures import (
    crossover_radius,
    curve_interval,
    edcs_events,
    front_outer_wheel,
    run_config,
    steady_state,
)
from tramdyn.analysis.runs import (
    FIGURES,
    MODES,
    PAPER,
    STEADY_ACCELERATION,
    STEADY_RADII,
    steady_run_name,
)

B1_WHEELS = ("B1A1L", "B1A1R", "B1A2L", "B1A2R")
WHEEL_STYLE = {
    "B1A1L": ("tab:blue", "-"),
    "B1A1R": ("tab:red", "-"),
    "B1A2L": ("tab:cyan", "--"),
    "B1A2R": ("tab:orange", "--"),
}
WHEEL_TEXT = {
    "B1A1L": "front left",
    "B1A1R": "front right",
    "B1A2L": "rear left",
    "B1A2R": "rear right",
}
AXLE_STYLE = {"B1A1": ("k", "-"), "B1A2": ("tab:green", "--")}
EVENT_COLOR = {"off": "tab:red", "on": "tab:green"}
MODE_TEXT = {"solid": "solid axles", "irw": "IRWs", "edcs": "electronic differential"}
LETTERS = "abcdefgh"


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> Path:
    from tramdyn.io import atomic_path

    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=110, format="png", bbox_inches="tight")
    return path


def _wheels(ax, data, variable: str, scale: float = 1.0) -> None:
    t = data["time"].values
    for wheel in B1_WHEELS:
        color, style = WHEEL_STYLE[wheel]
        ax.plot(
            t,
            data[variable].sel(wheel=wheel).values / scale,
            color=color,
            ls=style,
            lw=0.9,
            label=f"{wheel} ({WHEEL_TEXT[wheel]})",
        )


def _speed_difference(data, axle: str) -> np.ndarray:
    speed = data["wheel_speed"]
    return speed.sel(wheel=axle + "L").values - speed.sel(wheel=axle + "R").values


def _marks(ax, data, shade: bool = True) -> None:
    """Trailing axle of B1 on the curve (shaded) and B1's EDCS events (dash-dotted)."""
    if shade and "axle_curvature" in data:
        t = data["time"].values
        if np.abs(data["axle_curvature"].sel(axle="B1A2").values).max() > 0.0:
            entry, exit_ = curve_interval(data, "B1A2")  # NaN: beyond the run's ends
            entry = t[0] if np.isnan(entry) else entry
            exit_ = t[-1] if np.isnan(exit_) else exit_
            ax.axvspan(entry, exit_, color="0.92", zorder=0)
    if "edcs_event_time" in data:
        for when, kind in edcs_events(data):
            ax.axvline(when, color=EVENT_COLOR.get(kind, "k"), lw=1.0, ls="-.")


def sample_text(data) -> str:
    """The irregularity sample a run was made on, for a figure's title ("" on smooth track)."""
    irregularity = (run_config(data).get("track") or {}).get("irregularity") or {}
    if irregularity.get("level", "none") == "none":
        return ""
    return (
        f"one sample: irregularity seed {irregularity.get('seed')} "
        "(the summary's numbers are means over the seed ensemble)"
    )


def _with_sample(title: str, data) -> str:
    sample = sample_text(data)
    return f"{title}\n{sample}" if sample else title


def _finish(fig, axes, title: str, path: Path, legend_from=None, ncol: int = 4) -> Path:
    axes[-1].set_xlabel("time [s]")
    if legend_from is not None:
        handles, labels = legend_from.get_legend_handles_labels()
        fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize=8)
        fig.suptitle(title, fontsize=10)
        fig.tight_layout(rect=(0.0, 0.05, 1.0, 1.0))
    else:
        fig.suptitle(title, fontsize=10)
        fig.tight_layout()
    _save(fig, path)
    _pyplot().close(fig)
    return path


def _wheel_panels(datasets, panels, variable, scale, ylabel, title, path) -> Path:
    """One panel per (caption, run name), same y range, the four wheels of B1 in each."""
    plt = _pyplot()
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels) + 0.8), sharex=True)
    axes = np.atleast_1d(axes)
    for k, (ax, (caption, name)) in enumerate(zip(axes, panels, strict=True)):
        data = datasets[name]
        _wheels(ax, data, variable, scale)
        _marks(ax, data)
        ax.set_ylabel(ylabel)
        ax.set_title(f"({LETTERS[k]}) {caption}", fontsize=9)
        ax.grid(alpha=0.3)
    low = min(ax.get_ylim()[0] for ax in axes)
    high = max(ax.get_ylim()[1] for ax in axes)
    for ax in axes:
        ax.set_ylim(low, high)
    title = _with_sample(title, datasets[panels[0][1]])
    return _finish(fig, axes, title, path, legend_from=axes[0])


def fig2(datasets, path: Path) -> Path:
    """Lateral contact forces, tangent 40 km/h, ERRI high: (a) solid axles, (b) IRWs."""
    return _wheel_panels(
        datasets,
        [("solid axles", "tangent-solid"), ("IRWs", "tangent-irw")],
        "lateral_force",
        1e3,
        "lateral force [kN]",
        "Fig. 2 — wheel-rail lateral contact forces, tangent track, V = 40 km/h, "
        "ERRI B176 high",
        path,
    )


def fig3(datasets, path: Path) -> Path:
    """Frictional power, tangent 40 km/h, ERRI high: (a) solid axles, (b) IRWs."""
    return _wheel_panels(
        datasets,
        [("solid axles", "tangent-solid"), ("IRWs", "tangent-irw")],
        "frictional_power",
        1.0,
        "frictional power [W]",
        "Fig. 3 — frictional power, tangent track, V = 40 km/h, ERRI B176 high",
        path,
    )


def fig4(datasets, path: Path) -> Path:
    """Longitudinal contact forces, R 100 m, 25 km/h: (a) solid axles, (b) IRWs."""
    return _wheel_panels(
        datasets,
        [("solid axles", "curve-solid"), ("IRWs", "curve-irw")],
        "longitudinal_force",
        1e3,
        "longitudinal force [kN]",
        "Fig. 4 — wheel-rail longitudinal contact forces in curve, V = 25 km/h, R = 100 m",
        path,
    )


def fig5(datasets, path: Path) -> Path:
    """Steady state vs radius at 0.5 m/s²: (a) front outer wheel lateral force, (b) total
    frictional power of the bogie; solid axles and IRWs."""
    plt = _pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.4), sharex=True)
    style = {"solid": ("tab:red", "o-"), "irw": ("tab:blue", "s--")}
    sweep = [r for r in STEADY_RADII if all(steady_run_name(m, r) in datasets for m in MODES)]
    curves = {}
    for mode in MODES:
        radii = [r for r in STEADY_RADII if steady_run_name(mode, r) in datasets]
        values = [steady_state(datasets[steady_run_name(mode, r)]) for r in radii]
        curves[mode] = [v for r, v in zip(radii, values, strict=True) if r in sweep]
        color, marker = style[mode]
        wheel = front_outer_wheel(datasets[steady_run_name(mode, radii[0])]) if radii else ""
        axes[0].plot(
            radii,
            [abs(v[0]) / 1e3 for v in values],
            marker,
            color=color,
            label=f"{MODE_TEXT[mode]} ({wheel})",
        )
        axes[1].plot(radii, [v[1] for v in values], marker, color=color, label=MODE_TEXT[mode])
    # the crossovers: solid minus IRW changes sign (the summary's keys; paper's in the label)
    if sweep:
        for ax, column, key in (
            (axes[0], 0, "steady.force_crossover_radius_m"),
            (axes[1], 1, "steady.power_crossover_radius_m"),
        ):
            solid = [abs(v[column]) for v in curves["solid"]]
            irw = [abs(v[column]) for v in curves["irw"]]
            at = crossover_radius(sweep, solid, irw)
            if at is not None and np.isfinite(at):
                ax.axvline(at, color="0.3", ls=":", lw=1.2,
                           label=f"crossover {at:.0f} m (paper ≈ {PAPER[key][0]:.0f} m)")
    axes[0].set_ylabel("|lateral force| [kN]")
    axes[0].set_title("(a) lateral contact force on the front outer wheel", fontsize=9)
    axes[1].set_ylabel("frictional power [W]")
    axes[1].set_title("(b) total frictional power on the bogie (B1)", fontsize=9)
    axes[1].set_xlabel("curve radius [m]")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.set_ylim(bottom=0.0)
    fig.suptitle(
        f"Fig. 5 — steady-state curving vs curve radius, lateral acceleration "
        f"{STEADY_ACCELERATION} m/s², no cant, smooth track",
        fontsize=10,
    )
    fig.tight_layout()
    _save(fig, path)
    plt.close(fig)
    return path


def _speed_difference_panel(ax, data, caption: str) -> None:
    t = data["time"].values
    for axle in ("B1A1", "B1A2"):
        color, style = AXLE_STYLE[axle]
        ax.plot(
            t,
            _speed_difference(data, axle),
            color=color,
            ls=style,
            lw=0.9,
            label=f"{axle} ({'front' if axle.endswith('1') else 'rear'}): ω_L − ω_R",
        )
    ax.axhline(0.0, color="0.5", lw=0.5)
    ax.set_ylabel("speed difference [rad/s]")
    ax.set_title(caption, fontsize=9)
    ax.legend(fontsize=8, loc="best")


def _two_panels(data, top: str, top_label: str, top_caption: str, bottom_caption: str,
                title: str, path: Path, bottom: str = "difference") -> Path:
    plt = _pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(8, 6.2), sharex=True)
    _wheels(axes[0], data, top)
    axes[0].set_ylabel(top_label)
    axes[0].set_title(top_caption, fontsize=9)
    if bottom == "speed":
        _wheels(axes[1], data, "wheel_speed")
        axes[1].set_ylabel("angular speed [rad/s]")
        axes[1].set_title(bottom_caption, fontsize=9)
    else:
        _speed_difference_panel(axes[1], data, bottom_caption)
    for ax in axes:
        _marks(ax, data)
        ax.grid(alpha=0.3)
    return _finish(fig, axes, _with_sample(title, data), path, legend_from=axes[0])


def fig8(datasets, path: Path) -> Path:
    """Curve entrance, ESCS on: (a) reference torques, (b) wheel angular speeds."""
    return _two_panels(
        datasets["entrance"],
        "torque_reference",
        "reference torque [N m]",
        "(a) reference torques required by the ESCS",
        "(b) wheel angular speeds",
        "Fig. 8 — curve entrance with the ESCS on, R = 100 m, V = 25 km/h, tare, "
        "no irregularity",
        path,
        bottom="speed",
    )


def fig9(datasets, path: Path) -> Path:
    """Curve exit, ESCS off: (a) wheel angular speeds, (b) speed differences per axle."""
    return _two_panels(
        datasets["exit"],
        "wheel_speed",
        "angular speed [rad/s]",
        "(a) wheel angular speeds",
        "(b) difference between the angular speeds of the wheels of each axle",
        "Fig. 9 — curve exit with the ESCS off, R = 100 m, V = 25 km/h, tare, no irregularity",
        path,
    )


def fig10(datasets, path: Path) -> Path:
    """EDCS, tare, 36 km/h: (a) torques applied to the wheels, (b) speed differences."""
    return _two_panels(
        datasets["edcs-tare"],
        "torque_motor",
        "torque [N m]",
        "(a) torques applied to the wheels (red/green dash-dotted: EDCS 'off'/'on')",
        "(b) difference between the angular speeds of the wheels of each axle",
        "Fig. 10 — bogie with electronic differential, tare, V = 36 km/h, ERRI high",
        path,
    )


_FULL_PANELS = [
    ("bogie with electronic differential", "edcs-full-edcs"),
    ("solid axles", "edcs-full-solid"),
    ("IRWs", "edcs-full-irw"),
]


def fig11(datasets, path: Path) -> Path:
    """Lateral contact forces, full load, 36 km/h: (a) EDCS, (b) solid axles, (c) IRWs."""
    return _wheel_panels(
        datasets,
        _FULL_PANELS,
        "lateral_force",
        1e3,
        "lateral force [kN]",
        "Fig. 11 — wheel-rail lateral contact forces, full load, V = 36 km/h, ERRI high",
        path,
    )


def fig12(datasets, path: Path) -> Path:
    """Frictional power, full load, 36 km/h: (a) EDCS, (b) solid axles, (c) IRWs."""
    return _wheel_panels(
        datasets,
        _FULL_PANELS,
        "frictional_power",
        1.0,
        "frictional power [W]",
        "Fig. 12 — frictional power, full load, V = 36 km/h, ERRI high",
        path,
    )


def fig13(datasets, path: Path) -> Path:
    """EDCS with braking at entry and traction after exit: (a) torques, (b) differences."""
    return _two_panels(
        datasets["edcs-braking"],
        "torque_motor",
        "torque [N m]",
        "(a) torques applied to the wheels (braking 1–4.8 s, traction 10.8–14.6 s)",
        "(b) difference between the angular speeds of the wheels of each axle",
        "Fig. 13 — electronic differential, tare, braking at curve entrance and traction "
        "after exit, ERRI high",
        path,
    )


DRAW = {
    "fig2": fig2,
    "fig3": fig3,
    "fig4": fig4,
    "fig5": fig5,
    "fig8": fig8,
    "fig9": fig9,
    "fig10": fig10,
    "fig11": fig11,
    "fig12": fig12,
    "fig13": fig13,
}


def draw_figures(names, datasets: dict, out: str | Path) -> list[Path]:
    """Draw each figure of ``names`` whose runs are all in ``datasets`` as ``out/NAME.png``."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name in names:
        if all(run in datasets for run in FIGURES[name]):
            paths.append(DRAW[name](datasets, out / f"{name}.png"))
    return paths
