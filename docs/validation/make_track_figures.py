"""Figures and numbers of docs/validation/track.md.

Run from the repository root:  python docs/validation/make_track_figures.py
Writes track_psd_high.png, track_psd_low.png and track_layout.png next to this file and prints
the tables of the page (markdown) on stdout.
"""

from __future__ import annotations

import math
import tempfile
import time
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numba  # noqa: E402
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402
from scipy.special import fresnel  # noqa: E402

from tramdyn.track import (  # noqa: E402
    COMPONENTS,
    Curve,
    Irregularity,
    Tangent,
    TrackLayout,
    Transition,
    band_variance,
    interpolate_rails,
    octave_band_ratios,
    track_state,
)
from tramdyn.track.plotting import plot_irregularity_psd, plot_layout  # noqa: E402

HERE = Path(__file__).resolve().parent
SEEDS = range(50)


def psd_figures() -> None:
    for level in ("high", "low"):
        sample = Irregularity.from_erri(level, 10_000.0, seed=0)
        fig = plot_irregularity_psd(sample, HERE / f"track_psd_{level}.png")
        plt.close(fig)


def octave_table() -> None:
    print("\n### Welch PSD / ERRI PSD per octave band, 10 km samples, 50 seeds\n")
    header = None
    # Only "high": with the same seed a "low" sample is the "high" one times a constant per
    # component (the spectra differ only by their factor A), so its ratios are identical.
    for level in ("high",):
        deviations = {c: [] for c in COMPONENTS}
        for seed in SEEDS:
            sample = Irregularity.from_erri(level, 10_000.0, seed=seed)
            for component in COMPONENTS:
                ratios = octave_band_ratios(sample.column(component), sample.step, component, level)
                if header is None:
                    header = [f"{r[0]:.4g}-{r[1]:.4g} m" for r in ratios]
                    print("| level | component | " + " | ".join(header) + " |")
                    print("|---|---|" + "---|" * len(header))
                deviations[component].append([r[2] - 1.0 for r in ratios])
        for component in COMPONENTS:
            values = np.array(deviations[component])
            cells = [
                f"{100 * m:+.1f} / {100 * w:.1f}"
                for m, w in zip(values.mean(0), np.abs(values).max(0), strict=True)
            ]
            print(f"| {level} | {component} | " + " | ".join(cells) + " |")
    print("\n(cell: mean deviation / largest |deviation| over the 50 seeds, in %)")


def variance_table() -> None:
    print("\n### Variance against the band integral\n")
    print(
        "| level | component | band RMS √∫S dΩ | 10 km, seed 0, no fade-in: ratio "
        "| 10 km, seed 0, 20 m fade-in: RMS (ratio) "
        "| 1 km, 100 seeds: mean ± std of ratio | 5 km, 100 seeds: mean ± std |"
    )
    print("|---|---|---|---|---|---|---|")
    for level in ("high", "low"):
        windows = {length: {c: [] for c in COMPONENTS} for length in (1000.0, 5000.0)}
        for length in windows:
            for seed in range(100):
                sample = Irregularity.from_erri(level, length, seed=seed, fade_in=0.0)
                for component in COMPONENTS:
                    variance = np.mean(sample.column(component) ** 2)
                    windows[length][component].append(variance / band_variance(component, level))
        full = Irregularity.from_erri(level, 10_000.0, seed=0)
        unfaded = Irregularity.from_erri(level, 10_000.0, seed=0, fade_in=0.0)
        for component in COMPONENTS:
            unit, scale = ("mrad", 1e3) if component == "cross_level" else ("mm", 1e3)
            expected = band_variance(component, level)
            variance = np.mean(full.column(component)[:-1] ** 2)
            exact = np.mean(unfaded.column(component)[:-1] ** 2) / expected
            w1 = np.array(windows[1000.0][component])
            w5 = np.array(windows[5000.0][component])
            print(
                f"| {level} | {component} | {math.sqrt(expected) * scale:.3f} {unit} "
                f"| {exact:.6f} "
                f"| {math.sqrt(variance) * scale:.3f} {unit} ({variance / expected:.4f}) "
                f"| {w1.mean():.3f} ± {w1.std():.3f} | {w5.mean():.3f} ± {w5.std():.3f} |"
            )


