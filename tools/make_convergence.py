"""Write the convergence configs of data/convergence/ (README, Numerics): points C and F with the
presets' constants, 40 realisations x 19 tau, paired (one seed), varying one setting at a time:
the quadrature tolerance (the loosest tol that changes no class probability beyond
its error becomes the default) and the time step (halved from the default scheme's). The dip
map's heavy corner and the paper preset (90 realisations) are run with the default scheme at its
step and half of it, and with Heun's at 1/16 and 1/32.

    python tools/make_convergence.py     # then run each: python -m hom.sweep data/convergence/NAME.toml
"""

import argparse

import pathlib
import tomllib

from hom.numerics import DEFAULT_DT

ROOT = pathlib.Path(__file__).resolve().parents[1]
TOLS = {"tol2e-7": 2e-7, "tol1e-6": 1e-6, "tol1e-5": 1e-5, "tol1e-4": 1e-4}
DTS = {f"dt{round(2 / DEFAULT_DT)}": DEFAULT_DT / 2.0}
#: Heun's scheme at its own step and half of it (the scheme comparisons)
HEUN_RUNS = {"heun16": {"integrator": "heun", "dt": 1.0 / 16.0}, "heun32": {"integrator": "heun", "dt": 1.0 / 32.0}}
#: The dip map's corner C = 0.17, d = 1.0 mm, beta = 3 at tau = 0.95 (120 realisations), where the
#: step and the tolerance are varied one at a time: its map settings, dt / 2, tol / 100; and Heun's.
CORNER = "C=0.17 d=1.00 beta=3.00"
CORNER_RUNS = {"corner_base": {}, **{f"corner_{k}": {"dt": v} for k, v in DTS.items()}, "corner_tol1e-6": {"tol": 1e-6},
               **{f"corner_{k}": v for k, v in HEUN_RUNS.items()}}
#: The paper preset at the default scheme's step halved, and with Heun's (the preset itself is data/paper.nc)
PAPER_RUNS = {**{f"paper_{k}": {"dt": v} for k, v in DTS.items()}, **{f"paper_{k}": v for k, v in HEUN_RUNS.items()}}


def point_of(letter):
    paper = tomllib.loads((ROOT / "data" / "presets" / "paper.toml").read_text())
    return next(p for p in paper["points"] if p["name"] == letter)


def toml_lines(table: dict) -> list[str]:
    """``key = value`` lines of a flat table (strings quoted, numbers as Python writes them)."""
    return [f'{k} = "{v}"' if isinstance(v, str) else f"{k} = {v!r}" for k, v in table.items()]


def point_lines(p) -> list[str]:
    """A preset point's table (its bath keys as given there)."""
    return ["[[points]]"] + toml_lines({k: v for k, v in p.items() if k != "dt"})


def config(letter, name, run_extra):
    lines = [f'title = "convergence {letter} {name}"', "seed = 5", *point_lines(point_of(letter)),
             "[tau]", "start = 0.0", "stop = 2.864788975654116", "count = 19",
             "[run]", "realisations = 40", "t_end = 250.0", *toml_lines(run_extra),
             "[output]", "chunk_size = 20", ""]
    return "\n".join(lines)


def corner_config(name, run_extra):
    dip_map = tomllib.loads((ROOT / "data" / "presets" / "dip_map.toml").read_text())
    p = next(p for p in dip_map["points"] if p["name"] == CORNER)
    lines = [f'title = "convergence {CORNER} tau 0.95 {name}"', "seed = 5", *point_lines(p),
             "[tau]", "values = [0.954930]", "[run]", "realisations = 120", "t_end = 250.0",
             *toml_lines(run_extra), "[output]", "chunk_size = 30", ""]
    return "\n".join(lines)


def paper_config(name, run_extra):
    """The paper preset (its text, so its comments stay) with ``run_extra`` added to [run]."""
    head = ["# The paper preset, one setting changed at a time (docs/numerics.md; tools/convergence_table.py).",
            f'title = "convergence paper {name.removeprefix("paper_")}"']
    lines = (ROOT / "data" / "presets" / "paper.toml").read_text().splitlines()
    body = [line for line in lines if not line.startswith(("#", "title ="))]
    at = next(k for k, line in enumerate(body) if line.startswith("t_end")) + 1
    body[at:at] = toml_lines(run_extra)
    return "\n".join(head + body) + "\n"


def main():
    out = ROOT / "data" / "convergence"
    for old in out.glob("*.toml"):
        old.unlink()
    for letter in ("C", "F"):
        for name, tol in TOLS.items():
            (out / f"{letter}_{name}.toml").write_text(config(letter, name, {"tol": tol}))
        for name, dt in DTS.items():
            (out / f"{letter}_{name}.toml").write_text(config(letter, name, {"dt": dt}))
    for name, extra in CORNER_RUNS.items():
        (out / f"{name}.toml").write_text(corner_config(name, extra))
    for name, extra in PAPER_RUNS.items():
        (out / f"{name}.toml").write_text(paper_config(name, extra))
    print(f"wrote {len(list(out.glob('*.toml')))} configs in {out}")


if __name__ == "__main__":
    argparse.ArgumentParser(description=__doc__.strip().splitlines()[0]).parse_args()
    main()
