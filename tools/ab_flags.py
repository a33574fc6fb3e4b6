"""In-process A/B of the kernels' CPU compiler flags (README "Performance": the SLP depth).

Loads a second copy of hom.kernels.probe under another module name, compiles it with flags B
(the first copy keeps the kernels' own flags, A), and times the full history sum of both,
interleaved, in one process on one core, at the bench's launch after 10 time units. Across
processes this machine varies by up to 2x; within one process the two copies see the same spells.

    python tools/ab_flags.py                       # A: kernels' flags, B: Warp's defaults
    python tools/ab_flags.py --depth 4 --repeats 21 # B: the kernels' flags with SLP depth 4
"""

import argparse
import importlib.util
import statistics
import time

import numpy as np
import warp as wp

from hom.bench import _launch
from hom.device import init_warp
from hom.engine import Ensemble, Numerics
from hom.kernels import probe, walker


def second_copy(flags: str):
    """hom.kernels.probe loaded again as module ``probe_b``, compiled with ``flags``."""
    spec = importlib.util.spec_from_file_location("probe_b", probe.__file__)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    wp.set_module_options({"cpu_compiler_flags": flags}, module="probe_b")
    return mod


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--depth", type=int, default=None,
                    help="B: the kernels' flags with this SLP depth (default: Warp's own CPU flags)")
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--calls", type=int, default=8, help="history sums per trajectory and launch")
    args = ap.parse_args(argv)
    flags_a = walker.MODULE_OPTIONS["cpu_compiler_flags"]
    flags_b = wp.config.cpu_compiler_flags if args.depth is None else walker.cpu_flags(
        wp.config.cpu_compiler_flags, args.depth)
    init_warp("cpu")
    copy_b = second_copy(flags_b)
    kernels = {"A": probe.VARIANTS["full"], "B": copy_b.VARIANTS["full"]}
    p, pos, vel = _launch(64)
    numerics = Numerics(dt=0.0625)
    ens = Ensemble(p, pos, vel, numerics=numerics, device="cpu")
    ens.advance(int(round(10.0 / numerics.dt)))
    ens.stamp_now()
    count = ens.plan.residue_terms()[0]
    steps = ens.step - np.arange(args.calls)
    terms = ens.n_traj * ens.n_drop ** 2 * int(count[steps % ens.plan.period].sum())
    outs = {k: wp.zeros((ens.n_traj, ens.n_drop), dtype=wp.vec2d, device="cpu") for k in kernels}
    walls = {k: [] for k in kernels}
    for _ in range(args.repeats + 1):  # the first round compiles and warms up; dropped
        for k, kernel in kernels.items():
            t = time.perf_counter()
            wp.launch(kernel, dim=(ens.n_traj, ens.n_drop),
                      inputs=[ens.pos, ens.hist, ens.step, ens.quadrature, args.calls, outs[k]], device="cpu")
            wp.synchronize_device("cpu")
            walls[k].append(time.perf_counter() - t)
    same = np.array_equal(outs["A"].numpy(), outs["B"].numpy())
    for k, flags in (("A", flags_a), ("B", flags_b)):
        w = walls[k][1:]
        print(f"{k}: median {1e9 * statistics.median(w) / terms:.2f} ns/term, min {1e9 * min(w) / terms:.2f}"
              f"  ({flags})")
    ratio = statistics.median(walls["B"][1:]) / statistics.median(walls["A"][1:])
    print(f"B / A = {ratio:.3f}; the sums are {'bit for bit the same' if same else 'different'}")


if __name__ == "__main__":
    main()
