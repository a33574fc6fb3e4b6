"""``hom sweep`` (also ``python -m hom.sweep``): run a sweep from a config or preset and write it
to netCDF. Work is cut into chunks (hom.plan), run by hom.runner, stored by hom.store; finished
chunks are kept in ``OUT.parts/`` and ``--resume`` computes only what is missing.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from hom.config import load, load_preset, preset_names
from hom.errors import ConfigError, HomError, error_lines
from hom.plan import Chunk, plan_chunks  # noqa: F401  (public names of the sweep API)
from hom.runner import CONNECT_TIMEOUT, run_chunk, run_chunks, run_sweep  # noqa: F401
from hom.store import assemble, open_sweep, write_netcdf  # noqa: F401


class _DefaultsFormatter(argparse.ArgumentDefaultsHelpFormatter):
    """Shows a default only where there is one (not None, not a flag's False) and the help
    text does not give it already."""

    def _get_help_string(self, action):
        text = action.help or ""
        if action.default in (None, False, argparse.SUPPRESS) or "(default" in text:
            return text
        return super()._get_help_string(action)


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors and exit status 2, and the defaults in every help line."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("formatter_class", _DefaultsFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message):
        sys.stderr.write(f"{self.prog}: error: {message}\n")
        sys.exit(2)


def _int_at_least(lo: int, what: str):
    """argparse type: an integer >= lo, else a one-line error naming the allowed range."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {what} (allowed >= {lo}), got {text!r}") from None
        if value < lo:
            raise argparse.ArgumentTypeError(f"must be {what} (allowed >= {lo}), got {value}")
        return value

    return parse


positive_int = _int_at_least(1, "a positive integer")


def positive_float(text: str) -> float:
    """argparse type: a number > 0, else a one-line error naming the allowed range."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number of seconds (allowed > 0), got {text!r}") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a number of seconds (allowed > 0), got {text!r}")
    return value
seed_type = _int_at_least(0, "an integer")


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("config", nargs="?", help="sweep config (TOML); or use --preset")
    ap.add_argument("--preset", help=f"a shipped preset: {', '.join(preset_names())}")
    ap.add_argument("--out", type=Path, help="output netCDF file (default: NAME.nc)")
    ap.add_argument("--workers", type=positive_int, help="run on a local dask cluster of N worker processes")
    ap.add_argument("--scheduler", help="submit to an existing dask scheduler, e.g. tcp://host:8786")
    ap.add_argument("--connect-timeout", type=positive_float, default=CONNECT_TIMEOUT, metavar="SECONDS",
                    help="how long to wait for --scheduler")
    ap.add_argument("--resume", action="store_true", help="finish an interrupted run from OUT.parts/")
    ap.add_argument("--seed", type=seed_type, help="override the config's seed")
    ap.add_argument("--save-trajectories", action="store_true", help="store whole trajectories")
    ap.add_argument("--threads", type=positive_int, help="CPU threads (embedded mode; default every core)")
    ap.add_argument("--device", help="Warp device, e.g. cpu or cuda:0 (overrides run.device)")
    ap.add_argument("--dry-run", action="store_true", help="print the resolved config and the work, then stop")
    ap.add_argument("--quiet", action="store_true", help="no progress bar and no table at the end")


def run(args: argparse.Namespace, *, prog: str = "hom sweep", argv=None) -> int:
    """Run ``hom sweep`` with parsed arguments; returns the exit status."""
    try:
        if (args.config is None) == (args.preset is None):
            raise ConfigError("give a CONFIG.toml or --preset NAME (exactly one)")
        if args.workers and args.scheduler:
            raise ConfigError("--workers and --scheduler exclude each other")
        cfg = load_preset(args.preset) if args.preset else load(args.config)
        overrides = {}
        if args.seed is not None:
            overrides[""] = {"seed": args.seed}
        if args.save_trajectories:
            overrides["output"] = {"save_trajectories": True}
        if args.device:
            overrides["run"] = {"device": args.device}
        if overrides:
            cfg = cfg.with_overrides(**overrides)
        chunks = plan_chunks(cfg)
        if args.dry_run:
            print(json.dumps({k: v for k, v in cfg.data.items() if k != "raw"}, indent=2, default=str))
            n = sum(c.size for c in chunks)
            angles = f"{len(cfg.angles)} angles x " if cfg.angles else ""
            angles += f"{len(cfg.noises)} noise strengths x " if cfg.noises else ""
            print(f"# {len(cfg.points)} point(s) x {angles}{len(cfg.taus)} tau x "
                  f"{cfg.section('run')['realisations']} realisations = {n} trajectories in {len(chunks)} chunks")
            from hom.estimate import duration, estimate

            low, high, how = estimate(cfg, threads=args.threads)
            print(f"# estimated wall time: {duration(low)} to {duration(high)} ({how})")
            return 0
        out = args.out or Path(f"{args.preset or Path(args.config).stem}.nc")
        command = f"{prog} " + " ".join(argv if argv is not None else sys.argv[1:])
        run_sweep(cfg, out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                  progress=not args.quiet, threads=args.threads, command=command,
                  connect_timeout=args.connect_timeout)
    except HomError as exc:
        sys.stderr.write(error_lines(prog, exc))
        return 2
    except KeyboardInterrupt:
        sys.stderr.write(f"{prog}: interrupted; finished chunks are kept, rerun with --resume to finish\n")
        return 130
    if not args.quiet:
        from hom.summary import summary_text

        print(summary_text(open_sweep(out)))
        print(f"\nwrote {out}  (the same table: hom summary {out}; in Python: "
              f"hom.analysis.probabilities(hom.analysis.open_sweep('{out}')))")
    return 0


def build_parser(prog: str = "python -m hom.sweep") -> argparse.ArgumentParser:
    ap = Parser(prog=prog, description="Run a hom sweep and write it to netCDF.")
    add_arguments(ap)
    return ap


def main(argv=None) -> int:
    """``python -m hom.sweep ...``: the same as ``hom sweep ...``."""
    args = build_parser().parse_args(argv)
    return run(args, prog="python -m hom.sweep", argv=argv)


def exit_without_teardown(status: int) -> None:
    """End a command-line process with ``status`` once its work is done: run the atexit
    handlers, flush, and leave without the interpreter's teardown of its modules (0.3-0.4 s
    here, mostly Warp's JIT, netCDF4 and distributed freeing themselves), which comes after every
    file is written and closed. For the command-line entry points only, never inside a caller's
    process."""
    import atexit
    import os

    atexit._run_exitfuncs()
    try:
        sys.stdout.flush()
        sys.stderr.flush()
    except (BrokenPipeError, ValueError):  # a reader that went away, or a stream already closed
        pass
    os._exit(status)


if __name__ == "__main__":
    exit_without_teardown(main())
