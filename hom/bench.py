"""Benchmark: ``python -m hom.bench``.

Times the engine on a HOM launch at point-C-like parameters (64 trajectories, every core) with
the default history rule (Gauss-Legendre panels, shared predictor) and the two reference rules
(brute force, Gregory tiers), Heun's steps at --dt; the default rule with the order-5 exponential
Adams-Bashforth steps at --etd-dt (row etd5, hom.multistep); and the plain-numpy reference of
hom.reference at --dt and the same history window, all in one run. Reports the median of
repeats: trajectories/s (for a t = 250 run), per core, history terms/s, ns per term, the share
of wall time spent in the step kernel, the ratio to numpy, and the fraction of the CPU's peak
double-precision rate the terms reach (FLOPS_PER_TERM). ``--breakdown`` adds what each piece
of a term costs, from the variants of hom.kernels.probe on one core.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from hom.cf import LAMBDA_F
from hom.device import default_threads, init_warp
from hom.engine import RING_LAYOUTS, Ensemble, Numerics
from hom.errors import HomError
from hom.launch import hom_launch
from hom.numerics import ETD_DT, HEUN_DT
from hom.paper import PAPER_POINTS
from hom.params import from_bath
from hom.reference import ReferenceWalkers

DESCRIPTION = ("Time the engine (the default Gauss rule and the brute-force and tiered reference rules, Heun's "
               "steps; and the Gauss rule with the order-5 exponential Adams-Bashforth steps, etd5) and the "
               "plain-numpy reference on a point-C-like droplet; report medians of repeats: trajectories/s, "
               "history terms/s, ns per term, kernel share.")
#: The rows of the table: the brute-force and tiered reference rules, the default rule, and the
#: default rule stepped by the order-5 exponential Adams-Bashforth scheme (at --etd-dt).
PATHS = ("brute", "tiers", "gauss", "etd5")
#: The bench's droplet stays at the paper's printed d_hat of point C, so timings compare across versions.
BENCH_D_HAT = 0.13

#: Floating-point operations of one history term (one lane of kernels/walker.py push_factor and
#: its share of history_sum), a fused multiply-add counted as 2, a square root as 1, compares,
#: floors, selects and conversions as 0 (docs/performance-record.md derives them line by line):
#: separation 2, rho^2 3, square root 1, Bessel pair 14 (index 1, fraction 1, two cubics 12),
#: J1/rho + 2 a J0 3, exponent 1, exponential 16 (degree-8 polynomial; the table path, where an
#: exponent of the four reaches 1/8, has 14, so the count is an upper bound), damping product 1,
#: x and y 2, weighted accumulation 4. The range tests (kernels/lanes.py all_below) are
#: compares. The brute-force path's exact Bessel pair (hom.kernels.bessel) replaces the 14 by
#: about 140 (two Clenshaw sums of degree 14 below x = 8; above, four of degree 10, two
#: divisions, a square root, and a sine and a cosine counted as 20 each).
FLOPS_PER_TERM = {"table": 47.0, "exact": 173.0}
#: Double-precision flops per cycle and core: 2 FMA units x (8 lanes with AVX-512, 4 with AVX2) x 2.
FLOPS_PER_CYCLE = {"avx512f": 32.0, "avx2": 16.0}


def cpu_peak_flops(cores: int) -> tuple[float, str]:
    """The CPU's peak double-precision rate [flop/s] on ``cores`` cores, and a description."""
    mhz = None
    name = "unknown CPU"
    flags: set[str] = set()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("cpu MHz") and mhz is None:
                mhz = float(line.split(":")[1])
            if line.startswith("model name"):
                name = line.split(":")[1].strip()
            if line.startswith("flags"):
                flags = set(line.split(":")[1].split())
    except OSError:
        pass
    mhz = mhz or 2500.0
    isa = "avx512f" if "avx512f" in flags else "avx2"
    per_cycle = FLOPS_PER_CYCLE[isa]
    return cores * mhz * 1e6 * per_cycle, f"{name}, {cores} core(s) at {mhz:.0f} MHz, {per_cycle:.0f} flop/cycle ({isa})"