def layout_checks() -> None:
    print("\n### Layout closed forms\n")
    # Tangent - curve - tangent.
    a, radius, arc, b = 30.0, 100.0, 60.0, 40.0
    layout = TrackLayout([Tangent(a), Curve(radius, arc, "left"), Tangent(b)])
    s = np.linspace(a, a + arc + b, 2001)
    state = layout.state(s)
    phi = np.clip((s - a) / radius, 0, arc / radius)
    past = np.clip(s - a - arc, 0, None)
    x_ref = a + radius * np.sin(phi) + past * math.cos(arc / radius)
    y_ref = radius * (1 - np.cos(phi)) + past * math.sin(arc / radius)
    print(
        f"- tangent 30 m, left curve R 100 m × 60 m, tangent 40 m: max |Δx| "
        f"{np.abs(state.x - x_ref).max():.1e} m, max |Δy| {np.abs(state.y - y_ref).max():.1e} m, "
        f"max |Δheading| {np.abs(state.heading - phi).max():.1e} rad; end heading "
        f"{state.heading[-1]:.12f} rad (L/R = {arc / radius:.12f})"
    )
    # Tangent - clothoid - curve.
    a, length, radius = 50.0, 40.0, 80.0
    layout = TrackLayout([Tangent(a), Transition(length), Curve(radius, 100.0, "left", 0.09)])
    u = np.linspace(0, length, 401)
    state = layout.state(a + u)
    scale = math.sqrt(math.pi * radius * length)
    fs, fc = fresnel(u / scale)
    end = layout.state(np.array([a + length]))
    tau = length / (2 * radius)
    shift = end.y[0] - radius * (1 - math.cos(tau))
    print(
        f"- tangent 50 m, clothoid 40 m, curve R 80 m: max |Δx|, |Δy| against Fresnel integrals "
        f"{np.abs(state.x - a - scale * fc).max():.1e} m, {np.abs(state.y - scale * fs).max():.1e}"
        f" m; end point x − 50 = {end.x[0] - a:.9f} m, y = {end.y[0]:.9f} m, heading "
        f"{end.heading[0]:.12f} rad (L/2R = {tau:.12f}); shift p = {shift:.6f} m "
        f"(L²/24R − L⁴/2688R³ = {length**2 / (24 * radius) - length**4 / (2688 * radius**3):.6f})"
    )

    # Mirror.
    def build(direction):
        return TrackLayout(
            [Tangent(15.0), Transition(20.0), Curve(60.0, 35.0, direction, 0.05), Tangent(10.0)]
        )

    s = np.linspace(-5, 90, 951)
    left, right = build("left").state(s), build("right").state(s)
    mirror = max(
        np.abs(right.y + left.y).max(),
        np.abs(right.x - left.x).max(),
        np.abs(right.heading + left.heading).max(),
        np.abs(right.cant + left.cant).max(),
    )
    print(f"- left/right mirror: largest departure from (x, −y, −heading, −cant) {mirror:.1e}")
    # ODE reference on a compound/reverse layout.
    segments = [
        Tangent(12.0),
        Transition(18.0),
        Curve(45.0, 30.0, "left"),
        Transition(22.0),
        Curve(120.0, 25.0, "left"),
        Transition(30.0),
        Curve(70.0, 40.0, "right"),
    ]
    layout = TrackLayout(segments)
    s_eval = np.linspace(0, layout.length - 1e-9, 500)

    def rhs(s, z):
        curvature = float(layout.state(np.array([s])).curvature[0])
        return [curvature, math.cos(z[0]), math.sin(z[0])]

    solution = solve_ivp(
        rhs,
        (0, layout.length - 1e-9),
        [0, 0, 0],
        t_eval=s_eval,
        rtol=1e-12,
        atol=1e-12,
        method="DOP853",
        first_step=1e-3,
        max_step=0.5,
    )
    state = layout.state(s_eval)
    error = max(np.abs(state.x - solution.y[1]).max(), np.abs(state.y - solution.y[2]).max())
    print(
        f"- compound + reverse layout (177 m) against an ODE integration of its curvature: max "
        f"position error {error:.1e} m"
    )
    fig = plot_layout(
        TrackLayout(
            [
                Tangent(20.0),
                Transition(15.0),
                Curve(50.0, 40.0, "left", 0.06),
                Transition(15.0),
                Tangent(15.0),
                Curve(25.0, 30.0, "right"),
                Tangent(20.0),
            ]
        ),
        HERE / "track_layout.png",
    )
    plt.close(fig)


@numba.njit
def _many_track_states(s, arrays_start, k, dk, c, dc, h, x, y):
    total = 0.0
    for j in range(s.shape[0]):
        total += track_state(s[j], arrays_start, k, dk, c, dc, h, x, y)[0]
    return total


@numba.njit
def _many_interpolations(s, s_start, step, table, out, slopes):
    total = 0.0
    for j in range(s.shape[0]):
        interpolate_rails(s[j], s_start, step, table, out, slopes)
        total += out[0] + slopes[0]
    return total


def timing() -> None:
    print("\n### Timing (2-core shared machine, best of 5)\n")

    def best(function, repeat=5):
        times = []
        for _ in range(repeat):
            start = time.perf_counter()
            function()
            times.append(time.perf_counter() - start)
        return min(times)

    Irregularity.from_erri("high", 1000.0)
    for length in (1000.0, 10_000.0, 100_000.0):
        seconds = best(lambda length=length: Irregularity.from_erri("high", length, seed=1))
        print(
            f"- ERRI sample, four components + rails, {length / 1000:g} km: {seconds * 1e3:.1f} ms"
        )
    sample = Irregularity.from_erri("high", 1000.0)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "timing.csv"
        write = best(lambda: sample.to_csv(path, overwrite=True))
        read = best(lambda: Irregularity.from_csv(path))
    print(f"- CSV of 1 km (4001 rows): write {write * 1e3:.0f} ms, read {read * 1e3:.0f} ms")
    layout = TrackLayout(
        [Tangent(20.0), Transition(15.0), Curve(50.0, 40.0, "left", 0.06), Tangent(20.0)]
    )
    s = np.random.default_rng(0).uniform(-10, 110, 1_000_000)
    _many_track_states(s[:10], *layout.arrays)
    seconds = best(lambda: _many_track_states(s, *layout.arrays))
    print(f"- `track_state` (numba, mixed segments incl. clothoid): {seconds:.3f} µs per call")
    out, slopes = np.empty(8), np.empty(8)
    table = sample.spline_table
    _many_interpolations(s[:10], sample.s_start, sample.step, table, out, slopes)
    seconds = best(
        lambda: _many_interpolations(s, sample.s_start, sample.step, table, out, slopes)
    )
    print(f"- `interpolate_rails` (numba, cubic spline, 8 columns and their slopes): "
          f"{seconds:.3f} µs per call")


if __name__ == "__main__":
    psd_figures()
    octave_table()
    variance_table()
    layout_checks()
    timing()
