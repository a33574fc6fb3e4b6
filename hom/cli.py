"""The ``hom`` command: ``hom sweep | summary | animate | bench | compare | explain``.

Each subcommand is the same code as its module entry point (``python -m hom.sweep`` etc.); every
help line shows its default. Errors are one line on stderr with exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from hom import animate, bench, sweep
from hom.errors import ConfigError, HomError

# the dataset commands import the analysis stack (xarray) when they run: `hom sweep` starts
# stepping without it (hom.runner loads it beside the kernels)


def _summary(args) -> int:
    from hom.analysis import dip_table
    from hom.summary import summary_text
    from hom.diptable import write_dips
    from hom.store import open_sweep

    ds = open_sweep(args.dataset)
    print(summary_text(ds))
    if args.dips:
        if args.dips.suffix not in (".nc", ".csv"):
            raise ConfigError(f"--dips {str(args.dips)!r}: allowed endings .nc (netCDF) or .csv")
        write_dips(dip_table(ds), args.dips, attrs={"source": Path(args.dataset).name,
                                                     "history": f"hom summary {args.dataset} --dips {args.dips}"})
        print(f"wrote {args.dips}")
    return 0


def _compare(args) -> int:
    from hom.analysis import compare_sweeps
    from hom.store import open_sweep

    result = compare_sweeps(open_sweep(args.a), open_sweep(args.b))
    print(json.dumps(result, indent=1))
    return 1 if args.strict and result["outcomes_differ"] else 0


def _explain(args) -> int:
    from hom.rerun import explain_report, explain_text
    from hom.store import open_sweep

    report = explain_report(open_sweep(args.dataset), point=args.point)
    print(explain_text(report))
    if args.json:
        args.json.write_text(json.dumps(report, indent=1))
    return 0


def build_parser() -> argparse.ArgumentParser:
    ap = sweep.Parser(prog="hom", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True, parser_class=sweep.Parser)
    sweep.add_arguments(sub.add_parser("sweep", help="run a sweep and write its netCDF",
                                       description="Run a hom sweep and write it to netCDF."))
    p = sub.add_parser("summary", help="print a dataset's class table and dips",
                       description="Print the class probabilities and dips of a hom sweep dataset.")
    p.add_argument("dataset", help="a netCDF file written by hom sweep")
    p.add_argument("--dips", type=Path, default=None, help="also write the dips table here (.nc or .csv)")
    animate.add_arguments(sub.add_parser("animate", help="rerun one run and write a GIF/MP4 over the wave",
                                         description=animate.DESCRIPTION))
    bench.add_arguments(sub.add_parser("bench", help="time the engine and the numpy reference",
                                       description=bench.DESCRIPTION))
    p = sub.add_parser("compare", help="compare two paired sweeps outcome by outcome",
                       description="Compare two sweeps of the same config and seed: outcomes that differ, "
                                   "largest probability change and that over its binomial error.")
    p.add_argument("a", help="first dataset")
    p.add_argument("b", help="second dataset")
    p.add_argument("--strict", action="store_true", help="exit status 1 if any outcome differs")
    p = sub.add_parser("explain", help="why runs are unresolved; the promenaders' symmetry measures",
                       description="Rerun a dataset's unresolved and promenading runs and report what the "
                                   "classifier sees (angle axes included).")
    p.add_argument("dataset", help="a netCDF file written by hom sweep")
    p.add_argument("--point", default=None, help="only this point (its name in the dataset)")
    p.add_argument("--json", type=Path, default=None, help="also write the report here (JSON)")
    return ap


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        if args.command == "sweep":
            return sweep.run(args, prog="hom sweep", argv=argv[1:])
        if args.command == "animate":
            return animate.run(args)
        if args.command == "bench":
            return bench.run(args)
        return {"summary": _summary, "compare": _compare, "explain": _explain}[args.command](args)
    except HomError as exc:
        sys.stderr.write(f"hom {args.command}: error: {exc}\n")
        return 2
    except BrokenPipeError:  # e.g. piped into head
        sys.stderr.close()
        return 0


def entry() -> None:
    """The ``hom`` command (pyproject.toml): :func:`main`, then exit without the interpreter's
    teardown (:func:`hom.sweep.exit_without_teardown`)."""
    sweep.exit_without_teardown(main())


if __name__ == "__main__":
    entry()
