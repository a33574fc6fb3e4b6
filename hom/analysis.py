"""Analysis of sweep datasets: class probabilities, HOM dips, widths and visibilities, the
paper's marker rule, paired comparisons, and the numbers the figures draw.

Everything takes the Dataset written by ``hom sweep`` (open it with :func:`open_sweep`).
"""

from __future__ import annotations

import itertools

import numpy as np
import xarray as xr

from hom.classify import Outcome
from hom.dips import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, bootstrap_dips, can_mirror, curve_dips, find_dips, wilson_half_width
from hom.launch import TAU_MAX
from hom.errors import DatasetError
from hom.store import config_of, open_sweep

__all__ = ["open_sweep", "config_of", "probabilities", "find_dips", "dip_table", "classes_seen", "representatives",
           "mirror_symmetric",
           "compare_sweeps", "paired_shift", "summary_text", "comoving_offsets", "unbinding_grid", "wilson_interval"]

CLASSES = [o.label for o in Outcome]


def wilson_interval(k, n, z: float = 1.0):
    """Wilson score interval for k successes in n trials (z = 1: a one-sigma band)."""
    if not isinstance(k, xr.DataArray):
        k = np.asarray(k, dtype=float)
    if not isinstance(n, xr.DataArray):
        n = np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        centre = (k / n + z * z / (2 * n)) / (1.0 + z * z / n)
    half = wilson_half_width(k, n, z)
    return centre - half, centre + half


def probabilities(ds: xr.Dataset, *, z: float = 1.0) -> xr.Dataset:
    """P(class | point[, angle], tau) over realisations.

    Args:
        ds: a sweep dataset (:func:`open_sweep`).
        z: width of the Wilson interval in standard deviations.
    Returns:
        Dataset with dims (point[, angle], tau, outcome_class), points selectable by name
        (``.sel(point="C")``): ``count`` and ``n`` (classified realisations), ``probability``,
        ``wilson_low`` / ``wilson_high`` (the Wilson score interval of ``z`` sigma) and ``error``,
        its half-width, which is not zero where no run (or every run) fell in a class: at 0 of
        30 it is 0.016, where the plain binomial sqrt(p (1 - p) / n) would be 0. All dimensionless.
    """
    codes = ds["outcome"]
    n = (codes >= 0).sum("realisation")
    counts = xr.concat([(codes == o.value).sum("realisation") for o in Outcome], dim="outcome_class")
    counts = counts.assign_coords(outcome_class=CLASSES).transpose(..., "outcome_class")
    p = counts / n
    lo, hi = wilson_interval(counts, n, z)

    def var(values, long_name):
        out = values.copy()
        out.attrs = {"long_name": long_name, "units": "1"}  # no flag attributes: these are not flags
        return out

    return xr.Dataset(
        {
            "count": var(counts, "realisations in class"),
            "n": var(n, "classified realisations"),
            "probability": var(p, "probability of class"),
            "error": var(wilson_half_width(counts, n, z), f"half-width of the Wilson interval ({z:g} sigma)"),
            "wilson_low": var(lo, f"Wilson interval low ({z:g} sigma)"),
            "wilson_high": var(hi, f"Wilson interval high ({z:g} sigma)"),
        }
    )


FAMILIES = {
    "promenading": ("promenade_symmetric", "promenade_asymmetric", "promenade_circular"),
    "orbiting": ("orbit_small", "orbit_large"),
    "chasing": ("chase_circular", "chase_straight"),
}
#: The paper's marker rule: a class "is seen" at a point when its probability exceeds this at
#: some tau with 0 <= tau <= 18/2pi lambda_F.
MARKER_THRESHOLD = 0.2
TAU_MAX_PAPER = TAU_MAX  # the paper's tau range [lambda_F] (hom.launch)


#: The dimensions a sweep may have between point and tau, in their order.
SCAN_DIMS = ("angle", "noise")


def _blocks(ds: xr.Dataset):
    """(selection, labels) for every point (and angle, noise on such axes) of a sweep."""
    scans = [d for d in SCAN_DIMS if d in ds.dims]
    for k in range(ds.sizes["point"]):
        name = str(ds.point_name.values[k])
        for index in itertools.product(*(range(ds.sizes[d]) for d in scans)):
            sel = {"point": k, **dict(zip(scans, index))}
            labels = {"point": name, **{d: float(ds[d].values[i]) for d, i in zip(scans, index)}}
            yield sel, labels


