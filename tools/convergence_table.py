"""Print the README's convergence table from data/convergence/ (paired runs, one seed).

For each comparison, one setting changed at a time: the largest |Delta P| over tau and classes,
the largest |Delta P| / sigma (sigma: both runs' binomial errors combined; pairs where both P are
0 or 1 are skipped), how many of the runs' outcomes differ, and how many (tau, class) cells move
beyond the paired 2-sigma rule (hom.analysis.paired_shift at the runs' own realisations). The
dip map's corner C = 0.17, d = 1.0 mm, beta = 3 at tau = 0.95 (120 realisations) has its step and
its tolerance varied apart, and Heun's steps beside them. ``--paper`` adds the paper preset's step
comparisons: Heun's steps and the default scheme's (run.integrator), each coarse run against each
fine one. Each row's label is read from its two runs' resolved configs.
"""

import argparse
import json
import pathlib

import hom.analysis as analysis
from hom.numerics import DEFAULT_DT

ROOT = pathlib.Path(__import__("os").environ.get("HOM_DATA", pathlib.Path(__file__).resolve().parents[1] / "data")) / "convergence"
HALF = f"dt{round(2 / DEFAULT_DT)}"
COMPARISONS = [("tol2e-7", "tol1e-6"), ("tol2e-7", "tol1e-5"), ("tol2e-7", "tol1e-4"), ("tol1e-4", HALF)]
#: The heavy corner: the default scheme's step and tolerance apart, and Heun's steps
CORNER = [("corner_base", f"corner_{HALF}"), ("corner_base", "corner_tol1e-6"), ("corner_base", "corner_heun32"),
          ("corner_heun16", "corner_heun32"), ("corner_heun16", f"corner_{HALF}")]
#: The paper preset (points A-F, 90 realisations; data/paper.nc at the default scheme's step) with
#: that step halved and Heun's steps at 1/16 and 1/32: each coarse run against each fine one.
PAPER = [("paper_heun16", "paper_heun32"), ("../paper", "paper_heun32"), ("paper_heun16", f"paper_{HALF}"),
         ("../paper", f"paper_{HALF}"), ("paper_heun32", f"paper_{HALF}")]


def numerics_of(ds) -> dict:
    """The run's integrator, step and tolerance, from its resolved config."""
    run = json.loads(ds.attrs["config_json"])["run"]
    return {"integrator": run["integrator"], "dt": f"1/{round(1 / float(ds.dt.values.max()))}", "tol": f"tol {run['tol']:g}"}


def label(a, b) -> str:
    """'etd5 1/8 -> Heun 1/32': the settings that differ, the scheme and step always."""
    na, nb = numerics_of(a), numerics_of(b)
    keep = ["integrator", "dt"] + (["tol"] if na["tol"] != nb["tol"] else [])
    name = {"heun": "Heun", "etd5": "etd5"}
    words = [" ".join(name.get(n[k], n[k]) for k in keep) for n in (na, nb)]
    return " -> ".join(words)


def row(where, a_name, b_name):
    a, b = analysis.open_sweep(ROOT / f"{a_name}.nc"), analysis.open_sweep(ROOT / f"{b_name}.nc")
    c = analysis.compare_sweeps(a, b)
    shift = analysis.paired_shift(a, b, reference_realisations=a.sizes["realisation"])
    beyond = int((~shift.within.values.astype(bool)).sum())
    print(f"| {label(a, b)} | {where} | {c['max_abs_dp']:.3f} | {c['max_dp_over_sigma']:.2f} | "
          f"{c['outcomes_differ']} of {c['runs']} | {beyond} of {shift.within.size} |")


def main(args):
    print("| comparison | point | max abs ΔP over τ and classes | max ΔP / σ | outcomes that differ | cells beyond the paired 2σ |")
    print("|---|---|---|---|---|---|")
    for base, other in COMPARISONS:
        for letter in ("C", "F"):
            row(letter, f"{letter}_{base}", f"{letter}_{other}")
    for base, other in CORNER:
        row("C=0.17 d=1.00 β=3, τ 0.95", base, other)
    if args.paper:
        print()
        print("| comparison | points | max abs ΔP over τ and classes | max ΔP / σ | outcomes that differ | cells beyond the paired 2σ |")
        print("|---|---|---|---|---|---|")
        for base, other in PAPER:
            row("A-F", base, other)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--paper", action="store_true", help="also the paper preset's step comparisons (a second table)")
    main(ap.parse_args())
