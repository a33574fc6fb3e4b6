"""Paired outcome checks of an engine change: each regenerated dataset against the same preset
made by an earlier commit (same config and seeds, so run k is the same launch in both), outcome
by outcome and by the paired 2-sigma rule (hom.analysis.paired_shift: the change of every class
probability against 2 sigma of the two probabilities at the dataset's realisations).

    python tools/engine_pairs.py OLD_COMMIT [NAME ...]     (default: every dataset both have)
"""

import argparse
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from hom.analysis import compare_sweeps, open_sweep, paired_shift

ROOT = Path(__file__).resolve().parents[1]
DEFAULT = ("paper", "splitter", "out_of_phase", "angles", "parameter_space", "distinguishability",
           "distinguishability_wide", "calibration", "calibration_final", "parallel", "dip_map")


def old_dataset(commit: str, name: str, into: Path) -> Path | None:
    out = into / f"{name}.nc"
    res = subprocess.run(["git", "show", f"{commit}:data/{name}.nc"], cwd=ROOT, capture_output=True)
    if res.returncode != 0:
        return None
    out.write_bytes(res.stdout)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("commit", help="the commit that made the earlier datasets")
    ap.add_argument("names", nargs="*", default=list(DEFAULT))
    ap.add_argument("--data", type=Path, default=ROOT / "data", help="where the regenerated datasets are")
    args = ap.parse_args()
    print(f"| dataset | runs | outcomes that differ | largest abs(dP) / sigma | cells beyond the paired 2 sigma |")
    print("|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.names:
            path = old_dataset(args.commit, name, Path(tmp))
            new = args.data / f"{name}.nc"
            if path is None or not new.exists():
                continue
            a, b = open_sweep(path), open_sweep(new)
            if a.outcome.shape != b.outcome.shape:
                print(f"| {name} | — | shapes differ ({a.outcome.shape} and {b.outcome.shape}) | — | — |")
                continue
            c = compare_sweeps(a, b)
            shift = paired_shift(a, b, reference_realisations=a.sizes["realisation"])
            beyond = int((~shift.within.values.astype(bool)).sum())
            cells = int(np.prod(shift.within.shape))
            print(f"| {name} | {c['runs']:,} | {c['outcomes_differ']:,} ({100 * c['outcomes_differ'] / c['runs']:.1f} %) "
                  f"| {c['max_dp_over_sigma']:.2f} | {beyond} of {cells:,} |")


if __name__ == "__main__":
    main()
