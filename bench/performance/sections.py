"""The sections in the order they run and appear in the JSON: each a module with ``NAME`` (its
flag and JSON key), ``TITLE``, ``measure(options) -> dict`` and ``document(...)``; where the
issue sets a target, ``targets(section) -> list[dict]``.

A new section (e.g. a cold-start breakdown) is one more module here, in :data:`SECTIONS`, in
:data:`TARGET_ORDER` if it has targets, and in ``page.PARTS``.
"""

from __future__ import annotations

from bench.performance import accuracy, ivp, kernels, memory, realtime, scaling, startup

SECTIONS = {module.NAME: module
            for module in (realtime, accuracy, scaling, ivp, startup, memory, kernels)}
#: the rows of the targets table, in this order
TARGET_ORDER = (realtime, accuracy, startup, scaling, ivp, memory)
