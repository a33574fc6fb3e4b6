"""Write data/presets/dip_map.toml: the dip map of the bath's parameter plane.

Both drags of the paper (C = 0.17, 0.33), diameters 0.6 to 1.0 mm in 9 steps, and along each
(C, diameter) curve 10 forcings Gamma/Gamma_F spaced evenly in log beta from beta = 3 (a lone
walker covers 2 r_1 by t = 250) to beta = 25 (above the paper's "chasing or uncorrelated"
beta = 20); the paper's six points A-F are added on their own curves with their own Gamma.
a_A = 1.7 (the calibration), the growth-rate alpha, the paper's 19 tau, 30 realisations.
Each point's step is its scheme's rule, hom.numerics.step_for: for etd5, 1/8 halved until it is
at most 0.37 kappa (the rule the map's nine checked points passed, docs/numerics.md).

    python tools/make_dip_map.py
    python tools/make_dip_map.py --integrator heun --out FILE   # the same map for Heun's scheme

With --integrator heun the map is written for Heun's scheme instead (run.integrator = "heun",
run.dt = 1/16, each point's step from Heun's rule, hom.numerics.MAX_DT_PER_KAPPA = 0.2 kappa:
the map's paired checks failed for Heun at dt = 0.43 and 0.248 kappa).
"""

import argparse

import math
import pathlib

import numpy as np

from hom.paper import PAPER_POINTS
from hom.numerics import DEFAULT_INTEGRATOR, STEP_RULES, step_for
from hom.params import CALIBRATED_A_A, from_bath

PRESET = pathlib.Path(__file__).resolve().parents[1] / "data" / "presets" / "dip_map.toml"
DRAGS = (0.17, 0.33)
DIAMETERS = tuple(np.round(np.linspace(0.6, 1.0, 9), 3))
BETA_RANGE = (3.0, 25.0)
FORCINGS = 10
#: the drag of each paper point, as the calibration decided it (data/presets/paper.toml)
PAPER_DRAGS = {"A": 0.33, "B": 0.17, "C": 0.17, "D": 0.17, "E": 0.33, "F": 0.33}


def gamma_for_beta(diameter, drag, beta):
    """beta ~ (1 - Gamma)^-2 along a bath curve, so Gamma for a target beta is closed form."""
    g0 = 0.8
    b0 = from_bath(diameter_mm=diameter, gamma_ratio=g0, drag=drag, a_A=CALIBRATED_A_A).params.beta
    return 1.0 - (1.0 - g0) * math.sqrt(b0 / beta)


def step_lines(diameter, gamma, drag, a_A=CALIBRATED_A_A, integrator=DEFAULT_INTEGRATOR) -> list[str]:
    """A point's ``dt = ...`` line where hom.numerics.step_for gives it a finer step than
    run.dt (none elsewhere); gamma as the preset writes it, so the step is the written point's.
    ``diameter``: one, or each droplet's (the step is the faster-relaxing droplet's)."""
    base, rule = STEP_RULES[integrator]
    kappa = min(from_bath(diameter_mm=d, gamma_ratio=gamma, drag=drag, a_A=a_A).params.kappa
                for d in np.atleast_1d(diameter))
    dt = step_for(kappa, integrator)
    return [f"dt = {dt:g}   # 1/{round(1 / dt)}: kappa < {2 * dt / rule:g}"] if dt != base else []


def point(name, diameter, gamma, drag, integrator=DEFAULT_INTEGRATOR):
    gamma = float(f"{gamma:.6g}")
    step = step_lines(diameter, gamma, drag, integrator=integrator)
    return ["[[points]]", f'name = "{name}"', f"diameter_mm = {diameter:g}", f"gamma_ratio = {gamma:.6g}",
            f"drag = {drag}", f"a_A = {CALIBRATED_A_A}", 'alpha_model = "growth_rate"', *step, ""]


def main(integrator: str = DEFAULT_INTEGRATOR, out: pathlib.Path = PRESET):
    betas = np.geomspace(*BETA_RANGE, FORCINGS)
    lines = [f"# {line}" if line else "#" for line in __doc__.strip().splitlines()[:9]]
    lines += ["# Written by tools/make_dip_map.py.", 'title = "hom: the dip map of the bath parameter plane"',
              "seed = 28", ""]
    for drag in DRAGS:
        for d in DIAMETERS:
            for beta in betas:
                g = gamma_for_beta(d, drag, beta)
                lines += point(f"C={drag} d={d:.2f} beta={beta:.2f}", d, g, drag, integrator)
    for letter, drag in PAPER_DRAGS.items():
        pt = PAPER_POINTS[letter]
        lines += point(letter, pt["diameter_mm"], pt["gamma_ratio"], drag, integrator)
    lines += ["[tau]", "start = 0.0", "stop = 2.864788975654116   # 18 / 2 pi lambda_F", "count = 19", "",
              "[run]", "realisations = 30", "t_end = 250.0",
              *([f'integrator = "{integrator}"'] if integrator != DEFAULT_INTEGRATOR else []),
              "", "[output]", "chunk_size = 30", ""]
    out.write_text("\n".join(lines))
    print(f"wrote {out}: {sum(1 for x in lines if x == '[[points]]')} points")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("--integrator", choices=tuple(STEP_RULES), default=DEFAULT_INTEGRATOR,
                    help="the scheme the map is written for")
    ap.add_argument("--out", type=pathlib.Path, default=None, help=f"where to write it (default: {PRESET.name})")
    args = ap.parse_args()
    if args.integrator != DEFAULT_INTEGRATOR and args.out is None:
        ap.error(f"--integrator {args.integrator} needs --out (the shipped preset is {DEFAULT_INTEGRATOR}'s)")
    main(args.integrator, args.out or PRESET)
