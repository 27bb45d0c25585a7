"""Shared helpers for the profile tests."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

#: ../shared/profiles next to the repository (absent in a user's clone); TRAMDYN_SHARED_PROFILES
#: points elsewhere (a git worktree has no ../shared), as in tests/contact/test_two_point.py
SHARED_PROFILES = Path(
    os.environ.get(
        "TRAMDYN_SHARED_PROFILES",
        Path(__file__).resolve().parents[2] / ".." / "shared" / "profiles",
    )
)
MANCHESTER_WHEEL = SHARED_PROFILES / "MBench_S1002_v3.prw"
MANCHESTER_RAIL = SHARED_PROFILES / "MBench_UIC60_v3.prr"


@pytest.fixture
def manchester_files() -> tuple[Path, Path]:
    if not (MANCHESTER_WHEEL.is_file() and MANCHESTER_RAIL.is_file()):
        pytest.skip("../shared/profiles (Manchester benchmark files) not available")
    return MANCHESTER_WHEEL, MANCHESTER_RAIL
