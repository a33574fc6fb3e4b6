"""In-process A/B of the kernels against those of another commit (README "Performance": a block ahead).

Copies kernels/ as it was at COMMIT (`git show`) into a temporary package, its imports pointed
at that copy, and times the full history sum of hom.kernels.probe from both, interleaved, in one
process on one core, at the bench's launch after 10 time units (as hom.bench.time_probes does;
the two need their own quadrature structs, so the loop is spelled out here). Commits before
2f7ddaa store the Bessel table's cubics as J0's four coefficients, then J1/x's; their table is
that permutation of this one. Prints ns per term for both, the ratio and whether the sums are
bit for bit the same.

    python tools/ab_kernels.py c5cec11
    python tools/ab_kernels.py c5cec11 --brute     # the brute-force sum with the exact Bessel pair
"""

import argparse
import importlib
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import warp as wp

from hom.bench import _launch
from hom.device import init_warp
from hom.engine import Ensemble, Numerics
from hom.kernels import lanes, probe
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
    for f in files:
        text = subprocess.run(["git", "show", f"{commit}:kernels/{f}"], cwd=ROOT, capture_output=True,
                              text=True, check=True).stdout
        (pkg / f).write_text(text.replace("from hom.kernels import", f"from {name} import")
                             .replace("from hom.kernels.", f"from {name}."))
    if "probe.py" not in files:
        raise SystemExit(f"ab_kernels: {commit} has no kernels/probe.py (the probe kernels came after a225cdf)")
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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("commit")
    ap.add_argument("--brute", action="store_true", help="brute-force sum, exact Bessel pair")
    ap.add_argument("--repeats", type=int, default=11)
    args = ap.parse_args(argv)
    init_warp("cpu")
    with tempfile.TemporaryDirectory() as tmp:
        probe_b, walker_b = kernels_at(args.commit, Path(tmp))
        old_layout = "horner_pair" not in (Path(probe_b.__file__).parent / "lanes.py").read_text()
        numerics = (Numerics(dt=0.0625, tiers="brute", bessel="exact") if args.brute else Numerics(dt=0.0625))
        p, pos, vel = _launch(64)
        ens = Ensemble(p, pos, vel, numerics=numerics, device="cpu")
        ens.advance(int(round(10.0 / numerics.dt)))
        ens.stamp_now()
        calls = 2 if args.brute else 8
        count = ens.plan.residue_terms()[0]
        steps = ens.step - np.arange(calls)
        terms = ens.n_traj * ens.n_drop ** 2 * int(count[steps % ens.plan.period].sum())
        runs = {"this tree": (probe.VARIANTS["full"], ens.quadrature),
                args.commit: (probe_b.VARIANTS["full"], struct_like(ens.quadrature, walker_b, old_layout, args.brute))}
        outs = {k: wp.zeros((ens.n_traj, ens.n_drop), dtype=wp.vec2d, device="cpu") for k in runs}
        walls = {k: [] for k in runs}
        for _ in range(args.repeats + 1):  # the first round compiles and warms up; dropped
            for k, (kernel, q) in runs.items():
                t = time.perf_counter()
                wp.launch(kernel, dim=(ens.n_traj, ens.n_drop),
                          inputs=[ens.pos, ens.hist, ens.step, q, calls, outs[k]], device="cpu")
                wp.synchronize_device("cpu")
                walls[k].append(time.perf_counter() - t)
    med = {k: statistics.median(w[1:]) for k, w in walls.items()}
    for k, w in walls.items():
        print(f"{k:>10s}: median {1e9 * med[k] / terms:.2f} ns/term, min {1e9 * min(w[1:]) / terms:.2f}")
    same = np.array_equal(outs["this tree"].numpy(), outs[args.commit].numpy())
    print(f"this tree / {args.commit} = {med['this tree'] / med[args.commit]:.3f}; "
          f"the sums are {'bit for bit the same' if same else 'different'}")


if __name__ == "__main__":
    main()