def mirror_symmetric(ds: xr.Dataset) -> np.ndarray:
    """Per point [point], whether P(tau) = P(-tau) holds (docs/model.md section 5.7): the crossing
    launch of two identical droplets, in phase, without the beam splitter, on a tau grid from 0.
    Swapping the droplets and mirroring x maps the launch at tau onto the one at -tau, up to a
    start farther out by abs(tau) on the same straight free path."""
    config = config_of(ds) if "config_json" in ds.attrs else {}
    swept = (config.get("experiment", "hom") == "hom" and config.get("launch", {}).get("phase", "in") == "in"
             and not config.get("splitter", {}).get("enabled", False) and can_mirror(ds.tau.values))
    if "diameter_ratio" in ds.coords:
        equal = np.abs(ds.diameter_ratio.values.astype(float) - 1.0) < 1e-12
    else:
        equal = np.ones(ds.sizes["point"], dtype=bool)
    return np.asarray(swept & equal, dtype=bool) if config else np.zeros(ds.sizes["point"], dtype=bool)


def dip_table(ds: xr.Dataset, *, resamples: int = BOOTSTRAP_RESAMPLES, seed: int = BOOTSTRAP_SEED,
              **kwargs) -> list[dict]:
    """The dips of every point (and angle, noise) of a sweep with their errors
    (:func:`hom.dips.bootstrap_dips`; ``resamples=0``: no errors), the curve mirrored about tau = 0
    where :func:`mirror_symmetric` says P(tau) = P(-tau). Rows carry the point name (and the
    angle [degree], the noise); a block without a dip gives one row of depth 0."""
    rows = []
    codes_of = {o.label: o.value for o in Outcome}
    dims = [d for d in ("point", *SCAN_DIMS, "tau", "realisation") if d in ds.outcome.dims]
    codes = ds.outcome.transpose(*dims).values
    symmetric = mirror_symmetric(ds)
    for sel, labels in _blocks(ds):
        block = codes[tuple(sel[d] for d in dims[:-2])]
        options = {"symmetric": bool(symmetric[sel["point"]]), **kwargs}
        if resamples:
            dips = bootstrap_dips(block, ds.tau.values, CLASSES, codes_of=codes_of, resamples=resamples, seed=seed,
                                  **options)
        else:
            dips = curve_dips(block, ds.tau.values, CLASSES, codes_of=codes_of, **options)
        if not dips:
            rows.append({**labels, "tau": np.nan, "depth": 0.0, "visibility": 0.0, "width": np.nan,
                         "classes": [], "open": False})
        for d in dips:
            rows.append({**labels, **d})
    return rows


def classes_seen(ds: xr.Dataset, *, threshold: float = MARKER_THRESHOLD, tau_max: float = TAU_MAX_PAPER):
    """The paper's marker rule per point: {point: {"classes": [...], "families": [...]}}.

    A class (or a family: promenading, orbiting, chasing, summing its classes) is seen when its
    probability exceeds ``threshold`` at some tau in [0, tau_max]. A point with none is
    "uncorrelated only".
    """
    prob = probabilities(ds).probability
    prob = prob.sel(tau=prob.tau[(prob.tau >= -1e-12) & (prob.tau <= tau_max + 1e-9)])
    out = {}
    for k in range(ds.sizes["point"]):
        pk = prob.isel(point=k)  # on an angle axis: seen at some angle
        classes = [c for c in CLASSES if c not in ("uncorrelated", "unresolved")
                   and float(pk.sel(outcome_class=c).max()) > threshold]
        families = [f for f, members in FAMILIES.items()
                    if float(pk.sel(outcome_class=list(members)).sum("outcome_class").max()) > threshold]
        out[str(ds.point_name.values[k])] = {"classes": classes, "families": families}
    return out


def representatives(ds: xr.Dataset, *, include_unresolved: bool = False) -> dict[str, tuple[int, ...]]:
    """One (point, tau, realisation) index per class present, settled cases first
    ((point, angle, tau, realisation) on an angle axis)."""
    out = {}
    codes = ds["outcome"].values
    settled = ds["settled"].values if "settled" in ds else np.ones_like(codes)
    for o in Outcome:
        if o is Outcome.UNRESOLVED and not include_unresolved:
            continue
        hits = np.argwhere((codes == o.value) & (settled == 1))
        if hits.size == 0:
            hits = np.argwhere(codes == o.value)
        if hits.size:
            out[o.label] = tuple(int(v) for v in hits[0])
    return out


