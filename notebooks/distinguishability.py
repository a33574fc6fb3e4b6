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
# # Distinguishable droplets: does the HOM-like dip fade as the droplets differ?
#
# In the optical HOM experiment the dip is the mark of indistinguishable photons. Here droplet 2
# is made larger than droplet 1 (d2/d1 = 1 … 1.2; docs/model.md §1.1: each droplet its own κ_i,
# every pair its own β_ij, each launched at its own free speed) at the paper's points C (orbits)
# and F (symmetric promenading, circular chasers), 30 realisations per τ. The other kind of
# distinguishability — equal droplets bouncing out of phase — is beside it (`out_of_phase.nc`).
# The paper's caveat: for classical waves or independent particles a HOM dip's visibility
# cannot exceed 0.5 (the dotted line); these dips are bound states, not interference.

# %% tags=["parameters"]
DATASET = "../data/distinguishability.nc"
OUT_OF_PHASE = "../data/out_of_phase.nc"
LETTERS = ["C", "F"]
REGENERATE = False  # True: (re)run the full-scale sweep first (resumable; times in docs/results.md)

# %%
if REGENERATE:
    from hom.config import load_preset
    from hom.sweep import run_sweep

    run_sweep(load_preset("distinguishability"), DATASET, resume=True)

# %%
import pandas as pd

import hom.distinguish as distinguish
import hom.plots as plots
from hom.analysis import open_sweep

ds = open_sweep(DATASET)
oop = open_sweep(OUT_OF_PHASE) if OUT_OF_PHASE else None
fig = plots.distinguishability_figure(ds, LETTERS, out_of_phase=oop)

# %% [markdown]
# Each dip of the equal pair followed through the mismatch: where it sits, how visible it is and
# which classes fill it (`found = False`: no dip there any more; the visibility is then read at
# the equal pair's dip position).

# %%
rows = [dict(point=letter, **r) for letter in LETTERS for r in distinguish.follow_dips(ds, letter)]
pd.DataFrame(rows, columns=["point", "dip", "ratio", "tau", "visibility", "depth", "classes", "found"]).round(3)
