"""Where a sweep's wall time goes: a preset run under cProfile on one thread (so every piece is
counted once), its time split into the kernels, the records (copies out of the ensemble and the
trajectory records), the early stop, the classifier, the store and the rest.

    python tools/profile_sweep.py [--preset point_D] [--realisations 20] [--threads 1] [--run integrator=etd5 ...]

It imports only hom's public entry points, so the same file profiles an older commit too
(run it with that commit's environment).
"""

import argparse
import cProfile
import pstats
import tempfile
import time
from pathlib import Path

#: Piece -> what a profiled function's file or name must contain to count for it (first match).
PIECES = (("kernels", ("warp/_src/context.py:", "invoke", "launch")),
          ("early stop", ("hom/early_stop.py",)),
          ("classifier", ("hom/classify.py",)),
          ("store", ("hom/store.py", "netCDF4", "xarray")),
          ("records", ("hom/engine.py", "warp/_src/types.py")))


def piece_of(key) -> str:
    filename, _, name = key
    where = f"{filename}:{name}"
    for piece, marks in PIECES:
        if piece == "kernels":
            if "warp/_src/context.py" in filename and name in ("invoke", "launch"):
                return piece
            continue
        if any(m in where for m in marks):
            return piece
    return "rest"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="point_D")
    ap.add_argument("--realisations", type=int, default=20)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--run", action="append", default=[], metavar="KEY=VALUE",
                    help="a [run] setting of the profiled sweep, e.g. integrator=etd5 (numbers as numbers)")
    args = ap.parse_args()
    from hom.config import load_preset
    from hom import runner

    run = {"realisations": args.realisations}
    for item in args.run:
        key, value = item.split("=", 1)
        try:
            run[key] = float(value)
        except ValueError:
            run[key] = value
    cfg = load_preset(args.preset).with_overrides(run=run)
    out = Path(tempfile.mkdtemp()) / "profile.nc"
    runner.run_sweep(cfg.with_overrides(run={"realisations": 1}), out.with_name("warm.nc"), progress=False,
                     threads=args.threads)  # compiles the kernels outside the profile
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.runcall(runner.run_sweep, cfg, out, progress=False, threads=args.threads)
    wall = time.perf_counter() - t0
    stats = pstats.Stats(prof)
    totals = {}
    for key, (_, _, tottime, _, _) in stats.stats.items():
        piece = piece_of(key)
        totals[piece] = totals.get(piece, 0.0) + tottime
    profiled = sum(totals.values())
    settings = "".join(f", {item}" for item in args.run)
    print(f"preset {args.preset}{settings}, {args.realisations} realisations, {args.threads} thread(s): wall {wall:.2f} s "
          f"(under cProfile)")
    print("| piece | s | share |\n|---|---|---|")
    for piece in ("kernels", "records", "early stop", "classifier", "store", "rest"):
        t = totals.get(piece, 0.0)
        print(f"| {piece} | {t:.2f} | {100 * t / profiled:.1f} % |")


if __name__ == "__main__":
    main()
