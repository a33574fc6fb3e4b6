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
# # Typical trajectories of every class, and the wave that steers them
#
# For each outcome class found in the datasets, one real simulated case is rerun from the
# dataset's recorded config (bit-identical to the sweep) with its whole trajectory kept.
# Then the wavefield h(x, y) of one bound pair, evaluated on a grid by a Warp kernel.

# %% tags=["parameters"]
DATASETS = ["../data/paper.nc", "../data/parameter_space.nc"]  # sweeps to take examples from
REGENERATE = False  # True: (re)run the full-scale sweeps first (resumable; times in docs/results.md)
EVERY = 0.5  # trajectory sampling [T_F M_e]
WAVE_TIME = None  # time of the wavefield snapshot [T_F M_e]; None: the run's end
FIGURE = None


# %%
if REGENERATE:
    from hom.config import load_preset
    from hom.sweep import run_sweep

    run_sweep(load_preset("paper"), DATASETS[0], resume=True)
    run_sweep(load_preset("parameter_space"), DATASETS[1], resume=True)

# %%
import hom.analysis as analysis
import hom.plots as plots
import hom.rerun as rerun

cases, sources = {}, {}
for path in DATASETS:
    ds = analysis.open_sweep(path)
    for label, (p, t, r) in analysis.representatives(ds).items():
        if label not in cases:
            x, y, _ = rerun.resimulate(ds, p, t, r, every=EVERY)
            cases[label] = (x, y, float(ds.d_hat.values[p]))  # the panel's droplet diameter bar
            sources[label] = (path, str(ds.point_name.values[p]), float(ds.tau.values[t]), r)
for label, src in sources.items():
    print(f"{label:22s} from {src[0]} point {src[1]} tau = {src[2]:.2f} lambda_F realisation {src[3]}")

# %%
order = [c for c in analysis.CLASSES if c in cases]
fig = plots.trajectory_figure({c: cases[c] for c in order})
if FIGURE:
    fig.savefig(FIGURE, dpi=150)

# %% [markdown]
# The wave of a bound pair (or of the first case found), in model units.

# %%
bound = [c for c in order if c != "uncorrelated"] or order
label = bound[0]
path, _, _, r = sources[label]
ds = analysis.open_sweep(path)
p, t, r = analysis.representatives(ds)[label] if label in analysis.representatives(ds) else (0, 0, 0)
cfg = analysis.config_of(ds)
time = WAVE_TIME if WAVE_TIME is not None else cfg["run"]["t_end"]
x, y, h, pos = rerun.wavefield_at(ds, p, t, r, time=time)
fig = plots.wavefield_figure(x, y, h, pos, title=f"{label}, t = {time:g}")
