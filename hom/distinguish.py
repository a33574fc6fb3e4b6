"""Distinguishable droplets: the dips of an equal pair followed as droplet 2 grows (d2/d1), from
a distinguishability sweep (points named "LETTER d2/d1=r"; docs/model.md section 1.1)."""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from hom.analysis import CLASSES, find_dips, mirror_symmetric, probabilities
from hom.dips import MIN_DEPTH
from hom.cf import LAMBDA_F


#: A dip of d2/d1 = 1 is followed to a dip within this distance [lambda_F] at another mismatch.
DIP_FOLLOW = 0.32


def mismatch_points(ds: xr.Dataset, letter: str) -> list[tuple[float, int]]:
    """(d2/d1, point index) of the points of one paper point in a distinguishability sweep (names
    "LETTER d2/d1=r"), by increasing ratio."""
    found = [(float(ds.diameter_ratio.values[k]), k) for k, name in enumerate(ds.point_name.values)
             if str(name).split()[0] == letter]
    return sorted(found)


def arrival_shift(ds: xr.Dataset, k: int) -> float:
    """tau shift [lambda_F] that keeps both droplets arriving together at the crossing when
    droplet 2 walks at V2 and droplet 1 at V1: r1/V1 = (r1 - tau)/V2 gives tau = r1 (1 - V2/V1)."""
    r1 = json.loads(ds.attrs["config_json"])["launch"]["r1"]
    v1, v2 = (float(v) for v in ds.droplet_speed.values[k])
    return r1 * (1.0 - v2 / v1) / LAMBDA_F


def follow_dips(ds: xr.Dataset, letter: str, *, min_depth: float = MIN_DEPTH) -> list[dict]:
    """The dips of the equal pair (d2/d1 = 1) followed through the mismatch.

    A faster droplet 2 arrives earlier, so a dip of the equal pair at tau is looked for at
    tau + :func:`arrival_shift` (equal arrival times). For each dip of d2/d1 = 1 (at least
    ``min_depth`` deep) and each d2/d1: the dip found within DIP_FOLLOW of that place (its
    tau, depth, visibility (P_max - P_min) / P_max and the classes that fill it); where none is
    found, the visibility there, max(0, 1 - P / P_max); NaN when that place is off the tau
    grid. Rows: dip (its tau at d2/d1 = 1), ratio, expected (tau), tau, visibility, depth,
    classes, found.
    """
    prob = probabilities(ds)
    symmetric = mirror_symmetric(ds)
    bound = [c for c in CLASSES if c not in ("uncorrelated", "unresolved")]
    tau = ds.tau.values
    curves, shifts = {}, {}
    for ratio, k in mismatch_points(ds, letter):
        shifts[ratio] = arrival_shift(ds, k)
        pk = prob.isel(point=k)
        p_unc = pk.probability.sel(outcome_class="uncorrelated").values
        dips = find_dips(tau, pk["count"].sel(outcome_class="uncorrelated").values,
                         pk.n.values, min_depth=min_depth, symmetric=bool(symmetric[k]),
                         class_counts={c: pk["count"].sel(outcome_class=c).values for c in bound})
        curves[ratio] = (p_unc, dips)
    if 1.0 not in curves:
        return []
    rows = []
    for ref in curves[1.0][1]:
        for ratio, (p_unc, dips) in curves.items():
            expected = ref["tau"] + shifts[ratio]
            near = [d for d in dips if abs(d["tau"] - expected) <= DIP_FOLLOW]
            row = {"dip": ref["tau"], "ratio": ratio, "expected": expected}
            if near:
                d = max(near, key=lambda d: d["depth"])
                row.update(tau=d["tau"], visibility=d["visibility"], depth=d["depth"], classes=d["classes"], found=True)
            elif tau.min() - DIP_FOLLOW <= expected <= tau.max() + DIP_FOLLOW:
                p_max = float(np.nanmax(p_unc))
                at = float(p_unc[int(np.argmin(np.abs(tau - expected)))])
                vis = max(0.0, 1.0 - at / p_max) if p_max > 0 else 0.0
                row.update(tau=expected, visibility=vis, depth=p_max * vis, classes=[], found=False)
            else:
                row.update(tau=expected, visibility=np.nan, depth=np.nan, classes=[], found=False)
            rows.append(row)
    return rows


def arrival_offset(ds: xr.Dataset, k: int, tau0: float) -> float:
    """Where a dip of the equal pair at tau0 [lambda_F] goes when droplet 2 walks at V2: at the
    same arrival-time offset tau0 / V1 at the crossing, r1/V1 - tau0/V1 = (r1 - tau)/V2, so
    tau = r1 (1 - V2/V1) + tau0 V2/V1 (the additive rule is tau0 + r1 (1 - V2/V1))."""
    v1, v2 = (float(v) for v in ds.droplet_speed.values[k])
    return arrival_shift(ds, k) + tau0 * v2 / v1


def shift_rules(ds: xr.Dataset, letter: str, *, reach: float = 1.0) -> list[dict]:
    """For each dip of the equal pair and each mismatch: both predictions (additive, arrival)
    and the dip found nearest to either within ``reach`` [lambda_F] (tau, depth, classes);
    ``closer``: which prediction lies nearer to it (None when no dip is found)."""
    from hom.analysis import dip_table

    rows = []
    table = dip_table(ds, resamples=0)
    found = {}
    for r in table:
        if r["depth"] > 0:
            found.setdefault(str(r["point"]), []).append(r)
    points = mismatch_points(ds, letter)
    ref_name = next((str(ds.point_name.values[k]) for ratio, k in points if ratio == 1.0), None)
    if ref_name is None:
        return rows
    for ref in found.get(ref_name, []):
        for ratio, k in points:
            if ratio == 1.0:
                continue
            additive, arrival = ref["tau"] + arrival_shift(ds, k), arrival_offset(ds, k, ref["tau"])
            cands = [d for d in found.get(str(ds.point_name.values[k]), [])
                     if min(abs(d["tau"] - additive), abs(d["tau"] - arrival)) <= reach]
            row = {"point": letter, "dip": ref["tau"], "ratio": ratio, "additive": additive, "arrival": arrival,
                   "tau": np.nan, "depth": np.nan, "classes": [], "closer": None}
            if cands:
                d = min(cands, key=lambda d: min(abs(d["tau"] - additive), abs(d["tau"] - arrival)))
                closer = "arrival" if abs(d["tau"] - arrival) < abs(d["tau"] - additive) else "additive"
                row.update(tau=d["tau"], depth=d["depth"], classes=d["classes"], closer=closer)
            rows.append(row)
    return rows