def _run_dims(ds: xr.Dataset) -> list[str]:
    """The dimensions of a sweep's outcomes, in order, the realisations last."""
    return [d for d in ("point", *SCAN_DIMS, "tau", "realisation") if d in ds.outcome.dims]


def require_same_runs(a: xr.Dataset, b: xr.Dataset) -> None:
    """Two datasets compared run by run must have the same shape and the same runs (points, tau)."""
    dims_a, dims_b = _run_dims(a), _run_dims(b)
    shape_a = tuple(a.sizes[d] for d in dims_a)
    shape_b = tuple(b.sizes[d] for d in dims_b)
    if dims_a != dims_b or shape_a != shape_b:
        raise DatasetError(f"the datasets have different runs: {dict(zip(dims_a, shape_a))} against "
                           f"{dict(zip(dims_b, shape_b))}; allowed: two sweeps of the same shape")
    if not np.allclose(a.tau.values, b.tau.values) or list(a.point_name.values) != list(b.point_name.values):
        raise DatasetError("the datasets have different points or tau; allowed: two sweeps of the same runs")


def compare_sweeps(a: xr.Dataset, b: xr.Dataset) -> dict:
    """Two paired sweeps (same config and seed, e.g. before and after a change) outcome by outcome
    and class by class: runs, outcomes that differ, the largest ``|P_a - P_b|`` and that over its
    binomial error (errors of the two added in quadrature), overall and per point; and each run
    whose outcome differs (point, tau, realisation, class in a, class in b). Datasets that are not
    the same runs (require_same_runs) raise DatasetError."""
    require_same_runs(a, b)
    pa, pb = probabilities(a), probabilities(b)
    dp = np.abs(pa.probability - pb.probability)
    sigma = np.sqrt(pa.error**2 + pb.error**2)
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = (dp / sigma).where(sigma > 0)

    def worst(r):
        return float(r.max()) if np.isfinite(r).any() else 0.0

    dims = _run_dims(a)
    oa = a.outcome.transpose(*dims).values
    ob = b.outcome.transpose(*dims).values
    differ = oa != ob
    names = {int(o): o.name.lower() for o in Outcome}
    listed = []
    for index in zip(*np.nonzero(differ)):
        at = dict(zip(dims, index))
        row = {"point": str(a.point_name.values[at["point"]])}
        row.update({d: float(a[d].values[at[d]]) for d in SCAN_DIMS if d in at})
        row.update(tau=float(a.tau.values[at["tau"]]), realisation=int(a.realisation.values[at["realisation"]]),
                   a=names.get(int(oa[index]), "?"), b=names.get(int(ob[index]), "?"))
        listed.append(row)
    out = {"runs": int(a.outcome.size), "outcomes_differ": int(differ.sum()), "max_abs_dp": float(dp.max()),
           "max_dp_over_sigma": worst(ratio), "per_point": {}, "differences": listed}
    for k, name in enumerate(a.point_name.values):
        out["per_point"][str(name)] = {"outcomes_differ": int(differ[k].sum()), "max_abs_dp": float(dp.isel(point=k).max()),
                                       "max_dp_over_sigma": worst(ratio.isel(point=k))}
    return out


