"""``@kernel``: the decorator of the allocation-free numba functions of the time-step loop.

numba counts the references of every array a compiled function receives, passes on or slices,
with atomic increments and decrements (a ``lock``-prefixed instruction each). The right-hand
side receives some forty arrays and makes about a hundred small calls per evaluation: measured
with ``perf`` on the module-a vehicle, 64 % of its time went to those counters. Functions that
never allocate do not need them: compiled without numba's runtime (NRT) they borrow the
caller's arrays, which the calling Python code keeps alive for the whole call. A function that
allocates (``np.zeros``, array arithmetic, ...) fails to compile under this decorator, so the
rule checks itself; such functions keep ``numba.njit(cache=True)``.
"""

from __future__ import annotations

import numba


def kernel(function):
    """``numba.njit(cache=True)`` without numba's runtime: for allocation-free kernels only."""
    return numba.njit(cache=True, _nrt=False)(function)
