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
# # Noise: what it does to a HOM-like dip
#
# Three datasets at the paper's points A, C and F (docs/model.md §5.6 for the forcing):
# `noise` — noise from the launch at ten strengths ε from 0 to 1e-2 (1/k_F)²/(T_F M_e), 90
# realisations; `noise_fine` — no noise, on a fine τ grid; `noise_bound` — noise switched on at
# the encounter, to t = 500. And `noise_jitter`: lone walkers launched as each droplet is, whose
# effective path difference at the aimed crossing is the jitter that approach noise adds to τ
# (`hom.jitter`). Each noise-free dip is followed at its own τ (`hom.noise`): its visibility
# against ε with a 68 % interval over realisations, and the ε that halves it; the jitter
# convolved with the noise-free curve predicts it with no free parameter.

# %% tags=["parameters"]
DATASET = "../data/noise.nc"
FINE = "../data/noise_fine.nc"
BOUND = "../data/noise_bound.nc"
JITTER = "../data/noise_jitter.nc"
FIGURES = None  # a folder to save the figures in

# %%
from pathlib import Path

import matplotlib.pyplot as plt
import xarray as xr

from hom import analysis, noise, noiseplots

ds = analysis.open_sweep(DATASET)
followed = noise.followed_dips(ds)
jitter = xr.open_dataset(JITTER)
r1 = float(analysis.config_of(ds)["launch"]["r1"])
predicted = noise.predicted_visibility(followed, analysis.open_sweep(FINE), jitter, ds.tau.values, r1=r1)
print(f"{ds.sizes['point']} points x {ds.sizes['noise']} noise strengths x {ds.sizes['tau']} tau x "
      f"{ds.sizes['realisation']} realisations")
print("\n".join(noise.noise_table(followed)))

# %% [markdown]
# ## Visibility against ε, measured and predicted
# Points: the noisy sweeps, 68 % intervals. Lines: the noise-free curve smeared by the lone
# walkers' path-difference jitter at the same ε. Dashed: the classical bound 0.5; dotted: where
# each dip halves.

# %%
fig = noiseplots.noise_figure(followed, predicted)
if FIGURES:
    fig.savefig(Path(FIGURES) / "noise_visibility.png", dpi=110)
plt.show()

# %% [markdown]
# ## The jitter: its spread and how it scales
# σ_τ (λ_F) at each point, ε and launch distance r₁, and the log-log slopes in ε and in r₁.

# %%
print((noise.jitter_spread(jitter)).round(4).to_dataframe("sigma_tau").unstack("r1"))
print(noise.scaling_exponents(jitter))

# %% [markdown]
# ## Bound pairs with noise from the encounter
# The share of runs ending bound in each family (promenading one family: `hom.noise`) against ε.

# %%
survival = noise.bound_survival(analysis.open_sweep(BOUND))
fig = noiseplots.survival_figure(survival)
if FIGURES:
    fig.savefig(Path(FIGURES) / "noise_bound.png", dpi=110)
plt.show()
print(survival.share.sel(family="bound").round(2).to_dataframe().unstack("noise")["share"])
