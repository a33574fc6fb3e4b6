"""The dip map of the bath's parameter plane (preset ``dip_map``): per point, the number of HOM
dips, the visibility of the deepest one (with its error) and the family of classes that fills
it, and the paper's own statistic, the families above 20 % at some tau (its parameter-space
markers, :func:`hom.analysis.classes_seen`); and the figures that draw them over (diameter, Gamma/Gamma_F) and over the
paper's (kappa, beta) axes, one panel per drag C, with the paper's points A-F marked.

The table comes from :func:`hom.analysis.dip_table` (so from :mod:`hom.dips`); nothing here
runs simulations.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.ticker import NullFormatter, ScalarFormatter
import numpy as np
import xarray as xr

from hom.analysis import FAMILIES, classes_seen, dip_table

#: Family codes of ``deepest_family`` (0: no dip).
FAMILY_CODES = ("none", "promenading", "orbiting", "chasing", "other")
FAMILY_COLOUR = {"none": "0.85", "promenading": "tab:red", "orbiting": "tab:green", "chasing": "tab:blue",
                 "other": "0.45"}
PAPER_LETTERS = ("A", "B", "C", "D", "E", "F")
#: Bits of ``families_seen``: the families the paper marks (one bit each; 0: uncorrelated only).
SEEN_BITS = {family: 1 << k for k, family in enumerate(FAMILIES)}


def family_of(classes: list[str]) -> str:
    """The family (promenading, orbiting, chasing) of a dip's main filling class; 'other' when
    no bound class holds a fifth of it."""
    if not classes:
        return "other"
    for family, members in FAMILIES.items():
        if classes[0] in members:
            return family
    return "other"


def map_table(ds: xr.Dataset, rows: list[dict] | None = None) -> xr.Dataset:
    """Per point of a dip-map sweep: n_dips, deepest_visibility (and _error), deepest_tau,
    deepest_family (a code of FAMILY_CODES), families_seen (the paper's markers, bits of
    SEEN_BITS) beside the point's drag, diameter, Gamma, kappa, beta. rows: a
    :func:`hom.analysis.dip_table` of ``ds`` (computed if not given)."""
    rows = dip_table(ds) if rows is None else rows
    names = [str(n) for n in ds.point_name.values]
    n = len(names)
    n_dips = np.zeros(n, dtype=np.int16)
    vis, vis_err, tau = np.zeros(n), np.full(n, np.nan), np.full(n, np.nan)
    family = np.zeros(n, dtype=np.int8)
    for r in rows:
        if r.get("depth", 0) <= 0:
            continue
        k = names.index(str(r["point"]))
        n_dips[k] += 1
        if r["visibility"] > vis[k]:
            vis[k], vis_err[k], tau[k] = r["visibility"], r.get("visibility_error", np.nan), r["tau"]
            family[k] = FAMILY_CODES.index(family_of(r["classes"]))
    seen = classes_seen(ds)
    bits = np.array([sum(SEEN_BITS[f] for f in seen[name]["families"]) for name in names], dtype=np.int8)
    out = xr.Dataset(
        {"n_dips": ("point", n_dips, {"units": "1", "long_name": "number of dips"}),
         "families_seen": ("point", bits, {"long_name": "families above 20 % at some tau (the paper's markers)",
                                           "flag_masks": np.array(list(SEEN_BITS.values()), dtype=np.int8),
                                           "flag_meanings": " ".join(SEEN_BITS)}),
         "deepest_visibility": ("point", vis, {"units": "1", "long_name": "visibility of the most visible dip"}),
         "deepest_visibility_error": ("point", vis_err, {"units": "1", "long_name": "its 1-sigma error"}),
         "deepest_tau": ("point", tau, {"units": "lambda_F", "long_name": "position of the most visible dip"}),
         "deepest_family": ("point", family, {"long_name": "family filling the most visible dip",
                                              "flag_values": np.arange(len(FAMILY_CODES), dtype=np.int8),
                                              "flag_meanings": " ".join(FAMILY_CODES)})},
        coords={"point": names, **{c: ("point", ds[c].values) for c in
                                   ("drag", "diameter_mm", "gamma_ratio", "kappa", "beta") if c in ds.coords}},
    )
    return out


def _mark_paper_points(ax, table, x, y, drag):
    for letter in PAPER_LETTERS:
        if letter in table.point.values:
            pt = table.sel(point=letter)
            if abs(float(pt.drag) - drag) < 1e-9:
                ax.plot(float(pt[x]), float(pt[y]), "k*", ms=11, mfc="none", mew=1.2)
                ax.annotate(letter, (float(pt[x]), float(pt[y])), textcoords="offset points", xytext=(5, 4),
                            fontsize=9, fontweight="bold")


def dip_map_figure(table: xr.Dataset, *, axes: str = "bath"):
    """Rows: one per drag C; columns: the deepest dip's visibility, the number of dips, the family
    filling the deepest dip. axes="bath": over (diameter [mm], Gamma/Gamma_F); "beta_kappa": over
    the paper's (kappa, beta) plane, beta on a log axis, to lay over its parameter-space figure."""
    x, y = ("diameter_mm", "gamma_ratio") if axes == "bath" else ("kappa", "beta")
    drags = sorted({float(c) for c in table.drag.values})
    fig, grid = plt.subplots(len(drags), 3, figsize=(13.6, 3.6 * len(drags)), squeeze=False)
    for row, drag in enumerate(drags):
        on = np.isclose(table.drag.values, drag)
        sub = table.isel(point=np.flatnonzero(on))
        xs, ys = sub[x].values, sub[y].values
        ax = grid[row, 0]
        art = ax.scatter(xs, ys, c=sub.deepest_visibility.values, cmap="viridis", vmin=0, vmax=1, s=40, marker="s")
        fig.colorbar(art, ax=ax, label="visibility of the deepest dip")
        ax = grid[row, 1]
        art = ax.scatter(xs, ys, c=sub.n_dips.values, cmap="magma_r", vmin=0, vmax=max(3, int(table.n_dips.max())),
                         s=40, marker="s")
        fig.colorbar(art, ax=ax, label="number of dips")
        ax = grid[row, 2]
        colours = [FAMILY_COLOUR[FAMILY_CODES[int(f)]] for f in sub.deepest_family.values]
        ax.scatter(xs, ys, c=colours, s=40, marker="s")
        for name, colour in FAMILY_COLOUR.items():
            ax.scatter([], [], c=colour, marker="s", label=name)
        ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.02, 0.5), frameon=False)  # off the points
        for col, what in enumerate(("visibility", "dips", "family of the deepest dip")):
            ax = grid[row, col]
            _mark_paper_points(ax, table, x, y, drag)
            ax.set_title(f"C = {drag:g}: {what}", fontsize=9)
            ax.set_xlabel("d (mm)" if axes == "bath" else "κ")
            ax.set_ylabel("Γ/Γ_F" if axes == "bath" else "β")
            if axes != "bath":
                ax.set_yscale("log")
                ax.yaxis.set_major_formatter(ScalarFormatter())
                ax.yaxis.set_minor_formatter(NullFormatter())
                ax.axhline(3.0, color="k", lw=0.8, ls="--")
                ax.axhline(20.0, color="k", lw=0.8, ls=":")
    fig.tight_layout()
    return fig


