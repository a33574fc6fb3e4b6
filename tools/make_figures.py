"""Draw the README figures and films from the shipped datasets into data/figures/.

    python tools/make_figures.py            # figures
    python tools/make_figures.py --films    # also the GIFs of data/figures/animations/
"""

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")

import hom.analysis as analysis  # noqa: E402
import hom.plots as plots  # noqa: E402

DATA = pathlib.Path(__file__).resolve().parents[1] / "data"
OUT = DATA / "figures"
#: Unresolved runs of data/paper.nc shown in unresolved.png (tools/classifier_report.py names why).
UNRESOLVED = [("promenade: symmetric, then asymmetric", "A", 0.16, 2),
              ("promenade: asymmetric, then symmetric", "B", 0.0, 7),
              ("promenade: separation still drifting", "A", 0.0, 41),
              ("in line, 6.1 λ_F apart (beyond 30)", "A", 1.75, 0)]
#: One film per class family: (file stem, point, tau [lambda_F], realisation) of data/paper.nc.
FILMS = [("uncorrelated", "B", 2.71, 0), ("promenade_symmetric", "F", 0.48, 0), ("orbit_large", "C", 2.23, 5),
         ("chase_circular", "F", 2.55, 0)]


def _index(ds, name, tau):
    names = [str(n) for n in ds.point_name.values]
    return names.index(name), int(abs(ds.tau.values - tau).argmin())


def figures():
    OUT.mkdir(exist_ok=True)
    paper = analysis.open_sweep(DATA / "paper.nc")
    plots.dip_figure(paper).savefig(OUT / "dips.png", dpi=110)
    sweeps = [analysis.open_sweep(DATA / n) for n in ("parameter_space.nc", "paper.nc") if (DATA / n).exists()]
    parallel = analysis.open_sweep(DATA / "parallel.nc") if (DATA / "parallel.nc").exists() else None
    plots.parameter_space_figure(plots.bath_curves(a_A=float(paper.a_A[0])), sweeps=sweeps, parallel=parallel).savefig(
        OUT / "parameter_space.png", dpi=110)
    cases = {}
    for path in ("paper.nc", "parameter_space.nc", "calibration_fine.nc"):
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
    stuck = {}
    for label, name, tau, r in UNRESOLVED:
        p, t = _index(paper, name, tau)
        x, y, _ = analysis.resimulate(paper, p, t, r, every=0.5)
        stuck[f"{label}\n{name}, τ = {float(paper.tau[t]):.2f} λ_F, run {r}"] = (x, y, float(paper.d_hat.values[p]))
    fig = plots.trajectory_figure(stuck, ncols=2)
    fig.set_size_inches(8.0, 7.5)
    fig.tight_layout()
    fig.savefig(OUT / "unresolved.png", dpi=100)
    reps = analysis.representatives(paper)
    label = next((c for c in ("orbit_large", "orbit_small", "promenade_symmetric") if c in reps), None)
    if label:
        p, t, r = reps[label]
        x, y, h, pos = analysis.wavefield_at(paper, p, t, r, time=250.0)
        plots.wavefield_figure(x, y, h, pos, title=f"{label} at point {paper.point_name.values[p]}, t = 250").savefig(
            OUT / "wavefield.png", dpi=110)
    for coarse, fine in (("calibration.nc", "calibration_fine.nc"),):
        if (DATA / coarse).exists():
            rows = analysis.calibration_table(analysis.open_sweep(DATA / coarse))
            plots.calibration_score_figure(rows, chosen=analysis.choose_constants(rows)["a_A"]).savefig(
                OUT / "calibration_map.png", dpi=110)
        if (DATA / fine).exists():
            ds = analysis.open_sweep(DATA / fine)
            rows = analysis.calibration_table(ds)
            pairs = analysis.chosen_and_runner_up(ds, rows, analysis.choose_constants(rows))
            plots.candidate_dips_figure(ds, pairs).savefig(OUT / "calibration_candidates.png", dpi=90)
    if (DATA / "out_of_phase.nc").exists():
        plots.phase_figure(paper, analysis.open_sweep(DATA / "out_of_phase.nc")).savefig(OUT / "phase.png", dpi=110)
    if (DATA / "angles.nc").exists():
        plots.angle_figure(analysis.open_sweep(DATA / "angles.nc")).savefig(OUT / "angles.png", dpi=110)


def films():
    from hom.animate import record_frames, write_animation

    out = OUT / "animations"
    out.mkdir(parents=True, exist_ok=True)
    paper = analysis.open_sweep(DATA / "paper.nc")
    for stem, name, tau, r in FILMS:
        p, t = _index(paper, name, tau)
        frames = record_frames(paper, p, t, r, every=4.0, start=40.0, grid=56)
        path = write_animation(frames, out / f"{stem}.gif", fps=8, size_px=220)
        print(f"{path.name}: {path.stat().st_size / 1024:.0f} kB ({frames.title}); outcome in the sweep: "
              f"{analysis.CLASSES[int(paper.outcome.values[p, t, r])]}")


if __name__ == "__main__":
    figures()
    if "--films" in sys.argv:
        films()
