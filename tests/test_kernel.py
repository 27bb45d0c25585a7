"""``tramdyn.kernel``: one compilation per kernel, the same numbers from Python and from kernels."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from numba.core import config
from numba.core.caching import NullCache

from tramdyn.kernel import InnerKernelDispatcher, KernelDispatcher, kernel

pytestmark = pytest.mark.skipif(config.DISABLE_JIT, reason="compiled dispatch only")


@kernel
def _scaled(x, factor):
    return x * factor + 0.1 / x


@kernel(entry=True)
def _sum_of_scaled(values):
    total = 0.0
    for v in values:
        total += _scaled(v, 2) + _scaled(v, 3)  # literal factors: Literal[int](2), (3)
    return total


# compiled afresh in every session: a caller loaded from numba's cache holds its callee's code
# and leaves the callee uncompiled, which this test looks at
_scaled._cache = NullCache()
_sum_of_scaled._cache = NullCache()


def test_an_inner_kernel_called_with_literals_compiles_once_and_python_gets_the_same_numbers():
    values = np.array([0.3, 1.7, -2.5])
    total = _sum_of_scaled(values)
    # one specialisation for both literal factors (numba alone made one per value)
    assert len(_scaled.overloads) == 1
    assert isinstance(_scaled, InnerKernelDispatcher)
    assert _scaled.targetoptions["no_cpython_wrapper"]
    # from Python: the twin (with its CPython wrapper), bit for bit the kernels' numbers
    from_python = 0.0
    for v in values:
        from_python += _scaled(float(v), 2) + _scaled(float(v), 3)
    assert from_python == total
    twin = _scaled.__dict__["_python_twin"]
    assert type(twin) is KernelDispatcher
    assert "no_cpython_wrapper" not in twin.targetoptions
    assert twin.py_func.__qualname__ == _scaled.py_func.__qualname__ + "__python"
    # the entry kernel is called from Python directly, without a twin
    assert "_python_twin" not in _sum_of_scaled.__dict__
    assert not _sum_of_scaled.targetoptions.get("no_cpython_wrapper", False)


CHECK_RUN = """
import gc, json
from numba.core.registry import CPUDispatcher
from tramdyn.kernel import InnerKernelDispatcher
from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario
build_simulation(load_scenario("edcs", ["vehicle.name=module-a", "duration=0.01"])).run()
report = {"several": {}, "twice": []}
for obj in gc.get_objects():  # every numba function of tramdyn, @kernel or not
    if (isinstance(obj, CPUDispatcher) and obj.overloads
            and obj.py_func.__module__.startswith("tramdyn")):
        name = obj.py_func.__module__ + "." + obj.py_func.__qualname__
        if len(obj.overloads) > 1:
            report["several"][name] = [str(sig) for sig in obj.overloads]
        twin = obj.__dict__.get("_python_twin")
        if isinstance(obj, InnerKernelDispatcher) and twin is not None and twin.overloads:
            report["twice"].append(name)
print(json.dumps(report))
"""


def test_a_run_compiles_every_kernel_once():
    """An ``edcs`` run (drives, EDCS, the Rosenbrock-W integrator, the equilibrium): no kernel
    compiled for two signatures, none both without its CPython wrapper (from kernels) and as a
    twin (from Python): such a kernel should be ``@kernel(entry=True)``. In a fresh process, so
    that the other tests' calls do not count."""
    src = Path(__file__).resolve().parents[1] / "src"
    env = dict(os.environ, PYTHONPATH=str(src) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    output = subprocess.run(
        [sys.executable, "-c", CHECK_RUN], env=env, capture_output=True, text=True, check=True
    )
    report = json.loads(output.stdout.strip().splitlines()[-1])
    assert report == {"several": {}, "twice": []}
