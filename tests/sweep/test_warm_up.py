"""The client-side warm-up of the local cluster: when it is done, and that it never fails."""

from __future__ import annotations

from tramdyn.sweep.run import numba_cache_is_cold, warm_up
from tramdyn.sweep.study import load_study


def test_the_cache_is_cold_until_it_holds_an_engine_kernel(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "absent"))
    assert numba_cache_is_cold()
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    assert numba_cache_is_cold()
    (tmp_path / "contact_0123").mkdir()
    (tmp_path / "contact_0123" / "geometry.lookup-10.py311.nbi").write_bytes(b"")
    assert numba_cache_is_cold()  # the contact kernels alone: the integrator still compiles
    (tmp_path / "sim_4567").mkdir()
    (tmp_path / "sim_4567" / "rhs.rhs-140.py311.nbi").write_bytes(b"")
    assert not numba_cache_is_cold()


def test_warm_up_leaves_bad_cases_to_their_workers(tmp_path):
    path = tmp_path / "study.yaml"
    path.write_text(
        "base: curve\ncases:\n  - {track.curve.radius: 5}\n  - {speed: -1.0}\n", encoding="utf-8"
    )
    seconds = warm_up(load_study(path))  # nothing validates: nothing runs, nothing raises
    assert 0.0 <= seconds < 5.0
