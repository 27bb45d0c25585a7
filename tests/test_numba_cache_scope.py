"""The numba cache digest leaves out tramdyn.NOT_COMPILED_PACKAGES: that is safe only while no
module of the compiled engine imports from them (a kernel's globals come from its module and
what that module imports)."""

from __future__ import annotations

import ast
from pathlib import Path

import tramdyn

ROOT = Path(tramdyn.__file__).resolve().parent


def _imports(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
        elif isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
    return names


def test_the_engine_imports_nothing_outside_the_digest():
    excluded = {f"tramdyn.{name}" for name in tramdyn.NOT_COMPILED_PACKAGES}
    offenders = []
    for path in sorted(ROOT.rglob("*.py")):
        relative = path.relative_to(ROOT)
        if relative.parts[0] in tramdyn.NOT_COMPILED_PACKAGES:
            continue
        for name in _imports(path):
            if any(name == package or name.startswith(package + ".") for package in excluded):
                offenders.append(f"{relative}: {name}")
    assert not offenders, offenders


def test_editing_an_excluded_package_keeps_the_cache_folder(tmp_path, monkeypatch):
    import shutil

    copy = tmp_path / "tramdyn"
    shutil.copytree(ROOT, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(tramdyn, "__file__", str(copy / "__init__.py"))
    before = tramdyn._numba_cache_dir()
    (copy / "sweep" / "run.py").write_text("# edited\n", encoding="utf-8")
    assert tramdyn._numba_cache_dir() == before
    (copy / "sim" / "rhs.py").write_text("# edited\n", encoding="utf-8")
    assert tramdyn._numba_cache_dir() != before
