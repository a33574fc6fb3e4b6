"""The figures of a noisy bath (hom.noise): each noise-free dip's visibility against eps, measured
with its interval and as the path-difference jitter predicts it, and the bound families'
survival when the noise starts at the encounter. Draws only; the numbers come from hom.noise."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import xarray as xr


def _log_axis(eps: np.ndarray) -> np.ndarray:
    """eps with eps = 0 drawn a third of a decade left of the smallest nonzero strength."""
    eps = np.asarray(eps, float)
    return np.where(eps > 0, eps, eps[eps > 0].min() / 3.0)


def noise_figure(followed: xr.Dataset, predicted: np.ndarray | None = None):
    """Visibility of each noise-free dip against eps (log axis; eps = 0 at the left edge), one
    panel per point, with 68 % intervals, the halving strength marked, the classical bound 0.5,
    and (``predicted`` [dip, noise]) the jitter's prediction as a line."""
    points = list(dict.fromkeys(str(p) for p in followed.point_name.values))
    shown = _log_axis(followed.noise.values)
    fig, axes = plt.subplots(1, max(1, len(points)), figsize=(4.4 * max(1, len(points)), 3.6), squeeze=False,
                             sharey=True)
    if not points:
        axes[0, 0].text(0.5, 0.5, "no dip without noise", ha="center", va="center", transform=axes[0, 0].transAxes)
    for ax, name in zip(axes[0], points):
        for d in np.flatnonzero(followed.point_name.values == name):
            v = followed.visibility.values[d]
            err = np.abs(np.stack([v - followed.visibility_low.values[d], followed.visibility_high.values[d] - v]))
            line = ax.errorbar(shown, v, yerr=err, marker="o", ms=3, capsize=2, lw=0, elinewidth=1,
                               label=f"τ₀ = {float(followed.tau[d]):.2f}: {followed.classes.values[d]}")
            colour = line[0].get_color()
            if predicted is not None:
                ax.plot(shown, predicted[d], color=colour, lw=1.2, ls="-")
            half = float(followed.halving_noise[d])
            if np.isfinite(half):
                ax.axvline(half, color=colour, lw=0.8, ls=":")
        ax.axhline(0.5, color="k", lw=0.6, ls="--")
        ax.set_xscale("log")
        ax.set_xlabel("noise ε ((1/k_F)²/(T_F M_e); left edge: ε = 0)")
        ax.set_title(f"point {name}" + ("  (points: measured; lines: jitter prediction)" if predicted is not None
                                        else ""), fontsize=8.5)
        ax.set_ylim(-0.05, 1.05)
        ax.legend(fontsize=6.5, loc="lower left")
    axes[0, 0].set_ylabel("visibility at the noise-free dip")
    fig.tight_layout()
    return fig


#: Each family's colour (the paper's: promenading red, orbiting green, chasing blue), bound black.
FAMILY_COLOUR = {"promenading": "tab:red", "orbiting": "tab:green", "chasing": "tab:blue", "bound": "k"}


def survival_figure(survival: xr.Dataset):
    """Noise from the encounter: the share of runs ending bound (each family and all) against eps,
    one panel per point and dip tau, with Wilson 1-sigma bars."""
    points = list(survival.point.values)
    taus = survival.tau.values
    fig, axes = plt.subplots(len(points), len(taus), figsize=(3.2 * len(taus), 2.6 * len(points)), squeeze=False,
                             sharex=True, sharey=True)
    shown = _log_axis(survival.noise.values)
    for r, name in enumerate(points):
        for c, tau in enumerate(taus):
            ax = axes[r, c]
            for family in survival.family.values:
                s = survival.sel(point=name, tau=tau, family=family)
                if float(s.share.max()) <= 0:
                    continue
                bound = family == "bound"
                ax.errorbar(shown, s.share.values, yerr=s.share_error.values, marker="o", ms=2.5, capsize=1.5,
                            lw=2.4 if bound else 1.2, ls="--" if bound else "-", color=FAMILY_COLOUR.get(str(family)),
                            label=str(family), zorder=1 if bound else 2)
            ax.set_xscale("log")
            ax.set_ylim(-0.05, 1.05)
            ax.set_title(f"{name}, τ = {tau:.2f}", fontsize=8)
            if c == 0:
                ax.set_ylabel("share of runs")
            if r == len(points) - 1:
                ax.set_xlabel("ε (noise from the encounter)")
    for family, colour in FAMILY_COLOUR.items():
        axes[0, -1].plot([], [], color=colour, ls="--" if family == "bound" else "-", label=family)
    handles, labels = axes[0, -1].get_legend_handles_labels()
    unique = dict(zip(labels, handles))
    axes[0, -1].legend([unique[f] for f in FAMILY_COLOUR], list(FAMILY_COLOUR), fontsize=6, loc="upper right")
    fig.tight_layout()
    return fig
