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
# The paper does not state the drag coefficient C of each point or the prefactor a_A of the
# wave amplitude (nor α: hom uses the growth-rate α; docs/model.md §3). Two passes, both
# defined before they ran (`tools/make_calibration.py`):
#
# * coarse (`data/presets/calibration.toml`): a_A on 13 values in [1, 3], C ∈ {0.17, 0.33}, all
#   six points, the paper's 19 τ, 10 realisations;
# * fine (`calibration_fine.toml`): the coarse choice and its two grid neighbours, both C,
#   30 realisations, another seed.
#
# Score per candidate (`hom.analysis.agreement_score`): the Jaccard index of the classes seen
# (probability > 20 % at some τ, the paper's marker rule) against the paper's, plus the Dice
# agreement of the dips (≥ 0.2 deep) with the paper's dip positions (±0.3 λ_F; A: within
# 0 < τ ≲ 1; E, F: two dips at unstated places); 0 … 2. Decision rule
# (`hom.analysis.choose_constants`): one a_A for all points, maximising the sum over points of
# each point's best score over C; then C per point. The classifier and the numerics are the same
# for every candidate and were not tuned to the paper.

# %% tags=["parameters"]
DATASET = "../data/calibration.nc"  # coarse pass
FINE = "../data/calibration_fine.nc"  # fine pass
REGENERATE = False  # True: (re)run the full-scale sweeps first (resumable; see README for times)
FIGURES = None  # a folder to save the figures in


# %%
if REGENERATE:
    from hom.config import load_preset
    from hom.sweep import run_sweep

    run_sweep(load_preset("calibration"), DATASET, resume=True)
    run_sweep(load_preset("calibration_fine"), FINE, resume=True)

# %%
from pathlib import Path  # noqa: E402

import pandas as pd  # noqa: E402

import hom.analysis as analysis  # noqa: E402
import hom.plots as plots  # noqa: E402

coarse = analysis.open_sweep(DATASET)
rows = analysis.calibration_table(coarse)
choice = analysis.choose_constants(rows)
print("coarse pass: a_A =", round(choice["a_A"], 4))
totals = pd.DataFrame(choice["totals"], index=["total score", "class score", "family score", "points"]).T
totals.round(2)

# %% [markdown]
# The whole coarse map: score against a_A at every point, for both C (dashed line: the choice).

# %%
fig = plots.calibration_score_figure(rows, chosen=choice["a_A"])
if FIGURES:
    fig.savefig(Path(FIGURES) / "calibration_map.png", dpi=130)

# %% [markdown]
# The fine pass around the coarse choice decides.

# %%
fine = analysis.open_sweep(FINE)
fine_rows = analysis.calibration_table(fine)
final = analysis.choose_constants(fine_rows)
print("fine pass: a_A =", round(final["a_A"], 4))
pd.DataFrame(final["points"]).T

# %%
table = pd.DataFrame(fine_rows)
for col in ("classes_seen", "paper_classes"):
    table[col] = table[col].map(", ".join)
table[["paper_point", "drag", "a_A", "beta", "classes_seen", "paper_classes", "dip_taus", "paper_dip_taus",
       "class_score", "dip_score", "total"]].round(3)

# %% [markdown]
# Each point's chosen candidate beside its runner-up (the best other (a_A, C) of the fine pass).

# %%
fig = plots.candidate_dips_figure(fine, analysis.chosen_and_runner_up(fine, fine_rows, final))
if FIGURES:
    fig.savefig(Path(FIGURES) / "calibration_candidates.png", dpi=110)
