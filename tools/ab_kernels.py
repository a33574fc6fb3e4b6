"""In-process A/B of the kernels against those of another commit (README "Performance": a block ahead).

Copies kernels/ as it was at COMMIT (`git show`) into a temporary package, its imports pointed
at that copy, and times the full history sum of hom.kernels.probe from both, interleaved, in one
process on one core, at the bench's launch after 10 time units (hom.bench.time_probes; the copy
gets its own quadrature struct, a copy of this tree's). Commits before
2f7ddaa store the Bessel table's cubics as J0's four coefficients, then J1/x's; their table is
that permutation of this one. Prints ns per term for both, the ratio and whether the sums are
bit for bit the same.

    python tools/ab_kernels.py c5cec11
    python tools/ab_kernels.py c5cec11 --brute     # the brute-force sum with the exact Bessel pair
    python tools/ab_kernels.py e2eb9cb --walker    # whole Heun steps of the walker kernel instead

With --walker it times whole steps of the walker kernel (advance_heun: both stages, the shared
predictor, everything a sweep's launch does) from the same state, interleaved, and reports ns per
history term (hom.bench.terms_per_step) and whether the two runs end bit for bit the same.
"""

import argparse
import importlib
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import warp as wp

from hom.bench import _launch, terms_per_step, time_probes
from hom.device import init_warp
from hom.engine import Ensemble, Numerics
from hom.kernels import lanes, probe, walker
from hom.numerics import bessel_cubics

ROOT = Path(__file__).resolve().parent.parent
#: Columns of this table that make the layout before 2f7ddaa (J0's t^0..t^3, then J1/x's).
OLD_LAYOUT = [0, 2, 4, 6, 1, 3, 5, 7]


def kernels_at(commit: str, where: Path):
    """kernels/ at ``commit`` as package ``kernels_<commit>`` under ``where``: its probe module."""
    name = f"kernels_{commit}"
    pkg = where / name
    pkg.mkdir()
    files = subprocess.run(["git", "ls-tree", "--name-only", f"{commit}:kernels"], cwd=ROOT,
                           capture_output=True, text=True, check=True).stdout.split()
    if "probe.py" not in files:
        raise SystemExit(f"ab_kernels: {commit} has no kernels/probe.py (the probe kernels came after a225cdf)")
    for f in files:
        text = subprocess.run(["git", "show", f"{commit}:kernels/{f}"], cwd=ROOT, capture_output=True,
                              text=True, check=True).stdout
        (pkg / f).write_text(text.replace("from hom.kernels import", f"from {name} import")
                             .replace("from hom.kernels.", f"from {name}."))
    sys.path.insert(0, str(where))
    return importlib.import_module(f"{name}.probe"), importlib.import_module(f"{name}.walker")


def struct_like(q, walker_b, layout_old: bool, exact: bool):
    """A copy of quadrature struct ``q`` of walker_b's type (its Bessel table in its layout)."""
    qb = walker_b.HistoryQuadrature()
    for name in walker_b.HistoryQuadrature.vars:
        setattr(qb, name, getattr(q, name))
    if not exact:
        table = bessel_cubics()[:, OLD_LAYOUT] if layout_old else bessel_cubics()
        qb.bessel = wp.array(np.ascontiguousarray(table), dtype=lanes.vec8d, device="cpu")
    return qb


def time_walkers(walkers: dict, structs: dict, numerics: Numerics, *, repeats: int, steps: int = 320):
    """ns per history term (one core) of ``steps`` Heun steps of each walker kernel ({name: its
    kernels' walker module}) on its own copy of the bench's launch (64 trajectories, after 10
    time units), launched interleaved: ({name: median_ns, min_ns}, {name: final positions})."""
    import statistics
    import time

    p, pos, vel = _launch(64)
    runs = {}
    for name, walker_module in walkers.items():
        ens = Ensemble(p, pos, vel, numerics=numerics, device="cpu")
        ens._kernel = walker_module.advance_heun  # before the first launch records the command
        if name in structs:
            ens._quadrature = structs[name](ens._quadrature)
        ens.advance(int(round(10.0 / numerics.dt)))
        runs[name] = ens
    terms = 64 * steps * terms_per_step(numerics, next(iter(runs.values())).plan, 2)
    walls = {name: [] for name in runs}
    for _ in range(repeats + 1):  # the first round warms up; dropped
        for name, ens in runs.items():
            t = time.perf_counter()
            ens.advance(steps)
            wp.synchronize_device("cpu")
            walls[name].append(time.perf_counter() - t)
    rows = {name: dict(median_ns=1e9 * statistics.median(w[1:]) / terms, min_ns=1e9 * min(w[1:]) / terms)
            for name, w in walls.items()}
    return rows, {name: ens.state()[0] for name, ens in runs.items()}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("commit")
    ap.add_argument("--brute", action="store_true", help="brute-force sum, exact Bessel pair")
    ap.add_argument("--walker", action="store_true", help="whole Heun steps of the walker kernel (one core)")
    ap.add_argument("--repeats", type=int, default=11)
    args = ap.parse_args(argv)
    init_warp("cpu")
    with tempfile.TemporaryDirectory() as tmp:
        probe_b, walker_b = kernels_at(args.commit, Path(tmp))
        old_layout = "horner_pair" not in (Path(probe_b.__file__).parent / "lanes.py").read_text()
        numerics = Numerics(dt=0.0625, tiers="brute" if args.brute else "gauss", bessel="exact" if args.brute else "table",
                            integrator="heun")
        structs = {args.commit: lambda q: struct_like(q, walker_b, old_layout, args.brute)}
        if args.walker:
            rows, outs = time_walkers({"this tree": walker, args.commit: walker_b}, structs, numerics,
                                      repeats=args.repeats)
        else:
            kernels = {"this tree": probe.VARIANTS["full"], args.commit: probe_b.VARIANTS["full"]}
            rows, outs = time_probes(*_launch(64), numerics, kernels, repeats=args.repeats,
                                     calls=2 if args.brute else 8, structs=structs)
    for k, r in rows.items():
        print(f"{k:>10s}: median {r['median_ns']:.2f} ns/term, min {r['min_ns']:.2f}")
    same = np.array_equal(outs["this tree"], outs[args.commit])
    ratio = rows["this tree"]["median_ns"] / rows[args.commit]["median_ns"]
    what = "runs end" if args.walker else "sums are"
    print(f"this tree / {args.commit} = {ratio:.3f}; the {what} {'bit for bit the same' if same else 'different'}")


if __name__ == "__main__":
    main()
