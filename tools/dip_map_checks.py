"""The dip map's scale checks on a slice of it: the map's corners and the paper's points, the
first realisations, rerun (1) with --workers 2 and (2) interrupted after a few chunks and then
resumed, each compared bit for bit with the same runs of data/dip_map.nc.

    python tools/dip_map_checks.py [--realisations 3]
"""

import argparse
import copy
import sys
import tempfile
from pathlib import Path

import numpy as np

from hom import sweep
from hom.analysis import config_of, open_sweep
from hom.config import resolve

ROOT = Path(__file__).resolve().parents[1]
SLICE = ["C=0.17 d=0.60 beta=3.00", "C=0.17 d=1.00 beta=25.00", "C=0.33 d=0.60 beta=25.00",
         "C=0.33 d=1.00 beta=3.00", "A", "B", "C", "D", "E", "F"]


def _same(stored, rerun) -> bool:
    return all(np.array_equal(stored[v].values, rerun[v].values, equal_nan=True) for v in rerun.data_vars)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--realisations", type=int, default=3)
    args = ap.parse_args(argv)
    stored = open_sweep(ROOT / "data" / "dip_map.nc")
    raw = copy.deepcopy(config_of(stored)["raw"])
    raw["points"] = [p for p in raw["points"] if p["name"] in SLICE]
    raw["run"]["realisations"] = args.realisations
    raw["output"]["chunk_size"] = 1
    cfg = resolve(raw)
    want = stored.sel(point=[p["name"] for p in raw["points"]]).isel(realisation=slice(0, args.realisations))
    ok = True
    with tempfile.TemporaryDirectory() as work:
        workers = open_sweep(sweep.run_sweep(cfg, Path(work) / "workers.nc", workers=2, progress=False))
        same = _same(want, workers)
        print(f"--workers 2: {workers.outcome.size} runs, {'identical' if same else 'DIFFERENT'}")
        ok &= same
        out = Path(work) / "resumed.nc"
        stop = {"n": 0}

        def interrupt(chunk):
            stop["n"] += 1
            if stop["n"] == 5:
                raise KeyboardInterrupt

        try:
            sweep.run_sweep(cfg, out, progress=False, threads=2, on_chunk_saved=interrupt)
        except KeyboardInterrupt:
            pass
        kept = len(list(Path(str(out) + ".parts").glob("*.npz")))
        resumed = open_sweep(sweep.run_sweep(cfg, out, resume=True, progress=False))
        same = _same(want, resumed)
        print(f"interrupted after {kept} stored chunks, resumed: {'identical' if same else 'DIFFERENT'}")
        ok &= same
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
