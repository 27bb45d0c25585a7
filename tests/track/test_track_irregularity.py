"""ERRI B176 synthesis (spectrum, variance, determinism, fade-in), per-rail formulas, run-time
interpolation against np.interp, and the CSV contract (round trip and malformed files)."""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.signal import welch

from tramdyn.errors import InputError
from tramdyn.track import (
    COLUMNS,
    COMPONENTS,
    HALF_CONTACT_DISTANCE,
    VERTICAL,
    Irregularity,
    band_variance,
    erri_psd,
    interpolate_column,
    interpolate_rails,
    synthesize_erri,
)
from tramdyn.track.irregularity import erri_lines, synthesis_period

HEADER = (
    "s [m],alignment [m],vertical [m],cross_level [rad],gauge [m],left_lateral [m],"
    "left_vertical [m],right_lateral [m],right_vertical [m]"
)

# -- spectrum and variance ------------------------------------------------------------------


def _octave_ratios(values, step, component, level, band=(3.0, 150.0), segment=2048.0):
    """Mean Welch PSD / mean analytic PSD over the Welch bins of each octave band, computed
    here with scipy directly (not with tramdyn's helper)."""
    frequency, psd_cycles = welch(values, fs=1 / step, nperseg=round(segment / step))
    omega, psd = 2 * np.pi * frequency, psd_cycles / (2 * np.pi)  # per cycle/m -> per rad/m
    low, high = 2 * np.pi / band[1], 2 * np.pi / band[0]
    ratios = []
    edge = low
    while edge < high * (1 - 1e-12):
        top = min(2 * edge, high)
        inside = (omega >= edge) & (omega < top)
        ratios.append(psd[inside].sum() / erri_psd(component, level, omega[inside]).sum())
        edge = top
    return np.array(ratios)


@pytest.mark.parametrize("level,seeds", [("high", (0, 1, 2)), ("low", (7,))])
def test_welch_psd_within_25_percent_per_octave(level, seeds):
    """10 km sample (one synthesis period): every octave of every component within ±25 %."""
    for seed in seeds:
        sample = Irregularity.from_erri(level, 10_000.0, seed=seed)
        for component in COMPONENTS:
            ratios = _octave_ratios(sample.column(component), sample.step, component, level)
            assert ratios.size == 6
            assert np.all(np.abs(ratios - 1.0) < 0.25), (seed, component, ratios)


def test_variance_equals_band_integral():
    """A sample at least min_period long spans one period: variance = ∫S dΩ (fade-in off)."""
    for level in ("low", "high"):
        sample = Irregularity.from_erri(level, 10_000.0, seed=3, fade_in=0.0)
        for component in COMPONENTS:
            # The last row repeats the first (whole period): leave it out.
            variance = np.mean(sample.column(component)[:-1] ** 2)
            expected = band_variance(component, level)
            assert variance == pytest.approx(expected, rel=0.05)
            assert variance == pytest.approx(expected, rel=1e-3)  # what is actually achieved
    # With the default 20 m fade-in, the loss is 0.625 × 20 m / 10 km ≈ 0.1 %.
    faded = Irregularity.from_erri("high", 10_000.0, seed=3)
    variance = np.mean(faded.column("vertical")[:-1] ** 2)
    assert variance == pytest.approx(band_variance("vertical", "high"), rel=0.01)


def test_variance_of_short_windows_is_unbiased_over_seeds():
    """1 km samples (windows of an 8192 m realisation) scatter from seed to seed like a real
    stretch of track; averaged over 100 seeds their variance is the band integral."""
    ratios = {component: [] for component in COMPONENTS}
    for seed in range(100):
        sample = Irregularity.from_erri("high", 1000.0, seed=seed, fade_in=0.0)
        for component in COMPONENTS:
            variance = np.mean(sample.column(component) ** 2)
            ratios[component].append(variance / band_variance(component, "high"))
    for component, values in ratios.items():
        values = np.array(values)
        assert values.mean() == pytest.approx(1.0, abs=0.05), component
        assert values.std() > 0.02, component  # a window really fluctuates


