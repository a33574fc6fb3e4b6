"""Publication figures (matplotlib), axes in lambda_F like the paper.

Each function takes datasets or arrays and returns the Figure; nothing here runs simulations.
"""

from __future__ import annotations

import math

import matplotlib.pyplot as plt
import numpy as np

from hom.cf import LAMBDA_F

from hom.analysis import (CLASSES, PROMENADE_TAIL, TAU_MAX_PAPER, classes_seen, comoving_offsets, dip_table,
                          probabilities, tail, unbinding_grid)
from hom.distinguish import DIP_FOLLOW, follow_dips, mismatch_points


#: Line styles of the paper's dip figure: promenading red, orbiting green, chasing blue.
CLASS_STYLE = {
    "promenade_symmetric": dict(color="tab:red", ls="-"),
    "promenade_asymmetric": dict(color="tab:red", ls="--"),
    "promenade_circular": dict(color="tab:red", ls="-."),
    "orbit_small": dict(color="tab:green", ls="-"),
    "orbit_large": dict(color="tab:green", ls="--"),
    "chase_circular": dict(color="tab:blue", ls="-"),
    "chase_straight": dict(color="tab:blue", ls="--"),
    "unresolved": dict(color="0.55", ls=":"),
}
#: One distinct colour per class, for figures coloured by the class that fills a dip.
CLASS_COLOUR = {"promenade_symmetric": "tab:red", "promenade_asymmetric": "tab:orange", "promenade_circular": "tab:pink",
                "orbit_small": "tab:green", "orbit_large": "tab:olive", "chase_circular": "tab:blue",
                "chase_straight": "tab:cyan", "unresolved": "0.55"}
FAMILY_MARKER = {"promenading": ("o", "tab:red"), "orbiting": ("+", "tab:green"), "chasing": ("x", "tab:blue")}
PRETTY = {c: c.replace("_", " ") for c in CLASSES}


def _diameter_bar(ax, d_hat: float, *, x0=None, y0=None):
    """The droplet diameter d_hat [lambda_F] as a horizontal black bar (the paper's scale bar)."""
    xlim, ylim = ax.get_xlim(), ax.get_ylim()
    x0 = xlim[0] + 0.05 * (xlim[1] - xlim[0]) if x0 is None else x0
    y0 = ylim[0] + 0.08 * (ylim[1] - ylim[0]) if y0 is None else y0
    ax.plot([x0, x0 + d_hat], [y0, y0], color="k", lw=3, solid_capstyle="butt")


def dip_figure(ds, *, ncols: int = 3, show_unresolved: bool = True):
    """P(class | tau) per point: uncorrelated thick black, classes in the paper's styles."""
    prob = probabilities(ds)
    n = ds.sizes["point"]
    ncols = min(ncols, n)
    nrows = int(math.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.2 * nrows), squeeze=False, sharey=True)
    tau = ds.tau.values
    for k in range(nrows * ncols):
        ax = axes.flat[k]
        if k >= n:
            ax.axis("off")
            continue
        _draw_dips(ax, prob.isel(point=k), tau, show_unresolved=show_unresolved)
        name = str(ds.point_name.values[k])
        ax.set_title(f"({chr(ord('a') + k)}) {name}: d̂={float(ds.d_hat[k]):.2f}, Γ={float(ds.gamma_ratio[k]):.2f}, "
                     f"β={float(ds.beta[k]):.2f}", fontsize=9)
        ax.set_ylim(-0.05, 1.05)
        ax.set_xlim(tau.min(), tau.max())
        if k % ncols == 0:
            ax.set_ylabel("probability")
        if k >= n - ncols:
            ax.set_xlabel("τ (λ_F)")
        if np.isfinite(float(ds.d_hat[k])):
            _diameter_bar(ax, float(ds.d_hat[k]), y0=0.5)
    _shared_legend(fig, axes, fontsize=8, bottom=0.08)
    return fig


