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
# # Where do HOM-like dips live? The dip map
#
# The paper measured six points (A–F). Preset `dip_map` covers the bath's parameter plane: both
# drags C = 0.17 and 0.33, droplet diameters 0.6–1.0 mm, and along each (C, diameter) curve ten
# forcings Γ/Γ_F from β = 3 to β = 25, with A–F on their own curves; 19 τ, 30 realisations each.
# The 49 points whose droplet relaxes fastest (κ < 0.338, all at C = 0.33) run at dt = 1/16, the
# 3 lightest (κ < 0.169) at 1/32, the others at 1/8 (the dataset's coordinate `dt`): the order-5
# scheme's step is at most 0.37 κ, which the paired 120-run checks support (docs, "Numerics").
# For every point: its significant dips with their errors (`hom.dips`: a detector calibrated on
# dip-free curves), the visibility of the most visible one, how many there are, which family
# fills it, and the paper's own statistic, the families above 20 % at some τ.

# %% tags=["parameters"]
DATASET = "../data/dip_map.nc"
DIPS_OUT = None  # a path (.nc or .csv) to write the dips table to
FIGURES = None  # a folder to save the figures in

# %%
from pathlib import Path

import matplotlib.pyplot as plt

from hom import analysis, dipmap, summary
from hom.diptable import write_dips

ds = analysis.open_sweep(DATASET)
rows = analysis.dip_table(ds)
table = dipmap.map_table(ds, rows)
if DIPS_OUT:
    write_dips(rows, DIPS_OUT)
print(f"{ds.sizes['point']} points x {ds.sizes['tau']} tau x {ds.sizes['realisation']} realisations")

# %% [markdown]
# ## The map over (diameter, Γ/Γ_F)
# Rows: C = 0.17 and 0.33. Left, the visibility of each point's most visible dip (1: the
# uncorrelated probability falls to 0; the classical bound for waves is 0.5); middle, the number
# of dips; right, the family filling the most visible dip. Stars: the paper's A–F.

# %%
fig = dipmap.dip_map_figure(table, axes="bath")
if FIGURES:
    fig.savefig(Path(FIGURES) / "dip_map_bath.png", dpi=110)
plt.show()

# %% [markdown]
# ## The same on the paper's (κ, β) axes
# Dashed: β = 3 (the paper's lower limit); dotted: β = 20, above which the paper reports only
# chasing or uncorrelated pairs.

# %%
fig = dipmap.dip_map_figure(table, axes="beta_kappa")
if FIGURES:
    fig.savefig(Path(FIGURES) / "dip_map_beta_kappa.png", dpi=110)
plt.show()

# %% [markdown]
# ## In numbers

# %%
for drag, numbers in dipmap.where_dips_live(table).items():
    print(f"C = {drag:g}: {numbers}")

# %%
for letter in dipmap.PAPER_LETTERS:
    if letter in table.point.values:
        for r in (r for r in rows if r["point"] == letter and r["depth"] > 0):
            print(letter, summary.dip_line(r))
