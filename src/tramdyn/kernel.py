"""``@kernel``: the decorator of the numba functions of the engine.

No runtime. numba counts the references of every array a compiled function receives, passes on
or slices, with atomic increments and decrements (a ``lock``-prefixed instruction each). The
right-hand side receives some forty arrays and makes about a hundred small calls per evaluation:
measured with ``perf`` on the module-a vehicle, 64 % of its time went to those counters.
Functions that never allocate do not need them: compiled without numba's runtime (NRT) they
borrow the caller's arrays, which the calling Python code keeps alive for the whole call. A
function that allocates (``np.zeros``, array arithmetic, ...) fails to compile without it, so
the rule checks itself; such functions are ``@kernel(nrt=True)``.

No wrappers it does not use (the cold start, issue 19). numba gives every compiled function a
CPython wrapper (unboxing each argument from Python objects) and a C wrapper, compiled, optimised
and cached with it, even when only other compiled functions call it. For functions of many
arguments they are larger than the function: the wrapper of ``run_chunk`` had more LLVM
instructions than ``run_chunk`` itself, that of ``_start_of_step`` four times its body. So:

- a plain ``@kernel`` is compiled without either wrapper, for the calls from other kernels. A
  call from Python (tests, an occasional helper) goes to a twin compiled with the CPython
  wrapper, made and cached on the first such call (under its own cache name);
- ``@kernel(entry=True)`` marks the functions a run calls from Python *and* (possibly) from
  kernels (``rhs``: the equilibrium and the integrators): they keep the CPython wrapper, so
  that both callers share one compilation instead of two;
- a literal constant argument (``f(x, 0)``) types the call as ``Literal[int](0)``, and numba
  compiled one specialisation per value (``kalker._blended``: four). The calls are typed on the
  plain types instead: one compilation serves every value.

Python gets the same machine code in every case: the compiled functions are the same, only
their entry points differ.
"""

from __future__ import annotations

import types as _pytypes

from numba.core import config, types
from numba.core.registry import CPUDispatcher

#: suffix of the cache name (qualified name) of a kernel's Python-callable twin
TWIN_SUFFIX = "__python"


class KernelDispatcher(CPUDispatcher):
    """A numba dispatcher whose calls from other kernels are typed on non-literal arguments."""

    def get_call_template(self, args, kws):
        args = tuple(types.unliteral(arg) for arg in args)
        kws = {name: types.unliteral(arg) for name, arg in kws.items()}
        return super().get_call_template(args, kws)


class InnerKernelDispatcher(KernelDispatcher):
    """A :class:`KernelDispatcher` compiled without the CPython wrapper: a call from Python goes
    to a twin that has one (:func:`kernel`)."""

    def __call__(self, *args, **kwargs):
        twin = self.__dict__.get("_python_twin")
        if twin is None:
            twin = self.__dict__["_python_twin"] = self._make_twin()
        return twin(*args, **kwargs)

    def _make_twin(self) -> KernelDispatcher:
        function = self.py_func
        clone = _pytypes.FunctionType(
            function.__code__, function.__globals__, function.__name__, function.__defaults__,
            function.__closure__,
        )
        clone.__qualname__ = function.__qualname__ + TWIN_SUFFIX  # its own cache files
        clone.__module__ = function.__module__
        clone.__doc__ = function.__doc__
        options = dict(self.targetoptions)
        del options["no_cpython_wrapper"]
        return _dispatcher(KernelDispatcher, clone, options)


def _dispatcher(cls, function, options: dict) -> KernelDispatcher:
    dispatcher = cls(py_func=function, locals={}, targetoptions=options)
    dispatcher.enable_caching()
    return dispatcher


def kernel(function=None, *, entry: bool = False, nrt: bool = False, inline: bool = False):
    """Compile ``function`` with numba (nopython, cached).

    ``entry``: a run calls it from Python as well as from other kernels (keeps the CPython
    wrapper, see the module docstring). ``nrt``: it allocates (numba's runtime on).
    ``inline``: inlined into its callers by numba (no compilation of its own).
    """
    if function is None:
        return lambda f: kernel(f, entry=entry, nrt=nrt, inline=inline)
    if config.DISABLE_JIT:
        return function
    options = {"nopython": True, "no_cfunc_wrapper": True, "_nrt": nrt}
    if inline:
        options["inline"] = "always"
    if entry:
        return _dispatcher(KernelDispatcher, function, options)
    options["no_cpython_wrapper"] = True
    return _dispatcher(InnerKernelDispatcher, function, options)
