"""Driver torque programs: the torque per wheel [N m] the driver asks for, as a function of time
or of the vehicle position, applied to every wheel through the ESCS and the DCS.

Kinds: ``coasting`` (0 N m), ``constant`` (one torque throughout) and ``piecewise``: windows
[start, end) in time [s] or position [m] with their torque (negative = braking), ``base``
torque outside them (default 0: coasting), optionally ramped linearly over ``ramp`` (s or m)
at both ends of each window (to limit the jerk; 0: steps). Windows must not overlap.

The numba kernel :func:`driver_torque` reads a flat float64 array (layout below); build it from
a small mapping, as a scenario key ``drive.driver_torque`` gives it, with
:func:`torque_program_from_spec`::

    coasting | 0 | {kind: coasting}
    1500.0   | {kind: constant, torque: 1500.0}
    {kind: piecewise, basis: time, windows: [[1.0, 4.8, -1500.0], [10.8, 14.6, 1200.0]],
     ramp: 0.2, base: 0.0}
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from tramdyn.errors import InputError
from tramdyn.kernel import kernel

KIND_COASTING = 0
KIND_CONSTANT = 1
KIND_PIECEWISE = 2
KINDS = ("coasting", "constant", "piecewise")
BASIS_TIME = 0
BASIS_POSITION = 1
BASES = ("time", "position")

# array layout: header, then (start, end, torque) per window
A_KIND = 0
A_BASIS = 1
A_BASE = 2  #: torque outside the windows / the constant torque [N m]
A_RAMP = 3  #: ramp length at the ends of each window [s or m]
A_COUNT = 4  #: number of windows
A_WINDOWS = 5
WINDOW_SIZE = 3


@kernel(entry=True)
def driver_torque(t, s, program):
    """Driver torque per wheel [N m] at time t [s] and vehicle position s [m]."""
    kind = int(program[A_KIND])
    base = program[A_BASE]
    if kind == KIND_COASTING:
        return 0.0
    if kind == KIND_CONSTANT:
        return base
    x = t if int(program[A_BASIS]) == BASIS_TIME else s
    ramp = program[A_RAMP]
    for k in range(int(program[A_COUNT])):
        o = A_WINDOWS + WINDOW_SIZE * k
        start = program[o]
        end = program[o + 1]
        if start <= x < end:
            factor = 1.0
            if ramp > 0.0:
                factor = min(1.0, (x - start) / ramp, (end - x) / ramp)
            return base + (program[o + 2] - base) * factor
    return base


@dataclass(frozen=True)
class TorqueProgram:
    """A checked driver torque program; ``array`` feeds :func:`driver_torque`."""

    kind: str = "coasting"
    basis: str = "time"
    base: float = 0.0
    ramp: float = 0.0
    windows: tuple[tuple[float, float, float], ...] = field(default_factory=tuple)

    @property
    def array(self) -> np.ndarray:
        out = np.zeros(A_WINDOWS + WINDOW_SIZE * len(self.windows))
        out[A_KIND] = KINDS.index(self.kind)
        out[A_BASIS] = BASES.index(self.basis)
        out[A_BASE] = self.base
        out[A_RAMP] = self.ramp
        out[A_COUNT] = len(self.windows)
        for k, window in enumerate(self.windows):
            out[A_WINDOWS + WINDOW_SIZE * k : A_WINDOWS + WINDOW_SIZE * (k + 1)] = window
        return out

    def __call__(self, t: float, s: float = 0.0) -> float:
        return float(driver_torque(float(t), float(s), self.array))

    def to_spec(self) -> Any:
        """The mapping :func:`torque_program_from_spec` reads back (for the results' config)."""
        if self.kind == "coasting":
            return {"kind": "coasting"}
        if self.kind == "constant":
            return {"kind": "constant", "torque": self.base}
        return {"kind": "piecewise", "basis": self.basis, "base": self.base, "ramp": self.ramp,
                "windows": [list(w) for w in self.windows]}


def _number(value: Any, key: str, allowed: str = "a finite number") -> float:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise InputError(key, value, allowed)
    number = float(value)
    if not math.isfinite(number):
        raise InputError(key, value, allowed)
    return number


def torque_program_from_spec(spec: Any, key: str = "drive.driver_torque") -> TorqueProgram:
    """A :class:`TorqueProgram` from a scenario value (see the module docstring).

    Bad input raises InputError naming the dotted key (``drive.driver_torque.windows[1]``).
    """
    if spec is None or spec == "coasting":
        return TorqueProgram()
    if isinstance(spec, int | float) and not isinstance(spec, bool):
        torque = _number(spec, key)
        return TorqueProgram() if torque == 0.0 else TorqueProgram("constant", base=torque)
    if not isinstance(spec, Mapping):
        raise InputError(
            key, spec,
            "coasting, a torque [N m] or a mapping with kind: coasting | constant | piecewise",
        )
    kind = spec.get("kind")
    allowed_keys = {
        "coasting": {"kind"},
        "constant": {"kind", "torque"},
        "piecewise": {"kind", "basis", "windows", "ramp", "base"},
    }
    if kind not in allowed_keys:
        raise InputError(f"{key}.kind", kind, " or ".join(KINDS))
    unknown = sorted(set(spec) - allowed_keys[kind])
    if unknown:
        raise InputError(f"{key}.{unknown[0]}", spec[unknown[0]],
                         f"a key of a {kind} program ({', '.join(sorted(allowed_keys[kind]))})")
    if kind == "coasting":
        return TorqueProgram()
    if kind == "constant":
        if "torque" not in spec:
            raise InputError(f"{key}.torque", "(missing)", "given for a constant program")
        return TorqueProgram("constant", base=_number(spec["torque"], f"{key}.torque"))
    basis = spec.get("basis", "time")
    if basis not in BASES:
        raise InputError(f"{key}.basis", basis, "time or position")
    base = _number(spec.get("base", 0.0), f"{key}.base")
    ramp = _number(spec.get("ramp", 0.0), f"{key}.ramp", "zero or a positive number")
    if ramp < 0.0:
        raise InputError(f"{key}.ramp", ramp, "zero or a positive number")
    raw = spec.get("windows")
    if not isinstance(raw, Sequence) or isinstance(raw, str) or len(raw) == 0:
        raise InputError(f"{key}.windows", raw, "a non-empty list of [start, end, torque]")
    windows = []
    for i, item in enumerate(raw):
        wkey = f"{key}.windows[{i}]"
        if isinstance(item, Mapping):
            extra = sorted(set(item) - {"start", "end", "torque"})
            if extra or not {"start", "end", "torque"} <= set(item):
                raise InputError(wkey, dict(item), "a mapping with start, end and torque")
            item = (item["start"], item["end"], item["torque"])
        if not isinstance(item, Sequence) or isinstance(item, str) or len(item) != 3:
            raise InputError(wkey, item, "[start, end, torque]")
        start = _number(item[0], f"{wkey}.start")
        end = _number(item[1], f"{wkey}.end")
        torque = _number(item[2], f"{wkey}.torque")
        if not end > start:
            raise InputError(f"{wkey}.end", end, f"larger than its start ({start})")
        if 2.0 * ramp > end - start:
            raise InputError(f"{key}.ramp", ramp,
                             f"at most half the shortest window ({(end - start) / 2.0})")
        windows.append((start, end, torque))
    ordered = sorted(windows)
    for (s0, e0, _), (s1, _, _) in zip(ordered, ordered[1:], strict=False):
        if s1 < e0:
            index = windows.index(next(w for w in windows if w[0] == s1))
            raise InputError(f"{key}.windows[{index}].start", s1,
                             f"not inside another window ([{s0}, {e0}))")
    return TorqueProgram("piecewise", basis=basis, base=base, ramp=ramp,
                         windows=tuple(windows))