def _draw_dips(ax, pk, tau, *, show_unresolved: bool = True):
    """P(class | tau) of one point (probabilities() selected at that point) into ``ax``."""
    unc = pk.sel(outcome_class="uncorrelated")
    ax.errorbar(tau, unc.probability, yerr=unc.error, color="k", lw=2.5, capsize=2, label="uncorrelated")
    for c, style in CLASS_STYLE.items():
        if c == "unresolved" and not show_unresolved:
            continue
        pc = pk.sel(outcome_class=c)
        if float(pc.probability.max()) <= 0:
            continue
        ax.errorbar(tau, pc.probability, yerr=pc.error, lw=1.3, capsize=1.5, label=PRETTY[c], **style)
    ax.set_ylim(-0.05, 1.05)


def calibration_score_figure(rows: list[dict], *, chosen: float | None = None, min_beta: float = 3.0):
    """The whole calibration map: each point's score (the paper's classes' mass in the paper's
    dip windows, 0 ... 1, with its standard error) against a_A, one line per drag C; candidates
    below ``min_beta`` hollow. rows: :func:`hom.calibration.score_table`."""
    letters = sorted({r["paper_point"] for r in rows})
    fig, axes = plt.subplots(2, int(math.ceil(len(letters) / 2)), figsize=(10.5, 5.2), sharex=True, sharey=True,
                             squeeze=False)
    for ax, letter in zip(axes.flat, letters):
        for drag, color in ((0.17, "goldenrod"), (0.33, "darkred")):
            pts = sorted((r["a_A"], r["score"], r["error"], r["beta"]) for r in rows
                         if r["paper_point"] == letter and abs(r["drag"] - drag) < 1e-9)
            if pts:
                a, score, err, beta = np.array(pts).T
                ax.errorbar(a, score, yerr=err, fmt="-", color=color, lw=1, capsize=2, label=f"C = {drag}")
                ok = beta >= min_beta
                ax.plot(a[ok], score[ok], "o", color=color, ms=4)
                ax.plot(a[~ok], score[~ok], "o", mfc="none", color=color, ms=4)
        if chosen is not None:
            ax.axvline(chosen, color="k", lw=0.8, ls="--")
        ax.set_title(f"point {letter}", fontsize=9)
        ax.set_ylim(-0.02, 1.02)
    for ax in axes[-1]:
        ax.set_xlabel("a_A")
    for ax in axes[:, 0]:
        ax.set_ylabel("score")
    _shared_legend(fig, axes)
    return fig


def candidate_dips_figure(ds, pairs: dict):
    """Small multiples: for each paper point, the chosen candidate's P(class | tau) beside the
    other C's. pairs: {letter: (chosen point index, other index or None)} in ``ds``."""
    prob = probabilities(ds)
    tau = ds.tau.values
    fig, axes = plt.subplots(len(pairs), 2, figsize=(8.4, 2.3 * len(pairs)), sharex=True, sharey=True,
                             squeeze=False)
    for row, (letter, (best, runner)) in enumerate(sorted(pairs.items())):
        for col, (k, what) in enumerate(((best, "chosen"), (runner, "other C"))):
            ax = axes[row, col]
            if k is None:
                ax.axis("off")
                continue
            _draw_dips(ax, prob.isel(point=k), tau)
            ax.set_title(f"{letter} {what}: C = {float(ds.drag[k]):g}, a_A = {float(ds.a_A[k]):.3g}", fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("τ (λ_F)")
    _shared_legend(fig, axes)
    return fig


def trajectory_figure(cases: dict, *, ncols: int = 4, d_hat: float | None = None):
    """One panel per class. cases: {class label: (x, y)} or {label: (x, y, d_hat)}, x and y
    [droplet, time] in 1/k_F; each panel gets the droplet diameter bar (its own d_hat or ``d_hat``)."""
    n = len(cases)
    ncols = min(ncols, n)
    nrows = int(math.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.0 * ncols, 3.0 * nrows), squeeze=False)
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.axis("off")
            continue
        label, case = list(cases.items())[k]
        x, y = case[0], case[1]
        bar = case[2] if len(case) > 2 else d_hat
        for j, color in zip(range(x.shape[0]), ("tab:blue", "tab:orange")):
            ax.plot(x[j] / LAMBDA_F, y[j] / LAMBDA_F, color=color, lw=1.0)
            ax.plot(x[j, -1] / LAMBDA_F, y[j, -1] / LAMBDA_F, "o", color=color, ms=3)
        if label.startswith("promenade") and x.shape[0] == 2:
            _promenade_inset(ax, x, y)
        ax.set_aspect("equal", adjustable="datalim")
        ax.set_title(f"({chr(ord('a') + k)}) {PRETTY.get(label, label)}", fontsize=9)
        ax.set_xlabel("x (λ_F)")
        ax.set_ylabel("y (λ_F)")
        if bar is not None:
            _diameter_bar(ax, bar)
    fig.tight_layout()
    return fig


