# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # Calibration: which unstated constants reproduce the paper at A–F?
#
# The paper does not state the drag coefficient C of each point, the prefactor a_A of the wave
# amplitude, or the spatial damping α. `data/presets/calibration.toml` runs every point under
# every candidate (C ∈ {0.17, 0.33}, a_A ∈ {1, √2}, α from the Faraday growth rate or purely
# viscous). For each candidate: the classes seen with probability > 20 % (the paper's marker
# rule), the dips, and the agreement score fixed before the runs (`hom.analysis.agreement_score`:
# Jaccard index of the class sets, and of their families). The classifier and the numerics are
# the same for every candidate and were not tuned to the paper.

# %% tags=["parameters"]
DATASET = "../data/calibration.nc"
REGENERATE = False  # True: (re)run the full-scale sweeps first (resumable; see README for times)


# %%
if REGENERATE:
    from hom.config import load_preset
    from hom.sweep import run_sweep

    run_sweep(load_preset("calibration"), DATASET, resume=True)

# %%
import pandas as pd  # noqa: E402

import hom.analysis as analysis  # noqa: E402

ds = analysis.open_sweep(DATASET)
rows = analysis.calibration_table(ds)
table = pd.DataFrame(rows)
table["classes_seen"] = table["classes_seen"].map(", ".join)
table["paper_classes"] = table["paper_classes"].map(", ".join)
table[["paper_point", "drag", "a_A", "alpha_model", "beta", "classes_seen", "paper_classes", "dip_taus",
       "paper_dip_taus", "class_score", "family_score"]].round(3)

# %% [markdown]
# The decision rule (`hom.analysis.choose_constants`): one (a_A, α model) pair for all points,
# the C of each point by its best score.

# %%
choice = analysis.choose_constants(rows)
print("a_A =", round(choice["a_A"], 4), "| alpha model:", choice["alpha_model"])
print(pd.Series(choice["totals"], name="(class score, family score, points)"))
pd.DataFrame(choice["points"]).T
