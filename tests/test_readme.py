from pathlib import Path

from hom.config import schema_markdown

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()


def test_readme_documents_every_config_key():
    assert schema_markdown() in README


def test_readme_starts_with_the_two_commands():
    blocks = README.split("```")
    first, second = blocks[1], blocks[3]
    assert "hom sweep --preset quick" in first
    assert "pytest" in second
    ci = (Path(__file__).resolve().parents[1] / ".ci" / "run").read_text()
    assert "python -m pytest" in ci


def test_no_file_points_outside_the_project():
    """The project is self-contained: its model document is docs/model.md."""
    import subprocess

    root = Path(__file__).resolve().parents[1]
    files = subprocess.run(["git", "ls-files"], cwd=root, capture_output=True, text=True).stdout.split()
    patterns = [".." + "/shared", "shared" + "/seed", "shared" + "/model.md"]  # not spelled out: this file is scanned too
    offenders = []
    for name in files:
        path = root / name
        if path.suffix in (".nc", ".png", ".gif", ".npz") or not path.is_file():
            continue
        text = path.read_text(errors="ignore")
        if any(p in text for p in patterns):
            offenders.append(name)
    assert not offenders, offenders
    assert (root / "docs" / "model.md").exists()
    for section in ("## 1.", "## 2.", "## 3.", "### 5.3", "### 5.5", "## 6."):
        assert section in (root / "docs" / "model.md").read_text()


def test_readme_flop_table_adds_up_to_the_bench_ceiling():
    """The honest books: the README's per-piece flops of a term sum to what hom.bench divides by."""
    from hom.bench import FLOPS_PER_TERM

    table = README.split("| piece | operations | flops |")[1].split("| **one term** | | **")
    pieces = [line for line in table[0].splitlines() if line.startswith("| ") and not line.startswith("|---")]
    total = sum(int(line.rstrip(" |").rsplit("|", 1)[1]) for line in pieces)
    assert total == int(table[1].split("**")[0]) == FLOPS_PER_TERM["table"]