def _promenade_inset(ax, x, y):
    """The centre-of-mass path, and an inset of the droplets in the frame that travels with the
    pair's straight line: mirror-image strokes for a symmetric promenade, loops for an asymmetric one."""
    cx, cy = x.mean(axis=0) / LAMBDA_F, y.mean(axis=0) / LAMBDA_F
    last = tail(x.shape[1], PROMENADE_TAIL)
    ax.plot(cx[last], cy[last], color="k", lw=0.8, ls="--", label="centre of mass")
    inset = ax.inset_axes([0.58, 0.04, 0.4, 0.4])
    along, across = comoving_offsets(x, y)
    for j, color in zip(range(2), ("tab:blue", "tab:orange")):
        inset.plot(along[j] / LAMBDA_F, across[j] / LAMBDA_F, color=color, lw=0.8)
    inset.set_aspect("equal", adjustable="datalim")
    inset.set_title("frame of travel (λ_F)", fontsize=6)
    inset.tick_params(labelsize=5)


def _edges(centres: np.ndarray) -> np.ndarray:
    """Cell edges around sorted cell centres (for pcolormesh)."""
    c = np.asarray(centres, dtype=float)
    if len(c) == 1:
        return np.array([c[0] * 0.9, c[0] * 1.1])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[2 * c[0] - mid[0]], mid, [2 * c[-1] - mid[-1]]])


