"""The reproduction's catalogue: the runs behind each figure of Barbera et al. (2014) and the
paper's numbers.

:data:`RUNS` names every simulation (a preset with overrides), :data:`FIGURES` the runs each
figure is drawn from, :data:`PAPER` every number the paper states. What is read from a run is
in :mod:`tramdyn.analysis.measures`; running, the ensembles and the summary are in
:mod:`tramdyn.analysis.reproduce`, the drawings in :mod:`tramdyn.analysis.figures`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

#: Fig. 5 sweep: curve radii [m] and the lateral acceleration they are run at [m/s^2]. The
#: paper's axis runs to 500 m and its curves cross near 200 m (power) and 350 m (force). The
#: crossovers are located by linear interpolation of solid minus IRW between two radii; for a
#: difference that falls like 1/R that misplaces the zero by about h^2 / (4 R) for a spacing h,
#: so 50 m steps from 100 m on put it within 3 m (1.6 %) at 200 m and 2 m (0.5 %) at 350 m,
#: and the 25 m steps below 100 m follow the faster change of the tight curves.
STEADY_RADII = (
    25.0, 50.0, 75.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0, 400.0, 450.0, 500.0,
)
STEADY_ACCELERATION = 0.5
STEADY_DURATION = 8.0  # [s] simulated per radius
STEADY_WINDOW = 2.0  # [s] the steady-state values are means over the last STEADY_WINDOW
STEADY_APPROACH = 2.0  # [m] tangent before the curve: the bogie is in it after about 1 s
MODES = ("solid", "irw")


@dataclass(frozen=True)
class RunSpec:
    """One simulation: a preset with overrides; ``name`` is the run file's stem. ``seed``: the
    irregularity seed of one member of an ensemble (``None``: a run of :data:`RUNS` as such)."""

    name: str
    preset: str
    overrides: tuple[str, ...] = ()
    seed: int | None = None


def steady_run_name(mode: str, radius: float) -> str:
    return f"steady-{mode}-R{radius:03.0f}"


def steady_overrides(mode: str, radius: float) -> tuple[str, ...]:
    """The overrides of the ``curve`` preset for one run of the Fig. 5 sweep: ``drive.mode``
    ``mode`` on a curve of ``radius`` [m] at :data:`STEADY_ACCELERATION`, for
    :data:`STEADY_DURATION` after :data:`STEADY_APPROACH` of tangent (also for radii off
    :data:`STEADY_RADII`, as bench/steady_crossovers.py runs them)."""
    speed = math.sqrt(STEADY_ACCELERATION * radius)
    # long enough that the whole vehicle stays in the curve to the end
    length = max(200.0, speed * STEADY_DURATION + 60.0)
    return (
        f"drive.mode={mode}",
        f"track.curve.radius={radius}",
        f"track.curve.length={length}",
        f"track.approach={STEADY_APPROACH}",
        f"speed={speed!r}",
        f"duration={STEADY_DURATION}",
    )


def _steady_runs() -> list[RunSpec]:
    return [
        RunSpec(steady_run_name(mode, radius), "curve", steady_overrides(mode, radius))
        for mode in MODES
        for radius in STEADY_RADII
    ]


RUNS: dict[str, RunSpec] = {
    run.name: run
    for run in [
        # the tangent runs at the default (error-controlled) integrator (issue 19, reproduce.md)
        *(RunSpec(f"tangent-{m}", "tangent", (f"drive.mode={m}",)) for m in MODES),
        *(RunSpec(f"curve-{m}", "curve", (f"drive.mode={m}",)) for m in MODES),
        *_steady_runs(),
        RunSpec("entrance", "entrance"),
        RunSpec("exit", "exit"),
        RunSpec("edcs-tare", "edcs"),
        *(
            RunSpec(f"edcs-full-{m}", "edcs", ("vehicle.load=full", f"drive.mode={m}"))
            for m in ("edcs", "solid", "irw")
        ),
        RunSpec("edcs-braking", "edcs-braking"),
    ]
}

#: figure -> the runs it is drawn from (figs. 1, 6 and 7 are sketches and block diagrams)
FIGURES: dict[str, tuple[str, ...]] = {
    "fig2": ("tangent-solid", "tangent-irw"),
    "fig3": ("tangent-solid", "tangent-irw"),
    "fig4": ("curve-solid", "curve-irw"),
    "fig5": tuple(steady_run_name(m, r) for m in MODES for r in STEADY_RADII),
    "fig8": ("entrance",),
    "fig9": ("exit",),
    "fig10": ("edcs-tare",),
    "fig11": ("edcs-full-edcs", "edcs-full-solid", "edcs-full-irw"),
    "fig12": ("edcs-full-edcs", "edcs-full-solid", "edcs-full-irw"),
    "fig13": ("edcs-braking",),
}


# -- the paper's numbers ----------------------------------------------------------------------

#: key -> (paper value, unit, what it is)
PAPER = {
    "tangent.energy_solid_J": (3.7e3, "J", "frictional energy of bogie B1, tangent, solid axles"),
    "tangent.energy_irw_J": (5.7e3, "J", "frictional energy of bogie B1, tangent, IRW"),
    "tangent.energy_ratio": (
        5.7e3 / 3.7e3, "1", "tangent B1 energy, IRW / solid axles (ratio of the mean energies)",
    ),
    "edcs.off_time_s": (1.4, "s", "EDCS switches the shaft of B1 off (tare, fig. 10)"),
    "edcs.curve_exit_time_s": (6.7, "s", "trailing axle of B1 leaves the curve (tare)"),
    "edcs.on_time_s": (8.3, "s", "EDCS switches the shaft of B1 on again (tare)"),
    "edcs.energy_edcs_J": (45.3e3, "J", "frictional energy of B1, full load, EDCS"),
    "edcs.energy_solid_J": (59.0e3, "J", "frictional energy of B1, full load, solid axles"),
    "edcs.energy_irw_J": (46.0e3, "J", "frictional energy of B1, full load, IRW"),
    "braking.off_time_s": (1.4, "s", "EDCS 'off' of B1 with braking at entry (fig. 13)"),
    "braking.on_time_s": (7.9, "s", "EDCS 'on' of B1 with traction after exit (fig. 13)"),
    "steady.radius_m": (None, "m", "curve radii of the Fig. 5 sweep"),
    "steady.front_outer_lateral_force_solid_N": (
        None, "N", "steady lateral force on the front outer wheel (B1A1, outer rail), solid",
    ),
    "steady.front_outer_lateral_force_irw_N": (
        None, "N", "steady lateral force on the front outer wheel (B1A1, outer rail), IRW",
    ),
    "steady.frictional_power_solid_W": (None, "W", "steady total frictional power of B1, solid"),
    "steady.frictional_power_irw_W": (None, "W", "steady total frictional power of B1, IRW"),
    "steady.force_crossover_radius_m": (
        350.0, "m", "radius below which solid axles give the larger front-outer abs(Fy)",
    ),
    "steady.power_crossover_radius_m": (
        200.0, "m", "radius below which solid axles give the larger frictional power",
    ),
}
