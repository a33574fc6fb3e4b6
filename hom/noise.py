"""Dips in a noisy bath (presets ``noise``, ``noise_fine``, ``noise_bound``): each noise-free dip
of a point followed across the noise strengths eps, its visibility with a bootstrap interval over
realisations and the eps that halves it; the visibility predicted, with no free parameter, from
the noise-free curve and the path-difference jitter of lone walkers (hom.jitter); and how bound
pairs survive noise switched on at the encounter. Nothing here runs simulations.

A dip is followed at the tau where it sits without noise, tau_0 (the calibrated dips of
:mod:`hom.dips`): at each eps its visibility is (P_max - P(tau_0)) / P_max, P = P(uncorrelated |
tau) and P_max its largest value over tau at that eps. This is the dip's own visibility at eps =
0 and stays defined when noise fills the dip in. Intervals: whole realisations resampled
(seeded), the 16th and 84th percentiles (a 68 % interval). The halving strength is where the
visibility first falls below half its noise-free value, interpolated linearly in log eps between
the two strengths around the crossing ("not halved in range" if it never does on the grid or
does already at the smallest nonzero strength, below which the grid cannot place it; NaN in the
dataset).

Under noise the classifier settles a pair promenading in both halves of its window with the
whole window's label (hom.classify rule 4), which falls on the asymmetric side; so the noise
tables report promenading as one family (PROMENADING), never split into its modes.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from hom.analysis import FAMILIES, dip_table
from hom.classify import Outcome
from hom.dips import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, class_fraction, wilson_half_width

#: Percentiles of the bootstrap interval (a 68 % interval).
INTERVAL = (16.0, 84.0)
NOT_HALVED = "not halved in range"


def _visibility(codes: np.ndarray, k_tau: int) -> float:
    """(P_max - P(tau_k)) / P_max of P(uncorrelated) from codes [tau, realisation]."""
    p = class_fraction(codes, Outcome.UNCORRELATED.value)
    p_max = float(np.nanmax(p))
    return (p_max - float(p[k_tau])) / p_max if p_max > 0 else np.nan


def followed_dips(ds: xr.Dataset, *, resamples: int = BOOTSTRAP_RESAMPLES, seed: int = BOOTSTRAP_SEED) -> xr.Dataset:
    """Every noise-free dip of every point of a sweep with a noise axis, followed across eps:
    ``visibility`` [dip, noise] with its 68 % bootstrap interval ``visibility_low`` /
    ``visibility_high``, ``tau`` (tau_0), ``point_name`` and ``classes`` (what fills it without
    noise) [dip], ``halving_noise`` [dip] with its interval, and the realisations per tau."""
    if "noise" not in ds.dims or float(ds.noise.values[0]) != 0.0:
        raise ValueError("followed_dips needs a sweep whose noise axis starts at 0")
    quiet = ds.isel(noise=0)
    rows = [r for r in dip_table(quiet, resamples=0) if r["depth"] > 0]
    codes = ds.outcome.transpose("point", "noise", "tau", "realisation").values
    names = [str(n) for n in ds.point_name.values]
    eps = ds.noise.values.astype(float)
    n_real = codes.shape[-1]
    vis = np.full((len(rows), eps.size), np.nan)
    draws = np.full((len(rows), eps.size, resamples), np.nan)
    picks = np.random.default_rng(seed).integers(0, n_real, size=(resamples, n_real))
    for d, row in enumerate(rows):
        k = names.index(row["point"])
        t = int(np.argmin(np.abs(ds.tau.values - row["tau"])))
        for e in range(eps.size):
            block = codes[k, e]
            vis[d, e] = _visibility(block, t)
            for m in range(resamples):  # the same realisations at every tau and eps
                draws[d, e, m] = _visibility(block[:, picks[m]], t)
    low, high = (np.nanpercentile(draws, q, axis=-1) if resamples else np.full_like(vis, np.nan) for q in INTERVAL)
    half = np.array([halving(eps, vis[d]) for d in range(len(rows))])
    half_draws = np.array([[halving(eps, draws[d, :, m]) for m in range(resamples)] for d in range(len(rows))])
    half_draws = half_draws.reshape(len(rows), resamples)
    half_low, half_high = (np.array([_finite_percentile(h, q) for h in half_draws]) for q in INTERVAL)
    unit = {"units": "1"}
    out = xr.Dataset(
        {"visibility": (("dip", "noise"), vis, {**unit, "long_name": "visibility at the noise-free dip's tau"}),
         "visibility_low": (("dip", "noise"), low, {**unit, "long_name": "16th percentile over realisation resamples"}),
         "visibility_high": (("dip", "noise"), high, {**unit, "long_name": "84th percentile over realisation resamples"}),
         "tau": ("dip", np.array([r["tau"] for r in rows]), {"units": "lambda_F", "long_name": "dip position at eps = 0"}),
         "point_name": ("dip", np.array([r["point"] for r in rows], dtype=object), {"long_name": "point"}),
         "classes": ("dip", np.array([", ".join(r["classes"]) or "-" for r in rows], dtype=object),
                     {"long_name": "classes filling the dip at eps = 0"}),
         "memory": ("dip", np.array([float(ds.memory.values[names.index(r["point"])]) for r in rows]),
                    {**unit, "long_name": "memory M_e of the point"}),
         "halving_noise": ("dip", half, {**unit, "long_name": "eps at which the visibility halves "
                                                              "[(1/k_F)^2/(T_F M_e)] (NaN: not halved in range)"}),
         "halving_low": ("dip", half_low, {**unit, "long_name": "16th percentile of the halving eps over resamples "
                                                                "that halve in range"}),
         "halving_high": ("dip", half_high, {**unit, "long_name": "84th percentile of the halving eps"}),
         "halved_share": ("dip", np.mean(np.isfinite(half_draws), axis=-1) if resamples else np.full(len(rows), np.nan),
                          {**unit, "long_name": "share of resamples that halve in range"})},
        coords={"noise": ("noise", eps, dict(ds.noise.attrs)), "dip": np.arange(len(rows))},
        attrs={"realisations": n_real, "resamples": resamples},
    )
    return out


def _finite_percentile(values, q):
    values = np.asarray(values, float)
    values = values[np.isfinite(values)]
    return float(np.percentile(values, q)) if values.size else np.nan


def halving(eps: np.ndarray, visibility: np.ndarray) -> float:
    """The first eps where ``visibility`` falls below half its value at eps[0] = 0, linear in
    log eps between the grid strengths around it; NaN if it never does, or if it does already at
    eps[1] (then it halves somewhere in (0, eps[1]])."""
    target = 0.5 * visibility[0]
    for k in range(1, eps.size):
        if visibility[k] < target:
            if k == 1:
                return float("nan")  # halved below the smallest nonzero strength: not located
            a, b = np.log(eps[k - 1]), np.log(eps[k])
            va, vb = visibility[k - 1], visibility[k]
            return float(np.exp(a + (target - va) * (b - a) / (vb - va)))
    return float("nan")


def halving_text(value: float, low: float = np.nan, high: float = np.nan) -> str:
    """A halving strength for a table: with its interval, or NOT_HALVED."""
    if not np.isfinite(value):
        return NOT_HALVED
    interval = f" [{low:.2g}, {high:.2g}]" if np.isfinite(low) and np.isfinite(high) else ""
    return f"{value:.2g}{interval}"


def uncorrelated_curve(ds: xr.Dataset, point: str) -> tuple[np.ndarray, np.ndarray]:
    """(tau [lambda_F], P(uncorrelated | tau)) of one point of a noise-free sweep."""
    codes = ds.outcome.sel(point=ds.point_name == point).isel(point=0).transpose("tau", "realisation").values
    return ds.tau.values.astype(float), class_fraction(codes, Outcome.UNCORRELATED.value)


def jittered(tau_fine: np.ndarray, p_fine: np.ndarray, at: np.ndarray, delta: np.ndarray) -> np.ndarray:
    """P(tau) smeared by a path-difference jitter: the mean over the jitter's samples ``delta``
    [lambda_F] of P(abs(tau + delta)) (P(tau) = P(-tau) for these pairs), linear between the fine
    grid's points and constant beyond its end."""
    shifted = np.abs(np.asarray(at, float)[:, None] + np.asarray(delta, float)[None, :])
    return np.interp(shifted, tau_fine, p_fine).mean(axis=1)