def parameter_space_figure(curves: dict, *, sweeps=(), parallel=None, ax=None):
    """The beta-kappa plane: bath curves, beta = 2 and 3, class markers, unbinding region.

    sweeps: datasets whose points get the paper's markers (classes_seen); parallel: a parallel
    experiment dataset; where a majority of initially parallel walkers end uncorrelated is
    shaded grey, bounded by the contour of that fraction at 1/2 on the (kappa, beta) grid.
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.5, 4.8))
    else:
        fig = ax.figure
    styles = {0.6: "-", 0.7: "--", 0.8: "-.", 0.9: ":", 1.0: "-"}
    colors = {0.17: "gold", 0.33: "darkred"}
    if parallel is not None:
        prob = probabilities(parallel).probability.sel(outcome_class="uncorrelated").isel(tau=0).values
        kap, bet = parallel.kappa.values, parallel.beta.values
        ks, bs, grid = unbinding_grid(parallel)
        if len(ks) >= 3 and len(bs) >= 3:  # the boundary as a contour of the unbinding fraction
            ax.contourf(ks, bs, grid, levels=[0.5, 1.01], colors=["0.82"], zorder=0)
            ax.contour(ks, bs, grid, levels=[0.5], colors=["0.6"], linewidths=0.8, zorder=0)
        else:  # too few grid lines for a contour: the cells themselves
            ax.pcolormesh(_edges(ks), _edges(bs), np.ma.masked_where(~(grid > 0.5), grid), cmap="Greys", vmin=0,
                          vmax=4, shading="flat", zorder=0)
        ax.plot([], [], "s", color="0.82", ms=10, label="parallel walkers unbind (α̂ = 0)")
    for (c, d), (k, b, _) in curves.items():
        ax.plot(k, b, color=colors.get(c, "k"), ls=styles.get(d, "-"), lw=2.2 if d == 1.0 else 1.1,
                label=f"C = {c}, d = {d} mm")
    ax.axhline(2.0, color="k", lw=1)
    ax.axhline(3.0, color="k", lw=1, ls="--")
    for ds in sweeps:
        seen = classes_seen(ds)
        for k in range(ds.sizes["point"]):
            name = str(ds.point_name.values[k])
            kap, bet = float(ds.kappa[k]), float(ds.beta[k])
            fams = seen[name]["families"]
            if not fams:
                ax.plot(kap, bet, ".", color="k", ms=6)
            for f in fams:
                m, col = FAMILY_MARKER[f]
                ax.plot(kap, bet, m, color=col, ms=9, mfc="none", mew=1.6)
            if len(name) <= 2:  # label the paper's points A-F only
                ax.annotate(name, (kap, bet), textcoords="offset points", xytext=(5, 4), fontsize=9,
                            fontweight="bold")
    ax.set_xlabel("κ")
    ax.set_ylabel("β")
    ax.set_yscale("log")
    ax.set_xlim(0.0, 2.0)
    ax.set_ylim(1.5, 30.0)
    ax.legend(fontsize=6.5, ncol=2, loc="upper right")
    fig.tight_layout()
    return fig


def wavefield_figure(x, y, h, positions=None, *, ax=None, title: str | None = None):
    """h(x, y) [len(y), len(x)] on a grid in 1/k_F, drawn in lambda_F, droplets as dots."""
    if ax is None:
        fig, ax = plt.subplots(figsize=(5.0, 4.2))
    else:
        fig = ax.figure
    lim = float(np.max(np.abs(h))) or 1.0
    mesh = ax.pcolormesh(np.asarray(x) / LAMBDA_F, np.asarray(y) / LAMBDA_F, h, cmap="RdBu_r",
                         vmin=-lim, vmax=lim, shading="auto")
    fig.colorbar(mesh, ax=ax, label="h (model units)")
    if positions is not None:
        p = np.asarray(positions) / LAMBDA_F
        ax.plot(p[:, 0], p[:, 1], "ko", ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel("x (λ_F)")
    ax.set_ylabel("y (λ_F)")
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


def phase_figure(in_phase, out_of_phase, *, ncols: int = 3):
    """P(uncorrelated | tau) per point, in phase (solid) against out of phase (dashed), with
    the out-of-phase bound classes in the paper's colours. Points are matched by name."""
    names = [str(n) for n in in_phase.point_name.values]
    out_names = [str(n) for n in out_of_phase.point_name.values]
    p_in, p_out = probabilities(in_phase), probabilities(out_of_phase)
    n = len(names)
    ncols = min(ncols, n)
    nrows = int(math.ceil(n / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols, 3.0 * nrows), squeeze=False, sharey=True)
    tau = in_phase.tau.values
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.axis("off")
            continue
        a = p_in.isel(point=k).sel(outcome_class="uncorrelated")
        ax.errorbar(tau, a.probability, yerr=a.error, color="k", lw=2.2, capsize=2, label="uncorrelated, in phase")
        if names[k] in out_names:
            po = p_out.isel(point=out_names.index(names[k]))
            b = po.sel(outcome_class="uncorrelated")
            ax.errorbar(out_of_phase.tau.values, b.probability, yerr=b.error, color="k", lw=1.6, ls="--", capsize=2,
                        label="uncorrelated, out of phase")
            for c, style in CLASS_STYLE.items():
                pc = po.sel(outcome_class=c).probability
                if float(pc.max()) > 0:
                    ax.plot(out_of_phase.tau.values, pc, lw=1.0, alpha=0.8, label=f"{PRETTY[c]} (out of phase)", **style)
        ax.set_title(f"{names[k]}: β = {float(in_phase.beta[k]):.2f}", fontsize=9)
        ax.set_ylim(-0.05, 1.05)
        ax.set_xlabel("τ (λ_F)")
        if k % ncols == 0:
            ax.set_ylabel("probability")
    _shared_legend(fig, axes)
    return fig


def _shared_legend(fig, axes, *, fontsize: float = 7, bottom: float = 0.1):
    """One legend below all panels, each label once."""
    handles, labels = [], []
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            if lab not in labels:
                handles.append(h)
                labels.append(lab)
    fig.legend(handles, labels, loc="lower center", ncol=min(4, len(labels)), fontsize=fontsize, frameon=False)
    fig.tight_layout(rect=(0, bottom, 1, 1))


