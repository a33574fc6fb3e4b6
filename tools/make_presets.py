"""Write the presets that use the calibrated constants: paper, point_A ... point_F, quick,
splitter, out_of_phase, angles, parameter_space and parallel.

The constants come from the calibration's decision rule (hom.calibration.choose) applied to the
finalists (``data/calibration_final.nc``) with the coarse pass's choice (``data/calibration.nc``)
for ties: one a_A for all points, C per point, the growth-rate alpha. Run after the calibration:

    python tools/make_presets.py data/calibration.nc data/calibration_final.nc
"""

import argparse

import math
import pathlib
import sys

import numpy as np

from hom import calibration
from hom.analysis import open_sweep
from hom.numerics import step_for
from hom.paper import PAPER_POINTS
from hom.params import from_bath
from make_dip_map import step_lines

PRESETS = pathlib.Path(__file__).resolve().parents[1] / "data" / "presets"
TAU = ["[tau]", "start = 0.0", "stop = 2.864788975654116   # 18 / 2 pi lambda_F", "count = 19", ""]
DIAMETERS = (0.6, 0.7, 0.8, 0.9, 1.0)
TARGET_BETAS = (3.5, 7.0, 14.0)
DIAMETER_RATIOS = (1.0, 1.01, 1.02, 1.05, 1.1, 1.2)
PARALLEL_KAPPA = np.round(np.linspace(0.2, 1.8, 20), 4).tolist()
PARALLEL_BETA = np.round(np.linspace(2.5, 24.0, 20), 4).tolist()


def point_block(name, letter, drag, a_A):
    pt = PAPER_POINTS[letter]
    return ["[[points]]", f'name = "{name}"', f"diameter_mm = {pt['diameter_mm']}", f"gamma_ratio = {pt['gamma_ratio']}",
            f"drag = {drag}", f"a_A = {a_A!r}", 'alpha_model = "growth_rate"', ""]


def run_block(realisations, chunk=30):
    return ["[run]", f"realisations = {realisations}", "t_end = 250.0", "", "[output]", f"chunk_size = {chunk}", ""]


def write(name, lines):
    (PRESETS / f"{name}.toml").write_text("\n".join(lines))
    print(f"wrote data/presets/{name}.toml")


def gamma_for_beta(diameter, drag, beta, a_A):
    """beta ~ (1 - Gamma)^-2 along a bath curve, so Gamma for a target beta is closed form."""
    g0 = 0.8
    b0 = from_bath(diameter_mm=diameter, gamma_ratio=g0, drag=drag, a_A=a_A).params.beta
    return 1.0 - (1.0 - g0) * math.sqrt(b0 / beta)