def predicted_visibility(followed: xr.Dataset, fine: xr.Dataset, jitter: xr.Dataset, tau_grid: np.ndarray,
                         *, r1: float) -> np.ndarray:
    """[dip, noise] visibility of each followed dip predicted from the noise-free curve of
    ``fine`` (a fine tau grid) smeared by the lone-walker jitter at launch distance r1 and each
    eps, read on the noisy sweep's tau grid as there: no free parameter."""
    out = np.full(followed.visibility.shape, np.nan)
    for d in range(followed.sizes["dip"]):
        name = str(followed.point_name.values[d])
        tau_fine, p_fine = uncorrelated_curve(fine, name)
        t0 = int(np.argmin(np.abs(tau_grid - float(followed.tau[d]))))
        for e, eps in enumerate(followed.noise.values):
            if eps == 0.0:
                delta = np.zeros(1)
            else:
                delta = jitter.delta_tau.sel(point=name, r1=r1).sel(noise=eps, method="nearest").values
            p = jittered(tau_fine, p_fine, tau_grid, delta)
            out[d, e] = (p.max() - p[t0]) / p.max() if p.max() > 0 else np.nan
    return out


def jitter_spread(jitter: xr.Dataset) -> xr.DataArray:
    """sigma_tau [point, noise, r1] (lambda_F): the jitter's standard deviation."""
    return jitter.delta_tau.std("pair", ddof=1)