def paired_shift(a: xr.Dataset, b: xr.Dataset, *, reference_realisations: int, z: float = 2.0) -> xr.Dataset:
    """How far a change (sweep a -> sweep b, same config and seeds but for the change) moves each
    class probability, estimated from the paired runs, against the error a sweep of
    ``reference_realisations`` per tau reports.

    Only pairs classified in both count (n). Per (point[, angle, noise], tau, class): ``change`` =
    P_b - P_a; ``paired_error``, its 1 sigma standard error from the runs that enter (e) and
    leave (l) the class, sqrt(e + l - (e - l)^2 / n) / n (the paired, McNemar-type variance: runs
    that do not change cancel); ``bound`` = z sqrt(w(P_a)^2 + w(P_b)^2), w being the Wilson
    half-width at ``reference_realisations`` (the errors :func:`compare_sweeps` adds, as two sweeps
    of that size would report them); ``within`` = |change| <= bound. All dimensionless.
    """
    dims = _run_dims(a)
    oa, ob = a.outcome.transpose(*dims), b.outcome.transpose(*dims)
    if oa.shape != ob.shape:
        raise DatasetError(f"paired sweeps must have the same shape; got {oa.shape} and {ob.shape}")
    both = (oa.values >= 0) & (ob.values >= 0)
    n = both.sum(axis=-1)
    m = reference_realisations
    shift, error, bound = [], [], []
    with np.errstate(invalid="ignore", divide="ignore"):
        for o in Outcome:
            in_a, in_b = both & (oa.values == o.value), both & (ob.values == o.value)
            enter, leave = (in_b & ~in_a).sum(axis=-1), (in_a & ~in_b).sum(axis=-1)
            pa, pb = in_a.sum(axis=-1) / n, in_b.sum(axis=-1) / n
            shift.append(pb - pa)
            error.append(np.sqrt(enter + leave - (enter - leave) ** 2 / n) / n)
            bound.append(z * np.hypot(wilson_half_width(m * pa, m), wilson_half_width(m * pb, m)))
    out_dims = (*dims[:-1], "outcome_class")
    coords = {d: a[d] for d in dims[:-1]} | {"outcome_class": CLASSES}
    if "point_name" in a.coords:
        coords["point_name"] = a.point_name

    def var(values, long_name):
        return xr.DataArray(np.moveaxis(np.asarray(values), 0, -1), dims=out_dims,
                            attrs={"long_name": long_name, "units": "1"})

    shift, error, bound = np.asarray(shift), np.asarray(error), np.asarray(bound)
    return xr.Dataset(
        {
            "change": var(shift, "change of the class probability, P_b - P_a"),
            "paired_error": var(error, "standard error of the change from the paired runs (1 sigma)"),
            "bound": var(bound, f"{z:g} sigma of the two probabilities at {reference_realisations} realisations"),
            "within": var(np.abs(shift) <= bound, "change within the bound (1 true, 0 false)"),
        },
        coords=coords,
    )


#: The share of a run's saved trajectory read by :func:`comoving_offsets`.
PROMENADE_TAIL = 0.3


def tail(n: int, last: float) -> slice:
    """The last fraction ``last`` of n samples (at least 8)."""
    return slice(n - max(8, int(last * n)), n)


def comoving_offsets(x, y, *, last: float = PROMENADE_TAIL):
    """Each droplet's offset from the centre of mass over the last fraction of a run, in the
    frame of travel: (along, across) [droplet, time] in 1/k_F, 'along' on the net COM
    displacement. x, y [droplet, time] in 1/k_F. Mirror-symmetric (symmetric) promenaders move
    only across; asymmetric ones also along (they take turns to lead), or their COM wanders."""
    sl = tail(x.shape[1], last)
    px, py = x[:, sl], y[:, sl]
    cx, cy = px.mean(axis=0), py.mean(axis=0)
    track = np.array([cx[-1] - cx[0], cy[-1] - cy[0]])
    track = track / max(np.linalg.norm(track), 1e-300)
    normal = np.array([-track[1], track[0]])
    # the COM's own sideways wander about its straight line, added to the droplets' offsets
    t = np.arange(len(cx))
    fit_x, fit_y = np.polyval(np.polyfit(t, cx, 1), t), np.polyval(np.polyfit(t, cy, 1), t)
    dx, dy = px - fit_x, py - fit_y
    return dx * track[0] + dy * track[1], dx * normal[0] + dy * normal[1]


def unbinding_grid(parallel: xr.Dataset):
    """(kappa values, beta values, fraction [beta, kappa] of initially parallel walkers that end
    uncorrelated) from a parallel-experiment dataset on a kappa x beta grid."""
    prob = probabilities(parallel).probability.sel(outcome_class="uncorrelated").isel(tau=0).values
    kap, bet = parallel.kappa.values, parallel.beta.values
    ks, bs = np.unique(kap), np.unique(bet)
    grid = np.full((len(bs), len(ks)), np.nan)
    for p, k, b in zip(prob, kap, bet):
        grid[np.searchsorted(bs, b), np.searchsorted(ks, k)] = float(p)
    return ks, bs, grid
