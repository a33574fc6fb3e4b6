"""Print the README's data tables (markdown) from the shipped datasets.

    python tools/readme_tables.py calibration | against | held_out | beyond | splitter
"""

import argparse

import json
import pathlib
import sys

import numpy as np

import hom.analysis as analysis
import hom.calibration as calibration_rules
from hom.paper import FEATURES, PAPER_CLASSES, PAPER_DIPS

DATA = pathlib.Path(__file__).resolve().parents[1] / "data"


def _classes(cs):
    return ", ".join(c.replace("_", " ") for c in cs) or "uncorrelated only"


def calibration():
    coarse_rows = calibration_rules.score_table(analysis.open_sweep(DATA / "calibration.nc"))
    coarse_choice, finalists = calibration_rules.finalists(coarse_rows)
    final_rows = calibration_rules.score_table(analysis.open_sweep(DATA / "calibration_final.nc"))
    choice = calibration_rules.choose(final_rows, coarse_choice)
    for title, rows in (("Coarse pass (10 realisations)", coarse_rows), ("Finalists (90 realisations)", final_rows)):
        table = calibration_rules.totals(rows)
        print(f"\n{title}: total score (sum over the six points of each point's best score over C, max 6) "
              "+- its standard error, and each point's score (its C):\n")
        print("| a_A | total | " + " | ".join("ABCDEF") + " |")
        print("|---|---|" + "---|" * 6)
        for a, t in table.items():
            mark = " **chosen**" if abs(a - choice["a_A"]) < 1e-9 and rows is final_rows else ""
            cells = " | ".join(f"{t['picks'][k]['score']:.2f} ({t['picks'][k]['drag']:g})" for k in "ABCDEF")
            print(f"| {a:g}{mark} | {t['total']:.2f} ± {t['error']:.2f} | {cells} |")
    print(f"\nCoarse choice a_A = {coarse_choice:g}; finalists {finalists}. Chosen a_A = {choice['a_A']:g}, "
          f"{choice.get('a_A_margin_sigma', float('nan')):.1f} sigma above a_A = {choice.get('runner_up_a_A')}.\n")
    print("| point | C | β | score ± error | features (value in window) | other C: score | margin (σ) |")
    print("|---|---|---|---|---|---|---|")
    for letter, p in choice["points"].items():
        feats = "; ".join(f"{'+'.join(c.replace('_', ' ') for c in cls)} {w[0]:.2f}–{w[1]:.2f}: {v:.2f}"
                          for (cls, _), w, v in zip(FEATURES[letter], p["windows"], p["features"]))
        other = f"{p['other_score']:.2f} (C = {p['other_drag']:g})" if "other_score" in p else "β < 3"
        print(f"| {letter} | {p['drag']:g} | {p['beta']:.2f} | {p['score']:.2f} ± {p['error']:.2f} | {feats} | "
              f"{other} | {p['drag_margin_sigma']:.1f} |")
    print("\nWithin 2σ: " + ("; ".join(calibration_rules.undecided(choice)) or "none"))


def against():
    ds = analysis.open_sweep(DATA / "paper.nc")
    seen = analysis.classes_seen(ds)
    print("| point | C | β | classes seen (> 20 %) | dip τ (λ_F) | depth | visibility | width (λ_F) | filled by | paper |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for row in analysis.dip_table(ds):
        k = [str(n) for n in ds.point_name.values].index(row["point"])
        letter = row["point"]
        pd = ", ".join("?" if t is None else f"{t:g}" for t in PAPER_DIPS[letter])
        width = "open" if row.get("open") else f"{row['width']:.2f}"
        print(f"| {letter} | {float(ds.drag[k]):g} | {float(ds.beta[k]):.2f} | {_classes(seen[letter]['classes'])} | "
              f"{row['tau']:.2f} | {row['depth']:.2f} | {row['visibility']:.2f} | {width} | "
              f"{', '.join(c.replace('_', ' ') for c in row['classes']) or '—'} | "
              f"{_classes(sorted(PAPER_CLASSES[letter]))}; dips {pd} |")


def held_out():
    rows = calibration_rules.held_out_table(analysis.open_sweep(DATA / "paper.nc"))
    print("| case (paper's trajectory figure) | grid τ | appears | runs of that class | most frequent class there |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['point']} τ = {r['paper_tau']:.2f} {r['paper_class'].replace('_', ' ')} | {r['grid_tau']:.2f} | "
              f"{'yes' if r['appears'] else 'no'} | {r['count']}/{r['n']} | {r['most_frequent'].replace('_', ' ')} |")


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
    without = analysis.open_sweep(DATA / "paper.nc").isel(point=[2])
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
    tables = {"calibration": calibration, "against": against, "held_out": held_out, "beyond": beyond,
              "splitter": splitter}
    ap = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    ap.add_argument("table", choices=list(tables))
    tables[ap.parse_args().table]()