def _launch(n_traj: int):
    # pinned (C = 0.17, a_A = sqrt 2, as in every earlier measurement) so numbers compare across versions
    bp = from_bath(d_hat=BENCH_D_HAT, gamma_ratio=PAPER_POINTS["C"]["gamma_ratio"], drag=0.17, a_A=math.sqrt(2.0))
    p = bp.params
    # 1 lambda_F path difference; start close to the crossing so the droplets interact
    pos, vel = hom_launch(LAMBDA_F, p.speed, d_hat=bp.d_hat, seed=0, realisations=np.arange(n_traj), aim=False)
    return p, pos * 0.15, vel


def time_engine(p, pos, vel, numerics: Numerics, *, steps: int, threads: int, device: str, repeats: int,
                ring_layout: str = "auto"):
    """Median wall time of ``steps`` steps of every shard in parallel (the ensembles are built
    and their straight pasts filled before the clock starts: in a run that is a one-off), the
    share of it inside the step kernel, and the terms per step and trajectory."""
    import warp as wp

    init_warp(device)
    bounds = np.linspace(0, len(pos), threads + 1).astype(int)
    from concurrent.futures import ThreadPoolExecutor

    walls, kernel = [], []
    ens_list = None
    with ThreadPoolExecutor(max_workers=threads) as pool:
        for _ in range(repeats + 1):  # the first repeat warms caches and is dropped
            ens_list = [Ensemble(p, pos[a:b], vel[a:b], numerics=numerics, device=device, ring_layout=ring_layout)
                        for a, b in zip(bounds[:-1], bounds[1:])]
            wp.synchronize_device(device)
            k_times = []

            def run(ens):
                t = time.perf_counter()
                ens.advance(steps)
                wp.synchronize_device(device)
                k_times.append(time.perf_counter() - t)

            t0 = time.perf_counter()
            list(pool.map(run, ens_list))
            walls.append(time.perf_counter() - t0)
            kernel.append(max(k_times))
    plan = ens_list[0].plan
    return (statistics.median(walls[1:]), statistics.median(kernel[1:]) / statistics.median(walls[1:]),
            terms_per_step(numerics, plan, pos.shape[1]), plan)


def terms_per_step(numerics: Numerics, table, n_drop: int) -> float:
    """History terms one trajectory sums per step: both Heun stages over every node and droplet
    pair, or with the shared predictor the corrector's every node and the predictor's near ones,
    or the multistep scheme's one pass over every node (padding not counted)."""
    pairs = n_drop * n_drop
    if numerics.integrator == "etd5":
        return pairs * table.terms_per_source
    if numerics.shares and n_drop == 2:
        near = float(np.mean([(table.weight[r, : table.near[r]] != 0).sum() for r in range(table.period)]))
        return pairs * (table.terms_per_source + near)
    return 2 * pairs * table.terms_per_source


def time_reference(p, pos, vel, numerics: Numerics, *, steps: int, repeats: int) -> float:
    """Median wall time [s] of ``steps`` steps of the plain-numpy reference (hom.reference)."""
    walls = []
    for _ in range(repeats):
        w = ReferenceWalkers(p.kappa, p.beta, p.alpha_hat, p.memory, pos, vel,
                                     dt=numerics.dt, window=numerics.history)
        t = time.perf_counter()
        w.run(steps)
        walls.append(time.perf_counter() - t)
    return statistics.median(walls)


