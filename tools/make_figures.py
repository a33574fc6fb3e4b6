"""Draw the README figures and films from the shipped datasets into data/figures/.

    python tools/make_figures.py            # figures
    python tools/make_figures.py --films    # also the GIFs of data/figures/animations/
"""

import argparse

import pathlib
import sys

import matplotlib

matplotlib.use("Agg")

import hom.analysis as analysis  # noqa: E402
import hom.calibration as calibration  # noqa: E402
import hom.plots as plots  # noqa: E402
import hom.rerun as rerun  # noqa: E402
from hom.params import bath_curves  # noqa: E402

DATA = pathlib.Path(__file__).resolve().parents[1] / "data"
OUT = DATA / "figures"
#: How many unresolved runs of data/paper.nc unresolved.png shows (the first of each reason that
#: ``hom explain`` gives).
UNRESOLVED_PANELS = 4
#: One film per class family: the first settled run of that class in data/paper.nc.
FILMS = ("uncorrelated", "promenade_symmetric", "orbit_large", "chase_circular")


def _index(ds, name, tau):
    names = [str(n) for n in ds.point_name.values]
    return names.index(name), int(abs(ds.tau.values - tau).argmin())


def figures():
    OUT.mkdir(exist_ok=True)
    paper = analysis.open_sweep(DATA / "paper.nc")
    plots.dip_figure(paper).savefig(OUT / "dips.png", dpi=110)
    sweeps = [analysis.open_sweep(DATA / n) for n in ("parameter_space.nc", "paper.nc") if (DATA / n).exists()]
    parallel = analysis.open_sweep(DATA / "parallel.nc") if (DATA / "parallel.nc").exists() else None
    plots.parameter_space_figure(bath_curves(a_A=float(paper.a_A[0])), sweeps=sweeps, parallel=parallel).savefig(
        OUT / "parameter_space.png", dpi=110)
    cases = {}
    for path in ("paper.nc", "parameter_space.nc", "calibration_final.nc"):
        if not (DATA / path).exists():
            continue
        ds = analysis.open_sweep(DATA / path)
        for label, (p, t, r) in analysis.representatives(ds).items():
            if label not in cases:
                x, y, _ = rerun.resimulate(ds, p, t, r, every=0.5)
                cases[label] = (x, y, float(ds.d_hat.values[p]))
                print(f"{label}: {path} point {ds.point_name.values[p]} tau {float(ds.tau[t]):.2f} realisation {r}")
    order = [c for c in analysis.CLASSES if c in cases]
    plots.trajectory_figure({c: cases[c] for c in order}).savefig(OUT / "trajectories.png", dpi=110)
    report = rerun.explain_report(paper)
    print(rerun.explain_text(report))
    stuck, reasons = {}, set()
    for case in report["unresolved"]:
        why = case["reason"].split(" (")[0]
        if why in reasons or len(stuck) == UNRESOLVED_PANELS:
            continue
        reasons.add(why)
        p, t = _index(paper, case["point"], case["tau"])
        x, y, _ = rerun.resimulate(paper, p, t, case["realisation"], every=0.5)
        stuck[f"{why}\n{case['point']}, τ = {case['tau']:.2f} λ_F, run {case['realisation']}"] = (
            x, y, float(paper.d_hat.values[p]))
    if stuck:
        fig = plots.trajectory_figure(stuck, ncols=2)
        fig.set_size_inches(8.0, 7.5)
        fig.tight_layout()
        fig.savefig(OUT / "unresolved.png", dpi=100)
    reps = analysis.representatives(paper)
    label = next((c for c in ("orbit_large", "orbit_small", "promenade_symmetric") if c in reps), None)
    if label:
        p, t, r = reps[label]
        x, y, h, pos = rerun.wavefield_at(paper, p, t, r, time=250.0)
        plots.wavefield_figure(x, y, h, pos, title=f"{label} at point {paper.point_name.values[p]}, t = 250").savefig(
            OUT / "wavefield.png", dpi=110)
    if (DATA / "calibration.nc").exists() and (DATA / "calibration_final.nc").exists():
        rows = calibration.score_table(analysis.open_sweep(DATA / "calibration.nc"))
        coarse_choice, _ = calibration.finalists(rows)
        final = analysis.open_sweep(DATA / "calibration_final.nc")
        final_rows = calibration.score_table(final)
        choice = calibration.choose(final_rows, coarse_choice)
        plots.calibration_score_figure(rows, chosen=choice["a_A"]).savefig(OUT / "calibration_map.png", dpi=110)
        names = [str(n) for n in final.point_name.values]
        pairs = {}
        for letter, p in choice["points"].items():
            other = next((r["index"] for r in final_rows if r["paper_point"] == letter
                          and abs(r["a_A"] - choice["a_A"]) < 1e-9 and abs(r["drag"] - p["drag"]) > 1e-9), None)
            pairs[letter] = (names.index(p["name"]), other)
        plots.candidate_dips_figure(final, pairs).savefig(OUT / "calibration_candidates.png", dpi=90)
    if (DATA / "out_of_phase.nc").exists():
        plots.phase_figure(paper, analysis.open_sweep(DATA / "out_of_phase.nc")).savefig(OUT / "phase.png", dpi=110)
    if (DATA / "distinguishability.nc").exists():
        oop = analysis.open_sweep(DATA / "out_of_phase.nc") if (DATA / "out_of_phase.nc").exists() else None
        plots.distinguishability_figure(analysis.open_sweep(DATA / "distinguishability.nc"), out_of_phase=oop).savefig(
            OUT / "distinguishability.png", dpi=100)
    if (DATA / "angles.nc").exists():
        plots.angle_figure(analysis.open_sweep(DATA / "angles.nc")).savefig(OUT / "angles.png", dpi=110)
    if (DATA / "dip_map.nc").exists():
        from hom import dipmap

        ds = analysis.open_sweep(DATA / "dip_map.nc")
        table = dipmap.map_table(ds)
        dipmap.dip_map_figure(table, axes="bath").savefig(OUT / "dip_map_bath.png", dpi=100)
        dipmap.dip_map_figure(table, axes="beta_kappa").savefig(OUT / "dip_map_beta_kappa.png", dpi=100)
    if (DATA / "noise.nc").exists():
        import xarray as xr

        from hom import noise, noiseplots

        ds = analysis.open_sweep(DATA / "noise.nc")
        followed = noise.followed_dips(ds)
        predicted = noise.predicted_visibility(followed, analysis.open_sweep(DATA / "noise_fine.nc"),
                                               xr.open_dataset(DATA / "noise_jitter.nc"), ds.tau.values,
                                               r1=float(analysis.config_of(ds)["launch"]["r1"]))
        noiseplots.noise_figure(followed, predicted).savefig(OUT / "noise_visibility.png", dpi=110)
        noiseplots.survival_figure(noise.bound_survival(analysis.open_sweep(DATA / "noise_bound.nc"))).savefig(
            OUT / "noise_bound.png", dpi=100)


def films():
    from hom.animate import write_animation
    from hom.rerun import record_frames

    out = OUT / "animations"
    out.mkdir(parents=True, exist_ok=True)
    paper = analysis.open_sweep(DATA / "paper.nc")
    reps = analysis.representatives(paper)
    for stem in FILMS:
        if stem not in reps:
            continue
        p, t, r = reps[stem]
        frames = record_frames(paper, p, t, r, every=4.0, start=40.0, grid=56)
        path = write_animation(frames, out / f"{stem}.gif", fps=8, size_px=220)
        print(f"{path.name}: {path.stat().st_size / 1024:.0f} kB ({frames.title}); outcome in the sweep: "
              f"{analysis.CLASSES[int(paper.outcome.values[p, t, r])]}")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--films", action="store_true", help="also the GIFs of data/figures/animations/")
    films_too = ap.parse_args().films
    figures()
    if films_too:
        films()
