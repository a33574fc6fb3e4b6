"""The config page's examples show what their text describes: each included preset slice holds
the keys the page says it does (the points example all six points), and each preset passes
--dry-run. The slices are cut as Sphinx's literalinclude cuts them (start-at, end-at, end-before)."""

import re
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "user-guide" / "config.md"
#: preset -> what its slice on the config page must hold (keys, and the point names)
EXPECTED = {
    "quick.toml": {"keys": ["title", "seed", "points", "tau", "run"]},
    "paper.toml": {"points": ["A", "B", "C", "D", "E", "F"]},
    "parallel.toml": {"keys": ["grid"], "grid": ["kappa", "beta"]},
    "angles.toml": {"keys": ["launch"], "launch": ["angle_deg"]},
    "noise.toml": {"keys": ["run"], "run": ["noise"]},
    "noise_bound.toml": {"keys": ["run"], "run": ["noise", "noise_start"]},
}


def included():
    """(preset file, the slice the page shows) for every literalinclude of the page."""
    text = PAGE.read_text()
    for block in re.finditer(r"```\{literalinclude\} ([^\n]+)\n((?::[^\n]*\n)*)```", text):
        path = (PAGE.parent / block.group(1).strip()).resolve()
        options = dict(re.findall(r":([\w-]+): ?\"?([^\"\n]*)\"?", block.group(2)))
        lines = path.read_text().splitlines(keepends=True)
        start = next((k for k, line in enumerate(lines) if options["start-at"] in line), 0) if "start-at" in options else 0
        end = len(lines)
        if "end-before" in options:
            end = next(k for k in range(start + 1, len(lines)) if options["end-before"] in lines[k])
        if "end-at" in options:
            end = next(k for k in range(start, len(lines)) if options["end-at"] in lines[k]) + 1
        yield path, "".join(lines[start:end])


def test_every_example_is_checked():
    assert sorted(p.name for p, _ in included()) == sorted(EXPECTED)


@pytest.mark.parametrize("path, shown", list(included()), ids=lambda x: getattr(x, "name", "slice"))
def test_an_included_example_holds_what_the_text_describes(path, shown):
    from hom.config import load_preset

    parsed = tomllib.loads(shown)
    want = EXPECTED[path.name]
    for key in want.get("keys", []):
        assert key in parsed, (path.name, key, shown)
    if "points" in want:
        assert [p["name"] for p in parsed["points"]] == want["points"]
    for section in ("grid", "launch", "run"):
        for key in want.get(section, []):
            assert key in parsed[section], (path.name, section, key)
    load_preset(path.stem)  # the whole preset resolves
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-m", "hom.sweep", "--preset", path.stem, "--dry-run"], capture_output=True,
                         text=True, timeout=300, cwd=ROOT)
    assert res.returncode == 0 and "trajectories in" in res.stdout, res.stderr
