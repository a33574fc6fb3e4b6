"""In-process A/B of the kernels' CPU compiler flags (README "Performance": the SLP depth).

Loads a second copy of hom.kernels.probe under another module name, compiles it with flags B
(the first copy keeps the kernels' own flags, A), and times the full history sum of both,
interleaved, in one process on one core, at the bench's launch after 10 time units
(hom.bench.time_probes). Across processes this machine varies by up to 2x; within one process
the two copies see the same spells.

    python tools/ab_flags.py                       # A: kernels' flags, B: Warp's defaults
    python tools/ab_flags.py --depth 4 --repeats 21 # B: the kernels' flags with SLP depth 4
"""

import argparse
import importlib.util

import numpy as np
import warp as wp

from hom.bench import _launch, time_probes
from hom.device import init_warp
from hom.engine import Numerics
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
    rows, outs = time_probes(p, pos, vel, Numerics(dt=0.0625, integrator="heun"), kernels, repeats=args.repeats, calls=args.calls)
    same = np.array_equal(outs["A"], outs["B"])
    for k, flags in (("A", flags_a), ("B", flags_b)):
        print(f"{k}: median {rows[k]['median_ns']:.2f} ns/term, min {rows[k]['min_ns']:.2f}  ({flags})")
    ratio = rows["B"]["median_ns"] / rows["A"]["median_ns"]
    print(f"B / A = {ratio:.3f}; the sums are {'bit for bit the same' if same else 'different'}")


if __name__ == "__main__":
    main()
