"""Rerun the first N realisations of a shipped dataset's config with this code and compare every
data variable bit for bit with the stored ones (the realisations depend only on their global
index, so a prefix of a sweep is a sweep of its own).

    python tools/bitwise_check.py data/paper.nc [--realisations 30]
"""

import argparse
import copy
import sys
import tempfile
from pathlib import Path

import numpy as np

from hom.analysis import config_of, open_sweep
from hom.config import resolve
from hom.runner import run_sweep


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dataset")
    ap.add_argument("--realisations", type=int, default=30)
    args = ap.parse_args(argv)
    stored = open_sweep(args.dataset)
    raw = copy.deepcopy(config_of(stored)["raw"])
    n = min(args.realisations, stored.sizes["realisation"])
    raw.setdefault("run", {})["realisations"] = n
    raw.setdefault("output", {})["chunk_size"] = min(n, raw.get("output", {}).get("chunk_size", 30))
    with tempfile.TemporaryDirectory() as work:
        fresh = open_sweep(run_sweep(resolve(raw), Path(work) / "check.nc", progress=False))
    prefix = stored.isel(realisation=slice(0, n))
    differ = [name for name in prefix.data_vars
              if not np.array_equal(prefix[name].values, fresh[name].values, equal_nan=True)]
    print(f"{args.dataset} (made by {stored.attrs.get('git_commit')}): {fresh.outcome.size} runs rerun; "
          f"variables that differ: {differ or 'none'}")
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