def scaling_exponents(jitter: xr.Dataset) -> dict:
    """{point: (exponent of sigma_tau in eps at the middle r1, exponent in r1 at the middle eps)},
    least-squares slopes in log-log."""
    sigma = jitter_spread(jitter)
    out = {}
    for name in jitter.point.values:
        s = sigma.sel(point=name)
        mid_r = s.r1.values[len(s.r1) // 2]
        mid_e = s.noise.values[len(s.noise) // 2]
        in_eps = np.polyfit(np.log(s.noise.values), np.log(s.sel(r1=mid_r).values), 1)[0]
        in_r1 = np.polyfit(np.log(s.r1.values), np.log(s.sel(noise=mid_e).values), 1)[0]
        out[str(name)] = (float(in_eps), float(in_r1))
    return out


def family_counts(codes: np.ndarray) -> dict[str, np.ndarray]:
    """{family: runs in it} over the last axis of outcome codes, promenading one family."""
    out = {}
    for family, members in FAMILIES.items():
        values = [Outcome[m.upper()].value for m in members]
        out[family] = np.isin(codes, values).sum(axis=-1)
    return out


def bound_survival(ds: xr.Dataset) -> xr.Dataset:
    """Noise from the encounter (preset noise_bound): per point, tau and eps, the share of runs
    ending in each bound family (promenading, orbiting, chasing) and bound at all, with Wilson
    1-sigma half-widths, and ``survival``: the bound share over its noise-free value."""
    codes = ds.outcome.transpose("point", "noise", "tau", "realisation").values
    n = (codes >= 0).sum(axis=-1)
    counts = family_counts(codes)
    counts["bound"] = sum(counts.values())
    families = list(counts)
    k = np.stack([counts[f] for f in families], axis=-1)  # [point, noise, tau, family]
    with np.errstate(invalid="ignore", divide="ignore"):
        share = k / n[..., None]
        err = wilson_half_width(k, n[..., None])
        survival = share / share[:, :1]
    dims = ("point", "noise", "tau", "family")
    unit = {"units": "1"}
    return xr.Dataset(
        {"share": (dims, share, {**unit, "long_name": "share of runs ending bound in the family"}),
         "share_error": (dims, err, {**unit, "long_name": "Wilson 1-sigma half-width of share"}),
         "survival": (dims, survival, {**unit, "long_name": "share over its noise-free value"}),
         "n": (("point", "noise", "tau"), n, {**unit, "long_name": "classified runs"})},
        coords={"point": [str(p) for p in ds.point_name.values], "noise": ds.noise.values.astype(float),
                "tau": ds.tau.values.astype(float), "family": families},
    )


def noise_table(followed: xr.Dataset) -> list[str]:
    """One compact block per point: each followed dip's visibility against eps with its 68 %
    interval, and its halving strength (what ``hom summary`` prints for a noise axis)."""
    lines = []
    for name in dict.fromkeys(str(p) for p in followed.point_name.values):
        lines.append(f"point {name}: visibility of each noise-free dip against eps (68 % interval over "
                     f"{followed.attrs.get('realisations', '?')} realisations)")
        lines.append("  " + f"{'eps':>8s} " + " ".join(f"{'tau ' + format(float(followed.tau[d]), '.2f'):>17s}"
                                                       for d in np.flatnonzero(followed.point_name.values == name)))
        for e, eps in enumerate(followed.noise.values):
            cells = []
            for d in np.flatnonzero(followed.point_name.values == name):
                v, lo, hi = (float(followed[k].values[d, e]) for k in ("visibility", "visibility_low", "visibility_high"))
                cells.append(f"{v:5.2f} [{lo:4.2f}, {hi:4.2f}]" if np.isfinite(lo) else f"{v:5.2f}")
            lines.append("  " + f"{eps:8.1e} " + " ".join(f"{c:>17s}" for c in cells))
        for d in np.flatnonzero(followed.point_name.values == name):
            lines.append(f"  tau {float(followed.tau[d]):.2f} ({followed.classes.values[d]}): halved at eps "
                         + halving_text(float(followed.halving_noise[d]), float(followed.halving_low[d]),
                                        float(followed.halving_high[d])))
    return lines
