"""Numerics across the dip map: the map's corners (smallest and largest diameter at the smallest
and largest beta of each drag), and the point nearest the map's step rule on its coarse side (the
largest dt / kappa left at the scheme's own step, run.dt), rerun with the same seeds at half each point's step and
tol = 1e-6, against data/dip_map.nc. Writes data/convergence/dip_map_corners_fine.nc and prints, per point,
the largest |P_fine - P_map| over tau and class in units of its error (the two Wilson half-widths
added in quadrature); exits 1 if any exceeds 2.

With --floor the same points are rerun at the map's own step and tolerance with the exact Bessel
functions instead of the table (a force change of ~1e-9, no change of the numerics' order): what
that statistic reads when nothing but rounding moves the chaotic encounters
(data/convergence/dip_map_corners_floor.nc). With --other-seed they are rerun at the map's numerics with the
next seed: independent launches, what the statistic reads between two samples of the same
distribution (data/convergence/dip_map_corners_seed.nc).

With --bias, the decision rule for the step at these points (set before its runs, because the
rule above fails two independent samples of the same numerics at the chaotic high-beta points:
the largest of ~100 comparisons of two 30-run samples passes 2 sigma by chance alone): both the
map's numerics and the fine ones (half the step, tol = 1e-6) are rerun with BIAS_REALISATIONS =
120 realisations per tau, the map's seeds (realisations 0-29 are the map's own runs), paired run
by run (data/convergence/dip_map_corners_bias_map.nc, data/convergence/dip_map_corners_bias_fine.nc). The step's effect
on each probability, dP = P_fine - P_map over the 120 pairs, is then measured with a paired
standard error of at most ~0.84 sigma_30 (from the discordance of the 30-run checks), and a
point passes when abs(dP) <= 2 sqrt(sigma_30(P_map)^2 + sigma_30(P_fine)^2) at every tau and
class: the issue's 2 sigma, with the errors the two probabilities have at the map's 30
realisations (sigma_30: their Wilson half-widths; hom.analysis.paired_shift). The bound is then
at least ~3.4 paired standard errors. A point that fails has its step halved in the preset.
Exits 1 if any point fails. --bias-at NAME ... applies the same rule at other points of the map.
With --integrator NAME the rule checks that scheme at its own step rule (hom.numerics.STEP_RULES:
its run.dt halved until dt <= its largest dt / kappa) against itself at half the step and
tol = 1e-6: heun writes data/convergence/dip_map_corners_bias_{map,fine}.nc, etd5 (the map's own
scheme, the default) data/convergence/dip_map_corners_bias_etd5_{map,fine}.nc.

With --step-above R, what a finer step rule would change: the map's points at its run.dt whose
dt / kappa exceeds R, rerun with the map's seeds and tolerance at half that step (only the step
changes), against data/dip_map.nc (data/convergence/dip_map_step_above_R.nc).

The files without _etd5 are the Heun-era checks, made with the engine and the map of their day
(docs/results.md).

    python tools/dip_map_convergence.py [--map data/dip_map.nc] [--out data/convergence/dip_map_corners_fine.nc] [--floor | --other-seed | --bias | --step-above R]
"""

import argparse
import copy
import re
import sys
from pathlib import Path

import numpy as np

from hom import sweep
from hom.analysis import compare_sweeps, open_sweep, paired_shift
from hom.config import load_preset, resolve
from hom.numerics import DEFAULT_INTEGRATOR, STEP_RULES, step_for
from hom.plan import step_per_kappa

ROOT = Path(__file__).resolve().parents[1]
FINE_TOL = 1e-6
BIAS_REALISATIONS = 120


def corner_names(raw) -> list[str]:
    """Per drag: the smallest and largest diameter at the smallest and largest beta."""
    grid = [p for p in raw["points"] if p["name"].startswith("C=")]
    names = []
    for drag in sorted({p["drag"] for p in grid}):
        mine = [p for p in grid if p["drag"] == drag]
        for d in (min(p["diameter_mm"] for p in mine), max(p["diameter_mm"] for p in mine)):
            on = sorted((p for p in mine if p["diameter_mm"] == d), key=lambda p: p["gamma_ratio"])
            names += [on[0]["name"], on[-1]["name"]]
    return names


def edge_name(cfg) -> str:
    """The point of the map at its run.dt whose droplet relaxes fastest (largest dt / kappa)."""
    coarse = [p for p in cfg.points if p["dt"] == cfg.section("run")["dt"]]
    return max(coarse, key=step_per_kappa)["name"]


