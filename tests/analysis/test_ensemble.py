"""tramdyn.analysis.ensemble: seed SPECs, ensemble means and ratios, bootstrap intervals."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tramdyn.analysis import ensemble as ens
from tramdyn.errors import InputError


@pytest.mark.parametrize(
    ("spec", "seeds"),
    [
        ("10", tuple(range(1, 11))),
        ("1", (1,)),
        (3, (1, 2, 3)),
        ("4-6", (4, 5, 6)),
        (" 0 - 2 ", (0, 1, 2)),
        ("7-7", (7,)),
        ("9,2,5", (2, 5, 9)),
        ("3, 1", (1, 3)),
        ([4, 2], (2, 4)),
        ((5,), (5,)),  # a list of one seed is that seed, not 1..5
        (range(3, 5), (3, 4)),
        (f"1-{ens.MAX_ENSEMBLE}", tuple(range(1, ens.MAX_ENSEMBLE + 1))),
        (f"{ens.MAX_SEED}-{ens.MAX_SEED}", (ens.MAX_SEED,)),
    ],
)
def test_parse_seeds_accepts(spec, seeds):
    assert ens.parse_seeds(spec) == seeds


@pytest.mark.parametrize(
    "spec",
    ["", "0", "-3", "5-3", "1,1", "1,", ",2", "a", "1.5", "1-2,4", "1..3", True,
     str(ens.MAX_ENSEMBLE + 1), f"0-{ens.MAX_ENSEMBLE}", f"1,{ens.MAX_SEED + 1}",
     [], [1, 1], [-1], [1.5], ["1"]],
)
def test_parse_seeds_rejects_with_one_line_naming_the_option(spec):
    with pytest.raises(InputError) as caught:
        ens.parse_seeds(spec)
    message = str(caught.value)
    assert message.startswith(f"--seeds = {spec!r}" if isinstance(spec, str) else "--seeds =")
    assert "N (seeds 1..N), A-B" in message and "comma list" in message
    assert "\n" not in message


def test_parse_seeds_is_idempotent():
    for spec in ("10", "4-6", "9,2,5", "7-7"):
        seeds = ens.parse_seeds(spec)
        assert ens.parse_seeds(seeds) == seeds


def test_seeds_text():
    assert ens.seeds_text(range(1, 11)) == "1–10"
    assert ens.seeds_text([3, 1]) == "1, 3"
    assert ens.seeds_text([1, 2, 4]) == "1, 2, 4"


def test_bootstrap_hand_cases():
    # two seeds {0, 1}: the resampled means are 0, 0.5, 1 with probabilities 1/4, 1/2, 1/4,
    # so the 5 % and 95 % points are 0 and 1
    assert ens.bootstrap_interval(lambda a: a.mean(axis=1), [0.0, 1.0]) == (0.0, 1.0)
    # {0, 0, 3}: the resampled mean is the number of 3s drawn, Binomial(3, 1/3): P(<= 2) =
    # 26/27 = 0.963 > 0.95 and P(0) = 8/27 > 0.05, so the interval is (0, 2), not (0, 3)
    assert ens.bootstrap_interval(lambda a: a.mean(axis=1), [0.0, 0.0, 3.0]) == (0.0, 2.0)
    # one seed: no spread
    assert ens.bootstrap_interval(lambda a: a.mean(axis=1), [5.0]) == (5.0, 5.0)
    with pytest.raises(ValueError, match="equally long"):
        ens.bootstrap_interval(lambda a, b: a.mean(axis=1), [1.0, 2.0], [1.0])


def test_bootstrap_of_the_mean_matches_the_normal_interval_on_a_large_sample():
    """For n = 400 normal values the percentile bootstrap of the mean is x̄ ± 1.645 s / √n
    (central limit theorem) to within a few % of its half-width."""
    x = np.random.default_rng(42).normal(10.0, 2.0, 400)
    low, high = ens.mean_interval(x)
    half = 1.6449 * x.std(ddof=1) / math.sqrt(x.size)
    assert (low + high) / 2 == pytest.approx(x.mean(), abs=0.05 * half)
    assert (high - low) / 2 == pytest.approx(half, rel=0.05)
    # reproducible: the generator is seeded
    assert ens.mean_interval(x) == (low, high)
    assert ens.mean_interval(x, rng_seed=1) != (low, high)


def test_ratio_keeps_the_pairs_together():
    """Numerator = 2 x denominator seed by seed: every paired resample has ratio 2 exactly,
    although both energies spread by a factor 5 over the seeds."""
    denominator = [100.0, 300.0, 500.0, 200.0]
    statistic = ens.ensemble_ratio([2 * e for e in denominator], denominator, [1, 2, 3, 4])
    assert statistic.value == pytest.approx(2.0)
    assert statistic.ci90 == pytest.approx((2.0, 2.0))
    assert statistic.per_seed == pytest.approx((2.0,) * 4)


def test_ensemble_ratio_is_the_ratio_of_the_means():
    irw, solid = [300.0, 100.0, 200.0], [100.0, 100.0, 100.0]
    statistic = ens.ensemble_ratio(irw, solid, [1, 2, 3])
    assert statistic.value == pytest.approx(2.0)  # 200 / 100, not the mean of 3, 1, 2
    assert statistic.per_seed == pytest.approx((3.0, 1.0, 2.0))
    assert statistic.median == pytest.approx(2.0)
    low, high = statistic.ci90
    assert 1.0 <= low < 2.0 < high <= 3.0
    record = statistic.as_dict()
    assert record["seeds"] == [1, 2, 3] and record["bootstrap"] == ens.BOOTSTRAP
    assert len(record["per_seed"]) == 3


def test_ensemble_mean_leaves_out_seeds_without_a_value():
    statistic = ens.ensemble_mean([1.0, math.nan, 3.0, 8.0], [1, 2, 3, 4])
    assert statistic.seeds == (1, 3, 4) and statistic.missing == (2,)
    assert statistic.value == pytest.approx(4.0)
    assert statistic.median == pytest.approx(3.0)
    assert ens.ensemble_mean([math.nan], [1]) is None
    paired = ens.ensemble_ratio([1.0, 2.0, math.nan], [1.0, math.nan, 1.0], [1, 2, 3])
    assert paired.seeds == (1,) and paired.missing == (2, 3)
