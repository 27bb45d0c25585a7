"""Statistics over an ensemble of irregularity seeds: seed lists, means, ratios of means and
their bootstrap intervals.

A number that depends on a random irregularity sample is a draw from a distribution, so the
reproduction reports it over seeds: the mean over the seeds (a ratio as the ratio of the mean
energies, which weighs each seed by its energy like a longer run on one track would), the
median of the per-seed values, and a 90 % percentile-bootstrap interval of that statistic
(Efron & Tibshirani 1993, ch. 13). Seeds are resampled with replacement; for a ratio the
numerator and the denominator of one seed stay together, because both ran on the same track.
The bootstrap's generator is seeded (:data:`BOOTSTRAP`), so an interval is reproducible.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from tramdyn.errors import InputError

#: seeds 1..DEFAULT_SEEDS unless asked otherwise (the house rule: >= 10 seeds)
DEFAULT_SEEDS = 10
#: the largest irregularity seed the scenario schema accepts
MAX_SEED = 2**32 - 1
#: the most seeds one SPEC may name: a guard against a typo (10 000 seeds of the tangent case
#: alone are about a day of runs on 2 cores), not a statistical limit
MAX_ENSEMBLE = 10_000
#: percentile bootstrap: level of the interval, number of resamples, seed of its generator.
#: 10 000 resamples put the Monte-Carlo error of a 5 % / 95 % percentile near 0.2 % of the
#: interval's width (standard error of a quantile, p(1-p)/n), cheap on 10 seeds.
BOOTSTRAP = {"level": 0.90, "resamples": 10_000, "rng_seed": 0}

_SEEDS_ALLOWED = (
    "N (seeds 1..N), A-B (seeds A to B) or a comma list of distinct seeds: "
    f"integers 0..{MAX_SEED}, at most {MAX_ENSEMBLE} seeds"
)


def parse_seeds(spec: str | int | Sequence[int], field: str = "--seeds") -> tuple[int, ...]:
    """The seeds of a SPEC, sorted: ``N`` means 1..N, ``A-B`` A..B, ``a,b,c`` those seeds.

    One seed ``k`` alone is ``k-k`` (``k`` alone means 1..k). Raises
    :class:`~tramdyn.errors.InputError` naming ``field`` for anything else (an empty spec,
    N < 1, B < A, a repeated seed, a seed outside 0 .. 2^32 - 1, more than
    :data:`MAX_ENSEMBLE` seeds).
    """
    if isinstance(spec, bool):
        raise InputError(field, spec, _SEEDS_ALLOWED)
    if not isinstance(spec, int | str):  # a list of seeds (a parsed SPEC, too)
        seeds = list(spec)
        if (
            not seeds
            or not all(isinstance(s, int | np.integer) and not isinstance(s, bool) for s in seeds)
            or len(set(seeds)) != len(seeds)
            or not 0 <= min(seeds) <= max(seeds) <= MAX_SEED
            or len(seeds) > MAX_ENSEMBLE
        ):
            raise InputError(field, spec, _SEEDS_ALLOWED)
        return tuple(sorted(int(s) for s in seeds))
    text = str(spec).strip()
    count = re.fullmatch(r"\d+", text)
    span = re.fullmatch(r"(\d+)\s*-\s*(\d+)", text)
    listed = [part.strip() for part in text.split(",")]
    if count:
        if not 1 <= int(text) <= MAX_ENSEMBLE:
            raise InputError(field, spec, _SEEDS_ALLOWED)
        seeds = list(range(1, int(text) + 1))
    elif span:
        first, last = int(span[1]), int(span[2])
        if last < first or last > MAX_SEED or last - first >= MAX_ENSEMBLE:
            raise InputError(field, spec, _SEEDS_ALLOWED + ", A <= B")
        seeds = list(range(first, last + 1))
    elif len(listed) > 1 and all(re.fullmatch(r"\d+", part) for part in listed):
        seeds = [int(part) for part in listed]
        if len(set(seeds)) != len(seeds) or max(seeds) > MAX_SEED or len(seeds) > MAX_ENSEMBLE:
            raise InputError(field, spec, _SEEDS_ALLOWED)
    else:
        raise InputError(field, spec, _SEEDS_ALLOWED)
    return tuple(sorted(seeds))


def seeds_text(seeds: Sequence[int]) -> str:
    """``1–10`` for a run of consecutive seeds, else ``1, 3, 7``."""
    seeds = sorted(seeds)
    if not seeds:
        return "none"
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}–{seeds[-1]}"
    return ", ".join(str(s) for s in seeds)


def bootstrap_interval(
    statistic: Callable[..., np.ndarray],
    *samples: Sequence[float],
    level: float = BOOTSTRAP["level"],
    resamples: int = BOOTSTRAP["resamples"],
    rng_seed: int = BOOTSTRAP["rng_seed"],
) -> tuple[float, float]:
    """Percentile-bootstrap interval of ``statistic(*samples)`` at ``level``.

    ``samples`` are equally long, paired by index (seed); each resample draws indices with
    replacement once and applies them to every sample. ``statistic`` receives arrays of shape
    (resamples, n) and returns one value per row.
    """
    arrays = [np.asarray(s, float) for s in samples]
    n = arrays[0].size
    if n == 0 or any(a.size != n for a in arrays):
        raise ValueError("bootstrap samples must be non-empty and equally long")
    index = np.random.default_rng(rng_seed).integers(0, n, (int(resamples), n))
    values = statistic(*(a[index] for a in arrays))
    tail = 50.0 * (1.0 - level)
    low, high = np.percentile(values, [tail, 100.0 - tail])
    return float(low), float(high)


def _row_mean(a: np.ndarray) -> np.ndarray:
    return a.mean(axis=-1)


def _row_ratio_of_means(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a.mean(axis=-1) / b.mean(axis=-1)


def mean_interval(values: Sequence[float], **bootstrap) -> tuple[float, float]:
    """Bootstrap interval of the mean of ``values`` (keywords of :func:`bootstrap_interval`)."""
    return bootstrap_interval(_row_mean, values, **bootstrap)


def ratio_interval(
    numerator: Sequence[float], denominator: Sequence[float], **bootstrap
) -> tuple[float, float]:
    """Paired bootstrap interval of mean(numerator) / mean(denominator)."""
    return bootstrap_interval(_row_ratio_of_means, numerator, denominator, **bootstrap)


@dataclass(frozen=True)
class EnsembleStatistic:
    """One number over an ensemble of seeds.

    ``value``: the mean over the seeds (for a ratio: the ratio of the means); ``median``: the
    median of the per-seed values; ``ci90``: the bootstrap interval of ``value``;
    ``per_seed`` / ``seeds``: the value of each seed that has one (same order);
    ``missing``: seeds of the ensemble without a value (e.g. no switching event).
    """

    value: float
    median: float
    ci90: tuple[float, float]
    per_seed: tuple[float, ...]
    seeds: tuple[int, ...]
    missing: tuple[int, ...] = ()

    def as_dict(self) -> dict:
        return {
            "value": self.value,
            "median": self.median,
            "ci90": list(self.ci90),
            "per_seed": list(self.per_seed),
            "seeds": list(self.seeds),
            "missing_seeds": list(self.missing),
            "bootstrap": dict(BOOTSTRAP),
        }


def _finite_pairs(seeds, *columns):
    rows = [
        (seed, *values)
        for seed, *values in zip(seeds, *columns, strict=True)
        if all(v is not None and math.isfinite(v) for v in values)
    ]
    used = tuple(int(r[0]) for r in rows)
    missing = tuple(int(s) for s in seeds if int(s) not in used)
    return used, [np.array([r[k + 1] for r in rows], float) for k in range(len(columns))], missing


def ensemble_mean(values: Sequence[float], seeds: Sequence[int]) -> EnsembleStatistic | None:
    """Mean, median and bootstrap interval of the mean over the seeds with a finite value
    (``None`` when no seed has one)."""
    used, (x,), missing = _finite_pairs(seeds, values)
    if not used:
        return None
    return EnsembleStatistic(
        value=float(x.mean()),
        median=float(np.median(x)),
        ci90=mean_interval(x),
        per_seed=tuple(float(v) for v in x),
        seeds=used,
        missing=missing,
    )


def ensemble_ratio(
    numerator: Sequence[float], denominator: Sequence[float], seeds: Sequence[int]
) -> EnsembleStatistic | None:
    """Ratio of the means of two paired ensembles (same seeds), its paired bootstrap interval,
    and the per-seed ratios with their median (``None`` when no seed has both)."""
    used, (a, b), missing = _finite_pairs(seeds, numerator, denominator)
    if not used:
        return None
    per_seed = a / b
    return EnsembleStatistic(
        value=float(a.mean() / b.mean()),
        median=float(np.median(per_seed)),
        ci90=ratio_interval(a, b),
        per_seed=tuple(float(v) for v in per_seed),
        seeds=used,
        missing=missing,
    )