def test_band_integral_magnitudes_of_reference():
    """REFERENCE.md §1: high level, 3-150 m: alignment ≈ 3.5 mm RMS, vertical ≈ 4.7 mm RMS;
    and the quadrature agrees with an independent one of the spectrum typed again here."""
    assert math.sqrt(band_variance("alignment", "high")) == pytest.approx(3.5e-3, rel=0.02)
    assert math.sqrt(band_variance("vertical", "high")) == pytest.approx(4.7e-3, rel=0.02)
    a_v, omega_c, omega_r = 1.080e-6, 0.8246, 0.0206

    def vertical(w):
        return a_v * omega_c**2 / ((w**2 + omega_r**2) * (w**2 + omega_c**2))

    independent = quad(vertical, 2 * np.pi / 150, 2 * np.pi / 3)[0]
    assert band_variance("vertical", "high") == pytest.approx(independent, rel=1e-8)


def test_psd_formulas():
    omega = np.array([0.05, 0.3, 1.7])
    oc, orr, os_, b = 0.8246, 0.0206, 0.4380, 0.75
    for level, (a_v, a_a, a_g) in {
        "low": (4.032e-7, 2.119e-7, 5.32e-8),
        "high": (1.080e-6, 6.125e-7, 1.032e-7),
    }.items():
        w2 = omega**2
        base = oc**2 / ((w2 + orr**2) * (w2 + oc**2))
        np.testing.assert_allclose(erri_psd("vertical", level, omega), a_v * base, rtol=1e-14)
        np.testing.assert_allclose(erri_psd("alignment", level, omega), a_a * base, rtol=1e-14)
        np.testing.assert_allclose(
            erri_psd("cross_level", level, omega),
            a_v / b**2 * base * w2 / (w2 + os_**2),
            rtol=1e-14,
        )
        np.testing.assert_allclose(
            erri_psd("gauge", level, omega), a_g * base * w2 / (w2 + os_**2), rtol=1e-14
        )


# -- the synthesis itself -------------------------------------------------------------------


def test_fft_evaluation_equals_direct_sum_of_cosines():
    """The inverse FFT is only a fast way of summing the cosines: compare with the plain sum."""
    step, length, min_period, seed = 0.25, 100.0, 512.0, 11
    values = synthesize_erri("high", length, seed, (3.0, 150.0), step, min_period)
    n_fft = synthesis_period(length, step, min_period)
    period = n_fft * step
    rng = np.random.default_rng(seed)
    s = np.arange(values["vertical"].size) * step
    for component in COMPONENTS:  # same draw order as the implementation's contract
        k, amplitude = erri_lines(component, "high", (3.0, 150.0), period, n_fft)
        phase = 2 * np.pi * rng.random(k.size)
        omega = 2 * np.pi * k / period
        direct = np.sum(amplitude[:, None] * np.cos(omega[:, None] * s + phase[:, None]), axis=0)
        np.testing.assert_allclose(
            values[component], direct, rtol=0, atol=1e-12 * np.abs(direct).max()
        )
        # Σ a²/2 is the band integral (cells clipped to the band).
        assert np.sum(amplitude**2) / 2 == pytest.approx(band_variance(component, "high"), rel=1e-9)


def test_same_seed_same_track():
    first = Irregularity.from_erri("high", 300.0, seed=2024)
    second = Irregularity.from_erri("high", 300.0, seed=2024)
    assert np.array_equal(first.table, second.table)
    assert not np.allclose(first.table, Irregularity.from_erri("high", 300.0, seed=2025).table)
    # Pinned values: the stream of numpy's PCG64 + the draw order + the line grid are a contract
    # (every machine, every version); if this changes, every stored scenario's track changes.
    pinned = {
        200: [
            -0.001082694036872372,
            -0.007568772700600743,
            0.0009568179100373512,
            -0.00014256587947275345,
        ],
        500: [
            0.0005939327159960454,
            -0.001082106861473765,
            0.0004589427348519051,
            0.0006980253500886472,
        ],
        1000: [
            0.0023207542242246124,
            0.0054658237562968046,
            0.004058267859197565,
            0.00011456180170380228,
        ],
    }
    for row, values in pinned.items():
        np.testing.assert_allclose(first.table[row, :4], values, rtol=1e-9, atol=1e-15)


def test_shorter_sample_is_prefix_of_longer():
    short = Irregularity.from_erri("low", 700.0, seed=5)
    long = Irregularity.from_erri("low", 5000.0, seed=5)
    np.testing.assert_allclose(long.table[: short.n_rows], short.table, rtol=0, atol=1e-15)


