"""The ``hom`` command: ``hom sweep | summary | plot | presets | animate | bench | compare | explain``.

Each subcommand is the same code as its module entry point (``python -m hom.sweep`` etc.); every
help line shows its default. Errors are one line on stderr with exit status 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from hom import __version__, animate, bench, sweep
from hom.errors import ConfigError, HomError, error_lines

# the dataset commands import the analysis stack (xarray) when they run: `hom sweep` starts
# stepping without it (hom.runner loads it beside the kernels)


def _summary(args) -> int:
    from hom.analysis import dip_table
    from hom.summary import summary_text
    from hom.diptable import write_dips
    from hom.store import git_commit, open_sweep

    if args.dips:  # checked before any work, as --out is
        if args.dips.suffix not in (".nc", ".csv"):
            raise ConfigError(f"--dips {str(args.dips)!r}: allowed endings .nc (netCDF) or .csv")
        if not args.dips.parent.exists():
            raise ConfigError(f"--dips {str(args.dips)!r}: folder {str(args.dips.parent)!r} does not exist")
    ds = open_sweep(args.dataset)
    print(summary_text(ds))
    if args.dips:
        write_dips(dip_table(ds), args.dips, attrs={
            "source": Path(args.dataset).name, "source_git_commit": str(ds.attrs.get("git_commit", "unknown")),
            "git_commit": git_commit(), "hom_version": __version__,
            "history": f"hom summary {args.dataset} --dips {args.dips}"})
        print(f"wrote {args.dips}")
    return 0


def _compare(args) -> int:
    from hom.analysis import compare_sweeps
    from hom.commands import compare_table, compare_warnings
    from hom.store import open_sweep

    a, b = open_sweep(args.a), open_sweep(args.b)
    result = compare_sweeps(a, b)  # two datasets that are not the same runs: one line, exit 2
    for line in compare_warnings(a, b):
        sys.stderr.write(f"hom compare: warning: {line}\n")
    print(json.dumps(result, indent=1) if args.json else compare_table(result, args.a, args.b))
    return 1 if args.strict and result["outcomes_differ"] else 0


def _presets(args) -> int:
    from hom.commands import presets_table

    print(presets_table())
    return 0


def _plot(args) -> int:
    from hom.commands import check_figure_path, figure_for
    from hom.store import open_sweep

    out = check_figure_path(args.out or Path(args.dataset).with_suffix(".png"))
    import matplotlib

    matplotlib.use("Agg")
    fig, what = figure_for(open_sweep(args.dataset))
    fig.savefig(out, dpi=args.dpi, bbox_inches="tight")
    print(f"wrote {out} ({what})")
    return 0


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
    ap.add_argument("--version", action="version", version=f"hom {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=sweep.Parser)
    sweep.add_arguments(sub.add_parser("sweep", help="run a sweep and write its netCDF",
                                       description="Run a hom sweep and write it to netCDF."))
    p = sub.add_parser("summary", help="print a dataset's class table and dips",
                       description="Print the class probabilities and dips of a hom sweep dataset.")
    p.add_argument("dataset", help="a netCDF file written by hom sweep")
    p.add_argument("--dips", type=Path, default=None, help="also write the dips table here (.nc or .csv)")
    p = sub.add_parser("plot", help="draw the figure that fits a dataset",
                       description="Draw the figure that fits a dataset: P(class | tau) per point, the dip map, "
                                   "visibility against eps on a noise axis, the dips against the angle.")
    p.add_argument("dataset", help="a netCDF file written by hom sweep")
    p.add_argument("--out", type=Path, default=None, help="the figure (.png, .pdf or .svg; default: DATASET.png)")
    p.add_argument("--dpi", type=int, default=150, help="resolution of a .png")
    sub.add_parser("presets", help="list the shipped presets: what each is and how much work",
                   description="List the shipped presets (hom sweep --preset NAME): name, amount of work, what it is.")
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
    p.add_argument("--json", action="store_true", help="print the comparison as JSON (every differing run)")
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
        return {"summary": _summary, "compare": _compare, "explain": _explain, "presets": _presets,
                "plot": _plot}[args.command](args)
    except HomError as exc:
        sys.stderr.write(error_lines(f"hom {args.command}", exc))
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
