"""Write the convergence configs of data/convergence/ (README, Numerics): points C and F with the
presets' constants, 40 realisations x 19 tau, paired (one seed), varying one setting at a time:
the quadrature tolerance (the loosest tol that changes no class probability beyond
its error becomes the default) and the time step.

    python tools/make_convergence.py     # then run each: python -m hom.sweep data/convergence/NAME.toml
"""

import pathlib
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[1]
TOLS = {"tol2e-7": 2e-7, "tol1e-6": 1e-6, "tol1e-5": 1e-5, "tol1e-4": 1e-4}
DTS = {"dt32": 1.0 / 32.0}


def point_of(letter):
    paper = tomllib.loads((ROOT / "data" / "presets" / "paper.toml").read_text())
    return next(p for p in paper["points"] if p["name"] == letter)


def config(letter, name, run_extra):
    p = point_of(letter)
    lines = [f'title = "convergence {letter} {name}"', "seed = 5", "[[points]]", f'name = "{letter}"',
             f"d_hat = {p['d_hat']}", f"gamma_ratio = {p['gamma_ratio']}", f"drag = {p['drag']}", f"a_A = {p['a_A']!r}",
             'alpha_model = "growth_rate"', "[tau]", "start = 0.0", "stop = 2.864788975654116", "count = 19",
             "[run]", "realisations = 40", "t_end = 250.0", *[f"{k} = {v!r}" for k, v in run_extra.items()],
             "[output]", "chunk_size = 20", ""]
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
    print(f"wrote {len(list(out.glob('*.toml')))} configs in {out}")


if __name__ == "__main__":
    main()
