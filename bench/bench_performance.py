"""``python bench/bench_performance.py [options]``: the engine's performance on one core.

The command of :mod:`bench.performance` (one module per section, docs/performance.md from its
JSON), kept at this path for the command lines in the docs; ``python -m bench.performance`` is
the same. ``--help`` lists the sections and options.
"""

import sys
from pathlib import Path

if __package__ in (None, ""):  # run as a script: the repository root holds the bench package
    sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bench.performance.cli import main  # noqa: E402

if __name__ == "__main__":
    main()
