"""Track irregularity on an even grid of s: ERRI B176 synthesis, measured data (CSV), run-time
interpolation.

Components (track frame x forward, y left, z up; SI units):

- ``alignment`` [m]: lateral displacement of the track centre line, + to the left (+y);
- ``vertical`` [m]: vertical level of the centre line, + up;
- ``cross_level`` [rad]: roll angle of the line joining the two contact points, + when the left
  rail is higher (same sign as the layout's cant);
- ``gauge`` [m]: deviation of the gauge from nominal, + wider.

Per-rail displacements, with b = 0.75 m half the distance between contact points::

    left_lateral   = alignment + gauge / 2      right_lateral  = alignment - gauge / 2
    left_vertical  = vertical + b * cross_level right_vertical = vertical - b * cross_level

(a wider gauge moves the left rail to +y and the right rail to -y; a positive cross-level
raises the left rail; small angles, so b·sin(cross_level) is taken as b·cross_level).

Synthesis (:meth:`Irregularity.from_erri`): a sum of cosines per component,
``z(s) = Σ a_k cos(Ω_k s + φ_k)``, with lines Ω_k = k ΔΩ, ΔΩ = 2π / P, on the grid of a
period ``P = n_fft · step = max(grid length of the sample, min_period)``, amplitudes
``a_k = sqrt(2 ∫_cell S dΩ)`` over each line's cell [Ω_k ∓ ΔΩ/2] clipped to the band (so
Σ a_k²/2 = ∫_band S dΩ exactly, closed form of the integral), and phases φ_k uniform on
[0, 2π) drawn from ``numpy.random.default_rng(seed).random`` for alignment, vertical,
cross-level and gauge, in that order. The sum is evaluated on the grid with one inverse real
FFT (the same numbers as the direct sum, in O(n log n)). Consequences:

- the same (level, length, seed, band, step) gives the same track on every machine (PCG64
  and its uniform-double draw are platform-independent); for lengths up to ``min_period``
  (default 8192 m) a shorter sample is the beginning of a longer one, beyond it every length
  is its own realisation;
- a sample at least ``min_period`` long spans exactly one period: its variance equals the band
  integral (orthogonality of the lines) and its spectrum the ERRI curve, for every seed. A
  shorter sample, or a window of a sample, fluctuates from seed to seed like a stretch of real
  track (docs/validation/track.md measures how much).

A fade-in (raised cosine over ``fade_in`` metres) makes the run start on perfect track.

Run time: the rails between the grid points are the clamped cubic spline through the samples
(C2: position, slope and curvature continuous; slope 0 at both ends, where the values are held
beyond, so the rails never step). :attr:`Irregularity.spline_table` holds the node values and
the spline's node slopes, and :func:`interpolate_rails` / :func:`interpolate_column` (numba)
evaluate the cubic Hermite piece of a row in O(1). Why a spline and not the straight lines of
the samples: between straight pieces the rails' slopes, and so the contact velocities V·z',
step at every grid point (every 25 ms per axle at 10 m/s with the 0.25 m grid), an excitation
the ERRI band (3-150 m, below 3.3 Hz at 10 m/s) does not contain; it rang the axles' ~300 Hz
Hertz-contact modes, made B1's single-wheel peak lateral forces on irregular tangent track
depend on the step (up to 30 % off rk4 at 1/24 ms with the default solver) and made the
error-controlled steps land on every grid point (issue 19, docs/model.md "Integration"). The
spline's own error on a wave of wavelength λ is about (2π · step / λ)⁴ / 360 of its amplitude
(2.1e-4 at 3 m with 0.25 m, tests/track), against the straight lines' (π · step / λ)² / 2
(3.4 %).
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np

from tramdyn.errors import InputError
from tramdyn.io import atomic_path
from tramdyn.kernel import kernel
from tramdyn.track.erri import (
    COMPONENT_UNITS,
    COMPONENTS,
    DEFAULT_BAND,
    HALF_CONTACT_DISTANCE,
    band_omega,
    check_band,
    check_level,
    erri_psd_integral,
)

#: Per-rail columns, in the order of the CSV contract.
RAIL_COLUMNS: tuple[str, ...] = ("left_lateral", "left_vertical", "right_lateral", "right_vertical")
#: Columns of :attr:`Irregularity.table` (and of the CSV after ``s``): **contract**.
COLUMNS: tuple[str, ...] = COMPONENTS + RAIL_COLUMNS
UNITS: dict[str, str] = {"s": "m", **COMPONENT_UNITS, **{name: "m" for name in RAIL_COLUMNS}}

#: Column indices of the table, for numba callers.
ALIGNMENT, VERTICAL, CROSS_LEVEL, GAUGE = 0, 1, 2, 3
LEFT_LATERAL, LEFT_VERTICAL, RIGHT_LATERAL, RIGHT_VERTICAL = 4, 5, 6, 7

#: Default grid step [m] and fade-in length [m].
DEFAULT_STEP = 0.25
DEFAULT_FADE_IN = 20.0
#: Default shortest synthesis period [m]: samples up to this long are prefixes of each other.
DEFAULT_MIN_PERIOD = 8192.0
#: Largest number of grid points of a synthesis period (memory bound, ~4000 km at 0.25 m).
MAX_GRID_POINTS = 2**24
#: Fewest rows an irregularity table may have (a spline piece needs two).
MIN_ROWS = 2


class IrregularityValues(NamedTuple):
    """Irregularity at given positions (arrays shaped like the input s); units as in COLUMNS."""

    alignment: np.ndarray
    vertical: np.ndarray
    cross_level: np.ndarray
    gauge: np.ndarray
    left_lateral: np.ndarray
    left_vertical: np.ndarray
    right_lateral: np.ndarray
    right_vertical: np.ndarray


# -- run-time kernels ---------------------------------------------------------------------------


@kernel
def _grid_position(s, s_start, step, n_rows):
    """(lower row, fraction) of s on the even grid, clamped to the table."""
    position = (s - s_start) / step
    if position <= 0.0:
        return 0, 0.0
    row = int(position)
    if row >= n_rows - 1:
        return n_rows - 2, 1.0
    return row, position - row


@kernel
def hermite_piece(u, p0, m0, p1, m1, step):
    """Value and d/ds of a cubic Hermite piece at the fraction u of it: node values p0, p1,
    node slopes times the grid step m0, m1. Scalars in the kernels; numpy arrays through
    ``hermite_piece.py_func`` (:meth:`Irregularity.values_and_slopes`), the same arithmetic."""
    u2 = u * u
    u3 = u2 * u
    value = ((2.0 * u3 - 3.0 * u2 + 1.0) * p0 + (u3 - 2.0 * u2 + u) * m0
             + (-2.0 * u3 + 3.0 * u2) * p1 + (u3 - u2) * m1)
    slope = ((6.0 * u2 - 6.0 * u) * p0 + (3.0 * u2 - 4.0 * u + 1.0) * m0
             + (-6.0 * u2 + 6.0 * u) * p1 + (3.0 * u2 - 2.0 * u) * m1) / step
    return value, slope


@kernel
def _hermite(table, row, fraction, step, column, n_columns):
    """:func:`hermite_piece` of ``column`` between ``row`` and ``row`` + 1: the node values are
    ``table[:, column]``, the node slopes ``table[:, n_columns + column]``."""
    return hermite_piece(
        fraction, table[row, column], table[row, n_columns + column] * step,
        table[row + 1, column], table[row + 1, n_columns + column] * step, step,
    )


@kernel
def interpolate_column(s, s_start, step, spline_table, column):
    """Value of one ``column`` at s [m]: the cubic spline on the even grid, O(1).
    ``spline_table`` is :attr:`Irregularity.spline_table` (node values, then node slopes)."""
    n_columns = spline_table.shape[1] // 2
    row, fraction = _grid_position(s, s_start, step, spline_table.shape[0])
    value, _ = _hermite(spline_table, row, fraction, step, column, n_columns)
    return value


@kernel
def interpolate_rails(s, s_start, step, spline_table, out, slopes):
    """Every column at s [m] into ``out`` and its d/ds [1 or rad/m] into ``slopes`` (length
    ``out.size`` <= the table's columns): the cubic spline; outside the grid the end values are
    held (the end of the first or last piece, whose slope is the clamped spline's 0)."""
    n_columns = spline_table.shape[1] // 2
    row, fraction = _grid_position(s, s_start, step, spline_table.shape[0])
    for column in range(out.shape[0]):
        out[column], slopes[column] = _hermite(
            spline_table, row, fraction, step, column, n_columns
        )


def clamped_spline_slopes(values: np.ndarray, step: float) -> np.ndarray:
    """Node slopes of the clamped cubic spline through ``values`` (rows on an even grid of
    ``step``, every column its own curve): m_{i-1} + 4 m_i + m_{i+1} = 3 (y_{i+1} - y_{i-1}) /
    step inside, m = 0 at both ends. scipy's ``CubicSpline(bc_type="clamped")`` gives the same
    (tests/track), but scipy.interpolate costs 0.5 s of import on every start; the tridiagonal
    solve is scipy.linalg's (imported anyway: numba's BLAS)."""
    from scipy.linalg import solve_banded

    rows = values.shape[0]
    slopes = np.zeros_like(values, dtype=float)
    if rows < 3:
        return slopes
    inner = rows - 2
    bands = np.empty((3, inner))
    bands[0], bands[1], bands[2] = 1.0, 4.0, 1.0
    right = 3.0 * (values[2:] - values[:-2]) / step
    slopes[1:-1] = solve_banded((1, 1), bands, right)
    return np.ascontiguousarray(slopes)


# -- synthesis ----------------------------------------------------------------------------------


def _check_positive(field: str, value: object, unit: str = "m") -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(field, value, f"a finite number > 0 [{unit}]")
    number = float(value)
    if not math.isfinite(number) or number <= 0.0:
        raise InputError(field, value, f"a finite number > 0 [{unit}]")
    return number


def _check_seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or int(seed) < 0:
        raise InputError("seed", seed, "an integer >= 0")
    return int(seed)


def synthesis_period(length: float, step: float, min_period: float = DEFAULT_MIN_PERIOD) -> int:
    """Number of grid points n_fft of the synthesis period (period = n_fft · step) for a sample
    covering ``length`` [m]: the grid length of the sample, but at least ``min_period``.

    A sample at least ``min_period`` long therefore spans exactly one period (its variance and
    spectrum are those of the lines, whatever the seed); shorter samples are the beginning of
    the same ``min_period`` realisation.
    """
    intervals = int(math.ceil(length / step - 1e-9))
    n_fft = max(intervals, int(math.ceil(min_period / step - 1e-9)), 4)
    if n_fft > MAX_GRID_POINTS:
        raise InputError(
            "irregularity length / step",
            f"{length:g} m / {step:g} m",
            f"at most {MAX_GRID_POINTS} grid points per synthesis period",
        )
    return n_fft


def erri_lines(
    component: str,
    level: str,
    band: Sequence[float],
    period: float,
    n_fft: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Line indices k (Ω_k = 2π k / period) and amplitudes a_k of one component.

    a_k² / 2 is the integral of the PSD over the line's cell [Ω_k - ΔΩ/2, Ω_k + ΔΩ/2] clipped
    to the band (closed form, :func:`erri_psd_integral`), so that Σ a_k² / 2 = ∫_band S dΩ.
    """
    omega_min, omega_max = band_omega(band)
    d_omega = 2.0 * math.pi / period
    k_low = max(1, int(math.floor(omega_min / d_omega + 0.5)))
    k_high = min(n_fft // 2 - 1, int(math.ceil(omega_max / d_omega - 0.5)))
    k = np.arange(k_low, k_high + 1)
    cell_low = np.maximum((k - 0.5) * d_omega, omega_min)
    cell_high = np.minimum((k + 0.5) * d_omega, omega_max)
    width = cell_high - cell_low
    keep = width > 0.0
    k, cell_low, width = k[keep], cell_low[keep], width[keep]
    if k.size == 0:
        raise InputError("band", tuple(band), "wide enough to hold at least one frequency line")
    amplitude = np.sqrt(2.0 * erri_psd_integral(component, level, cell_low, cell_low + width))
    return k, amplitude


def synthesize_erri(
    level: str,
    length: float,
    seed: int = 0,
    band: Sequence[float] = DEFAULT_BAND,
    step: float = DEFAULT_STEP,
    min_period: float = DEFAULT_MIN_PERIOD,
) -> dict[str, np.ndarray]:
    """The four components (no fade-in) on the grid s = 0, step, ..., >= length.

    See the module docstring for the method; :meth:`Irregularity.from_erri` is the usual entry.
    """
    level = check_level(level)
    length = _check_positive("irregularity length", length)
    step = _check_positive("irregularity step", step)
    seed = _check_seed(seed)
    band = check_band(band)
    min_period = _check_positive("min_period", min_period)
    if band[0] <= 2.0 * step:
        raise InputError(
            "band", band, f"shortest wavelength > 2 × step = {2.0 * step:g} m (Nyquist)"
        )
    rows = int(math.ceil(length / step - 1e-9)) + 1
    n_fft = synthesis_period(length, step, min_period)
    period = n_fft * step
    rng = np.random.default_rng(seed)
    components = {}
    for component in COMPONENTS:  # fixed order: part of the reproducibility contract
        k, amplitude = erri_lines(component, level, band, period, n_fft)
        phase = 2.0 * math.pi * rng.random(k.size)
        spectrum = np.zeros(n_fft // 2 + 1, dtype=complex)
        # irfft(X)[j] = (2/n) |X_k| cos(2π k j / n + arg X_k) for 0 < k < n/2.
        spectrum[k] = 0.5 * n_fft * amplitude * np.exp(1j * phase)
        periodic = np.fft.irfft(spectrum, n_fft)
        # A sample spanning the whole period ends on the sample it started with.
        components[component] = periodic[np.arange(rows) % n_fft]
    return components


def fade_in_window(s: np.ndarray, fade_in: float) -> np.ndarray:
    """Raised-cosine ramp 0 -> 1 over [0, fade_in] m (continuous slope at both ends)."""
    if fade_in <= 0.0:
        return np.ones_like(s)
    ramp = 0.5 * (1.0 - np.cos(np.pi * np.clip(s / fade_in, 0.0, 1.0)))
    return ramp


def rails_from_components(
    alignment: np.ndarray, vertical: np.ndarray, cross_level: np.ndarray, gauge: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(left_lateral, left_vertical, right_lateral, right_vertical) [m]; see the module doc."""
    b = HALF_CONTACT_DISTANCE
    return (
        alignment + 0.5 * gauge,
        vertical + b * cross_level,
        alignment - 0.5 * gauge,
        vertical - b * cross_level,
    )


def components_from_rails(
    left_lateral: np.ndarray,
    left_vertical: np.ndarray,
    right_lateral: np.ndarray,
    right_vertical: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(alignment, vertical, cross_level, gauge): the inverse of :func:`rails_from_components`."""
    b = HALF_CONTACT_DISTANCE
    return (
        0.5 * (left_lateral + right_lateral),
        0.5 * (left_vertical + right_vertical),
        (left_vertical - right_vertical) / (2.0 * b),
        left_lateral - right_lateral,
    )


# -- the object layer ---------------------------------------------------------------------------


class Irregularity:
    """Irregularity of both rails on an even grid ``s = s_start + i · step``.

    ``table`` has one row per grid point and the columns :data:`COLUMNS` (the four components,
    then the four per-rail displacements). Numba callers pass ``(s_start, step,
    spline_table)`` to :func:`interpolate_rails` / :func:`interpolate_column`.
    """

    def __init__(
        self,
        s_start: float,
        step: float,
        table: np.ndarray,
        *,
        source: str = "",
        level: str | None = None,
        seed: int | None = None,
        band: tuple[float, float] | None = None,
    ):
        s_start_value = float(s_start)
        if not math.isfinite(s_start_value):
            raise InputError("irregularity s_start", s_start, "a finite number of metres")
        self.s_start = s_start_value
        self.step = _check_positive("irregularity step", step)
        table = np.ascontiguousarray(table, dtype=float)
        if table.ndim != 2 or table.shape[1] != len(COLUMNS) or table.shape[0] < MIN_ROWS:
            raise InputError(
                "irregularity table shape",
                table.shape,
                f"(rows >= {MIN_ROWS}, {len(COLUMNS)}) with columns {list(COLUMNS)}",
            )
        if not np.all(np.isfinite(table)):
            raise InputError("irregularity table", "non-finite values", "finite numbers")
        self.table = table
        self._node_slopes: np.ndarray | None = None
        self._spline_table: np.ndarray | None = None
        self.source = source
        self.level = level
        self.seed = seed
        self.band = band

    # -- constructors -------------------------------------------------------------------------

    @classmethod
    def from_components(
        cls,
        s_start: float,
        step: float,
        alignment: np.ndarray,
        vertical: np.ndarray,
        cross_level: np.ndarray,
        gauge: np.ndarray,
        **metadata: object,
    ) -> Irregularity:
        """From the four components sampled on the even grid (per-rail values follow)."""
        parts = [
            np.asarray(v, dtype=float).ravel() for v in (alignment, vertical, cross_level, gauge)
        ]
        if len({p.size for p in parts}) != 1:
            raise InputError(
                "irregularity components", [p.size for p in parts], "arrays of equal length"
            )
        table = np.column_stack([*parts, *rails_from_components(*parts)])
        return cls(s_start, step, table, **metadata)  # type: ignore[arg-type]

    @classmethod
    def from_rails(
        cls,
        s_start: float,
        step: float,
        left_lateral: np.ndarray,
        left_vertical: np.ndarray,
        right_lateral: np.ndarray,
        right_vertical: np.ndarray,
        **metadata: object,
    ) -> Irregularity:
        """From the per-rail displacements (the components follow)."""
        parts = [
            np.asarray(v, dtype=float).ravel()
            for v in (left_lateral, left_vertical, right_lateral, right_vertical)
        ]
        if len({p.size for p in parts}) != 1:
            raise InputError(
                "irregularity rails", [p.size for p in parts], "arrays of equal length"
            )
        return cls.from_components(s_start, step, *components_from_rails(*parts), **metadata)

    @classmethod
    def from_erri(
        cls,
        level: str,
        length: float,
        seed: int = 0,
        band: Sequence[float] = DEFAULT_BAND,
        step: float = DEFAULT_STEP,
        fade_in: float = DEFAULT_FADE_IN,
        min_period: float = DEFAULT_MIN_PERIOD,
    ) -> Irregularity:
        """ERRI B176 sample from s = 0 to at least ``length`` [m].

        Parameters
        ----------
        level:
            ``"low"`` or ``"high"`` (large amplitude defects, the paper's case).
        length:
            Length to cover [m]; the grid ends at the first multiple of ``step`` >= length.
        seed:
            Integer >= 0 for ``numpy.random.default_rng``.
        band:
            (shortest, longest) wavelength [m]; shortest > 2 step.
        step:
            Grid step [m]. The run-time cubic spline between samples is off by about
            (2π step / wavelength)⁴ / 360 of the amplitude (2.1e-4 at 3 m with 0.25 m).
        fade_in:
            Length [m] of the raised-cosine ramp from perfect track at s = 0; 0 for none.
        min_period:
            Shortest synthesis period [m] (see the module docstring).
        """
        values = synthesize_erri(level, length, seed, band, step, min_period)
        fade = float(fade_in) if not isinstance(fade_in, bool) else math.nan
        if not math.isfinite(fade) or fade < 0.0 or fade > float(length):
            raise InputError("fade_in", fade_in, f"a length in m, 0 ... the sample length {length}")
        rows = values["alignment"].size
        window = fade_in_window(np.arange(rows) * float(step), fade)
        band_tuple = check_band(band)
        return cls.from_components(
            0.0,
            step,
            *(values[name] * window for name in COMPONENTS),
            source=(
                f"ERRI B176 {level}, seed {seed}, band {band_tuple[0]:g}-{band_tuple[1]:g} m, "
                f"fade-in {fade:g} m"
            ),
            level=level,
            seed=int(seed),
            band=band_tuple,
        )

    @classmethod
    def none(cls, length: float, step: float = DEFAULT_STEP) -> Irregularity:
        """Perfect track from s = 0 to at least ``length`` [m]."""
        length = _check_positive("irregularity length", length)
        step = _check_positive("irregularity step", step)
        rows = max(MIN_ROWS, int(math.ceil(length / step - 1e-9)) + 1)
        return cls(0.0, step, np.zeros((rows, len(COLUMNS))), source="none")

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str]) -> Irregularity:
        """Read the CSV contract (see :meth:`to_csv`).

        Accepted columns: ``s`` plus the four components, or ``s`` plus the four per-rail
        displacements, or all nine; any order; each header cell ``name [unit]`` with the SI unit
        of the contract (m; rad for cross_level). ``s`` must be evenly spaced and increasing,
        every value finite, at least two rows. With all nine columns the per-rail values must
        agree with the components.
        """
        return _read_csv(Path(path))

    # -- output -------------------------------------------------------------------------------

    def to_csv(self, path: str | os.PathLike[str], *, overwrite: bool = False) -> Path:
        """Write the CSV contract atomically: one header row
        ``s [m],alignment [m],vertical [m],cross_level [rad],gauge [m],left_lateral [m],
        left_vertical [m],right_lateral [m],right_vertical [m]``, then one row per grid point.

        An existing file is replaced only with ``overwrite=True``.
        """
        target = Path(path)
        if target.exists() and not overwrite:
            raise InputError("output file", str(target), "a new file (or pass overwrite)")
        header = ",".join(f"{name} [{UNITS[name]}]" for name in ("s", *COLUMNS))
        data = np.column_stack([self.s, self.table]) + 0.0  # + 0.0: no "-0" in the file
        formats = ["%.12g"] * (1 + len(COLUMNS))
        with atomic_path(target) as tmp:
            np.savetxt(tmp, data, fmt=formats, delimiter=",", header=header, comments="")
        return target

    # -- evaluation ---------------------------------------------------------------------------

    @property
    def n_rows(self) -> int:
        return int(self.table.shape[0])

    @property
    def s(self) -> np.ndarray:
        """Grid positions [m]."""
        return self.s_start + self.step * np.arange(self.n_rows)

    @property
    def s_end(self) -> float:
        """Last grid position [m]."""
        return self.s_start + self.step * (self.n_rows - 1)

    @property
    def length(self) -> float:
        """Length covered by the grid [m]."""
        return self.step * (self.n_rows - 1)

    def column(self, name: str) -> np.ndarray:
        """Samples of one column (a view) by name, see :data:`COLUMNS`."""
        if name not in COLUMNS:
            raise InputError("irregularity column", name, f"one of {list(COLUMNS)}")
        return self.table[:, COLUMNS.index(name)]

    def at(self, s: float | np.ndarray) -> IrregularityValues:
        """All columns at positions ``s`` [m]: the run-time cubic spline (end values held)."""
        values, _ = self.values_and_slopes(s)
        return IrregularityValues(*values)

    def values_and_slopes(self, s: float | np.ndarray) -> tuple[list, list]:
        """(values, d/ds) of every column at positions ``s`` [m], each a list of arrays shaped
        like ``s``: the cubic Hermite pieces of :func:`interpolate_rails`, vectorised."""
        positions = np.asarray(s, dtype=float)
        position = (positions.ravel() - self.s_start) / self.step
        row = np.clip(np.floor(position), 0, self.n_rows - 2).astype(np.intp)
        u = np.clip(position - row, 0.0, 1.0)[:, None]
        values, slopes = hermite_piece.py_func(
            u, self.table[row], self.node_slopes[row] * self.step,
            self.table[row + 1], self.node_slopes[row + 1] * self.step, self.step,
        )
        shape = positions.shape
        return ([values[:, j].reshape(shape) for j in range(len(COLUMNS))],
                [slopes[:, j].reshape(shape) for j in range(len(COLUMNS))])

    @property
    def node_slopes(self) -> np.ndarray:
        """d/ds of every column at the grid points [1 or rad/m]: the clamped cubic spline
        through the samples (slope 0 at both ends, where the values are held beyond)."""
        if self._node_slopes is None:
            self._node_slopes = clamped_spline_slopes(self.table, self.step)
        return self._node_slopes

    @property
    def spline_table(self) -> np.ndarray:
        """The run-time table (rows × 2 · columns): the node values (:data:`COLUMNS`), then
        their node slopes (:attr:`node_slopes`), for :func:`interpolate_rails`."""
        if self._spline_table is None:
            self._spline_table = np.ascontiguousarray(np.hstack([self.table, self.node_slopes]))
        return self._spline_table

    def rms(self) -> dict[str, float]:
        """Root mean square of every column over the grid (m, cross_level in rad)."""
        return {name: float(np.sqrt(np.mean(self.column(name) ** 2))) for name in COLUMNS}

    def __repr__(self) -> str:
        return (
            f"Irregularity({self.source or 'unnamed'}; s {self.s_start:g}..{self.s_end:g} m, "
            f"step {self.step:g} m)"
        )


# -- CSV reader ---------------------------------------------------------------------------------

_HEADER_CELL = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*\[\s*([^\]]*?)\s*\]\s*$")


def _read_csv(path: Path) -> Irregularity:
    label = f"irregularity CSV {path.name}"
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError("irregularity CSV", str(path), "an existing file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(
            "irregularity CSV", str(path), f"a readable UTF-8 text file ({exc.__class__.__name__})"
        ) from None
    lines = text.splitlines()
    if not lines or not lines[0].strip():
        raise InputError(label, "empty header", "a header row 's [m],...'")
    names = []
    for cell in lines[0].split(","):
        match = _HEADER_CELL.match(cell)
        if match is None:
            raise InputError(f"{label} header cell", cell.strip(), "of the form 'name [unit]'")
        name, unit = match.group(1), match.group(2)
        if name not in UNITS:
            raise InputError(f"{label} column", name, f"one of {['s', *COLUMNS]}")
        if unit != UNITS[name]:
            raise InputError(f"{label} unit of {name}", unit, f"'{UNITS[name]}' (SI)")
        if name in names:
            raise InputError(f"{label} column", name, "given once")
        names.append(name)
    given = set(names)
    components, rails = set(COMPONENTS), set(RAIL_COLUMNS)
    if "s" not in given or not (
        given == {"s"} | components or given == {"s"} | rails or given == {"s"} | components | rails
    ):
        raise InputError(
            f"{label} columns",
            ",".join(names),
            "s plus alignment, vertical, cross_level, gauge and/or "
            "left_lateral, left_vertical, right_lateral, right_vertical",
        )
    data = _parse_rows(lines[1:], len(names), label)
    if data.shape[0] < MIN_ROWS:
        raise InputError(f"{label} rows", data.shape[0], f"at least {MIN_ROWS}")
    by_name = {name: data[:, j] for j, name in enumerate(names)}
    s = by_name["s"]
    spacing = np.diff(s)
    step = float((s[-1] - s[0]) / (s.size - 1))
    if not step > 0.0 or np.any(spacing <= 0.0):
        raise InputError(f"{label} s", "not increasing", "strictly increasing")
    worst = float(np.max(np.abs(spacing - step)))
    if worst > 1e-6 * step + 1e-9:
        row = int(np.argmax(np.abs(spacing - step))) + 2  # data row number in the file
        raise InputError(
            f"{label} s spacing",
            f"{spacing[row - 2]:g} m at line {row + 1}",
            f"even (step {step:g} m within 1e-6 relative)",
        )
    if given >= components:
        parts = [by_name[name] for name in COMPONENTS]
        result = Irregularity.from_components(float(s[0]), step, *parts, source=str(path))
        if given >= rails:
            # All nine given: check they agree, then keep the file's own per-rail values.
            _check_rails_consistent(result, by_name, label)
            table = np.column_stack([by_name[name] for name in COLUMNS])
            return Irregularity(float(s[0]), step, table, source=str(path))
        return result
    return Irregularity.from_rails(
        float(s[0]), step, *(by_name[name] for name in RAIL_COLUMNS), source=str(path)
    )


def _parse_rows(lines: list[str], n_columns: int, label: str) -> np.ndarray:
    rows = []
    for number, line in enumerate(lines, start=2):
        if not line.strip():
            continue
        cells = line.split(",")
        if len(cells) != n_columns:
            raise InputError(
                f"{label} line {number}",
                f"{len(cells)} values",
                f"{n_columns} values, one per column",
            )
        row = []
        for cell in cells:
            try:
                value = float(cell)
            except ValueError:
                raise InputError(f"{label} line {number}", cell.strip(), "a number") from None
            if not math.isfinite(value):
                raise InputError(f"{label} line {number}", cell.strip(), "a finite number")
            row.append(value)
        rows.append(row)
    return np.array(rows, dtype=float).reshape(len(rows), n_columns)


def _check_rails_consistent(
    result: Irregularity, by_name: dict[str, np.ndarray], label: str
) -> None:
    for name in RAIL_COLUMNS:
        expected = result.column(name)
        given = by_name[name]
        difference = float(np.max(np.abs(given - expected)))
        tolerance = 1e-9 + 1e-6 * float(np.max(np.abs(expected)))
        if difference > tolerance:
            raise InputError(
                f"{label} column {name}",
                f"{difference:.3g} m off the components",
                "consistent with alignment, vertical, cross_level, gauge (see the CSV contract)",
            )
