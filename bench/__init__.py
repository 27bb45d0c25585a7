"""tramdyn's benchmarks (not run by pytest; tests/test_bench.py checks their writers).

- ``bench/performance/``: the whole engine on one core (issues 8 and 19), one module per section
  (real-time factor, accuracy, scaling, solve_ivp baseline, start-up, memory, kernels), the
  targets and docs/performance.md; run ``python bench/bench_performance.py`` or
  ``python -m bench.performance``.
- ``bench/report.py``: the one writer of results (JSON) and Markdown tables, and what every
  benchmark records about the machine and the checkout.
- ``bench/bench_*.py``, ``bench/steady_crossovers.py``: single benchmarks run as scripts from
  the repository root (each puts the root on ``sys.path`` to import ``bench.report``).

Results go to ``bench/results/``. Only tramdyn's public API is used.
"""