def test_fade_in():
    fade = 20.0
    faded = Irregularity.from_erri("high", 200.0, seed=9, fade_in=fade)
    raw = Irregularity.from_erri("high", 200.0, seed=9, fade_in=0.0)
    assert np.all(faded.table[0] == 0.0)
    beyond = faded.s >= fade
    np.testing.assert_array_equal(faded.table[beyond], raw.table[beyond])
    inside = ~beyond
    window = 0.5 * (1 - np.cos(np.pi * faded.s[inside] / fade))
    np.testing.assert_allclose(faded.table[inside], raw.table[inside] * window[:, None], atol=1e-18)
    assert Irregularity.from_erri("high", 200.0, seed=9).source.endswith("fade-in 20 m")


def test_grid_and_perfect_track():
    sample = Irregularity.from_erri("low", 100.1, seed=1, step=0.5)
    assert sample.s_start == 0.0 and sample.step == 0.5
    assert sample.s_end == pytest.approx(100.5) and sample.n_rows == 202  # covers the length
    none = Irregularity.none(50.0)
    assert none.n_rows == 201 and np.all(none.table == 0.0)
    assert np.all(np.array(none.at(np.array([-3.0, 10.0, 80.0]))) == 0.0)


def test_rail_formulas_and_signs():
    """left = centre ± gauge/2 laterally (+y left), ± b·cross_level vertically (left up)."""
    s = np.arange(5) * 0.25
    alignment = np.array([0.0, 1e-3, 0.0, 0.0, 2e-3])
    vertical = np.array([0.0, 0.0, 2e-3, 0.0, -1e-3])
    cross_level = np.array([0.0, 0.0, 0.0, 4e-3, 1e-3])
    gauge = np.array([0.0, 0.0, 0.0, 0.0, 6e-3])
    sample = Irregularity.from_components(0.0, 0.25, alignment, vertical, cross_level, gauge)
    b = HALF_CONTACT_DISTANCE
    np.testing.assert_allclose(sample.column("left_lateral"), alignment + gauge / 2)
    np.testing.assert_allclose(sample.column("right_lateral"), alignment - gauge / 2)
    np.testing.assert_allclose(sample.column("left_vertical"), vertical + b * cross_level)
    np.testing.assert_allclose(sample.column("right_vertical"), vertical - b * cross_level)
    # Positive cross-level: left rail higher; wider gauge: left rail further left (+y).
    assert sample.column("left_vertical")[3] > 0 > sample.column("right_vertical")[3]
    assert sample.column("left_lateral")[4] - sample.column("right_lateral")[4] == pytest.approx(
        alignment[4] * 0 + 6e-3
    )
    # And back from the rails.
    back = Irregularity.from_rails(0.0, 0.25, *(sample.column(n) for n in COLUMNS[4:]))
    np.testing.assert_allclose(back.table, sample.table, atol=1e-18)
    assert s.size == sample.n_rows


# -- run-time interpolation -----------------------------------------------------------------


def test_interpolation_is_the_clamped_cubic_spline():
    """at(), interpolate_rails and interpolate_column give scipy's clamped cubic spline through
    the samples inside the grid, and hold the end values outside."""
    from scipy.interpolate import CubicSpline

    sample = Irregularity.from_erri("high", 60.0, seed=4, fade_in=5.0)
    sample = Irregularity(12.5, sample.step, sample.table)  # grid not starting at 0
    spline = CubicSpline(sample.s, sample.table, axis=0, bc_type="clamped")
    rng = np.random.default_rng(0)
    inside = np.concatenate([rng.uniform(12.5, 72.5, 300), sample.s[[0, 7, -1]]])
    values, slopes = sample.values_and_slopes(inside)
    for j, name in enumerate(COLUMNS):
        np.testing.assert_allclose(getattr(sample.at(inside), name), spline(inside)[:, j],
                                   rtol=0, atol=1e-15)
        np.testing.assert_allclose(slopes[j], spline(inside, 1)[:, j], rtol=0, atol=1e-13)
    out, rail_slopes = np.empty(len(COLUMNS)), np.empty(len(COLUMNS))
    table = sample.spline_table
    for position in inside[::7]:
        interpolate_rails(position, sample.s_start, sample.step, table, out, rail_slopes)
        np.testing.assert_allclose(out, spline(position), rtol=0, atol=1e-15)
        np.testing.assert_allclose(rail_slopes, spline(position, 1), rtol=0, atol=1e-13)
        assert interpolate_column(
            position, sample.s_start, sample.step, table, VERTICAL
        ) == pytest.approx(spline(position)[VERTICAL], abs=1e-15)
    for outside, row in ((-1e3, 0), (5.0, 0), (1e4, -1)):
        interpolate_rails(outside, sample.s_start, sample.step, table, out, rail_slopes)
        np.testing.assert_array_equal(out, sample.table[row])
        assert np.all(rail_slopes == 0.0)
        np.testing.assert_array_equal(np.array(sample.at(outside)), sample.table[row])


