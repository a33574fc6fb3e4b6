"""Write the convergence configs of data/convergence/ (README, Numerics): points C and F with the
presets' constants, 40 realisations x 19 tau, paired (one seed), varying one setting at a time:
the quadrature tolerance (the loosest tol that changes no class probability beyond
its error becomes the default) and the time step.

    python tools/make_convergence.py     # then run each: python -m hom.sweep data/convergence/NAME.toml
"""

import argparse

import pathlib
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[1]
TOLS = {"tol2e-7": 2e-7, "tol1e-6": 1e-6, "tol1e-5": 1e-5, "tol1e-4": 1e-4}
DTS = {"dt32": 1.0 / 32.0}
#: The dip map's corner C = 0.17, d = 1.0 mm, beta = 3 at tau = 0.95 (120 realisations), where the
#: step and the tolerance are varied one at a time: its map settings, dt / 2, tol / 100.
CORNER = "C=0.17 d=1.00 beta=3.00"
CORNER_RUNS = {"corner_base": {}, "corner_dt32": {"dt": 1.0 / 32.0}, "corner_tol1e-6": {"tol": 1e-6}}


def point_of(letter):
    paper = tomllib.loads((ROOT / "data" / "presets" / "paper.toml").read_text())
    return next(p for p in paper["points"] if p["name"] == letter)


def point_lines(p) -> list[str]:
    """A preset point's table (its bath keys as given there)."""
    return ["[[points]]"] + [f"{k} = {v!r}" if not isinstance(v, str) else f'{k} = "{v}"' for k, v in p.items()
                             if k != "dt"]


def config(letter, name, run_extra):
    lines = [f'title = "convergence {letter} {name}"', "seed = 5", *point_lines(point_of(letter)),
             "[tau]", "start = 0.0", "stop = 2.864788975654116", "count = 19",
             "[run]", "realisations = 40", "t_end = 250.0", *[f"{k} = {v!r}" for k, v in run_extra.items()],
             "[output]", "chunk_size = 20", ""]
    return "\n".join(lines)


def corner_config(name, run_extra):
    dip_map = tomllib.loads((ROOT / "data" / "presets" / "dip_map.toml").read_text())
    p = next(p for p in dip_map["points"] if p["name"] == CORNER)
    lines = [f'title = "convergence {CORNER} tau 0.95 {name}"', "seed = 5", *point_lines(p),
             "[tau]", "values = [0.954930]", "[run]", "realisations = 120", "t_end = 250.0",
             *[f"{k} = {v!r}" for k, v in run_extra.items()], "[output]", "chunk_size = 30", ""]
    return "\n".join(lines)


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
    print(f"wrote {len(list(out.glob('*.toml')))} configs in {out}")


if __name__ == "__main__":
    argparse.ArgumentParser(description=__doc__.strip().splitlines()[0]).parse_args()
    main()
