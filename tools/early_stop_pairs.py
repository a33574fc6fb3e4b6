"""Paired runs with the early stop on and off for every shipped preset family; prints a markdown
table (README, Performance) and exits non-zero if any outcome differs.

    python tools/early_stop_pairs.py [--realisations N] [--families paper,angles,...]

Families: paper, calibration_low / calibration_high (the coarse calibration preset's smallest and
largest a_A), angles (60 to 150 degrees), out_of_phase, splitter, alpha0 (the paper preset with
alpha_hat = 0), alpha0_crossings (B and D with alpha_hat = 0 crossing at 30, 45 and 60 degrees,
10 tau), alpha0_grid (a direct point kappa = 0.2, beta = 3.2, alpha_hat = 0). Same seeds on both
sides.
"""

import argparse
import copy
import math
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from hom import sweep
from hom.analysis import open_sweep
from hom.config import load_preset, resolve


def _calibration(extreme):
    raw = copy.deepcopy(load_preset("calibration").data["raw"])
    values = sorted({p["a_A"] for p in raw["points"]})
    keep = values[0] if extreme == "low" else values[-1]
    raw["points"] = [p for p in raw["points"] if p["a_A"] == keep]
    return raw


def _alpha0():
    raw = copy.deepcopy(load_preset("paper").data["raw"])
    for p in raw["points"]:
        p["alpha_model"] = "none"
    raw["title"] = "paper preset with alpha_hat = 0"
    return raw


def _alpha0_crossings():
    paper = {p["name"]: p for p in load_preset("paper").data["raw"]["points"]}
    points = [dict(paper[name], alpha_model="none") for name in ("B", "D")]
    return {"title": "B and D with alpha_hat = 0 at narrow crossing angles", "seed": 1, "points": points,
            "tau": {"start": 0.0, "stop": 18.0 / (2.0 * math.pi), "count": 10},
            "launch": {"angle_deg": [30.0, 45.0, 60.0]}, "run": {"t_end": 250.0}}


def _alpha0_grid():
    return {"title": "a direct point kappa = 0.2, beta = 3.2, alpha_hat = 0", "seed": 1,
            "points": [{"name": "k0.2_b3.2", "kappa": 0.2, "beta": 3.2, "alpha_hat": 0.0, "memory": 10.0}],
            "tau": {"start": 0.0, "stop": 18.0 / (2.0 * math.pi), "count": 10}, "run": {"t_end": 250.0}}


FAMILIES = {
    "paper": lambda: load_preset("paper").data["raw"],
    "calibration_low": lambda: _calibration("low"),
    "calibration_high": lambda: _calibration("high"),
    "angles": lambda: load_preset("angles").data["raw"],
    "out_of_phase": lambda: load_preset("out_of_phase").data["raw"],
    "splitter": lambda: load_preset("splitter").data["raw"],
    "alpha0": _alpha0,
    "alpha0_crossings": _alpha0_crossings,
    "alpha0_grid": _alpha0_grid,
}


def pair(name, realisations, workdir):
    raw = copy.deepcopy(FAMILIES[name]())
    raw.setdefault("run", {})["realisations"] = realisations
    raw.setdefault("output", {})["chunk_size"] = realisations
    out = {}
    for flag in (True, False):
        raw["run"]["early_stop"] = flag
        cfg = resolve(copy.deepcopy(raw))
        t0 = time.perf_counter()
        path = sweep.run_sweep(cfg, Path(workdir) / f"{name}-{'on' if flag else 'off'}.nc", progress=False)
        out[flag] = (open_sweep(path), time.perf_counter() - t0)
    on, off = out[True][0], out[False][0]
    differ = int(np.sum(on.outcome.values != off.outcome.values))
    stopped = float(np.isfinite(on.decided_at.values).mean())
    return {"family": name, "trajectories": int(on.outcome.size), "stopped": stopped, "differ": differ,
            "seconds_on": out[True][1], "seconds_off": out[False][1]}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--realisations", type=int, default=6)
    ap.add_argument("--families", default=",".join(FAMILIES))
    args = ap.parse_args(argv)
    rows = []
    print("| family | trajectories | stopped early | outcomes that differ | wall on / off (s) |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for name in args.families.split(","):
            r = pair(name, args.realisations, work)
            rows.append(r)
            print(f"| {r['family']} | {r['trajectories']} | {100 * r['stopped']:.0f} % | {r['differ']} | "
                  f"{r['seconds_on']:.0f} / {r['seconds_off']:.0f} |", flush=True)
    return 1 if any(r["differ"] for r in rows) else 0


if __name__ == "__main__":
    sys.exit(main())
