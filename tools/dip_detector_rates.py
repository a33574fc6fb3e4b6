"""The dip detector's false-dip rate on flat curves and its power on known dips (the seeded
synthetic curves of tests/test_dips.py), as the markdown tables of the dataset page.

    python tools/dip_detector_rates.py
"""

import argparse

import numpy as np

from hom.dips import ALPHA, FLAT_CURVES, dip_power, flat_false_dip_rates


def main():
    argparse.ArgumentParser(description=__doc__.splitlines()[0]).parse_args()
    rates = flat_false_dip_rates()
    levels = sorted({p for p, _, _ in rates})
    print(f"False-dip rate: share of {FLAT_CURVES} flat curves with a dip (family-wise alpha {ALPHA:g})\n")
    print("| realisations | τ count | " + " | ".join(f"P = {p:g}" for p in levels) + " |")
    print("|---|---|" + "---|" * len(levels))
    for n, t in sorted({(n, t) for _, n, t in rates}):
        print(f"| {n} | {t} | " + " | ".join(f"{rates[(p, n, t)]:.3f}" for p in levels) + " |")
    values = np.array(list(rates.values()))
    total = FLAT_CURVES * values.size
    print(f"\nAll {total} curves: {values.mean():.3f} (binomial 1-sigma {np.sqrt(values.mean() * (1 - values.mean()) / total):.3f})")
    power = dip_power()
    print("\nPower: share of 100 curves with a dip of depth 0.5 over two τ (30 realisations) where it is found\n")
    print("| τ count | " + " | ".join(f"P_max = {p:g}" for p in sorted({p for p, _ in power})) + " |")
    print("|---|" + "---|" * len({p for p, _ in power}))
    for t in sorted({t for _, t in power}):
        print(f"| {t} | " + " | ".join(f"{power[(p, t)]:.2f}" for p in sorted({p for p, _ in power})) + " |")


if __name__ == "__main__":
    main()
