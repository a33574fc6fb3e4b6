"""Print the README's convergence table from data/convergence/ (paired runs, one seed).

For each comparison, one setting changed at a time: the largest |Delta P| over tau and classes,
the largest |Delta P| / sigma (sigma: both runs' binomial errors combined; pairs where both P are
0 or 1 are skipped), how many of the runs' outcomes differ, and how many (tau, class) cells move
beyond the paired 2-sigma rule (hom.analysis.paired_shift at the runs' own realisations). The
dip map's corner C = 0.17, d = 1.0 mm, beta = 3 at tau = 0.95 (120 realisations) has its step and
its tolerance varied apart. ``--paper`` adds the paper preset's step comparisons: Heun's steps
and the etd5 scheme (run.integrator), each coarse run against each fine one.
"""

import argparse

import pathlib

import hom.analysis as analysis

ROOT = pathlib.Path(__import__("os").environ.get("HOM_DATA", pathlib.Path(__file__).resolve().parents[1] / "data")) / "convergence"
COMPARISONS = [("tol 2e-7 -> 1e-6", "tol2e-7", "tol1e-6"), ("tol 2e-7 -> 1e-5", "tol2e-7", "tol1e-5"),
               ("tol 2e-7 -> 1e-4", "tol2e-7", "tol1e-4"), ("dt 1/16 -> 1/32 (tol 1e-4)", "tol1e-4", "dt32")]
CORNER = [("dt 1/16 -> 1/32", "corner_base", "corner_dt32"), ("tol 1e-4 -> 1e-6", "corner_base", "corner_tol1e-6"),
          ("Heun 1/16 -> etd5 1/16", "corner_base", "corner_etd16"), ("etd5 1/8 -> Heun 1/32", "corner_etd8", "corner_dt32"),
          ("etd5 1/8 -> etd5 1/16", "corner_etd8", "corner_etd16")]
#: The paper preset (points A-F, 90 realisations) with Heun's steps at 1/16 and 1/32 and the etd5
#: scheme at 1/8 and 1/16: each coarse run against each fine one.
PAPER = [("Heun 1/16 -> Heun 1/32", "paper_heun16", "paper_heun32"), ("etd5 1/8 -> Heun 1/32", "paper_etd8", "paper_heun32"),
         ("Heun 1/16 -> etd5 1/16", "paper_heun16", "paper_etd16"), ("etd5 1/8 -> etd5 1/16", "paper_etd8", "paper_etd16"),
         ("Heun 1/32 -> etd5 1/16", "paper_heun32", "paper_etd16")]


def row(label, where, a_name, b_name):
    a, b = analysis.open_sweep(ROOT / f"{a_name}.nc"), analysis.open_sweep(ROOT / f"{b_name}.nc")
    c = analysis.compare_sweeps(a, b)
    shift = analysis.paired_shift(a, b, reference_realisations=a.sizes["realisation"])
    beyond = int((~shift.within.values.astype(bool)).sum())
    print(f"| {label} | {where} | {c['max_abs_dp']:.3f} | {c['max_dp_over_sigma']:.2f} | "
          f"{c['outcomes_differ']} of {c['runs']} | {beyond} of {shift.within.size} |")


def main(args):
    print("| comparison | point | max abs ΔP over τ and classes | max ΔP / σ | outcomes that differ | cells beyond the paired 2σ |")
    print("|---|---|---|---|---|---|")
    for label, base, other in COMPARISONS:
        for letter in ("C", "F"):
            row(label, letter, f"{letter}_{base}", f"{letter}_{other}")
    for label, base, other in CORNER:
        if (ROOT / f"{other}.nc").exists():
            row(label, "C=0.17 d=1.00 β=3, τ 0.95", base, other)
    if args.paper:
        print()
        print("| comparison | points | max abs ΔP over τ and classes | max ΔP / σ | outcomes that differ | cells beyond the paired 2σ |")
        print("|---|---|---|---|---|---|")
        for label, base, other in PAPER:
            row(label, "A-F", base, other)


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--paper", action="store_true", help="also the paper preset's step comparisons (a second table)")
    main(ap.parse_args())
