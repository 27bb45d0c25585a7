"""EDCS threshold tuning from a study (Barbera et al. 2014, section 4.3, done as a tool).

Two thresholds decide when the electric shaft of a bogie switches (drive set drive-hub-motor):

* off at curve entry, when the trailing-axle torque-request difference (what the ESCS asks for,
  before the drive's limit) stays above the torque threshold for the hold time (0.5 s). With the
  shaft on (``drive.mode: escs``), the threshold must be above the largest sustained (0.5 s)
  difference of any tangent case with irregularity (else the shaft drops out on straight track)
  and below the smallest sustained difference of any curve case (else the shaft stays on in that
  curve): admissible interval (max tangent sustained, min curve sustained). Both sides use the
  switching rule's own signal. The largest instantaneous tangent difference is reported beside
  it (``tangent_peak``): a threshold above it also keeps a margin against any single excursion,
  which the paper's wording ("much higher than the torque difference ... on a tangent track
  section with certain irregularity") asks of its choice, but the logic does not need.
* on after curve exit, when the moving average of the trailing-axle wheel-speed difference
  falls below the speed threshold. With the shaft off (``drive.mode: irw``), the threshold must
  be above the lowest average reached on the tangent after the curve (else the shaft never
  comes back) and above the lowest average of the windows ending within the 3.5 s 'on'
  allowance after the exit (else it comes back later than that, issue 18), and below the
  lowest average in full curve (else it switches on inside the curve): admissible interval
  (max over cases of after-exit and by-allowance, min over cases of in-curve).

Cases are classified per row of the results table by the metrics ``run_kind``: curve or
tangent, shaft on (authority 1 throughout) or off (0 throughout). Rows of other kinds (EDCS
switching during the run) do not enter either interval.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from tramdyn.sweep.run import SweepSummary, read_results, run_study
from tramdyn.sweep.study import Study

TUNING_METRICS = [
    "run_kind",
    "trailing_torque_difference_max",
    "torque_difference_sustained",
    "speed_difference_average",
]
PAPER_TORQUE_THRESHOLD = 4000.0  # [N m] Barbera et al. 2014, section 4.3.1
PAPER_SPEED_THRESHOLD = 0.05  # [rad/s] Barbera et al. 2014, section 4.3.2


@dataclass
class Interval:
    """Admissible threshold values: above ``low`` and below ``high`` (NaN: no case bounds it)."""

    low: float
    high: float
    low_case: str | None = None
    high_case: str | None = None
    #: (case id, value) of every case bounding from below and from above
    lower_values: list[tuple[str, float]] = field(default_factory=list)
    upper_values: list[tuple[str, float]] = field(default_factory=list)

    @property
    def bounded(self) -> bool:
        """True when some case of the study bounds this threshold (from either side)."""
        return bool(self.lower_values or self.upper_values)

    @property
    def admissible(self) -> bool:
        """True when some threshold satisfies every case (an unbounded side counts as open)."""
        return not (self.low >= self.high)  # NaN on either side compares False

    def contains(self, value: float) -> bool:
        above = math.isnan(self.low) or value > self.low
        below = math.isnan(self.high) or value < self.high
        return above and below


@dataclass
class EdcsTuning:
    torque: Interval  # [N m]
    speed: Interval  # [rad/s]
    n_rows: int
    summary: SweepSummary | None = None
    #: (case id, value [N m]) of the largest instantaneous trailing-axle torque difference of
    #: any tangent case with the shaft on; (None, NaN) when the study has none
    tangent_peak: tuple[str | None, float] = (None, math.nan)
    #: the same margins from each bogie's columns alone (:func:`tune_edcs` fills it)
    by_bogie: dict[str, EdcsTuning] = field(default_factory=dict)


def _columns(row: dict, prefix: str, bogie: str | None = None) -> list[float]:
    """The finite values of the per-bogie columns ``<prefix><bogie>`` (every bogie: None)."""
    values = [
        v for k, v in row.items()
        if k.startswith(prefix) and (bogie is None or k == prefix + bogie) and v is not None
    ]
    return [float(v) for v in values if not math.isnan(float(v))]


def bogies_of(rows: list[dict[str, Any]]) -> list[str]:
    """The bogies (``B1``, ...) that the tuning columns of ``rows`` name, in order."""
    names = {
        key[len(prefix):]
        for row in rows
        for key in row
        for prefix in ("torque_difference_sustained_", "speed_difference_average_curve_")
        if key.startswith(prefix)
    }
    return sorted(names, key=lambda name: (len(name), name))


def _interval(lower: list[tuple[str, float]], upper: list[tuple[str, float]]) -> Interval:
    low_case, low = max(lower, key=lambda item: item[1]) if lower else (None, math.nan)
    high_case, high = min(upper, key=lambda item: item[1]) if upper else (None, math.nan)
    return Interval(low, high, low_case, high_case, lower, upper)


def margins_from_rows(rows: list[dict[str, Any]], bogie: str | None = None) -> EdcsTuning:
    """Both admissible intervals from the rows of a results table (ok rows only), over every
    bogie or, with ``bogie`` (``B1``, ...), over that bogie's columns only (which bogie sets a
    bound: the end bogies carry less and may be limited by adhesion)."""
    torque_lower, torque_upper, speed_lower, speed_upper = [], [], [], []
    tangent_peaks: list[tuple[str, float]] = []
    usable = [r for r in rows if r.get("status") == "ok" and r.get("curve_run") is not None]
    for row in usable:
        case_id = row["case_id"]
        curve = row["curve_run"] == 1.0
        shaft = row.get("shaft_active_fraction")
        if shaft == 1.0 and not curve:
            torque_lower += [
                (case_id, v) for v in _columns(row, "torque_difference_sustained_", bogie)
            ]
            # the switching rule's own signal: the torque request (rows of runs that recorded
            # it), else the reference torque
            maxima = (_columns(row, "torque_request_difference_max_", bogie)
                      or _columns(row, "torque_reference_difference_max_", bogie))
            tangent_peaks += [(case_id, v) for v in maxima]
        elif shaft == 1.0 and curve:
            torque_upper += [
                (case_id, v) for v in _columns(row, "torque_difference_sustained_", bogie)
            ]
        elif shaft == 0.0 and curve:
            speed_lower += [
                (case_id, v)
                for v in _columns(row, "speed_difference_average_after_exit_", bogie)
            ]
            # within the 'on' allowance after the exit (issue 18): a threshold below this
            # switches the shaft on, but later than the allowance
            speed_lower += [
                (case_id, v)
                for v in _columns(row, "speed_difference_average_by_allowance_", bogie)
            ]
            speed_upper += [
                (case_id, v) for v in _columns(row, "speed_difference_average_curve_", bogie)
            ]
    return EdcsTuning(
        torque=_interval(torque_lower, torque_upper),
        speed=_interval(speed_lower, speed_upper),
        n_rows=len(usable),
        tangent_peak=max(tangent_peaks, key=lambda item: item[1]) if tangent_peaks
        else (None, math.nan),
    )


def tune_edcs(study: Study, out_dir: str | Path, **run_options: Any) -> EdcsTuning:
    """Run ``study`` (with the tuning metrics added) into ``out_dir``, then the margins.

    ``run_options`` go to :func:`tramdyn.sweep.run.run_study` (scheduler, workers, ...).
    """
    metrics = list(study.metrics) + [m for m in TUNING_METRICS if m not in study.metrics]
    summary = run_study(replace(study, metrics=metrics), out_dir, **run_options)
    rows = read_results(out_dir)
    tuning = margins_from_rows(rows)
    tuning.summary = summary
    tuning.by_bogie = {bogie: margins_from_rows(rows, bogie) for bogie in bogies_of(rows)}
    return tuning


def plot_tuning(tuning: EdcsTuning, path: str | Path) -> None:
    """Both intervals as a figure (PNG): each case's bound, the admissible band, the paper's."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from tramdyn.io import atomic_path

    figure, axes = plt.subplots(1, 2, figsize=(10, 4))
    panels = (
        (axes[0], tuning.torque, PAPER_TORQUE_THRESHOLD, "torque difference [N m]",
         "tangent sustained (shaft on)", "curve sustained (shaft on)"),
        (axes[1], tuning.speed, PAPER_SPEED_THRESHOLD, "speed difference average [rad/s]",
         "after exit (shaft off)", "in curve (shaft off)"),
    )
    for axis, interval, paper, label, lower_label, upper_label in panels:
        if not interval.bounded:
            # no band where nothing bounds the threshold (an entrance study has no exit cases)
            axis.text(0.5, 0.5, "no case of this study bounds it", ha="center", va="center",
                      transform=axis.transAxes)
            axis.set_ylabel(label)
            axis.set_xticks([])
            axis.set_yticks([])
            continue
        for values, marker, text in (
            (interval.lower_values, "v", lower_label),
            (interval.upper_values, "^", upper_label),
        ):
            if values:
                axis.plot(range(len(values)), [v for _, v in values], marker, label=text)
        if interval.admissible:
            low = interval.low if not math.isnan(interval.low) else axis.get_ylim()[0]
            high = interval.high if not math.isnan(interval.high) else axis.get_ylim()[1]
            axis.axhspan(low, high, color="tab:green", alpha=0.15, label="admissible")
        axis.axhline(paper, color="k", linestyle="--", label=f"paper {paper:g}")
        if interval is tuning.torque and not math.isnan(tuning.tangent_peak[1]):
            axis.axhline(tuning.tangent_peak[1], color="tab:gray", linestyle=":",
                         label="tangent instantaneous max")
        axis.set_xlabel("case")
        axis.set_ylabel(label)
        axis.legend(fontsize=8)
    figure.tight_layout()
    with atomic_path(path) as tmp:
        figure.savefig(tmp, format="png", dpi=100)
    plt.close(figure)
