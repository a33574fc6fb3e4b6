"""Print the README's data tables (markdown) from the shipped datasets.

    python tools/readme_tables.py calibration | against | held_out | beyond | splitter
"""

import json
import pathlib
import sys

import numpy as np

import hom.analysis as analysis

DATA = pathlib.Path(__file__).resolve().parents[1] / "data"
RUNS = pathlib.Path(__file__).resolve().parents[1] / "runs"


def _classes(cs):
    return ", ".join(c.replace("_", " ") for c in cs) or "uncorrelated only"


def calibration():
    coarse = analysis.calibration_table(analysis.open_sweep(DATA / "calibration.nc"))
    fine = analysis.calibration_table(analysis.open_sweep(DATA / "calibration_fine.nc"))
    for title, rows in (("Coarse pass (10 realisations)", coarse), ("Fine pass (30 realisations)", fine)):
        choice = analysis.choose_constants(rows)
        print(f"\n{title}: chosen a_A = {choice['a_A']:g}. Sum over the six points of each point's best score over C:\n")
        print("| a_A | total (max 12) | class score (max 6) | family score (max 6) |")
        print("|---|---|---|---|")
        for a, t in choice["totals"].items():
            mark = " **chosen**" if abs(float(a) - choice["a_A"]) < 1e-9 else ""
            print(f"| {float(a):.3f}{mark} | {t[0]:.2f} | {t[1]:.2f} | {t[2]:.2f} |")
        print("\nPer point: the chosen a_A, and the a_A that point alone would pick:\n")
        print("| point | chosen C | total | classes seen | dips (λ_F) | paper | point's own best a_A (C, total) |")
        print("|---|---|---|---|---|---|---|")
        for letter, p in choice["points"].items():
            paper = _classes(sorted(analysis.PAPER_CLASSES[letter]))
            dips = ", ".join(f"{t:.2f}" for t in p["dip_taus"]) or "—"
            pd = analysis.PAPER_DIPS[letter]
            pdips = ", ".join("?" if t is None else f"{t:g}" for t in pd)
            print(f"| {letter} | {p['drag']} | {p['total']:.2f} | {_classes(p['classes_seen'])} | {dips} | {paper}; dips {pdips} | "
                  f"{p['own_best_a_A']:.3g} ({p['own_best_drag']}, {p['own_best_total']:.2f}) |")


def against():
    ds = analysis.open_sweep(DATA / "paper.nc")
    seen = analysis.classes_seen(ds)
    print("| point | C | β | classes seen (> 20 %) | dip τ (λ_F) | depth | visibility | width (λ_F) | filled by | paper |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for row in analysis.dip_table(ds):
        k = [str(n) for n in ds.point_name.values].index(row["point"])
        letter = row["point"]
        pd = ", ".join("?" if t is None else f"{t:g}" for t in analysis.PAPER_DIPS[letter])
        width = "open" if row.get("open") else f"{row['width']:.2f}"
        print(f"| {letter} | {float(ds.drag[k]):g} | {float(ds.beta[k]):.2f} | {_classes(seen[letter]['classes'])} | "
              f"{row['tau']:.2f} | {row['depth']:.2f} | {row['visibility']:.2f} | {width} | "
              f"{', '.join(c.replace('_', ' ') for c in row['classes']) or '—'} | "
              f"{_classes(sorted(analysis.PAPER_CLASSES[letter]))}; dips {pd} |")


def held_out():
    before = analysis.held_out_table(analysis.open_sweep(RUNS / "paper_before.nc"))
    after = analysis.held_out_table(analysis.open_sweep(DATA / "paper.nc"))
    print("| case (paper's trajectory figure) | grid τ | before: a_A = √2, earlier classifier | after: a_A = 1.7, this classifier |")
    print("|---|---|---|---|")
    for b, a in zip(before, after):
        def cell(r):
            top = "" if r["most_frequent"] == r["paper_class"] else f"; most: {r['most_frequent'].replace('_', ' ')}"
            return f"{'yes' if r['appears'] else 'no'}, {r['count']}/{r['n']}{top}"
        print(f"| {a['point']} τ = {a['paper_tau']:.2f} {a['paper_class'].replace('_', ' ')} | {a['grid_tau']:.2f} | "
              f"{cell(b)} | {cell(a)} |")


def beyond():
    inp = analysis.open_sweep(DATA / "paper.nc")
    out = analysis.open_sweep(DATA / "out_of_phase.nc")
    print("| point | in phase: dips (τ: classes) | out of phase: dips (τ: classes) |")
    print("|---|---|---|")
    rows_in, rows_out = analysis.dip_table(inp), analysis.dip_table(out)
    for name in [str(n) for n in inp.point_name.values]:
        def cells(rows):
            d = [r for r in rows if r["point"] == name and r["depth"] > 0]
            return "; ".join(f"{r['tau']:.2f} ({r['depth']:.2f}): {', '.join(c.replace('_', ' ') for c in r['classes']) or '—'}"
                             for r in d) or "none"
        print(f"| {name} | {cells(rows_in)} | {cells(rows_out)} |")
    ang = analysis.open_sweep(DATA / "angles.nc")
    print("\n| angle | dips at point C (τ (depth): classes) |")
    print("|---|---|")
    rows = analysis.dip_table(ang)
    for a in ang.angle.values:
        d = [r for r in rows if r["angle"] == float(a) and r["depth"] > 0]
        print(f"| {a:g}° | " + ("; ".join(f"{r['tau']:.2f} ({r['depth']:.2f}): {', '.join(c.replace('_', ' ') for c in r['classes']) or '—'}"
                                          for r in d) or "none") + " |")


def splitter():
    with_ = analysis.open_sweep(DATA / "splitter.nc")
    without = analysis.open_sweep(DATA / "paper.nc").sel(point=[2])
    print("| run | dip τ (λ_F) | depth | visibility | width (λ_F) | filled by |")
    print("|---|---|---|---|---|---|")
    for label, ds in (("without splitter", without), ("with splitter", with_)):
        for r in analysis.dip_table(ds):
            if r["depth"] <= 0:
                continue
            width = "open" if r.get("open") else f"{r['width']:.2f}"
            print(f"| {label} | {r['tau']:.2f} | {r['depth']:.2f} | {r['visibility']:.2f} | {width} | "
                  f"{', '.join(c.replace('_', ' ') for c in r['classes']) or '—'} |")
    flips = json.loads(with_.attrs["config_json"])
    print(f"\n(seed {flips['seed']})")


if __name__ == "__main__":
    {"calibration": calibration, "against": against, "held_out": held_out, "beyond": beyond,
     "splitter": splitter}[sys.argv[1]]()
