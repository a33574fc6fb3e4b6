"""The README and the docs as a reader meets them: the two commands first, a short README,
every TOML example runs, the flop table adds up, and nothing points outside the project."""

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
DOCS = sorted((ROOT / "docs").rglob("*.md"))


def test_readme_starts_with_the_two_commands_and_stays_short():
    blocks = README.split("```")
    first, second = blocks[1], blocks[3]
    assert "hom sweep --preset quick" in first
    assert "pytest" in second
    assert "python -m pytest" in (ROOT / ".ci" / "run").read_text()
    assert len(README.splitlines()) <= 200


def _toml_blocks():
    for path in [ROOT / "README.md", *DOCS]:
        if "_build" in path.parts:
            continue
        for k, block in enumerate(re.findall(r"```toml\n(.*?)```", path.read_text(), flags=re.S)):
            yield pytest.param(block, id=f"{path.relative_to(ROOT)}#{k}")


@pytest.mark.parametrize("text", list(_toml_blocks()))
def test_every_toml_example_passes_dry_run(text, tmp_path, capsys):
    from hom import sweep

    path = tmp_path / "example.toml"
    path.write_text(text)
    assert sweep.main([str(path), "--dry-run"]) == 0, capsys.readouterr().err
    assert "trajectories in" in capsys.readouterr().out


def test_the_config_page_is_generated_from_the_schema():
    text = (ROOT / "docs" / "user-guide" / "config.md").read_text()
    assert "```{include} _schema.md" in text
    assert "schema_markdown()" in (ROOT / "docs" / "conf.py").read_text()


def test_no_file_points_outside_the_project():
    """The project is self-contained: its model document is docs/model.md."""
    import subprocess

    files = subprocess.run(["git", "ls-files"], cwd=ROOT, capture_output=True, text=True).stdout.split()
    patterns = [".." + "/shared", "shared" + "/seed", "shared" + "/model.md"]  # not spelled out: this file is scanned too
    offenders = []
    for name in files:
        path = ROOT / name
        if path.suffix in (".nc", ".png", ".gif", ".npz") or not path.is_file():
            continue
        text = path.read_text(errors="ignore")
        if any(p in text for p in patterns):
            offenders.append(name)
    assert not offenders, offenders
    for section in ("## 1.", "## 2.", "## 3.", "### 5.3", "### 5.5", "### 5.6", "## 6."):
        assert section in (ROOT / "docs" / "model.md").read_text()


def test_the_flop_table_adds_up_to_the_bench_ceiling():
    """The honest books: the record's per-piece flops of a term sum to what hom.bench divides by."""
    from hom.bench import FLOPS_PER_TERM

    record = (ROOT / "docs" / "performance-record.md").read_text()
    table = record.split("| piece | operations | flops |")[1].split("| **one term** | | **")
    pieces = [line for line in table[0].splitlines() if line.startswith("| ") and not line.startswith("|---")]
    total = sum(int(line.rstrip(" |").rsplit("|", 1)[1]) for line in pieces)
    assert total == int(table[1].split("**")[0]) == FLOPS_PER_TERM["table"]


def test_the_schema_table_names_every_key():
    from hom.schema import POINT, SCHEMA, schema_markdown

    table = schema_markdown()
    for section, keys in SCHEMA.items():
        for key in keys:
            assert f"`{section + '.' if section else ''}{key}`" in table, (section, key)
    for key in POINT:
        assert f"`points[].{key}`" in table or f"`{key}`" in table, key
