"""HOM dips of a sweep and their uncertainties: where P(uncorrelated | tau) dips, how deep, how
wide, how visible, which classes fill each dip, and a 1-sigma bootstrap error on every number.

A dip (:func:`find_dips`): the reference level is P_max = max P over tau. A dip is a maximal run
of tau points with P <= P_max - threshold, threshold = max(min_depth, n_sigma * error at the
maximum), the error being the Wilson half-width (:func:`hom.analysis.probabilities`). Its bottom
is the points of the run within one error of its lowest P; the dip sits at the centre of its
bottom (a flat-bottomed dip at the middle of its floor, not at its first point). Depth is
P_max - P_min, visibility depth / P_max, width the full width at half depth (crossings
interpolated linearly; ``open`` if a side runs off the tau grid). A class fills a dip with its
mean share of the missing probability over the dip's run; those above 20 % are named.

Uncertainties (:func:`bootstrap_dips`): the realisations at each tau are resampled with
replacement (seeded, so reruns agree), the dips found again, and each resampled dip matched to
the nearest original dip whose half-depth span holds it. The error of each number is the standard
deviation over the resamples where the dip was found; ``found`` is the share of resamples that
found it.
"""

from __future__ import annotations

import numpy as np

#: Resamples of the bootstrap, and its seed.
BOOTSTRAP_RESAMPLES = 200
BOOTSTRAP_SEED = 20180610
#: A class named as filling a dip holds at least this share of the missing probability.
FILL_SHARE = 0.2
#: The numbers of a dip that get a bootstrap error.
MEASURES = ("tau", "depth", "width", "visibility")


def _crossing(t0, p0, t1, p1, level):
    """tau where the straight line from (t0, p0) to (t1, p1) meets ``level``."""
    if p1 == p0:
        return 0.5 * (t0 + t1)
    return t0 + (level - p0) * (t1 - t0) / (p1 - p0)


