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
# # Calibration: which unstated constants reproduce the paper at A–F?
#
# The paper does not state the drag coefficient C of each point or the prefactor a_A of the
# wave amplitude (nor α: hom uses the growth-rate α; docs/model.md §3). Score and decision rule
# (`hom.calibration`) were committed before the runs:
#
# * a **feature** is one statement of the paper's text — a class (D: both chaser kinds together)
#   and a τ window (the stated position ± 0.3 λ_F; A: 0 < τ ≲ 1; E, F: the best-placed window of
#   four τ). Its value is the mean probability of the class inside the window, so a class earns
#   a dip only where it fills it; a point's score is the mean over its features (0 … 1), with a
#   binomial standard error;
# * candidates only where β ≥ 3 (the paper ran nothing below);
# * coarse pass (`calibration.toml`: nine a_A in [1.4, 2.8] × both C, 10 realisations); the
#   finalists — its best a_A and the two grid neighbours, both C, every point — at **90
#   realisations** (`calibration_final.toml`, another seed) decide a_A (largest total) and then
#   C per point; every margin is given in standard errors.

# %% tags=["parameters"]
DATASET = "../data/calibration.nc"  # coarse pass
FINE = "../data/calibration_final.nc"  # finalists
REGENERATE = False  # True: (re)run the full-scale sweeps first (resumable; times in docs/results.md)
FIGURES = None  # a folder to save the figures in


# %%
if REGENERATE:
    from hom.config import load_preset
    from hom.sweep import run_sweep

    run_sweep(load_preset("calibration"), DATASET, resume=True)
    run_sweep(load_preset("calibration_final"), FINE, resume=True)

# %%
from pathlib import Path

import pandas as pd

import hom.calibration as calibration
import hom.plots as plots
from hom.analysis import open_sweep

# %% [markdown]
# ## Coarse pass: the whole map

# %%
coarse = open_sweep(DATASET)
rows = calibration.score_table(coarse)
coarse_choice, finalists = calibration.finalists(rows, grid=sorted({r["a_A"] for r in rows}))
totals = calibration.totals(rows)
pd.DataFrame([{"a_A": a, "total": t["total"], "error": t["error"],
               **{f"{k} (C)": f"{p['score']:.2f} ({p['drag']:g})" for k, p in t["picks"].items()}}
              for a, t in totals.items()])

# %%
fig = plots.calibration_score_figure(rows, chosen=coarse_choice)
if FIGURES:
    fig.savefig(Path(FIGURES) / "calibration_map.png", dpi=120)
print(f"coarse choice a_A = {coarse_choice:g}; finalists {finalists}")

# %% [markdown]
# ## Finalists at 90 realisations: the decision and its margins

# %%
fine = open_sweep(FINE)
fine_rows = calibration.score_table(fine)
choice = calibration.choose(fine_rows, coarse_choice)
pd.DataFrame([{"point": k, "C": p["drag"], "score": p["score"], "error": p["error"],
               "other C": p.get("other_drag"), "its score": p.get("other_score"),
               "margin (sigma)": p["drag_margin_sigma"]} for k, p in choice["points"].items()])

# %%
print(f"a_A = {choice['a_A']:g}: total {choice['total']:.3f} +- {choice['error']:.3f}; "
      f"over {choice.get('runner_up_a_A')} by {choice.get('a_A_margin_sigma', float('nan')):.1f} sigma")
print("within 2 sigma:", calibration.undecided(choice) or "none")

# %%
names = [str(n) for n in fine.point_name.values]
pairs = {}
for letter, p in choice["points"].items():
    other = next((r["index"] for r in fine_rows if r["paper_point"] == letter and abs(r["a_A"] - choice["a_A"]) < 1e-9
                  and abs(r["drag"] - p["drag"]) > 1e-9), None)
    pairs[letter] = (names.index(p["name"]), other)
fig = plots.candidate_dips_figure(fine, pairs)
if FIGURES:
    fig.savefig(Path(FIGURES) / "calibration_candidates.png", dpi=110)
