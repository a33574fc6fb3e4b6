# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#       format_version: '1.3'
#       jupytext_version: 1.19.8
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Beyond the paper: out-of-phase pairs and the crossing angle
#
# The paper studies in-phase droplets on paths crossing at 90°. Here the same points A–F with
# the droplets bouncing out of phase (the partner's wave enters each droplet's force with the
# opposite sign; docs/model.md §5.5), and point C with the crossing angle as a sweep axis
# (60°–150°). Presets `paper`, `out_of_phase` and `angles`.

# %% tags=["parameters"]
IN_PHASE = "../data/paper.nc"
OUT_OF_PHASE = "../data/out_of_phase.nc"
ANGLES = "../data/angles.nc"
GIF = "../data/figures/animations/orbit_large.gif"  # a film to show inline, if present
REGENERATE = False  # True: (re)run the full-scale sweeps first (resumable; times in docs/results.md)
FIGURES = None  # a folder to save the figures in


# %%
if REGENERATE:
    from hom.config import load_preset
    from hom.sweep import run_sweep

    for name, path in (("paper", IN_PHASE), ("out_of_phase", OUT_OF_PHASE), ("angles", ANGLES)):
        run_sweep(load_preset(name), path, resume=True)

# %%
from pathlib import Path

import pandas as pd

import hom.analysis as analysis
import hom.plots as plots

inp, outp, ang = (analysis.open_sweep(p) for p in (IN_PHASE, OUT_OF_PHASE, ANGLES))
fig = plots.phase_figure(inp, outp)
if FIGURES:
    fig.savefig(Path(FIGURES) / "phase.png", dpi=130)

# %% [markdown]
# Dips in phase and out of phase, per point.

# %%
rows = [dict(r, phase="in") for r in analysis.dip_table(inp)] + [dict(r, phase="out") for r in analysis.dip_table(outp)]
table = pd.DataFrame(rows)[["point", "phase", "tau", "depth", "visibility", "width", "classes"]]
table["classes"] = table["classes"].map(", ".join)
table.sort_values(["point", "phase"]).round(2)

# %% [markdown]
# The dips of point C against the angle between the two paths.

# %%
fig = plots.angle_figure(ang)
if FIGURES:
    fig.savefig(Path(FIGURES) / "angles.png", dpi=130)
rows = pd.DataFrame(analysis.dip_table(ang))[["angle", "tau", "depth", "visibility", "width", "classes"]]
rows["classes"] = rows["classes"].map(", ".join)
rows.round(2)

# %% [markdown]
# A run as a film: the large orbit of `data/figures/animations/orbit_large.gif` is point A, τ 2.39,
# realisation 62 of `data/paper.nc` (`hom animate ../data/paper.nc --point A --tau 2.39 --realisation 62
# --out run.gif`; `tools/make_figures.py --films` picks it with `hom.analysis.representatives`).

# %%
if GIF and Path(GIF).exists():
    from IPython.display import Image

    display(Image(filename=GIF))  # noqa: F821 (IPython's display)
