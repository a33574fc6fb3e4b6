"""The numbers of the docs' dip-map and noise sections (docs/beyond.md), from the shipped
datasets: per drag, where dips live and which family fills the most visible one; the paper's
A-F in the map; each noise-free dip's visibility against eps and the eps that halves it, in
model units and mm^2/s.

    python tools/beyond_numbers.py dip_map | noise
"""

import argparse

import sys
from pathlib import Path

import numpy as np

from hom import analysis, dipmap, noise
from hom.params import Bath

DATA = Path(__file__).resolve().parents[1] / "data"


def _counts(counts: dict) -> str:
    return ", ".join(f"{k} {n}" for k, n in counts.items() if n) or "—"


def dip_map_numbers():
    ds = analysis.open_sweep(DATA / "dip_map.nc")
    rows = analysis.dip_table(ds)
    table = dipmap.map_table(ds, rows)
    print("| C | points | with a dip | visibility > 0.5 | median dips | above 20 % at some τ (the paper's markers) "
          "| family of the most visible dip |")
    print("|---|---|---|---|---|---|---|")
    for drag, v in dipmap.where_dips_live(table).items():
        print(f"| {drag:g} | {v['points']} | {v['with_dip']} | {v['visibility_above_half']} | {v['median_dips']:g} | "
              f"{_counts(v['seen'])} | {_counts(v['families'])} |")
    print("\n| C | β range | points | with a dip | visibility > 0.5 | above 20 % at some τ (the paper's markers) "
          "| most visible dip filled by |")
    print("|---|---|---|---|---|---|---|")
    for drag in sorted({float(c) for c in table.drag.values}):
        for lo, hi in ((3, 5), (5, 10), (10, 20), (20, 26)):
            sel = np.flatnonzero(np.isclose(table.drag.values, drag) & (table.beta.values >= lo - 1e-9)
                                 & (table.beta.values < hi))
            sub = table.isel(point=sel)
            fams = [dipmap.FAMILY_CODES[int(f)] for f in sub.deepest_family.values]
            count = _counts({f: fams.count(f) for f in dipmap.FAMILY_CODES})
            print(f"| {drag:g} | [{lo}, {hi}) | {sub.sizes['point']} | {int((sub.n_dips > 0).sum())} | "
                  f"{int((sub.deepest_visibility > 0.5).sum())} | {_counts(dipmap.seen_counts(sub))} | {count} |")
    print("\n| point | β | above 20 % at some τ | dips (τ: visibility ± error, filled by) |")
    print("|---|---|---|---|")
    seen = analysis.classes_seen(ds)
    for letter in dipmap.PAPER_LETTERS:
        mine = [r for r in rows if r["point"] == letter and r["depth"] > 0]
        text = "; ".join(f"{r['tau']:.2f}: {r['visibility']:.2f} ± {r.get('visibility_error', np.nan):.2f}, "
                         f"{', '.join(c.replace('_', ' ') for c in r['classes']) or '—'}" for r in mine) or "none"
        classes = ", ".join(c.replace("_", " ") for c in seen[letter]["classes"]) or "none"
        print(f"| {letter} | {float(table.beta.sel(point=letter)):.2f} | {classes} | {text} |")


def noise_numbers():
    ds = analysis.open_sweep(DATA / "noise.nc")
    f = noise.followed_dips(ds)
    bath = Bath()
    print("| point | dip τ₀ | filled by (ε = 0) | visibility at ε = 0, 1e-6, 1e-5, 1e-4, 1e-3 | halved at ε | in mm²/s |")
    print("|---|---|---|---|---|---|")
    eps = list(f.noise.values)
    for d in range(f.sizes["dip"]):
        vis = ", ".join(f"{f.visibility.values[d][eps.index(e)]:.2f} ± {f.visibility_error.values[d][eps.index(e)]:.2f}"
                        for e in (0.0, 1e-6, 1e-5, 1e-4, 1e-3) if e in eps)
        half = float(f.halving_noise[d])
        mm2 = bath.diffusivity_mm2_per_s(half, float(f.memory[d]))
        half_txt = f"{half:.2g}" if np.isfinite(half) else "—"
        mm2_txt = f"{mm2:.2g}" if np.isfinite(mm2) else "—"
        print(f"| {f.point_name.values[d]} | {float(f.tau[d]):.2f} | {f.classes.values[d].replace('_', ' ')} | {vis} | "
              f"{half_txt} | {mm2_txt} |")
    unresolved = analysis.probabilities(ds).probability.sel(outcome_class="unresolved").max("tau")
    print("\nlargest P(unresolved) over tau, per point, at eps = 0 and at the smallest nonzero eps:")
    for name in unresolved.point.values:
        u = unresolved.sel(point=name).values
        print(f"  {name}: {100 * u[0]:.1f} %, {100 * u[1]:.1f} % (eps = {eps[1]:g})")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("table", choices=("dip_map", "noise"), help="which section's numbers")
    {"dip_map": dip_map_numbers, "noise": noise_numbers}[ap.parse_args().table]()
