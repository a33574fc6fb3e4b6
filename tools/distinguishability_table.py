"""The distinguishability tables of the docs (docs/beyond.md), from data/distinguishability.nc:
each dip of the equal pair at each mismatch d2/d1, where the additive shift and the fixed
arrival-time offset put it, the dip found nearest (within 1 lambda_F), and which rule is closer.

    python tools/distinguishability_table.py [data/distinguishability.nc]
"""

import argparse

import sys
from pathlib import Path

from hom.analysis import open_sweep
from hom.distinguish import shift_rules

ROOT = Path(__file__).resolve().parents[1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("dataset", nargs="?", default=ROOT / "data" / "distinguishability.nc")
    ds = open_sweep(ap.parse_args(argv).dataset)
    rows = [r for letter in ("C", "F") for r in shift_rules(ds, letter)]
    print("| point | equal-pair dip τ | d2/d1 | additive | arrival offset | dip found | depth | filled by | closer |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        found = f"{r['tau']:.2f}" if r["closer"] else "—"
        depth = f"{r['depth']:.2f}" if r["closer"] else "—"
        print(f"| {r['point']} | {r['dip']:.2f} | {r['ratio']:g} | {r['additive']:.2f} | {r['arrival']:.2f} | {found} | "
              f"{depth} | {', '.join(c.replace('_', ' ') for c in r['classes']) or '—'} | {r['closer'] or '—'} |")
    positive = [r for r in rows if r["closer"] and r["tau"] > 0]
    better = sum(r["closer"] == "arrival" for r in positive)
    print(f"\nOf {len(positive)} dips found at positive tau, the arrival-time offset is closer for {better}, "
          f"the additive shift for {len(positive) - better}.")
    wide = ROOT / "data" / "distinguishability_wide.nc"
    if wide.exists():
        print_wide(open_sweep(wide))
    return 0


def print_wide(ds):
    """Every dip of the wide-range dataset (10 and 20 % mismatches down to -12 lambda_F)."""
    from hom.analysis import dip_table
    from hom.distinguish import arrival_shift

    names = [str(n) for n in ds.point_name.values]
    print("\n| point | d2/d1 | arrival shift (λ_F) | dips (τ: depth, classes) |")
    print("|---|---|---|---|")
    for k, name in enumerate(names):
        dips = [r for r in dip_table(ds.isel(point=[k]), resamples=0) if r["depth"] > 0]
        text = "; ".join(f"{r['tau']:.2f}: {r['depth']:.2f}, {', '.join(c.replace('_', ' ') for c in r['classes']) or '—'}"
                         for r in dips) or "none"
        print(f"| {name.split()[0]} | {float(ds.diameter_ratio.values[k]):g} | {arrival_shift(ds, k):.2f} | {text} |")


if __name__ == "__main__":
    sys.exit(main())