def time_probes(p, pos, vel, numerics: Numerics, kernels: dict, *, repeats: int, calls: int = 8, structs=None):
    """ns per history term (one core) of probe kernels (pos, hist, step, q, repeats, out), like
    those of hom.kernels.probe, at the bench's launch after 10 time units, launched interleaved
    so a slow spell of the machine hits every kernel: ({name: median_ns, min_ns over ``repeats``
    launches, each summing every droplet's history as at ``calls`` successive steps}, {name:
    the sums of the last launch [trajectory, droplet, 2]}). ``structs`` ({name: function of the
    ensemble's quadrature struct}) gives a kernel its own struct (another copy of the kernels)."""
    import warp as wp

    init_warp("cpu")
    ens = Ensemble(p, pos, vel, numerics=numerics, device="cpu")
    ens.advance(int(round(10.0 / numerics.dt)))
    ens.stamp_now()
    structs = structs or {}
    quads = {name: structs[name](ens.quadrature) if name in structs else ens.quadrature for name in kernels}
    outs = {name: wp.zeros((ens.n_traj, ens.n_drop), dtype=wp.vec2d, device="cpu") for name in kernels}
    count = ens.plan.real  # real terms per source at each residue (no padding)
    steps = ens.step - np.arange(calls)
    terms = ens.n_traj * ens.n_drop ** 2 * int(count[steps % ens.plan.period].sum())
    walls: dict[str, list[float]] = {name: [] for name in kernels}
    for _ in range(repeats + 1):  # the first round compiles and warms up; dropped
        for name, kernel in kernels.items():
            t = time.perf_counter()
            wp.launch(kernel, dim=(ens.n_traj, ens.n_drop),
                      inputs=[ens.pos, ens.hist, ens.step, quads[name], calls, outs[name]], device="cpu")
            wp.synchronize_device("cpu")
            walls[name].append(time.perf_counter() - t)
    rows = {name: dict(median_ns=1e9 * statistics.median(w[1:]) / terms, min_ns=1e9 * min(w[1:]) / terms)
            for name, w in walls.items()}
    return rows, {name: out.numpy() for name, out in outs.items()}


def time_breakdown(p, pos, vel, numerics: Numerics, *, repeats: int, calls: int = 8) -> dict[str, dict]:
    """ns per history term (one core) of each variant of hom.kernels.probe (:func:`time_probes`,
    which starts Warp and compiles the probe in its first, dropped round)."""
    from hom.kernels import probe

    return time_probes(p, pos, vel, numerics, probe.VARIANTS, repeats=repeats, calls=calls)[0]


#: What each step of the breakdown removes (hom.kernels.probe, in order).
BREAKDOWN_PIECES = {"no_exp": "damping exponential", "no_bessel": "Bessel pair (table)", "no_sqrt": "square root",
                    "read_only": "rest of the term (products, weights)", "loop_only": "ring reads (memory traffic)"}


def print_breakdown(rows: dict[str, dict]) -> None:
    names = list(rows)
    print(f"per-term breakdown, one core ({len(names)} variants of hom.kernels.probe, interleaved):")
    print(f"{'variant':10s} {'ns/term':>8s} {'min':>6s}   piece removed: ns/term")
    for k, name in enumerate(names):
        r = rows[name]
        line = f"{name:10s} {r['median_ns']:8.2f} {r['min_ns']:6.2f}"
        if k:
            prev = rows[names[k - 1]]
            line += f"   {BREAKDOWN_PIECES[name]}: {prev['median_ns'] - r['median_ns']:.2f}"
        print(line)
    print(f"{'':10s} loop, node loads and index arithmetic: {rows[names[-1]]['median_ns']:.2f}")


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("--trajectories", type=int, default=64, metavar="N",
                    help="trajectories per timed batch, launched near the crossing at point C")
    ap.add_argument("--steps", type=int, default=1280, metavar="N", help="engine steps per repeat (the gauss and tiers paths)")
    ap.add_argument("--brute-steps", type=int, default=320, metavar="N", help="engine steps per repeat (brute-force path)")
    ap.add_argument("--reference-steps", type=int, default=6, metavar="N",
                    help="steps of the numpy reference per repeat; it is slow")
    ap.add_argument("--repeats", type=int, default=5, metavar="N",
                    help="timed repeats after one warm-up; the median is reported")
    ap.add_argument("--device", default="cpu", help="Warp device: cpu or cuda:N")
    ap.add_argument("--threads", type=int, default=None, metavar="N",
                    help="CPU threads, each stepping its own shard of the batch (default: every core)")
    ap.add_argument("--dt", type=float, default=HEUN_DT, help="time step of Heun's rows (brute, tiers, gauss) [T_F M_e]")
    ap.add_argument("--etd-dt", type=float, default=ETD_DT, help="time step of the etd5 row [T_F M_e]")
    ap.add_argument("--history", type=float, default=Numerics().history,
                    help="memory window of the history sum [T_F M_e]")
    ap.add_argument("--tol", type=float, default=Numerics().tol,
                    help="tolerance of the history rules")
    ap.add_argument("--ring-layout", choices=RING_LAYOUTS, default="auto",
                    help="the history ring's memory layout (auto: by device; trajectory: one trajectory's lags "
                         "contiguous; slot: trajectory fastest, coalesced on a GPU)")
    ap.add_argument("--no-reference", action="store_true", help="skip the plain-numpy reference")
    ap.add_argument("--scaling", action="store_true",
                    help="also time 100, 1000 and 10000 trajectories per batch (cost per trajectory)")
    ap.add_argument("--breakdown", action="store_true",
                    help="also time the per-term variants of hom.kernels.probe (what each piece of a term costs, one core)")
    ap.add_argument("--json", type=Path, default=None, metavar="FILE", help="also write the numbers here (JSON)")


