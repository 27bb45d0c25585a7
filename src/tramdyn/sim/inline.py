"""``@inline_kernel``: :func:`tramdyn.kernel.kernel` inlined into its callers by numba.

The right-hand side is split into kernels per element kind (:mod:`tramdyn.sim.rhs`) that take
its arrays in named tuples. Called as separate functions, their arguments (tuples of array
structs) cost a fifth of the RHS's time (interleaved timing of 2000 calls, tram35 edcs); numba's
IR inlining removes the calls, so the split costs nothing at run time.
"""

from __future__ import annotations

import numba


def inline_kernel(function):
    """An allocation-free kernel (no NRT, cached) that numba inlines where it is called."""
    return numba.njit(cache=True, _nrt=False, inline="always")(function)