def test_rails_smooth_across_grid_points():
    """Value, slope and curvature continuous at every grid point (the straight pieces' slopes
    stepped there); the ends' slope is 0, as outside."""
    sample = Irregularity.from_erri("high", 40.0, seed=4)
    nodes = sample.s[1:-1]
    for offset in (-1e-10, 1e-10):
        values, slopes = sample.values_and_slopes(nodes + offset)
        np.testing.assert_allclose(np.array(values).T, sample.table[1:-1], rtol=0, atol=1e-12)
    h = 1e-5
    below, above = sample.values_and_slopes(nodes - h)[1], sample.values_and_slopes(nodes + h)[1]
    at_node = sample.values_and_slopes(nodes)[1]
    scale = np.max(np.abs(sample.node_slopes), axis=0)
    # slope continuous: the two sides differ by the curvature times 2h only
    jump = np.abs(np.array(above) - np.array(below)).max(axis=1)
    assert np.all(jump <= 1e-3 * scale + 1e-18)
    # curvature continuous: the one-sided differences agree
    left = (np.array(at_node) - np.array(below)) / h
    right = (np.array(above) - np.array(at_node)) / h
    curvature = np.abs(left).max(axis=1) + 1e-18
    assert np.all(np.abs(right - left).max(axis=1) <= 1e-2 * curvature)
    np.testing.assert_allclose(sample.node_slopes[[0, -1]], 0.0, atol=1e-18)


def test_spline_error_on_a_three_metre_wave():
    """The figure the module docstring quotes: (2π step / λ)⁴ / 360 of the amplitude at the
    band's shortest wavelength, against the straight lines' 3.4 %."""
    step, wavelength = 0.25, 3.0
    s = np.arange(0.0, 300.0, step)
    wave = np.sin(2 * np.pi * s / wavelength + 0.3)
    zero = np.zeros_like(s)
    sample = Irregularity.from_components(0.0, step, zero, wave, zero, zero)
    x = np.linspace(100.0, 200.0, 20001)
    error = np.max(np.abs(sample.at(x).vertical - np.sin(2 * np.pi * x / wavelength + 0.3)))
    assert error == pytest.approx((2 * np.pi * step / wavelength) ** 4 / 360, rel=0.05)
    assert error < 1e-2 * (np.pi * step / wavelength) ** 2 / 2


def test_one_km_well_under_a_second():
    Irregularity.from_erri("high", 1000.0, seed=0)  # warm-up (imports, FFT plans)
    best = math.inf
    for seed in range(3):
        start = time.perf_counter()
        Irregularity.from_erri("high", 1000.0, seed=seed)
        best = min(best, time.perf_counter() - start)
    print(f"1 km of the four components: {best * 1e3:.1f} ms")
    assert best < 1.0


# -- bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "kwargs,field",
    [
        ({"level": "medium"}, "level"),
        ({"level": "HIGH"}, "level"),
        ({"length": -5.0}, "length"),
        ({"length": 0.0}, "length"),
        ({"seed": -1}, "seed"),
        ({"seed": 1.5}, "seed"),
        ({"band": (150.0, 3.0)}, "band"),
        ({"band": (3.0,)}, "band"),
        ({"band": (0.4, 150.0)}, "band"),  # below 2 × step
        ({"step": 0.0}, "step"),
        ({"fade_in": -1.0}, "fade_in"),
        ({"fade_in": 1e4}, "fade_in"),
    ],
)
def test_bad_synthesis_input(kwargs, field):
    arguments = {"level": "high", "length": 100.0} | kwargs
    with pytest.raises(InputError) as info:
        Irregularity.from_erri(**arguments)
    message = str(info.value)
    assert field in message and "\n" not in message


# -- CSV contract ---------------------------------------------------------------------------


