"""tramdyn.docs: the README's generated block, the generators' registry (issue 20, item 5)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tramdyn import docs
from tramdyn.errors import InputError

ROOT = Path(__file__).resolve().parents[1]


def test_the_readme_block_is_the_rendering_of_the_committed_summary():
    summary = json.loads((ROOT / docs.SUMMARY_FILE).read_text(encoding="utf-8"))
    assert docs.readme_block_in(ROOT / "README.md") == docs.readme_block(summary)


def test_the_readme_figures_are_the_reproductions():
    for name in docs.README_FIGURES:
        assert (ROOT / "docs" / "figures" / name).stat().st_size > 10_000
        assert f"docs/figures/{name}" in (ROOT / "README.md").read_text(encoding="utf-8")


def test_update_readme_replaces_only_the_block(tmp_path):
    summary = json.loads((ROOT / docs.SUMMARY_FILE).read_text(encoding="utf-8"))
    readme = tmp_path / "README.md"
    readme.write_text(f"before\n{docs.README_START}\nold numbers\n{docs.README_END}\nafter\n",
                      encoding="utf-8")
    assert docs.update_readme(readme, summary)
    text = readme.read_text(encoding="utf-8")
    assert text.startswith("before\n") and text.endswith("\nafter\n")
    assert "old numbers" not in text and "`tangent.energy_ratio`" in text
    assert not docs.update_readme(readme, summary)  # nothing left to change
    readme.write_text("no block here\n", encoding="utf-8")
    with pytest.raises(InputError, match="README.md"):
        docs.update_readme(readme, summary)


def test_the_block_follows_the_summary():
    summary = json.loads((ROOT / docs.SUMMARY_FILE).read_text(encoding="utf-8"))
    changed = json.loads(json.dumps(summary))
    changed["edcs.on_time_s"]["value"] = 99.0
    assert "99.00 s" in docs.readme_block(changed)
    assert docs.readme_block(changed) != docs.readme_block(summary)


def test_every_generator_script_exists_and_unknown_names_are_refused():
    for generator in docs.GENERATORS:
        if generator.script is not None:
            assert (ROOT / "docs" / "validation" / generator.script).is_file(), generator.name
    with pytest.raises(InputError, match="docs generator"):
        docs.regenerate(ROOT, ["no-such-page"])


def test_every_generator_script_imports():
    """Each generator's module-level imports resolve (a name it takes from bench/ or tests/ that
    was renamed fails here, not an hour into ``tramdyn docs``); in a child process, because the
    scripts put folders on sys.path."""
    import subprocess
    import sys

    scripts = sorted({g.script for g in docs.GENERATORS if g.script is not None})
    probe = (
        "import importlib.util, sys\n"
        "for path in sys.argv[1:]:\n"
        "    spec = importlib.util.spec_from_file_location('generator_probe', path)\n"
        "    spec.loader.exec_module(importlib.util.module_from_spec(spec))\n"
    )
    paths = [str(ROOT / "docs" / "validation" / script) for script in scripts]
    done = subprocess.run([sys.executable, "-c", probe, *paths], capture_output=True, text=True,
                          cwd=ROOT, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]


def test_a_generator_that_needs_input_is_skipped_without_it(tmp_path):
    outcome = docs.regenerate(ROOT, ["line"], echo=lambda _: None)
    assert outcome["line"].startswith("skipped: needs --input line=DIR")


def test_a_failing_script_is_reported_and_writes_no_page(tmp_path):
    root = tmp_path / "checkout"
    (root / "docs" / "validation").mkdir(parents=True)
    (root / "docs" / "validation" / "make_broken.py").write_text(
        "print('half a table'); raise SystemExit('broken on purpose')\n", encoding="utf-8")
    generator = docs.Generator("broken", "a broken page", "make_broken.py",
                               stdout_page="broken.md")
    with pytest.raises(RuntimeError, match="broken on purpose"):
        docs.run_generator(root, generator, None)
    assert not (root / docs.GENERATED_DIR / "broken.md").exists()


@pytest.mark.slow
def test_the_committed_summary_is_the_current_reproduction_of_the_edcs_times(tmp_path):
    """Re-runs the reproduction's fig. 10 (edcs-tare over the committed summary's seeds) and
    compares its B1 switching times with docs/reproduction/summary.json: a README left behind
    by a change of the model fails here."""
    from tramdyn.analysis.reproduce import reproduce

    summary = json.loads((ROOT / docs.SUMMARY_FILE).read_text(encoding="utf-8"))
    seeds = summary["meta"]["ensemble"]["seeds"]
    result = reproduce(["fig10"], out=tmp_path / "r", jobs=2, seeds=seeds, figures=False)
    assert all(o.status == "ok" for o in result.runs)
    fresh = json.loads((tmp_path / "r" / "summary.json").read_text(encoding="utf-8"))
    for key in ("edcs.off_time_s", "edcs.on_time_s", "edcs.curve_exit_time_s"):
        assert fresh[key]["per_seed"] == pytest.approx(summary[key]["per_seed"], rel=1e-9), key


def test_a_generated_page_is_embedded_between_its_markers_only(tmp_path):
    start, end = docs.embed_markers("table.md")
    (tmp_path / "docs" / "generated").mkdir(parents=True)
    with_markers = tmp_path / "docs" / "page.md"
    with_markers.write_text(f"intro\n{start}\nold table\n{end}\noutro\n", encoding="utf-8")
    without = tmp_path / "docs" / "other.md"
    without.write_text("no markers\n", encoding="utf-8")
    changed = docs.embed_generated(tmp_path, "table.md", "\n| a | b |\n|---|---|\n")
    assert changed == [with_markers]
    assert with_markers.read_text(encoding="utf-8") == (
        f"intro\n{start}\n| a | b |\n|---|---|\n{end}\noutro\n")
    assert without.read_text(encoding="utf-8") == "no markers\n"
    assert docs.embed_generated(tmp_path, "table.md", "| a | b |\n|---|---|") == []
    broken = tmp_path / "docs" / "broken.md"
    broken.write_text(f"{start}\nno end\n", encoding="utf-8")
    with pytest.raises(InputError, match="broken.md"):
        docs.embed_generated(tmp_path, "table.md", "x")


def test_the_pages_carry_the_committed_generated_pages():
    """A page's embedded block is the committed generated page (what tramdyn docs wrote)."""
    for generated in sorted((ROOT / "docs" / "generated").glob("*.md")):
        start, end = docs.embed_markers(generated.name)
        body = generated.read_text(encoding="utf-8").split("\n", 2)[2].strip("\n")
        for page in (ROOT / "docs").rglob("*.md"):
            text = page.read_text(encoding="utf-8")
            if start in text:
                block = text[text.index(start) + len(start):text.index(end)].strip("\n")
                assert block == body, f"{page.name}: block of {generated.name} is stale"
