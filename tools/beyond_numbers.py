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

DATA = Path(__import__("os").environ.get("HOM_DATA", Path(__file__).resolve().parents[1] / "data"))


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


#: The dips followed in data/noise_bound.nc: point -> its noise-free dips' tau there [lambda_F].
BOUND_DIPS = {"A": (0.0,), "C": (0.95493, 2.148592), "F": (0.0, 2.546479)}


def noise_numbers():
    import xarray as xr

    ds = analysis.open_sweep(DATA / "noise.nc")
    f = noise.followed_dips(ds)
    jitter = xr.open_dataset(DATA / "noise_jitter.nc")
    r1 = float(analysis.config_of(ds)["launch"]["r1"])
    pred = noise.predicted_visibility(f, analysis.open_sweep(DATA / "noise_fine.nc"), jitter, ds.tau.values, r1=r1)
    bath = Bath()
    eps = list(f.noise.values)
    shown = [e for e in (0.0, 1e-6, 1e-5, 1e-4, 1e-3) if e in eps]
    print(f"Noise from the launch ({f.attrs['realisations']} realisations; 68 % intervals over realisation "
          "resamples; the prediction: the noise-free curve of data/noise_fine.nc smeared by the lone walkers' jitter)\n")
    print("| point | dip τ₀ | filled by (ε = 0) | visibility at ε = " + ", ".join(f"{e:g}" for e in shown)
          + " | predicted | halved at ε | predicted halving | in mm²/s |")
    print("|---|---|---|---|---|---|---|---|")
    for d in range(f.sizes["dip"]):
        vis = "; ".join(f"{f.visibility.values[d][eps.index(e)]:.2f} [{f.visibility_low.values[d][eps.index(e)]:.2f}, "
                        f"{f.visibility_high.values[d][eps.index(e)]:.2f}]" for e in shown)
        p = ", ".join(f"{pred[d][eps.index(e)]:.2f}" for e in shown)
        half = float(f.halving_noise[d])
        text = noise.halving_text(half, float(f.halving_low[d]), float(f.halving_high[d]))
        mm2 = bath.diffusivity_mm2_per_s(half, float(f.memory[d])) if np.isfinite(half) else np.nan
        print(f"| {f.point_name.values[d]} | {float(f.tau[d]):.2f} | {f.classes.values[d].replace('_', ' ')} | {vis} | "
              f"{p} | {text} | {noise.halving_text(noise.halving(f.noise.values, pred[d]))} | "
              f"{f'{mm2:.2g}' if np.isfinite(mm2) else '—'} |")
    gap = pred - f.visibility.values
    print(f"\npredicted minus measured visibility over every dip and eps: {np.nanmin(gap):+.2f} to {np.nanmax(gap):+.2f}")
    sigma = noise.jitter_spread(jitter)
    print(f"\nThe jitter σ_τ (λ_F) of {jitter.sizes['pair']} lone-walker pairs at r₁ = {r1:g} (1/k_F), and its "
          "log-log slopes in ε (at r₁ = 100) and in r₁ (at the middle ε):\n")
    cols = [e for e in jitter.noise.values if e <= 1e-4]
    print("| point | " + " | ".join(f"ε = {e:g}" for e in cols) + " | slope in ε | slope in r₁ (r₁ = "
          + ", ".join(f"{r:g}" for r in jitter.r1.values) + ") |")
    print("|---|" + "---|" * (len(cols) + 2))
    slopes = noise.scaling_exponents(jitter.sel(noise=cols))
    for name in jitter.point.values:
        row = " | ".join(f"{float(sigma.sel(point=name, r1=r1, noise=e)):.3f}" for e in cols)
        print(f"| {name} | {row} | {slopes[str(name)][0]:.2f} | {slopes[str(name)][1]:.2f} |")
    s = noise.bound_survival(analysis.open_sweep(DATA / "noise_bound.nc"))
    print("\nNoise from the encounter (data/noise_bound.nc, t = 500): share of runs ending bound, ± Wilson 1σ, "
          "at the noise-free dips\n")
    print("| point | τ | bound family at ε = 0 | " + " | ".join(f"ε = {e:g}" for e in s.noise.values)
          + " | bound share halved at ε |")
    print("|---|---|---|" + "---|" * (s.sizes["noise"] + 1))
    for name, taus in BOUND_DIPS.items():
        for tau in taus:
            cell = s.sel(point=name).sel(tau=tau, method="nearest")
            fam = [str(x) for x in cell.family.values if x != "bound" and float(cell.share.sel(family=x)[0]) > 0.1]
            row = " | ".join(f"{float(cell.share.sel(family='bound')[k]):.2f} ± {float(cell.share_error.sel(family='bound')[k]):.2f}"
                             for k in range(s.sizes["noise"]))
            half = noise.halving(s.noise.values, cell.share.sel(family="bound").values)
            print(f"| {name} | {float(cell.tau):.2f} | {', '.join(fam) or '—'} | {row} | {noise.halving_text(half)} |")


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("table", choices=("dip_map", "noise"), help="which section's numbers")
    {"dip_map": dip_map_numbers, "noise": noise_numbers}[ap.parse_args().table]()
