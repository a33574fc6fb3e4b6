"""Draw the README figures from the shipped datasets into data/figures/ (python tools/make_figures.py)."""

import pathlib

import matplotlib

matplotlib.use("Agg")

import hom.analysis as analysis  # noqa: E402
import hom.plots as plots  # noqa: E402

DATA = pathlib.Path(__file__).resolve().parents[1] / "data"
OUT = DATA / "figures"


def main():
    OUT.mkdir(exist_ok=True)
    paper = analysis.open_sweep(DATA / "paper.nc")
    plots.dip_figure(paper).savefig(OUT / "dips.png", dpi=110)
    sweeps = [analysis.open_sweep(DATA / n) for n in ("parameter_space.nc", "paper.nc") if (DATA / n).exists()]
    parallel = analysis.open_sweep(DATA / "parallel.nc") if (DATA / "parallel.nc").exists() else None
    plots.parameter_space_figure(plots.bath_curves(), sweeps=sweeps, parallel=parallel).savefig(
        OUT / "parameter_space.png", dpi=110)
    cases = {}
    for path in ("paper.nc", "calibration.nc", "parameter_space.nc"):
        if not (DATA / path).exists():
            continue
        ds = analysis.open_sweep(DATA / path)
        for label, (p, t, r) in analysis.representatives(ds).items():
            if label not in cases:
                x, y, _ = analysis.resimulate(ds, p, t, r, every=0.5)
                cases[label] = (x, y, float(ds.d_hat.values[p]))
                print(f"{label}: {path} point {ds.point_name.values[p]} tau {float(ds.tau[t]):.2f} realisation {r}")
    order = [c for c in analysis.CLASSES if c in cases]
    plots.trajectory_figure({c: cases[c] for c in order}).savefig(OUT / "trajectories.png", dpi=110)
    reps = analysis.representatives(paper)
    label = next((c for c in ("orbit_large", "orbit_small", "promenade_symmetric") if c in reps), None)
    if label:
        p, t, r = reps[label]
        x, y, h, pos = analysis.wavefield_at(paper, p, t, r, time=250.0)
        plots.wavefield_figure(x, y, h, pos, title=f"{label} at point {paper.point_name.values[p]}, t = 250").savefig(
            OUT / "wavefield.png", dpi=110)


if __name__ == "__main__":
    main()
