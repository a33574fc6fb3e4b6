"""Print the README's convergence table from data/convergence/ (paired runs, one seed).

For each comparison: the largest |Delta P| over tau and classes, the largest |Delta P| / sigma
(sigma: both runs' binomial errors combined; pairs where both P are 0 or 1 are skipped), and how
many of the runs' outcomes differ.
"""

import argparse

import pathlib

import hom.analysis as analysis

ROOT = pathlib.Path(__file__).resolve().parents[1] / "data" / "convergence"
COMPARISONS = [("tol 2e-7 -> 1e-6", "tol2e-7", "tol1e-6"), ("tol 2e-7 -> 1e-5", "tol2e-7", "tol1e-5"),
               ("tol 2e-7 -> 1e-4", "tol2e-7", "tol1e-4"), ("dt 1/16 -> 1/32", "tol2e-7", "dt32")]


def main():
    print("| comparison | point | max abs ΔP over τ and classes | max ΔP / σ | outcomes that differ |")
    print("|---|---|---|---|---|")
    for label, base, other in COMPARISONS:
        for letter in ("C", "F"):
            a = analysis.open_sweep(ROOT / f"{letter}_{base}.nc")
            b = analysis.open_sweep(ROOT / f"{letter}_{other}.nc")
            c = analysis.compare_sweeps(a, b)
            print(f"| {label} | {letter} | {c['max_abs_dp']:.3f} | {c['max_dp_over_sigma']:.2f} | "
                  f"{c['outcomes_differ']} of {c['runs']} |")


if __name__ == "__main__":
    argparse.ArgumentParser(description=__doc__.strip().splitlines()[0]).parse_args()
    main()
