"""The recorded samples of a run: all in memory, or a bounded window streamed to a file.

The numba core writes records into plain arrays at a row index (:func:`tramdyn.sim.integrate.
run_chunk`). Held whole, those arrays grow with the run's length (tram35 ``edcs``: 4 kB a
record, 0.8 GB per 1000 s simulated at 200 Hz, and the Dataset's copies on top). A streamed run
keeps only a window of rows instead: records are numbered globally, row 0 of the arrays holds
record ``base``, and when the rows run short the records that can no longer change are handed
to a sink (the results file, :class:`tramdyn.sim.results.ResultsStream`) and the rest moved to
the front.

"Can no longer change": a re-check of a failed Rosenbrock-W stretch rewinds the run to the
oldest checkpoint it keeps and writes the records from there again
(:meth:`tramdyn.sim.simulation.Simulation.run`). So only records older than that checkpoint are
handed on; the caller passes that index as ``settled``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from tramdyn.io import interrupts_deferred

Sink = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray], None]


class RecordBuffer:
    """Rows for records ``base`` … ``base + rows - 1`` of a run (time, state, diagnostics,
    shaft authority, driver columns)."""

    def __init__(
        self, rows: int, n_state: int, n_wheels: int, n_diag: int, n_bogies: int,
        n_driver: int, sink: Sink | None = None,
    ) -> None:
        self.time = np.zeros(rows)
        self.state = np.zeros((rows, n_state))
        self.diag = np.zeros((rows, n_wheels, n_diag))
        self.authority = np.zeros((rows, n_bogies))
        self.driver = np.zeros((rows, n_driver))
        self.base = 0  #: global index of the record in row 0
        self.sink = sink  #: receives settled records; None: the buffer holds the whole run

    @property
    def rows(self) -> int:
        return self.time.size

    @property
    def nbytes(self) -> int:
        return sum(a.nbytes for a in self._arrays())

    def _arrays(self) -> tuple[np.ndarray, ...]:
        return self.time, self.state, self.diag, self.authority, self.driver

    def row(self, index: int) -> int:
        """The row of record ``index`` (global)."""
        return index - self.base

    def reserve(self, end: int, settled: int, needed: int) -> None:
        """Room for ``needed`` records after record ``end`` (exclusive), handing the records
        before ``settled`` to the sink if the rows run short."""
        if end - self.base + needed <= self.rows:
            return
        if self.sink is not None and settled > self.base:
            self.flush(settled, end)
        if end - self.base + needed > self.rows:
            raise RuntimeError(
                f"record buffer of {self.rows} rows too small: records {self.base}..{end} "
                f"held and {needed} more to come"
            )

    def flush(self, settled: int, end: int) -> None:
        """Hand records ``base`` … ``settled - 1`` to the sink and move those up to ``end``
        (exclusive) to the front. Ctrl-C and SIGTERM wait until the rows are consistent."""
        n = settled - self.base
        kept = end - settled
        if n <= 0 or self.sink is None:
            return
        with interrupts_deferred():
            self.sink(*(a[:n] for a in self._arrays()))
            for a in self._arrays():
                a[:kept] = a[n : n + kept]
            self.base = settled

    def held(self, end: int) -> tuple[np.ndarray, ...]:
        """Views of the records held, up to record ``end`` (exclusive)."""
        n = end - self.base
        return tuple(a[:n] for a in self._arrays())
