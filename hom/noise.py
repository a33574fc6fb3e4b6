"""Dips in a noisy bath (preset ``noise``): each noise-free dip of a point followed across the
noise strengths eps, its visibility with a bootstrap error, and the eps that halves it; and the
figure of visibility against eps. Nothing here runs simulations.

A dip is followed at the tau where it sits without noise, tau_0 (:mod:`hom.dips`): at each eps
its visibility is (P_max - P(tau_0)) / P_max, P = P(uncorrelated | tau) and P_max its largest
value over tau at that eps. This is the dip's own visibility at eps = 0 and stays defined when
noise fills the dip in (it falls towards 0, not to "no dip"). Errors: realisations resampled at
each tau (seeded), as for the dips. The halving strength is where the visibility first falls
below half its noise-free value, interpolated linearly in log eps between the two strengths
around the crossing (NaN if it never does on the grid, or does already at the smallest nonzero
strength, below which the grid cannot place it).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr

from hom.analysis import dip_table
from hom.classify import Outcome
from hom.dips import BOOTSTRAP_RESAMPLES, BOOTSTRAP_SEED, class_fraction


def _visibility(codes: np.ndarray, k_tau: int) -> float:
    """(P_max - P(tau_k)) / P_max of P(uncorrelated) from codes [tau, realisation]."""
    p = class_fraction(codes, Outcome.UNCORRELATED.value)
    p_max = float(p.max())
    return (p_max - float(p[k_tau])) / p_max if p_max > 0 else np.nan


def followed_dips(ds: xr.Dataset, *, resamples: int = BOOTSTRAP_RESAMPLES, seed: int = BOOTSTRAP_SEED) -> xr.Dataset:
    """Every noise-free dip of every point of a sweep with a noise axis, followed across eps:
    ``visibility`` and ``visibility_error`` [dip, noise], ``tau`` (tau_0), ``point_name`` and
    ``classes`` (what fills it without noise) [dip], and ``halving_noise`` [dip]."""
    if "noise" not in ds.dims or float(ds.noise.values[0]) != 0.0:
        raise ValueError("followed_dips needs a sweep whose noise axis starts at 0")
    quiet = ds.isel(noise=0)
    rows = [r for r in dip_table(quiet, resamples=0) if r["depth"] > 0]
    codes = ds.outcome.transpose("point", "noise", "tau", "realisation").values
    names = [str(n) for n in ds.point_name.values]
    eps = ds.noise.values.astype(float)
    vis = np.full((len(rows), eps.size), np.nan)
    err = np.full_like(vis, np.nan)
    rng = np.random.default_rng(seed)
    for d, row in enumerate(rows):
        k = names.index(row["point"])
        t = int(np.argmin(np.abs(ds.tau.values - row["tau"])))
        for e in range(eps.size):
            block = codes[k, e]
            vis[d, e] = _visibility(block, t)
            if resamples:
                n_tau, n_real = block.shape
                draws = [_visibility(block[np.arange(n_tau)[:, None], rng.integers(0, n_real, (n_tau, n_real))], t)
                         for _ in range(resamples)]
                err[d, e] = float(np.nanstd(draws, ddof=1))
    out = xr.Dataset(
        {"visibility": (("dip", "noise"), vis, {"units": "1", "long_name": "visibility at the noise-free dip's tau"}),
         "visibility_error": (("dip", "noise"), err, {"units": "1", "long_name": "1-sigma bootstrap error"}),
         "tau": ("dip", np.array([r["tau"] for r in rows]), {"units": "lambda_F", "long_name": "dip position at eps = 0"}),
         "point_name": ("dip", np.array([r["point"] for r in rows], dtype=object), {"long_name": "point"}),
         "classes": ("dip", np.array([", ".join(r["classes"]) or "-" for r in rows], dtype=object),
                     {"long_name": "classes filling the dip at eps = 0"}),
         "memory": ("dip", np.array([float(ds.memory.values[names.index(r["point"])]) for r in rows]),
                    {"units": "1", "long_name": "memory M_e of the point"})},
        coords={"noise": ("noise", eps, dict(ds.noise.attrs)), "dip": np.arange(len(rows))},
    )
    out["halving_noise"] = ("dip", np.array([halving(eps, vis[d]) for d in range(len(rows))]),
                            {"units": "1", "long_name": "eps at which the visibility halves [(1/k_F)^2/(T_F M_e)]"})
    return out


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


def noise_figure(followed: xr.Dataset):
    """Visibility of each noise-free dip against eps (log axis; eps = 0 drawn at the left edge),
    one panel per point, with 1-sigma errors, the halving strength marked, and the classical
    bound 0.5."""
    points = list(dict.fromkeys(str(p) for p in followed.point_name.values))
    eps = followed.noise.values
    shown = np.where(eps > 0, eps, eps[eps > 0].min() / 3.0)
    fig, axes = plt.subplots(1, max(1, len(points)), figsize=(4.4 * max(1, len(points)), 3.4), squeeze=False,
                             sharey=True)
    if not points:
        axes[0, 0].text(0.5, 0.5, "no dip without noise", ha="center", va="center", transform=axes[0, 0].transAxes)
    for ax, name in zip(axes[0], points):
        for d in np.flatnonzero(followed.point_name.values == name):
            line = ax.errorbar(shown, followed.visibility.values[d], yerr=followed.visibility_error.values[d],
                               marker="o", ms=3, capsize=2, lw=1.2,
                               label=f"τ₀ = {float(followed.tau[d]):.2f}: {followed.classes.values[d]}")
            half = float(followed.halving_noise[d])
            if np.isfinite(half):
                ax.axvline(half, color=line[0].get_color(), lw=0.8, ls=":")
        ax.axhline(0.5, color="k", lw=0.6, ls="--")
        ax.set_xscale("log")
        ax.set_xlabel("noise ε ((1/k_F)²/(T_F M_e); left edge: ε = 0)")
        ax.set_title(f"point {name}", fontsize=9)
        ax.set_ylim(-0.05, 1.05)
        ax.legend(fontsize=6.5, loc="lower left")
    axes[0, 0].set_ylim(-0.05, 1.05)
    axes[0, 0].set_ylabel("visibility at the noise-free dip")
    fig.tight_layout()
    return fig