def largest_paired_z(a: np.ndarray, b: np.ndarray) -> float:
    """Largest |c - n| / sqrt(c + n) over tau and class of two paired runs' outcomes [tau,
    realisation]: c runs enter a class, n leave it (McNemar's statistic; about N(0, 1) per
    comparison when the changed runs move at random). A diagnostic beside the issue's rule."""
    worst = 0.0
    for code in np.union1d(a, b):
        enter = ((b == code) & (a != code)).sum(axis=1)
        leave = ((a == code) & (b != code)).sum(axis=1)
        moved = enter + leave
        z = np.abs(enter - leave)[moved > 0] / np.sqrt(moved[moved > 0])
        worst = max(worst, float(z.max(initial=0.0)))
    return worst


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--map", type=Path, default=ROOT / "data" / "dip_map.nc")
    ap.add_argument("--out", type=Path, default=None)
    mode = ap.add_mutually_exclusive_group()
    mode.add_argument("--floor", action="store_true", help="rerun at the map's numerics with exact Bessel functions")
    mode.add_argument("--other-seed", action="store_true", help="rerun at the map's numerics with the next seed")
    mode.add_argument("--bias", action="store_true",
                      help=f"both numerics at {BIAS_REALISATIONS} realisations: the step's effect against the map's 2 sigma")
    mode.add_argument("--bias-at", nargs="+", metavar="NAME",
                      help="the --bias rule at the map's points NAME (data/convergence/dip_map_bias_at_NAME_{map,fine}.nc)")
    ap.add_argument("--integrator", choices=tuple(STEP_RULES), default=None,
                    help="with --bias: that scheme at its own step rule (hom.numerics.STEP_RULES; default: the map's)")
    mode.add_argument("--step-above", type=float, default=None, metavar="R",
                      help="rerun the map's points at its run.dt with dt / kappa > R at half that step")
    args = ap.parse_args(argv)
    if args.bias or args.bias_at:
        return bias_check(args.map, args.bias_at, args.integrator)
    if args.step_above is not None:
        return step_above(args.map, args.step_above, args.out)
    stem = "floor" if args.floor else "seed" if args.other_seed else "fine"
    args.out = args.out or ROOT / "data" / "convergence" / f"dip_map_corners_{stem}.nc"
    raw, names = checked_points()
    if args.other_seed:
        raw["title"] = "hom: the dip map's corners and its step rule's edge with the next seed"
        raw["seed"] = raw.get("seed", 1) + 1
    elif args.floor:
        raw["title"] = "hom: the dip map's corners and its step rule's edge with exact Bessel functions"
        raw["run"]["bessel"] = "exact"
    else:
        refine(raw)
    fine = open_sweep(sweep.run_sweep(resolve(raw), args.out, resume=True, progress=True))
    worst = report(open_sweep(args.map), fine, names)
    return 1 if worst > 2.0 else 0


def checked_points(names: list[str] | None = None):
    """The dip-map preset's raw config cut to the checked points (or to ``names``), and their
    names in order."""
    preset = load_preset("dip_map")
    raw = copy.deepcopy(preset.data["raw"])
    names = names or corner_names(raw) + [edge_name(preset)]
    unknown = set(names) - {p["name"] for p in raw["points"]}
    if unknown:
        raise SystemExit(f"--bias-at: no point named {sorted(unknown)[0]!r} in the dip map")
    raw["points"] = [p for p in raw["points"] if p["name"] in names]
    return raw, names


def refine(raw) -> None:
    """Halve every point's step and tighten the history tolerance, in place."""
    steps = {p["name"]: p["dt"] for p in resolve(copy.deepcopy(raw)).points}
    for p in raw["points"]:
        p["dt"] = steps[p["name"]] / 2.0
    raw["title"] = "hom: the dip map's corners and its step rule's edge at half their step, tol = 1e-6"
    raw["run"]["tol"] = FINE_TOL


def scheme_steps(raw, integrator: str) -> None:
    """The scheme ``integrator`` with its own step rule at every point, in place (--integrator)."""
    kappas = {p["name"]: min(p["droplet_kappa"]) for p in resolve(copy.deepcopy(raw)).points}
    raw["run"]["integrator"] = integrator
    raw["run"].pop("dt", None)
    for p in raw["points"]:
        p["dt"] = step_for(kappas[p["name"]], integrator)


