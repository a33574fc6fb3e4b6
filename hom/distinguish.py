"""Distinguishable droplets: the dips of an equal pair followed as droplet 2 grows (d2/d1), from
a distinguishability sweep (points named "LETTER d2/d1=r"; docs/model.md section 1.1)."""

from __future__ import annotations

import numpy as np
import xarray as xr

from hom.analysis import CLASSES, find_dips, probabilities


#: A dip of d2/d1 = 1 is followed to a dip within this distance [lambda_F] at another mismatch.
DIP_FOLLOW = 0.32


def mismatch_points(ds: xr.Dataset, letter: str) -> list[tuple[float, int]]:
    """(d2/d1, point index) of the points of one paper point in a distinguishability sweep (names
    "LETTER d2/d1=r"), by increasing ratio."""
    found = [(float(ds.diameter_ratio.values[k]), k) for k, name in enumerate(ds.point_name.values)
             if str(name).split()[0] == letter]
    return sorted(found)


def follow_dips(ds: xr.Dataset, letter: str, *, min_depth: float = 0.1) -> list[dict]:
    """The dips of the equal pair (d2/d1 = 1) followed through the mismatch.

    For each dip of d2/d1 = 1 (at least ``min_depth`` deep) and each d2/d1: the dip found within
    DIP_FOLLOW of it (its tau, depth, visibility (P_max - P_min) / P_max and the classes that
    fill it); where none is found, the visibility at the equal pair's dip position,
    max(0, 1 - P(tau_dip) / P_max). Rows: dip (its tau at d2/d1 = 1), ratio, tau, visibility,
    depth, classes, found.
    """
    prob = probabilities(ds)
    bound = [c for c in CLASSES if c not in ("uncorrelated", "unresolved")]
    tau = ds.tau.values
    curves = {}
    for ratio, k in mismatch_points(ds, letter):
        pk = prob.isel(point=k)
        p_unc = pk.probability.sel(outcome_class="uncorrelated").values
        dips = find_dips(tau, p_unc, error=pk.error.sel(outcome_class="uncorrelated").values, min_depth=min_depth,
                         class_probs={c: pk.probability.sel(outcome_class=c).values for c in bound})
        curves[ratio] = (p_unc, dips)
    if 1.0 not in curves:
        return []
    rows = []
    for ref in curves[1.0][1]:
        for ratio, (p_unc, dips) in curves.items():
            near = [d for d in dips if abs(d["tau"] - ref["tau"]) <= DIP_FOLLOW]
            if near:
                d = max(near, key=lambda d: d["depth"])
                rows.append({"dip": ref["tau"], "ratio": ratio, "tau": d["tau"], "visibility": d["visibility"],
                             "depth": d["depth"], "classes": d["classes"], "found": True})
            else:
                p_max = float(np.nanmax(p_unc))
                at = float(p_unc[int(np.argmin(np.abs(tau - ref["tau"])))])
                vis = max(0.0, 1.0 - at / p_max) if p_max > 0 else 0.0
                rows.append({"dip": ref["tau"], "ratio": ratio, "tau": ref["tau"], "visibility": vis,
                             "depth": p_max * vis, "classes": [], "found": False})
    return rows
