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
# # HOM dips at the paper's points A–F
#
# P(class | τ) for each point from a `python -m hom.sweep` dataset, the paper's dip figure, and a
# table of every dip: where it falls, its depth, full width at half depth and visibility
# (P_max − P_min)/P_max, and the classes that fill it. Classical HOM dips cannot exceed a
# visibility of 0.5.

# %% tags=["parameters"]
DATASET = "../data/paper.nc"  # made by: python -m hom.sweep --preset paper --out data/paper.nc
REGENERATE = False  # True: (re)run the full-scale sweeps first (resumable; times in docs/results.md)
FIGURE = None  # e.g. "../data/figures/dips.png" to save the figure


# %%
if REGENERATE:
    from hom.config import load_preset
    from hom.sweep import run_sweep

    run_sweep(load_preset("paper"), DATASET, resume=True)

# %%
import pandas as pd

import hom.analysis as analysis
import hom.plots as plots

ds = analysis.open_sweep(DATASET)
print(ds.attrs["title"], "|", ds.sizes["realisation"], "realisations per tau |", ds.attrs["git_commit"][:10])

# %%
fig = plots.dip_figure(ds)
if FIGURE:
    fig.savefig(FIGURE, dpi=150)

# %%
table = pd.DataFrame(analysis.dip_table(ds))
table[["point", "tau", "depth", "visibility", "width", "open", "classes"]].round(3)

# %%
pd.DataFrame(analysis.classes_seen(ds)).T
