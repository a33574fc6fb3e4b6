"""Could fewer steps of a higher order do the work of Heun's? Exponential Adams-Bashforth
schemes against the engine's Heun steps, through encounters (docs/performance.md).

Steps launches through their encounters at the points A-F of the paper preset (its parameters and
history rule; 7 taus from 0 to 18 / k_F, two realisations each, started 12 / k_F from the
crossing, as tools/far_extrapolation.py) to t = --t-end, and compares each droplet's position
then with a converged trajectory:

* ``Heun``: the engine's own steps (``hom.engine.Ensemble.advance``), what sweeps use;
* ``ETD-ABp``: kappa r'' + r' = F with the drag integrated exactly over a step and F / kappa
  taken as the polynomial through its values at the last p steps (hom.multistep): one
  force per step, at the new position, and no predictor, so in a kernel a step would cost the
  corrector's pass without the Jacobian (a whole walker step without the Jacobian's terms was
  1.23-1.28 times faster, docs/performance.md). Its first p - 1 steps are taken from the
  converged trajectory, so what it shows is the scheme's error, not its start.

The converged trajectory is the highest order's scheme at dt = 1/128, started from Heun steps at
1/1024; the same scheme at 1/64 is its first row, to show how far it has converged. The history
rule is the preset's at every dt (its nodes do not depend on dt; each node's past position is the
cubic through the four stored steps around it, so a coarser step interpolates the past more
coarsely too). Prints a Markdown table: the median and largest position error [1/k_F] over
trajectories x droplets at each point, scheme and dt.

    python tools/step_order.py                  # t = 20; dt 1/16, 1/8, 1/4; orders 3, 4, 5
    python tools/step_order.py --preset dip_map --points "C=0.33 d=0.60 beta=25.00" --dts 0.015625 0.0625 0.125
"""

import argparse
import dataclasses

import numpy as np

from hom.config import load_preset
from hom.engine import Ensemble
from hom.launch import hom_launch
from hom.multistep import etd_step
from hom.plan import point_params, run_numerics

TAUS = np.linspace(0.0, 18.0, 7)
REFERENCE_DT = 1.0 / 128.0


def launches(cfg, k: int):
    p = point_params(cfg, k)
    pv = [hom_launch(tau, p.speed, d_hat=cfg.points[k]["d_hat"], seed=11, realisations=np.arange(2 * j, 2 * j + 2))
          for j, tau in enumerate(TAUS)]
    return p, np.concatenate([a for a, _ in pv]) * 0.12, np.concatenate([v for _, v in pv])


def heun(p, pos, vel, numerics, marks: list[float]) -> dict:
    """States {t: (positions, velocities)} of the engine's Heun steps at each time of ``marks``."""
    ens, out = Ensemble(p, pos, vel, numerics=numerics), {}
    for t in sorted(marks):
        ens.advance(int(round(t / numerics.dt)) - (ens.step - ens.step0))
        r, v, _ = ens.state()
        out[t] = (r.copy(), v.copy())  # state() views the ensemble's arrays on the CPU
    return out


def etd_ab(p, pos, vel, numerics, marks: list[float], start: dict, order: int) -> dict:
    """States {t: (positions, velocities)} at each time of ``marks`` of the exponential
    Adams-Bashforth scheme of ``order``, its first order - 1 steps taken from ``start`` (states
    likewise at t = dt, 2 dt, ...)."""
    h = numerics.dt
    ens = Ensemble(p, pos, vel, numerics=numerics)
    kappa = np.asarray(ens.droplets.kappa, dtype=float)
    at_step = {int(round(t / h)): t for t in marks}
    r, v = pos.copy(), vel.copy()
    accel, out = [], {}
    for n in range(1, max(at_step) + 1):
        ens.pos.assign(r)
        accel.insert(0, ens.force() / kappa[None, :, None])
        del accel[order:]
        ens.step += 1
        r, v = start[n * h] if n < order else etd_step(r, v, accel, h, kappa)
        if n in at_step:
            out[at_step[n]] = (r, v)
    return out


def starts(dts, order: int) -> list[float]:
    """The times whose states start the schemes at each dt of ``dts``."""
    return [n * dt for dt in dts for n in range(1, order)]


def reference(p, pos, vel, numerics, marks: list[float], order: int) -> dict:
    """The converged trajectory: the scheme of ``order`` at REFERENCE_DT, started from Heun steps
    at REFERENCE_DT / 8."""
    ref_dt = dataclasses.replace(numerics, dt=REFERENCE_DT)
    first = heun(p, pos, vel, dataclasses.replace(numerics, dt=REFERENCE_DT / 8), starts([REFERENCE_DT], order))
    return etd_ab(p, pos, vel, ref_dt, marks, first, order)


def cell(r, ref) -> str:
    """Median (largest) distance [1/k_F] of positions r from ref over trajectories x droplets."""
    e = np.linalg.norm(r - ref, axis=-1).ravel()
    return f"{np.median(e):.1e} ({e.max():.1e})"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--t-end", type=float, default=20.0, help="how long to step each point [T_F M_e]")
    ap.add_argument("--dts", type=float, nargs="+", default=[1 / 16, 1 / 8, 1 / 4], help="time steps tried")
    ap.add_argument("--orders", type=int, nargs="+", default=[3, 4, 5], help="orders of the Adams-Bashforth schemes")
    ap.add_argument("--preset", default="paper", help="the preset whose points (parameters, history rule) are stepped")
    ap.add_argument("--points", nargs="+", default=None, metavar="NAME", help="only these of its points (default: all)")
    args = ap.parse_args(argv)
    print("| point | dt | Heun | " + " | ".join(f"ETD-AB{order}" for order in args.orders) + " |")
    print("|---|---|---|" + "---|" * len(args.orders))
    cfg = load_preset(args.preset)
    top, t = max(args.orders), args.t_end
    names = [point["name"] for point in cfg.points]
    for name in args.points or []:
        if name not in names:
            ap.error(f"--points: {name!r} is not a point of the {args.preset} preset")
    for k, point in enumerate(cfg.points):
        if args.points and point["name"] not in args.points:
            continue
        p, pos, vel = launches(cfg, k)
        numerics = run_numerics(cfg, k)
        label = point["name"] if args.preset == "paper" else f"{point['name']} (κ = {min(point['droplet_kappa']):.3f})"
        states = reference(p, pos, vel, numerics, [t] + starts(args.dts + [2 * REFERENCE_DT], top), top)
        ref = states[t][0]
        for dt in args.dts:
            at = dataclasses.replace(numerics, dt=dt)
            cells = [cell(heun(p, pos, vel, at, [t])[t][0], ref)]
            cells += [cell(etd_ab(p, pos, vel, at, [t], states, order)[t][0], ref) for order in args.orders]
            print(f"| {label} | 1/{round(1 / dt)} | " + " | ".join(cells) + " |", flush=True)
        at = dataclasses.replace(numerics, dt=2 * REFERENCE_DT)  # how far the reference has converged
        check = cell(etd_ab(p, pos, vel, at, [t], states, top)[t][0], ref)
        print(f"| {label} | 1/{round(1 / at.dt)} | | " + " | " * (len(args.orders) - 1) + check + " |")


if __name__ == "__main__":
    main()
