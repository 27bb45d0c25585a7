"""tramdyn: tramcar dynamics with electrically driven independently rotating wheels.

The package is a small functional numba core (plain SI floats and arrays) under a thin, typed
object layer. See README.md for the layout and docs/model.md for the equations.
"""

import hashlib
import os
import sys
from pathlib import Path

__version__ = "0.1.0"

#: sub-packages outside the compiled engine: no module with numba code imports them (checked by
#: tests/test_numba_cache_scope.py), so their source cannot change a compiled kernel and is left
#: out of the cache digest; editing the CLI, a study or a plot then needs no 35 s recompile
NOT_COMPILED_PACKAGES = ("analysis", "cli", "docs", "scenarios", "sweep")


def engine_digest() -> str:
    """SHA-256 (hex) of the version and the source of every compiled sub-package.

    It names numba's cache folder (:func:`_numba_cache_dir`) and keys the reproduction's run
    cache (``tramdyn.analysis.reproduce.input_hash``): a changed model, contact or profile
    source must recompile and must re-run, while an edit of the CLI, a study or a plot must not.
    The digest of ~70 files costs a few milliseconds.
    """
    digest = hashlib.sha256(__version__.encode())
    root = Path(__file__).resolve().parent
    for path in sorted(root.rglob("*.py")):
        if path.relative_to(root).parts[0] in NOT_COMPILED_PACKAGES:
            continue
        digest.update(path.relative_to(root).as_posix().encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


def _numba_cache_dir() -> Path:
    """A numba cache folder keyed by the package's source.

    numba's own cache checks the timestamp of the file that holds a compiled function, not of the
    functions it calls in other modules, so after an edit (or an upgrade) a cached caller could
    keep running an old callee. One folder per :func:`engine_digest` makes every change of the
    engine's source recompile.
    """
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "tramdyn" / "numba"
    return base / f"{__version__}-{engine_digest()[:16]}"


def numba_cache_is_cold() -> bool:
    """True when the numba cache holds no compiled kernel of the engine (``tramdyn.sim``).

    The cache folder is ``NUMBA_CACHE_DIR`` (tramdyn sets it, one folder per source digest,
    see below), else numba's default ``__pycache__`` next to the sources.
    """
    folder = os.environ.get("NUMBA_CACHE_DIR")
    if folder:
        index_files = Path(folder).glob("sim_*/*.nbi")  # numba: one folder per source folder
    else:
        index_files = (Path(__file__).parent / "sim" / "__pycache__").glob("*.nbi")
    return next(iter(index_files), None) is None


# Only where the user has not chosen a cache folder. numba reads its configuration once, at its
# own import; if that has happened already (``import numba`` before ``import tramdyn``), its
# config is set directly: cache locations are looked up when a cached function is declared,
# i.e. when tramdyn's modules are imported, after this. Without it a script importing numba
# first used the caches next to the sources and could run a stale callee (seen in a benchmark).
if "NUMBA_CACHE_DIR" not in os.environ:
    try:
        _cache_dir = str(_numba_cache_dir())
    except OSError:  # an unreadable source tree or home: numba's default (next to the sources)
        _cache_dir = None
    if _cache_dir is not None:
        if "numba" in sys.modules:
            from numba.core import config as _numba_config

            _numba_config.CACHE_DIR = _cache_dir
        else:
            os.environ["NUMBA_CACHE_DIR"] = _cache_dir