def main(argv=None) -> int:
    """``python -m hom.bench ...``: the same as ``hom bench ...``."""
    ap = argparse.ArgumentParser(prog="python -m hom.bench", description=DESCRIPTION,
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_arguments(ap)
    args = ap.parse_args(argv)
    try:
        return run(args)
    except HomError as exc:
        print(f"python -m hom.bench: error: {exc}", file=sys.stderr)
        return 2


def run(args: argparse.Namespace) -> int:
    """Run the bench with parsed arguments; returns the exit status."""
    threads = args.threads or default_threads(args.device)
    for name in ("trajectories", "steps", "brute_steps", "reference_steps", "repeats"):
        if getattr(args, name) < 1:
            print(f"hom bench: --{name.replace('_', '-')} = {getattr(args, name)} is out of range; allowed: at least 1",
                  file=sys.stderr)
            return 2
    numerics = Numerics(dt=args.dt, history=args.history, tol=args.tol, integrator="heun")  # bad numerics fail first
    init_warp(args.device)  # start-up messages before the table
    p, pos, vel = _launch(args.trajectories)
    t_end = 250.0
    results = {"device": args.device, "threads": threads, "trajectories": args.trajectories,
               "ring_layout": args.ring_layout,
               "dt": args.dt, "history": args.history, "params": p.as_dict()}
    peak, cpu = cpu_peak_flops(threads)
    results["cpu"] = cpu
    print(f"hom.bench: the bench's pinned point-C-like droplet (d_hat {BENCH_D_HAT}, a_A sqrt 2: kappa={p.kappa:.3f}, "
          f"beta={p.beta:.3f}, alpha_hat={p.alpha_hat:.4f}; a sweep's point C is d_hat 0.126, a_A 1.7), "
          f"{args.trajectories} trajectories, dt={args.dt:g} (etd5: {args.etd_dt:g}), history={args.history:g}, "
          f"device={args.device}, threads={threads}, ring layout {args.ring_layout}")
    rows = {}
    etd = Numerics(dt=args.etd_dt, history=args.history, tol=args.tol, integrator="etd5")
    for label, num in (("brute", dataclasses.replace(numerics, tiers="brute", bessel="exact")),
                       ("tiers", dataclasses.replace(numerics, tiers="auto")), ("gauss", numerics), ("etd5", etd)):
        steps = args.brute_steps if label == "brute" else args.steps
        wall, share, terms, plan = time_engine(p, pos, vel, num, steps=steps, threads=threads,
                                               device=args.device, repeats=args.repeats,
                                               ring_layout=args.ring_layout)
        per_traj_step = wall / (steps * args.trajectories)
        traj_per_s = 1.0 / (per_traj_step * t_end / num.dt)
        terms_per_s = terms / per_traj_step
        ceiling = peak / FLOPS_PER_TERM[num.bessel]  # terms/s at the peak flop rate
        rows[label] = dict(wall_s=wall, kernel_share=share, terms_per_traj_step=terms,
                           traj_step_s=per_traj_step, trajectories_per_s_t250=traj_per_s,
                           trajectories_per_s_per_core=traj_per_s / threads, terms_per_s=terms_per_s,
                           ns_per_term=1e9 / terms_per_s, ceiling_terms_per_s=ceiling, flops_per_term=FLOPS_PER_TERM[num.bessel],
                           ceiling_fraction=terms_per_s / ceiling if args.device == "cpu" else None,
                           plan=plan.describe(), dt=num.dt, integrator=num.integrator)
    if not args.no_reference:
        num = Numerics(dt=args.dt, history=args.history, integrator="heun")
        wall = time_reference(p, pos, vel, num, steps=args.reference_steps, repeats=args.repeats)
        ref_traj_step = wall / (args.reference_steps * args.trajectories)
        rows["numpy"] = dict(wall_s=wall, traj_step_s=ref_traj_step,
                             trajectories_per_s_t250=1.0 / (ref_traj_step * t_end / args.dt),
                             terms_per_s=rows["brute"]["terms_per_traj_step"] / ref_traj_step,
                             ns_per_term=1e9 * ref_traj_step / rows["brute"]["terms_per_traj_step"])
        for label in PATHS:  # per trajectory to t = 250, so that rows at another dt compare
            rows[label]["ratio_to_numpy"] = rows[label]["trajectories_per_s_t250"] / rows["numpy"]["trajectories_per_s_t250"]
    results["rows"] = rows
    results["peak_flops"] = peak
    print(f"{'path':8s} {'traj/s (t=250)':>15s} {'per core':>10s} {'terms/s':>10s} {'ns/term':>8s} {'terms/step':>11s} "
          f"{'kernel %':>9s} {'x numpy':>8s} {'of ceiling':>10s}")
    for label, r in rows.items():
        ratio = r.get("ratio_to_numpy")
        frac = r.get("ceiling_fraction")
        print(f"{label:8s} {r['trajectories_per_s_t250']:15.4g} "
              f"{r.get('trajectories_per_s_per_core', float('nan')):10.4g} {r['terms_per_s']:10.3g} "
              f"{r['ns_per_term']:8.2f} "
              f"{r.get('terms_per_traj_step', float('nan')):11.0f} "
              f"{100 * r.get('kernel_share', float('nan')):9.1f} "
              f"{(ratio if ratio else float('nan')):8.1f} "
              f"{(100 * frac if frac else float('nan')):9.2f}%")
    for label in PATHS:
        r = rows[label]
        print(f"ceiling ({label}): {r['ceiling_terms_per_s']:.3g} terms/s = {peak:.3g} flop/s ({cpu}) / "
              f"{r['flops_per_term']:.0f} flop per term")
    for label in PATHS:
        print(f"{label} plan: {rows[label]['plan']}")
    if args.scaling:
        num = numerics  # the Heun rows' numerics
        print(f"{'batch':>7s} {'kernel us / traj-step':>22s} {'traj/s (t=250)':>15s} {'bytes / traj':>13s}")
        results["scaling"] = []
        for n in (100, 1000, 10000):
            p_n, pos_n, vel_n = _launch(n)
            steps = 64  # the same for every batch: the droplets stay within the Bessel table
            wall, share, _, _ = time_engine(p_n, pos_n, vel_n, num, steps=steps, threads=threads,
                                            device=args.device, repeats=max(1, args.repeats - 1))
            per = wall * share / (steps * n)  # time in the step kernel: launch overheads excluded
            mem = Ensemble(p_n, pos_n[:1], vel_n[:1], numerics=num, device=args.device).memory_bytes_per_trajectory
            results["scaling"].append(dict(batch=n, traj_step_s=per, bytes_per_trajectory=mem))
            print(f"{n:7d} {1e6 * per:22.3f} {1.0 / (per * t_end / args.dt):15.4g} {mem:13d}")
    if args.breakdown:
        results["breakdown"] = time_breakdown(p, pos, vel, numerics, repeats=max(args.repeats, 9))
        print_breakdown(results["breakdown"])
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