def _runs(mask):
    """[start, stop) of each maximal run of True in mask."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def find_dips(tau, p_unc, *, error=None, min_depth: float = 0.1, n_sigma: float = 2.0, class_probs=None):
    """Dips of an uncorrelated-probability curve (the rule in this module's docstring).

    Args:
        tau: path differences [lambda_F], shape [n].
        p_unc: P(uncorrelated | tau), shape [n]; error: its errors [n] (optional).
        min_depth, n_sigma: a dip is at least min_depth deep and n_sigma errors below P_max.
        class_probs: {class: P(class | tau) [n]}, to name the classes that fill each dip.
    Returns:
        A list of dicts, one per dip: tau, p_min, p_max, depth, visibility, width, tau_left,
        tau_right [lambda_F], open, classes (named, largest share first) and shares {class: share}.
    """
    tau = np.asarray(tau, dtype=float)
    p = np.asarray(p_unc, dtype=float)
    err = np.zeros_like(p) if error is None else np.asarray(error, dtype=float)
    k_max = int(np.nanargmax(p))
    p_max = float(p[k_max])
    threshold = max(min_depth, n_sigma * float(err[k_max])) if error is not None else min_depth
    dips = []
    for start, stop in _runs(p <= p_max - threshold):
        run = np.arange(start, stop)
        k_min = int(run[np.argmin(p[run])])
        p_min = float(p[k_min])
        bottom = run[p[run] <= p_min + float(err[k_min]) + 1e-12]
        half = p_max - 0.5 * (p_max - p_min)
        left = k_min
        while left > 0 and p[left - 1] < half:
            left -= 1
        right = k_min
        while right < len(p) - 1 and p[right + 1] < half:
            right += 1
        open_left = left == 0 and p[0] < half
        open_right = right == len(p) - 1 and p[-1] < half
        t_left = tau[0] if open_left else _crossing(tau[left - 1], p[left - 1], tau[left], p[left], half)
        t_right = tau[-1] if open_right else _crossing(tau[right], p[right], tau[right + 1], p[right + 1], half)
        dip = {"tau": 0.5 * float(tau[bottom[0]] + tau[bottom[-1]]), "p_min": p_min, "p_max": p_max,
               "depth": p_max - p_min, "visibility": (p_max - p_min) / p_max if p_max > 0 else np.nan,
               "width": float(t_right - t_left), "tau_left": float(t_left), "tau_right": float(t_right),
               "open": bool(open_left or open_right), "classes": [], "shares": {}}
        if class_probs:
            missing = np.maximum(p_max - p[run], 1e-12)
            shares = {c: float(np.mean(np.asarray(v)[run] / missing)) for c, v in class_probs.items()}
            dip["shares"] = shares
            dip["classes"] = [c for c, s in sorted(shares.items(), key=lambda kv: -kv[1]) if s > FILL_SHARE]
        dips.append(dip)
    return dips


def wilson_half_width(k, n, z: float = 1.0):
    """Half the width of the Wilson score interval for k successes in n trials (z sigma); not
    zero at k = 0 or k = n: 1 / (2 (n + 1)) there at z = 1."""
    with np.errstate(invalid="ignore", divide="ignore"):
        p = k / n
        return z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1.0 + z * z / n)


def class_fraction(codes: np.ndarray, code: int) -> np.ndarray:
    """P(code | tau) from one block's outcome codes [tau, realisation] (negative: unclassified)."""
    n = (codes >= 0).sum(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        return (codes == code).sum(axis=1) / n


def curve_dips(codes: np.ndarray, tau, classes: list[str], *, codes_of: dict[str, int], **kwargs):
    """:func:`find_dips` of one block's outcome codes [tau, realisation] (negative: unclassified)."""
    n = (codes >= 0).sum(axis=1).astype(float)
    prob = {c: class_fraction(codes, codes_of[c]) for c in classes}
    k_unc = (codes == codes_of["uncorrelated"]).sum(axis=1)
    bound = {c: v for c, v in prob.items() if c not in ("uncorrelated", "unresolved")}
    return find_dips(tau, prob["uncorrelated"], error=wilson_half_width(k_unc, n), class_probs=bound, **kwargs)


def _matching(dip, resampled):
    inside = [d for d in resampled if dip["tau_left"] - 1e-9 <= d["tau"] <= dip["tau_right"] + 1e-9]
    return min(inside, key=lambda d: abs(d["tau"] - dip["tau"])) if inside else None


def bootstrap_dips(codes: np.ndarray, tau, classes: list[str], *, codes_of: dict[str, int],
                   resamples: int = BOOTSTRAP_RESAMPLES, seed: int = BOOTSTRAP_SEED, **kwargs) -> list[dict]:
    """The dips of one block (codes [tau, realisation]) with a bootstrap error on each number:
    ``<measure>_error`` for tau, depth, width, visibility, ``share_errors`` {class: error}, and
    ``found`` (share of resamples that found the dip)."""
    dips = curve_dips(codes, tau, classes, codes_of=codes_of, **kwargs)
    if not dips:
        return dips
    rng = np.random.default_rng(seed)
    n_tau, n_real = codes.shape
    draws = {id(d): [] for d in dips}
    rows = np.arange(n_tau)[:, None]
    for _ in range(resamples):
        sample = codes[rows, rng.integers(0, n_real, size=(n_tau, n_real))]
        again = curve_dips(sample, tau, classes, codes_of=codes_of, **kwargs)
        for d in dips:
            m = _matching(d, again)
            if m is not None:
                draws[id(d)].append(m)
    for d in dips:
        found = draws[id(d)]
        d["found"] = len(found) / resamples
        for key in MEASURES:
            values = np.array([m[key] for m in found])
            d[f"{key}_error"] = float(np.std(values, ddof=1)) if values.size > 1 else np.nan
        d["share_errors"] = {c: float(np.std([m["shares"][c] for m in found], ddof=1)) if len(found) > 1 else np.nan
                             for c in d["shares"]}
    return dips


#: The bound classes a dip can be filled by, in the order of their codes in ``main_class``.
FILL_CLASSES = ("promenade_symmetric", "promenade_asymmetric", "promenade_circular", "orbit_small", "orbit_large",
                "chase_circular", "chase_straight")
_FLOAT_COLUMNS = {
    "tau": ("lambda_F", "path difference at the centre of the dip's bottom"),
    "depth": ("1", "P_max - P_min of P(uncorrelated)"),
    "width": ("lambda_F", "full width at half depth"),
    "visibility": ("1", "depth / P_max"),
    "p_max": ("1", "reference level: the largest P(uncorrelated) over tau"),
    "p_min": ("1", "lowest P(uncorrelated) in the dip"),
    "tau_left": ("lambda_F", "left half-depth crossing"),
    "tau_right": ("lambda_F", "right half-depth crossing"),
    "found": ("1", "share of bootstrap resamples that found the dip"),
}


def dips_dataset(rows: list[dict], *, attrs: dict | None = None):
    """The dips of :func:`hom.analysis.dip_table` as an xarray Dataset on a ``dip`` axis (CF
    attributes; blocks without a dip left out), loadable without hom."""
    import xarray as xr

    rows = [r for r in rows if r.get("depth", 0) > 0]
    n = len(rows)
    data = {"point_name": ("dip", np.array([str(r["point"]) for r in rows], dtype=object),
                           {"long_name": "point the dip belongs to"})}
    if any("angle" in r for r in rows):
        data["angle"] = ("dip", np.array([r.get("angle", np.nan) for r in rows]),
                         {"units": "degree", "long_name": "crossing angle"})
    if any("noise" in r for r in rows):
        data["noise"] = ("dip", np.array([r.get("noise", np.nan) for r in rows]),
                         {"units": "1", "long_name": "noise strength eps [(1/k_F)^2/(T_F M_e)]"})
    for key, (units, long_name) in _FLOAT_COLUMNS.items():
        data[key] = ("dip", np.array([float(r.get(key, np.nan)) for r in rows]), {"units": units, "long_name": long_name})
        if key in MEASURES:
            data[f"{key}_error"] = ("dip", np.array([float(r.get(f"{key}_error", np.nan)) for r in rows]),
                                    {"units": units, "long_name": f"1-sigma bootstrap error of {key}"})
    data["open"] = ("dip", np.array([int(r["open"]) for r in rows], dtype=np.int8),
                    {"long_name": "a half-depth side runs off the tau grid", "flag_values": np.array([0, 1], np.int8),
                     "flag_meanings": "closed open"})
    share = np.array([[r.get("shares", {}).get(c, np.nan) for c in FILL_CLASSES] for r in rows]).reshape(n, -1)
    share_err = np.array([[r.get("share_errors", {}).get(c, np.nan) for c in FILL_CLASSES] for r in rows]).reshape(n, -1)
    data["share"] = (("dip", "fill_class"), share, {"units": "1", "long_name": "mean share of the missing probability"})
    data["share_error"] = (("dip", "fill_class"), share_err, {"units": "1", "long_name": "1-sigma bootstrap error of share"})
    main = np.array([int(np.nanargmax(s)) if np.isfinite(s).any() else -1 for s in share], dtype=np.int8)
    data["main_class"] = ("dip", main, {"long_name": "class with the largest share (-1: none)",
                                        "flag_values": np.arange(-1, len(FILL_CLASSES), dtype=np.int8),
                                        "flag_meanings": "none " + " ".join(FILL_CLASSES)})
    ds = xr.Dataset(data, coords={"dip": np.arange(n), "fill_class": list(FILL_CLASSES)})
    ds["dip"].attrs = {"long_name": "dip index"}
    ds["fill_class"].attrs = {"long_name": "bound outcome class"}
    ds.attrs = {"Conventions": "CF-1.8", "title": "HOM dips with bootstrap errors (hom.dips)",
                "bootstrap_resamples": BOOTSTRAP_RESAMPLES, "bootstrap_seed": BOOTSTRAP_SEED, **(attrs or {})}
    return ds


def write_dips(rows: list[dict], path, *, attrs: dict | None = None):
    """Write the dips to ``path``: netCDF (``.nc``) or CSV (``.csv``, one row per dip)."""
    from pathlib import Path

    path = Path(path)
    ds = dips_dataset(rows, attrs=attrs)
    if path.suffix == ".csv":
        table = ds.drop_dims("fill_class").to_dataframe()
        for c in FILL_CLASSES:
            table[f"share_{c}"] = ds.share.sel(fill_class=c).values
            table[f"share_{c}_error"] = ds.share_error.sel(fill_class=c).values
        table.to_csv(path)
    else:
        ds.to_netcdf(path, engine="netcdf4")
    return path