def main(coarse_path, final_path):
    coarse_choice, _ = calibration.finalists(calibration.score_table(open_sweep(coarse_path)))
    choice = calibration.choose(calibration.score_table(open_sweep(final_path)), coarse_choice)
    a_A = float(choice["a_A"])
    drags = {letter: p["drag"] for letter, p in choice["points"].items()}
    why = (f"# Constants from the calibration ({pathlib.Path(coarse_path).name} coarse pass, {pathlib.Path(final_path).name}\n"
           f"# finalists; hom.calibration; README \"The calibration\"): a_A = {a_A:g} and the growth-rate\n"
           f"# alpha for all points, C per point.")
    body = []
    for letter in sorted(drags):
        p = choice["points"][letter]
        other = (f"over the other C by {p['drag_margin_sigma']:.1f} sigma" if "other_score" in p
                 else "the other C has beta < 3")
        body += [f"# {letter}: C = {drags[letter]} (score {p['score']:.3f} +- {p['error']:.3f}; {other})"]
        body += point_block(letter, letter, drags[letter], a_A)
    write("paper", ["# The paper's dip figure: points A-F, tau from 0 to 18/2pi lambda_F in 19 steps, 90 realisations,",
                    "# t = 250 (docs/model.md sections 5 and 7).", why,
                    'title = "hom: the paper\'s dip figure, points A-F"', "seed = 1", "", *body, *TAU, *run_block(90)])
    write("out_of_phase", ["# The paper preset with the droplets bouncing out of phase (half a Faraday period apart;",
                           "# docs/model.md section 5.5): the partner's wave enters each force with the opposite sign.",
                           why, 'title = "hom: points A-F, out of phase"', "seed = 1", "", *body, *TAU,
                           "[launch]", 'phase = "out"', "", *run_block(90)])
    for letter in sorted(drags):
        pt = PAPER_POINTS[letter]
        write(f"point_{letter}", [f"# The paper's point {letter}: d = {pt['diameter_mm']} mm, Gamma = {pt['gamma_ratio']}.", why,
                                  f'title = "hom: paper point {letter}"', "seed = 1", "",
                                  *point_block(letter, letter, drags[letter], a_A), *TAU, *run_block(90)])
    write("quick", ["# The main job on small defaults: point C, where the paper finds two orbiting dips, over the",
                    "# paper's tau range with 48 realisations per tau.", why, 'title = "hom: quick look at point C"',
                    "seed = 1", "", *point_block("C", "C", drags["C"], a_A), *TAU, *run_block(48, 24)])
    write("splitter", ["# The ad hoc beam splitter (paper, Conclusions; docs/model.md section 5.4) at point C: on entering",
                       "# the strip |x| < 0.5 lambda_F, each droplet independently (probability 1/2) has the x-component",
                       "# of its velocity and its whole stored path mirrored about the vertical line through it.",
                       "# Compare with the same sweep without the splitter (data/paper.nc, point C).", why,
                       'title = "hom: point C with the ad hoc beam splitter"', "seed = 1", "",
                       *point_block("C", "C", drags["C"], a_A), *TAU, *run_block(90),
                       "[splitter]", "enabled = true", "halfwidth = 0.5", ""])
    write("angles", ["# Point C with the crossing angle as a sweep axis: 60 to 150 degrees in 15-degree steps",
                     "# (the paper fixes 90 and notes that the dynamics are sensitive to it).", why,
                     'title = "hom: point C against the crossing angle"', "seed = 1", "",
                     *point_block("C", "C", drags["C"], a_A), *TAU,
                     "[launch]", "angle_deg = [60.0, 75.0, 90.0, 105.0, 120.0, 135.0, 150.0]", "", *run_block(30)])
    dist = ["# Distinguishable droplets (docs/model.md section 1.1): the paper's points C (orbits) and F",
            "# (symmetric promenading, circular chasers) with droplet 2 larger than droplet 1 by d2/d1; droplet 1",
            "# keeps the paper's diameter. d2/d1 = 1 is the paper's pair.", why,
            'title = "hom: distinguishable droplets, d2/d1 at points C and F"', "seed = 1", ""]
    for letter in ("C", "F"):
        pt = PAPER_POINTS[letter]
        for ratio in DIAMETER_RATIOS:
            d1 = pt["diameter_mm"]
            size = f"{d1}" if ratio == 1.0 else f"[{d1}, {round(d1 * ratio, 6)}]"
            dist += ["[[points]]", f'name = "{letter} d2/d1={ratio:g}"', f"diameter_mm = {size}",
                     f"gamma_ratio = {pt['gamma_ratio']}", f"drag = {drags[letter]}", f"a_A = {a_A!r}",
                     'alpha_model = "growth_rate"',
                     *step_lines([d1, round(d1 * ratio, 6)], pt["gamma_ratio"], drags[letter], a_A), ""]
    write("distinguishability", dist + ["[tau]  # the paper's 19 tau and as many below zero (droplet 2 starting farther out),",
                                        "# where a faster droplet 2 meets droplet 1 at the crossing",
                                        "start = -2.864788975654116", "stop = 2.864788975654116", "count = 37", ""]
          + run_block(30))
    wide = ["# Distinguishable droplets far apart in size: C and F at d2/d1 = 1.1 and 1.2 over a wide tau range",
            "# (down to -12 lambda_F), where equal arrival times put the dips of the equal pair (hom.distinguish).", why,
            'title = "hom: distinguishable droplets, d2/d1 = 1.1 and 1.2 over a wide tau range"', "seed = 1", ""]
    for letter in ("C", "F"):
        pt = PAPER_POINTS[letter]
        for ratio in (1.1, 1.2):
            d1 = pt["diameter_mm"]
            wide += ["[[points]]", f'name = "{letter} d2/d1={ratio:g}"', f"diameter_mm = [{d1}, {round(d1 * ratio, 6)}]",
                     f"gamma_ratio = {pt['gamma_ratio']}", f"drag = {drags[letter]}", f"a_A = {a_A!r}",
                     'alpha_model = "growth_rate"',
                     *step_lines([d1, round(d1 * ratio, 6)], pt["gamma_ratio"], drags[letter], a_A), ""]
    write("distinguishability_wide", wide + ["[tau]", "start = -12.095775", "stop = 2.864789", "count = 48", ""]
          + run_block(20, 20))
    lines = ["# Points along the paper's bath curves for its parameter-space figure (beta-kappa plane):",
             f"# C in {{0.17, 0.33}}, d = 0.6 ... 1.0 mm, at the Gamma where beta = {', '.join(f'{b:g}' for b in TARGET_BETAS)}.",
             why, "# 30 realisations per tau (a 20 % marker is 6 runs).",
             'title = "hom: parameter space along the bath curves"', "seed = 3", ""]
    for drag in (0.17, 0.33):
        for d in DIAMETERS:
            for beta in TARGET_BETAS:
                g = gamma_for_beta(d, drag, beta, a_A)
                if not 0.0 < g < 0.99:
                    continue
                lines += ["[[points]]", f'name = "C={drag} d={d} beta={beta:g}"', f"diameter_mm = {d}",
                          f"gamma_ratio = {g:.6f}", f"drag = {drag}", f"a_A = {a_A!r}",
                          *step_lines(d, float(f"{g:.6f}"), drag, a_A), ""]
    write("parameter_space", lines + TAU + run_block(30))
    parallel_dt = step_for(min(PARALLEL_KAPPA))  # a grid has one step for all its points
    write("parallel", ["# Parallel-walker experiment (the grey region of the paper's beta-kappa figure): two walkers",
                       "# start side by side, 1.2 lambda_F apart, walking in parallel at the free speed, with",
                       "# alpha_hat = 0 (as in Valani & Slim). A (kappa, beta) 'unbinds' when the pair ends uncorrelated.",
                       "# A 20 x 20 grid, so that the boundary can be drawn as a contour.",
                       'title = "hom: parallel walkers on a kappa x beta grid, alpha_hat = 0"', "seed = 1",
                       'experiment = "parallel"', "", "[grid]", f"kappa = {PARALLEL_KAPPA}", f"beta = {PARALLEL_BETA}",
                       "alpha_hat = 0.0", "memory = 6.0", "d_hat_jitter = 0.19", "", "[tau]", "values = [0.0]", "",
                       "[launch]", "separation = 1.2", "", "[run]", "realisations = 4", "t_end = 250.0",
                       f"dt = {parallel_dt:g}   # the grid's lightest droplet: step_for(kappa = {min(PARALLEL_KAPPA):g})", "",
                       "[output]", "chunk_size = 4", ""])


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("coarse", nargs="?", default="data/calibration.nc")
    ap.add_argument("final", nargs="?", default="data/calibration_final.nc")
    args = ap.parse_args()
    main(args.coarse, args.final)