def seen_families(table: xr.Dataset) -> list[list[str]]:
    """Per point of a map table, the families above 20 % at some tau (the paper's markers)."""
    return [[f for f, bit in SEEN_BITS.items() if int(b) & bit] for b in table.families_seen.values]


def seen_counts(table: xr.Dataset) -> dict:
    """How many points of a map table have each family above 20 % at some tau, and how many none."""
    seen = seen_families(table)
    out = {f: sum(f in s for s in seen) for f in SEEN_BITS}
    out["none"] = sum(not s for s in seen)
    return out


def where_dips_live(table: xr.Dataset) -> dict:
    """Numbers for the text: per drag, points, points with a dip, with a dip of visibility above
    0.5 (classical bound), median number of dips, how often each family fills the deepest, and
    how many points have each family above 20 % at some tau (the paper's statistic)."""
    out = {}
    for drag in sorted({float(c) for c in table.drag.values}):
        sub = table.isel(point=np.flatnonzero(np.isclose(table.drag.values, drag)))
        fams = [FAMILY_CODES[int(f)] for f in sub.deepest_family.values]
        out[drag] = {"points": int(sub.sizes["point"]), "with_dip": int((sub.n_dips > 0).sum()),
                     "visibility_above_half": int((sub.deepest_visibility > 0.5).sum()),
                     "median_dips": float(np.median(sub.n_dips.values)),
                     "families": {f: fams.count(f) for f in FAMILY_CODES if fams.count(f)},
                     "seen": seen_counts(sub)}
    return out
