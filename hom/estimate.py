"""How long a sweep will take on this machine (``hom sweep --dry-run``): a short measured probe of
the engine at the sweep's first point, scaled to every point by its work per time unit.

The probe steps PROBE_RUNS runs of the first point for PROBE_TIME time units (after compiling
the kernels) on one thread and times it. A point's cost per run scales with the history terms it
sums per step over its step dt (hom.bench.terms_per_step); runs of one sweep go on in parallel on
every thread. Noise-free runs stop early once a pair can no longer rebind (docs/model.md 5.3),
which saves between nothing and about EARLY_STOP_SAVING of them; the estimate is that range.
"""

from __future__ import annotations

import time

from hom.config import SweepConfig
from hom.device import default_threads

PROBE_RUNS = 8
PROBE_TIME = 40.0
#: The largest share of the stepping the early stop has saved on a shipped preset (paper: 58 %).
EARLY_STOP_SAVING = 0.6


def _work(cfg: SweepConfig, point: int) -> float:
    """History terms per run and time unit at a point."""
    from hom.bench import terms_per_step
    from hom.plan import point_params, run_numerics

    numerics = run_numerics(cfg, point)
    table = numerics.plan(point_params(cfg, point))
    return terms_per_step(numerics, table, 2) / numerics.dt


def estimate(cfg: SweepConfig, *, threads: int | None = None) -> tuple[float, float, str]:
    """(low, high) estimated wall time [s] of the whole sweep on ``threads`` threads, and how."""
    from hom.batch import run_batch
    from hom.plan import Chunk, chunk_launch, point_params, run_numerics

    run = cfg.section("run")
    threads = threads or default_threads(run["device"])
    chunk = Chunk(0, len(cfg.taus) // 2, 0, min(PROBE_RUNS, run["realisations"]), angle=0 if cfg.angles else -1,
                  noise=0 if cfg.noises else -1)
    pos, vel, flips = chunk_launch(cfg, chunk)
    numerics = run_numerics(cfg, 0)
    kw = dict(numerics=numerics, device=run["device"], threads=1, split_flip=flips)
    run_batch(point_params(cfg, 0), pos, vel, t_end=numerics.dt * 8, **kw)  # compiles the kernels
    t0 = time.perf_counter()
    run_batch(point_params(cfg, 0), pos, vel, t_end=PROBE_TIME, **kw)
    probe = time.perf_counter() - t0
    per_term = probe / (pos.shape[0] * PROBE_TIME * _work(cfg, 0))  # s per term, one thread
    per_point_runs = len(cfg.taus) * run["realisations"] * len(cfg.angles or [0])  # each noise strength below
    noises = cfg.noises or [run["noise"]]
    full = quiet = 0.0
    for k in range(len(cfg.points)):
        cost = per_point_runs * run["t_end"] * _work(cfg, k) * per_term
        for eps in noises:
            full += cost
            quiet += cost if eps == 0 else 0.0
    full /= threads
    low = full - EARLY_STOP_SAVING * quiet / threads if run["early_stop"] else full
    how = (f"from a {PROBE_TIME:g}-time-unit probe of {pos.shape[0]} runs at point {cfg.points[0]['name']} "
           f"({probe:.2f} s on one thread), scaled by each point's history terms per time unit, on {threads} "
           f"thread(s); the early stop saves 0-{100 * EARLY_STOP_SAVING:.0f} % of the noise-free stepping")
    return float(low), float(full), how


def duration(seconds: float) -> str:
    """A duration for people: 45 s, 3.2 min, 1.4 h."""
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"