def bias_check(map_path: Path, names: list[str] | None = None, integrator: str | None = None) -> int:
    """The --bias rule (module docstring): both numerics at BIAS_REALISATIONS, paired; at the
    nine checked points, or at the map's points ``names`` (--bias-at); with ``integrator`` =
    "heun" or "etd5", that scheme at its own step rule against itself at half the step (default:
    the map preset's scheme, as written)."""
    raw, checked = checked_points(names)
    if names is None:
        stem, where = "dip_map_corners_bias", "the dip map's corners and its step rule's edge"
    else:
        stem = "dip_map_bias_at_" + re.sub(r"[^0-9A-Za-z]+", "_", "_".join(names))
        where = "the dip map at " + "; ".join(checked)
    if integrator is not None:
        scheme_steps(raw, integrator)
    if raw["run"].get("integrator", DEFAULT_INTEGRATOR) == "etd5":
        stem, where = stem + "_etd5", where + " with the etd5 scheme at its step rule"
    map_realisations = int(open_sweep(map_path).sizes["realisation"])
    raw["run"]["realisations"] = BIAS_REALISATIONS
    runs = {}
    for numerics in ("map", "fine"):
        if numerics == "fine":
            refine(raw)
        finer = " at half their step, tol = 1e-6" if numerics == "fine" else ""
        raw["title"] = f"hom: {where}{finer}, {BIAS_REALISATIONS} realisations"
        out = ROOT / "data" / "convergence" / f"{stem}_{numerics}.nc"
        runs[numerics] = open_sweep(sweep.run_sweep(resolve(copy.deepcopy(raw)), out, resume=True, progress=True))
    return 1 if bias_report(runs["map"], runs["fine"], checked, map_realisations) else 0


def step_above(map_path: Path, ratio: float, out: Path | None) -> int:
    """The --step-above rerun (module docstring); prints the comparison table."""
    preset = load_preset("dip_map")
    raw = copy.deepcopy(preset.data["raw"])
    base = preset.section("run")["dt"]
    names = [p["name"] for p in preset.points if p["dt"] == base and step_per_kappa(p) > ratio]
    raw["points"] = [dict(p, dt=base / 2.0) for p in raw["points"] if p["name"] in names]
    raw["title"] = (f"hom: the dip map's points above dt = {ratio:g} kappa at dt = 1/{round(1 / base)}, "
                    f"rerun at 1/{round(2 / base)}")
    out = out or ROOT / "data" / "convergence" / f"dip_map_step_above_{ratio:g}.nc"
    finer = open_sweep(sweep.run_sweep(resolve(raw), out, resume=True, progress=True))
    report(open_sweep(map_path), finer, names)
    return 0


def bias_report(coarse, fine, names: list[str], reference: int) -> int:
    """Print the --bias table; returns how many points fail."""
    shift = paired_shift(coarse, fine, reference_realisations=reference)
    ratio = (abs(shift.change) / shift.bound).fillna(0.0)
    margin = (shift.bound / shift.paired_error).where(shift.paired_error > 0)
    print(f"| point | kappa | map dt | largest abs(dP) / bound (tau, class) | "
          f"smallest bound / paired error | outcomes that differ | passes |")
    print("|---|---|---|---|---|---|---|")
    failures = 0
    for name in names:
        k = [str(n) for n in coarse.point_name.values].index(name)
        r = ratio.isel(point=k)
        at = np.unravel_index(int(np.argmax(r.values)), r.shape)
        here = coarse.isel(point=k)
        ok = float(r.max()) <= 1.0
        failures += not ok
        differ = int((here.outcome.values != fine.outcome.isel(point=k).values).sum())
        print(f"| {name} | {float(here.kappa):.3f} | 1/{round(1 / float(here.dt))} | {float(r.max()):.2f} "
              f"({float(r.tau[at[0]]):+.2f}, {str(r.outcome_class.values[at[1]])}) | {float(margin.isel(point=k).min()):.1f} | "
              f"{differ} of {here.outcome.size} | {'yes' if ok else 'no'} |")
    return failures


def report(dip_map, rerun, names: list[str]) -> float:
    """Print the table of the rerun against the map's same points, in the order of ``names``;
    returns the largest abs(dP) / sigma."""
    coarse = dip_map.sel(point=list(rerun.point_name.values))  # compare_sweeps pairs points by position
    per_point = compare_sweeps(coarse, rerun)["per_point"]
    print("| point | beta | V | kappa | map dt | largest abs(dP) / sigma | outcomes that differ | largest paired z |")
    print("|---|---|---|---|---|---|---|---|")
    for name in names:
        here, stats = coarse.sel(point=name), per_point[name]
        print(f"| {name} | {float(here.beta):.2f} | {float(here.speed):.2f} | {float(here.kappa):.3f} | "
              f"1/{round(1 / float(here.dt))} | {stats['max_dp_over_sigma']:.2f} | "
              f"{stats['outcomes_differ']} of {here.outcome.size} | "
              f"{largest_paired_z(here.outcome.values, rerun.outcome.sel(point=name).values):.2f} |")
    return max(stats["max_dp_over_sigma"] for stats in per_point.values())


if __name__ == "__main__":
    sys.exit(main())
