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
# # Noise: does a HOM-like dip survive a noisy bath?
#
# Preset `noise`: the paper's points A, C and F with a stochastic forcing η of strength ε on
# each droplet (docs/model.md §5.6), nine strengths from 0 to 0.03 (1/k_F)²/(T_F M_e), the
# paper's 19 τ and 30 realisations. Each dip of the noise-free runs is followed at its own τ
# (`hom.noise`): its visibility against ε, with bootstrap errors, and the ε that halves it, in
# model units and in mm²/s.

# %% tags=["parameters"]
DATASET = "../data/noise.nc"
FIGURES = None  # a folder to save the figures in

# %%
from pathlib import Path

import matplotlib.pyplot as plt

from hom import analysis, noise
from hom.params import Bath

ds = analysis.open_sweep(DATASET)
followed = noise.followed_dips(ds)
print(f"{ds.sizes['point']} points x {ds.sizes['noise']} noise strengths x {ds.sizes['tau']} tau x "
      f"{ds.sizes['realisation']} realisations")

# %% [markdown]
# ## Visibility against ε
# Dashed: the classical bound 0.5. Dotted: where each dip's visibility halves.

# %%
fig = noise.noise_figure(followed)
if FIGURES:
    fig.savefig(Path(FIGURES) / "noise_visibility.png", dpi=110)
plt.show()

# %% [markdown]
# ## The strength that halves each dip

# %%
bath = Bath()
for d in range(followed.sizes["dip"]):
    eps = float(followed.halving_noise[d])
    mm2 = bath.diffusivity_mm2_per_s(eps, float(followed.memory[d]))
    print(f"{followed.point_name.values[d]} dip at tau {float(followed.tau[d]):.2f} ({followed.classes.values[d]}): "
          f"halved at eps = {eps:.2g} (1/k_F)^2/(T_F M_e) = {mm2:.2g} mm^2/s")

# %% [markdown]
# ## Unresolved runs: does the classifier still decide under small noise?

# %%
p = analysis.probabilities(ds).probability.sel(outcome_class="unresolved")
print((100 * p.max("tau")).round(1).to_pandas())
