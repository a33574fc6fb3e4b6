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
# # The β–κ parameter space
#
# Curves traced by droplets of d = 0.6 … 1.0 mm for drag C = 0.17 and 0.33 as Γ varies (at the
# calibrated a_A of the datasets), the
# walking threshold β = 2 and the line β = 3, markers for the classes seen with probability
# above 20 % (the paper's rule) at every simulated point, and in grey the (κ, β) where initially
# parallel walkers at α̂ = 0 unbind.

# %% tags=["parameters"]
SWEEPS = ["../data/parameter_space.nc", "../data/paper.nc"]
PARALLEL = "../data/parallel.nc"
REGENERATE = False  # True: (re)run the full-scale sweeps first (resumable; times in docs/results.md)
FIGURE = None


# %%
if REGENERATE:
    from hom.config import load_preset
    from hom.sweep import run_sweep

    run_sweep(load_preset("parameter_space"), SWEEPS[0], resume=True)
    run_sweep(load_preset("paper"), SWEEPS[1], resume=True)
    run_sweep(load_preset("parallel"), PARALLEL, resume=True)

# %%
import pandas as pd

import hom.analysis as analysis
import hom.plots as plots
from hom.params import bath_curves

sweeps = [analysis.open_sweep(p) for p in SWEEPS]
parallel = analysis.open_sweep(PARALLEL) if PARALLEL else None
a_A = float(sweeps[0].a_A.values[0])  # the bath curves move with the wave-amplitude prefactor
fig = plots.parameter_space_figure(bath_curves(a_A=a_A), sweeps=sweeps, parallel=parallel)
if FIGURE:
    fig.savefig(FIGURE, dpi=150)

# %%
rows = []
for ds in sweeps:
    for name, seen in analysis.classes_seen(ds).items():
        k = list(ds.point_name.values).index(name)
        rows.append({"point": name, "kappa": float(ds.kappa[k]), "beta": float(ds.beta[k]),
                     "families": ", ".join(seen["families"]) or "uncorrelated only",
                     "classes": ", ".join(seen["classes"])})
pd.DataFrame(rows).round(3)
