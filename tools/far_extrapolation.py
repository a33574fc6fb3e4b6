"""Could the far pass run every m-th step only? Its sum extrapolated in time between (docs/performance.md).

Steps launches through their encounters at the points A-F of the paper preset (its parameters
and numerics; 7 taus from 0 to 18 / k_F, two realisations each, started 12 / k_F from the
crossing) one step at a time, keeping what the shared predictor keeps after every step: the
corrector's far sum, its Jacobian and where it was taken. Then, at every step that is not a
multiple of m, it predicts that far sum from the sums kept at earlier multiples of m, as a
skipped far pass would have to:

* ``order k``: the polynomial through the last k + 1 kept sums, extrapolated in time;
* ``Jacobian carry``: the last kept sum carried to the new position by its Jacobian (the sum moved
  with the droplet, unchanged in time).

An error is |predicted - computed| relative to the force / beta on that droplet at that step,
floored at a tenth of a free walker's V / beta, as in tests/test_accuracy_guard.py. Prints a
Markdown table (median, 99th percentile and maximum over steps x droplets) per point.

    python tools/far_extrapolation.py               # t = 60, m = 2 and 3
"""

import argparse

import numpy as np
from scipy.interpolate import BarycentricInterpolator

from hom.config import load_preset
from hom.engine import Ensemble
from hom.launch import hom_launch
from hom.plan import point_params, run_numerics

TAUS = np.linspace(0.0, 18.0, 7)


def record(cfg, k: int, t_end: float):
    """Per step [step, trajectory, droplet, ...] at point k of config cfg: far sum, its Jacobian,
    where it was taken, the force scale (floored |force| / beta); and which trajectories kept a
    valid far sum throughout."""
    p = point_params(cfg, k)
    launches = [hom_launch(tau, p.speed, d_hat=cfg.points[k]["d_hat"], seed=11,
                           realisations=np.arange(2 * j, 2 * j + 2)) for j, tau in enumerate(TAUS)]
    numerics = run_numerics(cfg, k)
    ens = Ensemble(p, np.concatenate([a for a, _ in launches]) * 0.12, np.concatenate([v for _, v in launches]),
                   numerics=numerics)
    rows = {"sum": [], "jac": [], "at": [], "scale": [], "valid": []}
    floor = 0.1 * p.speed / p.beta
    for _ in range(int(round(t_end / numerics.dt))):
        ens.advance(1)
        rows["sum"].append(ens.far_sum.numpy().copy())
        rows["jac"].append(ens.far_jac.numpy().copy())
        rows["at"].append(ens.far_at.numpy().copy())
        rows["valid"].append(ens.far_valid.numpy().copy())
        rows["scale"].append(np.maximum(np.linalg.norm(ens.force(), axis=-1) / p.beta, floor))
    out = {key: np.array(v) for key, v in rows.items()}
    return out, out.pop("valid").all(axis=0).astype(bool)


def errors(rec: dict, valid: np.ndarray, every: int, order: int | None) -> np.ndarray:
    """Relative errors [skipped step x droplet of a valid trajectory] of one predictor
    (order None: the Jacobian carry)."""
    f, n = rec["sum"], len(rec["sum"])
    out = []
    for s in range(every * ((order or 0) + 2), n):
        s0 = (s // every) * every
        if s0 == s:
            continue
        if order is None:
            guess = f[s0] + np.einsum("tdij,tdj->tdi", rec["jac"][s0], rec["at"][s] - rec["at"][s0])
        else:
            kept = s0 - every * np.arange(order + 1)
            guess = BarycentricInterpolator((kept - s) / every, f[kept], axis=0)(0.0)
        out.append((np.linalg.norm(guess - f[s], axis=-1) / rec["scale"][s])[valid])
    return np.array(out).ravel()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=60.0, help="how long to step each point [T_F M_e]")
    ap.add_argument("--every", type=int, nargs="+", default=[2, 3], help="the far pass every m-th step")
    args = ap.parse_args(argv)
    print("| point | m | predictor | median | 99th percentile | maximum | n |")
    print("|---|---|---|---|---|---|---|")
    cfg = load_preset("paper")
    for k, point in enumerate(cfg.points):
        name = point["name"]
        rec, valid = record(cfg, k, args.t_end)
        for every in args.every:
            for order in (1, 2, 4, None):
                e = errors(rec, valid, every, order)
                what = "Jacobian carry" if order is None else f"order {order} in time"
                print(f"| {name} | {every} | {what} | {np.median(e):.1e} | {np.percentile(e, 99):.1e} | "
                      f"{e.max():.1e} | {e.size} |", flush=True)


if __name__ == "__main__":
    main()
