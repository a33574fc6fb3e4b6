"""The results page's table of shipped datasets, from the files themselves: each file's shape,
the commit that made it (its git_commit attribute), its title, and its wall time and peak memory
from data/regenerate.log (tools/regenerate_data.sh), where that log has it.

    python tools/datasets_table.py
"""

import argparse
import re
from pathlib import Path

import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "data"


def times() -> dict:
    """{name: (wall s, peak MB)} of the last run of each sweep in data/regenerate.log."""
    out = {}
    log = DATA / "regenerate.log"
    if log.exists():
        for line in log.read_text().splitlines():
            m = re.match(r"([\w/.-]+): wall ([\d.]+) s(?:, user [\d.]+ s, max RSS (\d+) kB)?", line)
            if m:
                out[m.group(1)] = (float(m.group(2)), int(m.group(3)) / 1024 if m.group(3) else None)
    return out


def took(seconds: float) -> str:
    whole = round(seconds)
    return f"{whole} s" if whole < 120 else f"{whole // 60} min {whole % 60:02d} s"


def main():
    argparse.ArgumentParser(description=__doc__.strip().splitlines()[0]).parse_args()
    walls = times()
    print("| file | trajectories | took | peak memory | code | what |")
    print("|---|---|---|---|---|---|")
    files = sorted(DATA.glob("*.nc")) + sorted((DATA / "convergence").glob("*.nc")) + sorted((DATA / "point_b").glob("*.nc"))
    for path in files:
        ds = xr.open_dataset(path)
        name = path.relative_to(DATA).with_suffix("").as_posix()
        if "outcome" in ds:
            shape = " × ".join(f"{ds.sizes[d]} {d}" for d in ds.outcome.dims)
            size = f"{ds.outcome.size:,} ({shape})"
        else:
            size = "—"
        wall, mem = walls.get(name, (None, None))
        commit = str(ds.attrs.get("git_commit", "?"))
        code = commit[:7] + ("+dirty" if commit.endswith("+dirty") else "")
        print(f"| `data/{name}.nc` | {size} | {took(wall) if wall else '—'} | {f'{mem:.0f} MB' if mem else '—'} | "
              f"{code} | {ds.attrs.get('title', '')} |")
        ds.close()


if __name__ == "__main__":
    main()
