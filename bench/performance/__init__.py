"""Performance of the whole engine on one core (issue 8): speed, accuracy, scaling, baseline.

Run (from the repository root, with the project's environment):

    python bench/bench_performance.py                  # sections a-f, then docs/performance.md
    python bench/bench_performance.py --realtime --scaling --quick   # a partial, short run
    python bench/bench_performance.py --docs           # only rewrite docs/performance.md

(``python -m bench.performance`` is the same command.)

Sections (flags; any subset, the JSON ``bench/results/performance.json`` keeps the others):

  --realtime  a. simulated s per wall s of the time stepping, ``edcs`` preset, 15 s, on tram35,
              module-a and tram35 with layout A; compile or cache load and the static
              equilibrium timed apart; steps, right-hand sides (RHS), Jacobians, µs per RHS and
              per step; best and median of ``--repeat`` runs.
  --accuracy  b. frictional energy per bogie, peak |lateral force| per wheel of the leading
              bogie and peak Y/Q against a tight reference (rk4 at 1/24 ms, cached in
              ``bench/results/performance_reference.json`` until the engine's source changes),
              on ``edcs`` (tram35, module-a) and on the ``tangent`` preset with IRWs (seeds
              1-3).
  --scaling   c. wall time against simulated time (10, 20, 40 s) and against vehicle size
              (layouts A, ABA, ABABA, ABABABA), with linear fits.
  --ivp       d. the same RHS driven by ``scipy.integrate.solve_ivp`` (RK45, LSODA, BDF) over
              a short window from static equilibrium, EDCS switching frozen; ratio to tramdyn.
  --startup   e. cold start (empty numba cache) and warm start of ``tramdyn run edcs``.
  --memory    f. peak resident memory of a 15 s tram35 ``edcs`` run with default recording.
  --kernels   per-call cost of the contact and drive kernels (bench_wheel_contact.py and
              bench_drive.py, run as subprocesses).

The process pins itself to one core (the first one it may use, or ``--cpu``) and sets
NUMBA_NUM_THREADS=1 (and the BLAS thread counts) before numba is imported; subprocesses
inherit both. The integrator is whatever the engine offers: every ``solver.method`` the
scenario schema lists is measured, the schema's default decides the targets; where the results
lack ``n_rhs`` (the engine before the Rosenbrock integrator) 4 RHS per RK4 step are assumed.

Layout: one module per section (``realtime``, ``accuracy``, ``scaling``, ``ivp``, ``startup``,
``memory``, ``kernels``), each with ``measure(options) -> dict`` (the section's JSON),
``document(...) -> list[str]`` (its part of docs/performance.md) and, where the issue sets
one, ``targets(section) -> list[dict]``; ``sections`` lists them in order, ``common`` holds the
runs and subprocesses they share, ``targets`` and ``page`` the verdicts and the page, ``cli``
the command line. Results and Markdown are written by ``bench/report.py``. Nothing here imports
numba, numpy or tramdyn at module level (see ``cli.main``).
"""
