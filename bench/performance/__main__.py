"""``python -m bench.performance [options]``: see :mod:`bench.performance`."""

from bench.performance.cli import main

if __name__ == "__main__":
    main()