def angle_figure(ds, *, point: int = 0):
    """Dips against the crossing angle (a sweep with an angle axis): left, each dip's tau
    (marker area ~ depth, colour by the class that fills it most); right, its depth."""
    name = str(ds.point_name.values[point])
    rows = [r for r in dip_table(ds) if r["point"] == name and r["depth"] > 0]
    fig, (left, right) = plt.subplots(1, 2, figsize=(9.0, 3.6))
    for r in rows:
        cls = r["classes"][0] if r["classes"] else "unresolved"
        color = CLASS_COLOUR.get(cls, CLASS_COLOUR["unresolved"])
        left.scatter(r["angle"], r["tau"], s=200 * r["depth"], color=color, alpha=0.7, edgecolor="k", lw=0.5)
        right.plot(r["angle"], r["depth"], "o", color=color)
    for cls, colour in CLASS_COLOUR.items():
        if any((r["classes"] or ["unresolved"])[0] == cls for r in rows):
            left.scatter([], [], color=colour, label=PRETTY[cls])
    left.set_xlabel("angle between the paths (degrees)")
    left.set_ylabel("dip position τ (λ_F)")
    left.set_title(f"point {name}: dips (area ~ depth, colour: main class)", fontsize=9)
    left.legend(fontsize=7)
    right.set_xlabel("angle between the paths (degrees)")
    right.set_ylabel("dip depth")
    right.set_ylim(0, 1.05)
    right.set_title("depth of each dip", fontsize=9)
    fig.tight_layout()
    return fig


def distinguishability_figure(ds, letters=("C", "F"), *, out_of_phase=None):
    """Top: P(uncorrelated | tau) at each d2/d1 (darker: larger mismatch), one panel per paper
    point; bottom: each equal-pair dip's visibility against d2/d1 (:func:`hom.distinguish.follow_dips`),
    with the out-of-phase pair's visibility of the nearest dip beside it (open marker at the right)."""
    from matplotlib import cm

    fig, axes = plt.subplots(2, len(letters), figsize=(4.6 * len(letters), 6.4), squeeze=False)
    prob = probabilities(ds)
    tau = ds.tau.values
    for col, letter in enumerate(letters):
        top, bottom = axes[0, col], axes[1, col]
        points = mismatch_points(ds, letter)
        colours = cm.viridis(np.linspace(0.0, 0.85, len(points)))
        for (ratio, k), colour in zip(points, colours):
            p = prob.isel(point=k).probability.sel(outcome_class="uncorrelated")
            top.plot(tau, p, "-", color=colour, lw=2.2 if ratio == 1.0 else 1.2, label=f"d2/d1 = {ratio:g}")
        top.set_ylim(-0.05, 1.05)
        top.set_title(f"point {letter}: P(uncorrelated)", fontsize=9)
        top.set_xlabel("τ (λ_F)")
        rows = follow_dips(ds, letter)
        ratios = sorted({r["ratio"] for r in rows})
        for dip in sorted({r["dip"] for r in rows}):
            sel = [r for r in rows if r["dip"] == dip]
            line, = bottom.plot([r["ratio"] for r in sel], [r["visibility"] for r in sel], "o-", ms=4,
                                label=f"dip at τ = {dip:.2f}")
            if out_of_phase is not None and letter in [str(n) for n in out_of_phase.point_name.values]:
                k = [str(n) for n in out_of_phase.point_name.values].index(letter)
                d = [x for x in dip_table(out_of_phase.isel(point=[k])) if x["depth"] > 0]
                near = min(d, key=lambda x: abs(x["tau"] - dip)) if d else None
                vis = near["visibility"] if near and abs(near["tau"] - dip) <= DIP_FOLLOW else 0.0
                bottom.plot([max(ratios) * 1.04], [vis], "o", mfc="none", color=line.get_color())
        bottom.axhline(0.5, color="0.6", lw=0.8, ls=":")
        bottom.set_ylim(-0.05, 1.05)
        bottom.set_xlabel("d2/d1 (open markers at the right: out of phase, equal droplets)")
        bottom.set_ylabel("visibility")
        bottom.legend(fontsize=7)
        top.legend(fontsize=6)
    fig.tight_layout()
    return fig


__all__ = ["dip_figure", "trajectory_figure", "parameter_space_figure", "wavefield_figure",
           "phase_figure", "angle_figure", "calibration_score_figure", "candidate_dips_figure",
           "distinguishability_figure"]
