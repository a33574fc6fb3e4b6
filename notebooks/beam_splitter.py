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
# # The ad hoc beam splitter
#
# The paper's Conclusions propose a numerical 50/50 beam splitter: when a droplet enters a strip
# about the y-axis, with probability ½ its x-velocity and its whole memory are mirrored. The paper
# reports that "the qualitative features of the two-droplet correlation dips persist". Here the
# same point with and without the splitter.

# %% tags=["parameters"]
WITHOUT = "../data/paper.nc"
WITH = "../data/splitter.nc"
REGENERATE = False  # True: (re)run the full-scale sweeps first (resumable; times in docs/results.md)
POINT = "C"
FIGURE = None


# %%
if REGENERATE:
    from hom.config import load_preset
    from hom.sweep import run_sweep

    run_sweep(load_preset("paper"), WITHOUT, resume=True)
    run_sweep(load_preset("splitter"), WITH, resume=True)

# %%
import matplotlib.pyplot as plt
import pandas as pd

import hom.analysis as analysis

runs = {"without splitter": analysis.open_sweep(WITHOUT), "with splitter": analysis.open_sweep(WITH)}
fig, ax = plt.subplots(figsize=(6, 3.6))
rows = []
for (label, ds), style in zip(runs.items(), ("-", "--")):
    k = list(ds.point_name.values).index(POINT)
    pr = analysis.probabilities(ds).isel(point=k)
    for c, color in (("uncorrelated", "k"), ("orbit_small", "tab:green"), ("orbit_large", "darkgreen")):
        q = pr.sel(outcome_class=c)
        ax.errorbar(ds.tau, q.probability, yerr=q.error, ls=style, color=color, capsize=2, label=f"{c}, {label}")
    for d in analysis.dip_table(ds.isel(point=[k])):
        rows.append({"run": label, **{key: d[key] for key in ("tau", "depth", "visibility", "width", "classes")}})
ax.set_xlabel("τ (λ_F)")
ax.set_ylabel("probability")
ax.legend(fontsize=6)
fig.tight_layout()
if FIGURE:
    fig.savefig(FIGURE, dpi=150)
pd.DataFrame(rows).round(3)
