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


def _medians(a: float, b: float) -> str:
    return f"{a:g} dips per point at both drags" if a == b else f"{a:g} and {b:g} dips per point"


def _seen_in(table, drag, lo, hi):
    sel = np.flatnonzero(np.isclose(table.drag.values, drag) & (table.beta.values >= lo - 1e-9) & (table.beta.values < hi))
    return table.isel(point=sel)


def dip_map_numbers(section: bool = False):
    """The dip map's tables (and, with ``section``, the whole section of docs/beyond.md up to
    its numerics, with every count in its words computed here)."""
    ds = analysis.open_sweep(DATA / "dip_map.nc")
    rows = analysis.dip_table(ds)
    table = dipmap.map_table(ds, rows)
    live = dipmap.where_dips_live(table)
    out = []
    out.append("| C | points | with a dip | visibility > 0.5 | median dips | above 20 % at some τ (the paper's markers) "
               "| family of the most visible dip |")
    out.append("|---|---|---|---|---|---|---|")
    for drag, v in live.items():
        out.append(f"| {drag:g} | {v['points']} | {v['with_dip']} | {v['visibility_above_half']} | {v['median_dips']:g} | "
                   f"{_counts(v['seen'])} | {_counts(v['families'])} |")
    by_beta = ["| C | β range | points | with a dip | visibility > 0.5 | above 20 % at some τ (the paper's markers) "
               "| most visible dip filled by |", "|---|---|---|---|---|---|---|"]
    bins = ((3, 5), (5, 10), (10, 20), (20, 26))
    for drag in sorted({float(c) for c in table.drag.values}):
        for lo, hi in bins:
            sub = _seen_in(table, drag, lo, hi)
            fams = [dipmap.FAMILY_CODES[int(f)] for f in sub.deepest_family.values]
            count = _counts({f: fams.count(f) for f in dipmap.FAMILY_CODES})
            by_beta.append(f"| {drag:g} | [{lo}, {hi}) | {sub.sizes['point']} | {int((sub.n_dips > 0).sum())} | "
                           f"{int((sub.deepest_visibility > 0.5).sum())} | {_counts(dipmap.seen_counts(sub))} | {count} |")
    paper = ["| point | β | above 20 % at some τ | dips (τ: visibility ± error, filled by) |", "|---|---|---|---|"]
    seen = analysis.classes_seen(ds)
    for letter in dipmap.PAPER_LETTERS:
        mine = [r for r in rows if r["point"] == letter and r["depth"] > 0]
        text = "; ".join(f"{r['tau']:.2f}: {r['visibility']:.2f} ± {r.get('visibility_error', np.nan):.2f}, "
                         f"{', '.join(c.replace('_', ' ') for c in r['classes']) or '—'}" for r in mine) or "none"
        classes = ", ".join(c.replace("_", " ") for c in seen[letter]["classes"]) or "none"
        paper.append(f"| {letter} | {float(table.beta.sel(point=letter)):.2f} | {classes} | {text} |")
    if not section:
        print("\n".join(out + [""] + by_beta + [""] + paper))
        return
    n_dips = sum(1 for r in rows if r["depth"] > 0)
    lo17, lo33 = _seen_in(table, 0.17, 3, 5), _seen_in(table, 0.33, 3, 5)
    mid17, mid33 = _seen_in(table, 0.17, 5, 10), _seen_in(table, 0.33, 5, 10)
    hi17, hi33 = _seen_in(table, 0.17, 10, 20), _seen_in(table, 0.33, 10, 20)
    top = table.isel(point=np.flatnonzero(table.beta.values >= 20 - 1e-9))
    sc = dipmap.seen_counts
    s17, s33 = live[0.17], live[0.33]
    v17_low = int((_seen_in(table, 0.17, 3, 10).deepest_visibility > 0.5).sum())
    n17_low = _seen_in(table, 0.17, 3, 10).sizes["point"]
    v17_high = int((_seen_in(table, 0.17, 10, 26).deepest_visibility > 0.5).sum())
    n17_high = _seen_in(table, 0.17, 10, 26).sizes["point"]
    only_chasing17 = sum(1 for f in dipmap.seen_families(hi17) if f == ["chasing"])
    commit = str(ds.attrs.get("git_commit", "?"))[:7]
    print(f"""## Where do HOM-like dips live? The dip map

The paper measured six points and found dips at all of them. Preset `dip_map` asks whether that
is generic: both drags (C = 0.17 and 0.33), droplet diameters 0.6–1.0 mm in nine steps, and along
each (C, diameter) curve ten forcings Γ/Γ_F spaced evenly in log β from β = 3 (the paper's lower
limit) to β = 25 (above its "chasing or uncorrelated" β = 20), with A–F added on their own
curves: 186 points × 19 τ × 30 realisations, a_A = 1.7, the growth-rate α (`data/dip_map.nc`, made
by {commit}; its {n_dips} dips with their errors and significance in `data/dip_map_dips.nc`;
`notebooks/dip_map.py`; the tables below are `python tools/beyond_numbers.py dip_map`). A dip is
one the calibrated detector finds (family-wise 5 % on flat curves; the dataset page), so a
shallow wiggle of 30 runs is not counted.

```{{figure}} _static/figures/dip_map_bath.png
:alt: the dip map over (diameter, Γ/Γ_F)

The dip map over (diameter, Γ/Γ_F), one row per drag C (`data/dip_map.nc`, 30 realisations per
τ): the most visible dip's visibility, the number of dips, and the family filling the most
visible dip; the paper's points A–F starred. Click for full size.
```

```{{figure}} _static/figures/dip_map_beta_kappa.png
:alt: the dip map on the paper's (κ, β) axes

The same map on the paper's (κ, β) axes (β logarithmic; dashed β = 3, dotted β = 20), to lay over
its parameter-space figure. Click for full size.
```

{chr(10).join(out)}

By β along the curves:

{chr(10).join(by_beta)}

The paper's six points in the map, each dip with its error:

{chr(10).join(paper)}

**Against the paper, by its own statistic.** The paper's parameter-space figure marks, at each
point, every family seen with probability above 20 % at some τ in 0 ≤ τ ≤ 18/2π, and says of
it: at C = 0.17, orbiting at low memory, promenading at mid memory and "only chasing" at high
memory; at C = 0.33, promenading and orbiting at low memory, promenading and chasing at mid
memory, only chasing at high memory; above β = 20, chasing or uncorrelated. The map, read the
same way (the "above 20 %" column): at C = 0.17 and β < 5, {sc(lo17)['orbiting']} of
{lo17.sizes['point']} points have orbits above 20 % and {sc(lo17)['promenading']} promenaders; from 5
to 10, {sc(mid17)['promenading']} of {mid17.sizes['point']} have promenaders; from 10 to 20,
{sc(hi17)['chasing']} of {hi17.sizes['point']} have chasers ({only_chasing17} chasers alone) and
{sc(hi17)['none']} no class above 20 % at all. At C = 0.33 and β < 5, {sc(lo33)['promenading']} of
{lo33.sizes['point']} have promenaders and {sc(lo33)['orbiting']} orbits; from 5 to 10,
{sc(mid33)['promenading']} of {mid33.sizes['point']} promenaders and {sc(mid33)['chasing']} chasers;
from 10 to 20, {sc(hi33)['chasing']} of {hi33.sizes['point']} chasers and {sc(hi33)['promenading']}
promenaders. Above β = 20, {sc(top)['chasing']} of {top.sizes['point']} points have chasers and
{sc(top)['none']} none: the paper's "chasing or uncorrelated". So the map agrees with the paper's
statistic family by family and band by band, with one difference: at C = 0.17, β 10–20, where
the paper has only chasing, {sc(hi17)['none']} of {hi17.sizes['point']} points have no class above
20 % (no class in more than 6 of the 30 runs at any τ) and {sc(hi17)['promenading']} keep
promenaders. The family that fills each point's *most visible* dip (the last column) is a
different statistic, one the paper does not use; it ranks orbits lower at C = 0.33, β < 5
(orbits fill the most visible dip at {sum(1 for f in lo33.deepest_family.values if dipmap.FAMILY_CODES[int(f)] == 'orbiting')} of
{lo33.sizes['point']} points there, where {sc(lo33)['orbiting']} have orbits above 20 %): at
{sum(1 for f in lo33.deepest_family.values if dipmap.FAMILY_CODES[int(f)] == 'promenading')} of them the promenading dip is the
more visible one.

In numbers: **HOM-like dips are generic in walker pairs.** {s17['with_dip'] + s33['with_dip']} of the
186 points have at least one dip ({s17['with_dip']} of {s17['points']} at C = 0.17, {s33['with_dip']} of
{s33['points']} at C = 0.33), with a median of {_medians(s17['median_dips'], s33['median_dips'])}. How visible they
are depends on the drag and on β: at C = 0.33, {s33['visibility_above_half']} of {s33['points']} points
have a dip more visible than the classical bound 0.5; at C = 0.17, {s17['visibility_above_half']} of
{s17['points']} do, nearly all of them below β = 10 ({v17_low} of {n17_low} there, {v17_high} of
{n17_high} at β ≥ 10). The six paper points sit where the map puts their families (the table
above).
""")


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
    ap.add_argument("--section", action="store_true",
                    help="dip_map: print the whole dip-map section of docs/beyond.md, its words' counts computed")
    args = ap.parse_args()
    dip_map_numbers(args.section) if args.table == "dip_map" else noise_numbers()