def test_csv_round_trip(tmp_path):
    sample = Irregularity.from_erri("high", 50.0, seed=8)
    path = sample.to_csv(tmp_path / "track.csv")
    lines = path.read_text().splitlines()
    assert lines[0] == HEADER
    assert len(lines) == sample.n_rows + 1
    back = Irregularity.from_csv(path)
    assert back.step == pytest.approx(sample.step, rel=1e-12)
    np.testing.assert_allclose(back.table, sample.table, rtol=1e-11, atol=1e-18)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["track.csv"]  # no temporary left
    with pytest.raises(InputError, match="output file"):
        sample.to_csv(path)
    Irregularity.none(10.0).to_csv(path, overwrite=True)
    assert np.all(Irregularity.from_csv(path).table == 0.0)


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "in.csv"
    path.write_text(text)
    return path


def test_csv_components_only_or_rails_only(tmp_path):
    rows = "\n".join(f"{10 + 0.5 * i},{i * 1e-4},{-i * 1e-4},{i * 1e-5},{1e-4}" for i in range(6))
    path = _write(
        tmp_path, "s [m], alignment [m], vertical [m], cross_level [rad], gauge [m]\n" + rows
    )
    sample = Irregularity.from_csv(path)
    assert sample.s_start == 10.0 and sample.step == 0.5 and sample.n_rows == 6
    np.testing.assert_allclose(sample.column("left_lateral"), np.arange(6) * 1e-4 + 0.5e-4)
    # Per-rail columns only, in another order.
    rows = "\n".join(f"{1e-3},{0.25 * i},{2e-3},{-1e-3},{0.0}" for i in range(4))
    path = _write(
        tmp_path,
        "right_lateral [m],s [m],left_lateral [m],left_vertical [m],right_vertical [m]\n" + rows,
    )
    sample = Irregularity.from_csv(path)
    np.testing.assert_allclose(sample.column("gauge"), 1e-3)
    np.testing.assert_allclose(sample.column("alignment"), 1.5e-3)
    np.testing.assert_allclose(sample.column("cross_level"), -1e-3 / 1.5)


GOOD_ROWS = "0,0,0,0,0\n0.25,0,0,0,0\n0.5,0,0,0,0\n"
COMPONENT_HEADER = "s [m],alignment [m],vertical [m],cross_level [rad],gauge [m]\n"


@pytest.mark.parametrize(
    "text,fragment",
    [
        ("", "header"),
        ("s,alignment,vertical,cross_level,gauge\n" + GOOD_ROWS, "name [unit]"),
        ("s [m],alignment [mm],vertical [m],cross_level [rad],gauge [m]\n" + GOOD_ROWS, "unit"),
        ("s [m],alignment [m],vertical [m],cross_level [m],gauge [m]\n" + GOOD_ROWS, "unit"),
        ("s [m],wobble [m],vertical [m],cross_level [rad],gauge [m]\n" + GOOD_ROWS, "wobble"),
        ("s [m],s [m],vertical [m],cross_level [rad],gauge [m]\n" + GOOD_ROWS, "once"),
        ("s [m],alignment [m],vertical [m],cross_level [rad]\n0,0,0,0\n1,0,0,0\n", "columns"),
        ("alignment [m],vertical [m],cross_level [rad],gauge [m]\n0,0,0,0\n0,0,0,0\n", "columns"),
        (COMPONENT_HEADER + "0,0,0,0,0\n0.25,0,x,0,0\n", "line 3"),
        (COMPONENT_HEADER + "0,0,0,0,0\n0.25,0,nan,0,0\n", "finite"),
        (COMPONENT_HEADER + "0,0,0,0,0\n0.25,0,0,0\n", "values"),
        (COMPONENT_HEADER + "0,0,0,0,0\n", "rows"),
        (COMPONENT_HEADER + "0,0,0,0,0\n0.25,0,0,0,0\n0.6,0,0,0,0\n", "spacing"),
        (COMPONENT_HEADER + "0,0,0,0,0\n-0.25,0,0,0,0\n", "increasing"),
        (
            HEADER + "\n" + "0,0,0,0,0,0,0,0,0\n0.25,1e-3,0,0,0,0,0,0,0\n",  # rails != components
            "left_lateral",
        ),
    ],
)
def test_malformed_csv(tmp_path, text, fragment):
    path = _write(tmp_path, text)
    with pytest.raises(InputError) as info:
        Irregularity.from_csv(path)
    message = str(info.value)
    assert fragment in message and "\n" not in message


def test_missing_csv(tmp_path):
    with pytest.raises(InputError, match="existing file"):
        Irregularity.from_csv(tmp_path / "nope.csv")
