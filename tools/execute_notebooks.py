"""Run every notebook on the shipped datasets and store the outputs in its .ipynb twin, so a
reader sees the figures and tables without running anything (python tools/execute_notebooks.py)."""

import argparse

import pathlib
import sys

import jupytext
from nbclient import NotebookClient

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main(names=None):
    for path in sorted((ROOT / "notebooks").glob("*.py")):
        if names and path.stem not in names:
            continue
        nb = jupytext.read(path)
        NotebookClient(nb, timeout=1200, kernel_name="python3",
                       resources={"metadata": {"path": str(path.parent)}}).execute()
        errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if o.output_type == "error"]
        if errors:
            raise SystemExit(f"{path.name}: {errors[0].get('ename')}: {errors[0].get('evalue')}")
        jupytext.write(nb, path.with_suffix(".ipynb"))
        print(f"executed {path.name} -> {path.with_suffix('.ipynb').name}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("names", nargs="*", help="notebooks to run (default: all)")
    main(ap.parse_args().names)
