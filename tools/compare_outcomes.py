"""Compare two paired sweeps (same config and seed) outcome by outcome and class by class.

    python tools/compare_outcomes.py A.nc B.nc
"""

import sys

import numpy as np

import hom.analysis as analysis


def compare(a, b):
    pa, pb = analysis.probabilities(a), analysis.probabilities(b)
    dp = np.abs(pa.probability - pb.probability)
    sigma = np.sqrt(pa.error**2 + pb.error**2)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = (dp / sigma).where(sigma > 0)
    differ = a.outcome.values != b.outcome.values
    out = {"runs": int(a.outcome.size), "outcomes_differ": int(differ.sum()),
           "max_abs_dp": float(dp.max()), "max_dp_over_sigma": float(ratio.max()) if np.isfinite(ratio).any() else 0.0,
           "per_point": {}}
    for k, name in enumerate(a.point_name.values):
        out["per_point"][str(name)] = {"outcomes_differ": int(differ[k].sum()), "max_abs_dp": float(dp.isel(point=k).max()),
                                       "max_dp_over_sigma": float(ratio.isel(point=k).max())}
    return out


if __name__ == "__main__":
    import json

    print(json.dumps(compare(analysis.open_sweep(sys.argv[1]), analysis.open_sweep(sys.argv[2])), indent=1))
