from pathlib import Path

from hom.config import schema_markdown

README = (Path(__file__).resolve().parents[1] / "README.md").read_text()


def test_readme_documents_every_config_key():
    assert schema_markdown() in README


def test_readme_starts_with_the_two_commands():
    blocks = README.split("```")
    first, second = blocks[1], blocks[3]
    assert "hom.sweep --preset quick" in first
    assert "pytest" in second
    ci = (Path(__file__).resolve().parents[1] / ".ci" / "run").read_text()
    assert "python -m pytest" in ci
