"""The static equilibrium is kept on disk between runs, keyed by every number it depends on."""

from __future__ import annotations

import numpy as np
import pytest

from tramdyn.scenarios.build import build_simulation
from tramdyn.scenarios.schema import load_scenario
from tramdyn.sim.simulation import Simulation, _equilibrium_cache_file


@pytest.fixture(scope="module")
def sim():
    return build_simulation(load_scenario("edcs", ["vehicle.name=module-a"]))


@pytest.fixture
def cache_home(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.delenv("TRAMDYN_EQUILIBRIUM_CACHE", raising=False)
    return tmp_path


def _files(root):
    return sorted((root / "tramdyn" / "equilibrium").rglob("*.npy"))


def _fresh():
    return build_simulation(load_scenario("edcs", ["vehicle.name=module-a"]))


def test_the_state_read_back_is_the_solved_state_bit_for_bit(cache_home, monkeypatch):
    """A second simulation of the same scenario (a second run of a command) reads the first's
    state back instead of solving."""
    solved = _fresh().equilibrium()
    assert len(_files(cache_home)) == 1

    def no_solve(self, fixed=None):  # noqa: ARG001
        raise AssertionError("solved again")

    monkeypatch.setattr(Simulation, "solve_equilibrium", no_solve)
    again = _fresh().equilibrium()
    monkeypatch.undo()
    assert again.dtype == np.float64
    np.testing.assert_array_equal(again, solved)
    np.testing.assert_array_equal(again, _fresh().solve_equilibrium())


def test_any_changed_input_is_another_key(sim, cache_home):
    key = _equilibrium_cache_file(sim, None)
    assert key == _equilibrium_cache_file(sim, None)
    assert _equilibrium_cache_file(sim, {7: 1e-3}) != key  # a held coordinate
    authority = sim.axle_authority.copy()  # an array the right-hand side reads
    try:
        sim.axle_authority[0] = 0.5
        assert _equilibrium_cache_file(sim, None) != key
    finally:
        sim.axle_authority[:] = authority
    assert _equilibrium_cache_file(sim, None) == key


def test_a_damaged_file_is_solved_again_and_replaced(cache_home):
    solved = _fresh().equilibrium()
    (path,) = _files(cache_home)
    path.write_bytes(b"not an array")
    np.testing.assert_array_equal(_fresh().equilibrium(), solved)
    np.testing.assert_array_equal(np.load(path), solved)


def test_the_cache_can_be_switched_off(sim, cache_home, monkeypatch):
    monkeypatch.setenv("TRAMDYN_EQUILIBRIUM_CACHE", "0")
    assert _equilibrium_cache_file(sim, None) is None
    sim.equilibrium()
    assert _files(cache_home) == []
