"""Output files written atomically: a temporary name in the same folder, then a rename.

An interrupted write leaves either the previous file or a complete new one, never half a file.
A streamed run's results file is written over the whole run under a visible partial name
(:func:`partial_path`) and renamed when the run has ended, ok or failed
(:class:`tramdyn.sim.results.ResultsStream`).
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; rename it onto ``path`` if the block succeeds.

    The writer (numpy, matplotlib, xarray, ...) writes to the yielded path; on any exception the
    temporary file is removed and ``path`` is left untouched.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(
        prefix=f".{target.stem}.", suffix=f".tmp{target.suffix}", dir=target.parent
    )
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        # mkstemp makes the file private (0600); give it the permissions of a normal new file
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    finally:
        if tmp.exists():
            tmp.unlink()


def partial_path(path: str | os.PathLike[str]) -> Path:
    """Where a file written over a long time (a streamed run's results) lives until it is
    complete: ``<stem>.partial<suffix>`` next to ``path``, then renamed onto it."""
    target = Path(path)
    return target.with_name(f"{target.stem}.partial{target.suffix}")


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write a text file atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


@contextlib.contextmanager
def atomic_directory(path: str | os.PathLike[str], overwrite: bool = False) -> Iterator[Path]:
    """Yield an empty temporary folder next to ``path``; rename it onto ``path`` if the block
    succeeds (with ``overwrite``, an existing ``path`` is replaced only then).

    On any exception the temporary folder is removed and ``path`` is left as it was.
    """
    import shutil

    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent))
    old = None
    try:
        yield tmp
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o777 & ~umask)
        if target.exists() and overwrite:
            old = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".old",
                                        dir=target.parent))
            os.rmdir(old)
            os.replace(target, old)
        try:
            os.replace(tmp, target)  # refused for an existing non-empty folder
        except OSError:
            if old is not None:
                os.replace(old, target)
            raise
    finally:
        if tmp.exists():
            shutil.rmtree(tmp, ignore_errors=True)
        if old is not None and old.exists():
            shutil.rmtree(old, ignore_errors=True)


@contextlib.contextmanager
def interrupts_deferred() -> Iterator[None]:
    """Hold Ctrl-C and SIGTERM until the block is done, then deliver them.

    A file being appended to (a streamed results file) must not be left between two writes by
    a KeyboardInterrupt raised mid-way. Only the main thread can set signal handlers; elsewhere
    the block runs as it is.
    """
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    caught: list[int] = []
    signals = (signal.SIGINT, signal.SIGTERM)
    previous = {s: signal.getsignal(s) for s in signals}
    for s in signals:
        signal.signal(s, lambda signum, frame: caught.append(signum))
    try:
        yield
    finally:
        for s, handler in previous.items():
            signal.signal(s, handler)
        for s in dict.fromkeys(caught):  # each signal once, in the order they came
            handler = previous[s]
            if callable(handler):
                handler(s, None)
            elif handler == signal.SIG_DFL:  # the default action (SIGINT's is a Python handler)
                os.kill(os.getpid(), s)


class InterruptNotes:
    """Ctrl-C and SIGTERM noted instead of raised, from :meth:`start` to :meth:`stop`.

    A long loop (the time stepping) checks :attr:`requested` between its steps and stops
    there, with everything it holds consistent; a KeyboardInterrupt raised wherever the
    interpreter happens to be could land between two bookkeeping statements, outside any
    handler. At :meth:`stop` the handlers are restored; a signal whose handler was the
    default action (SIGTERM outside the CLI: end the process) is delivered again then, once
    the loop's results are saved; others (KeyboardInterrupt raisers: the loop was their
    interruption) are taken as handled. Off the main thread nothing is noted.
    """

    def __init__(self) -> None:
        self.caught: list[int] = []
        self._previous: dict | None = None

    @property
    def requested(self) -> bool:
        return bool(self.caught)

    def start(self) -> None:
        import signal
        import threading

        if self._previous is not None or threading.current_thread() is not threading.main_thread():
            return
        signals = (signal.SIGINT, signal.SIGTERM)
        self._previous = {s: signal.getsignal(s) for s in signals}
        for s in signals:
            signal.signal(s, lambda signum, frame: self.caught.append(signum))

    def stop(self) -> None:
        import signal

        previous, self._previous = self._previous, None
        if previous is None:
            return
        for s, handler in previous.items():
            signal.signal(s, handler)
        for s in dict.fromkeys(self.caught):
            if previous[s] == signal.SIG_DFL:
                os.kill(os.getpid(), s)
