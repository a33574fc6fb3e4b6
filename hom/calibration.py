"""The calibration of the paper's unstated constants (a_A for all points, C per point): score and
decision rule, fixed before the runs they judge (docs/results.md "The calibration", docs/model.md 3).

Score. The paper names, at each of its points A-F, which class makes each dip and (mostly) where
the dip is. Each such statement is a *feature*: a set of classes and a tau window [lambda_F].
A feature's value is the probability mass of its classes inside its window, the mean over the
window's tau of P(classes | tau), in [0, 1]: a class earns a dip only where it fills it. Where
the paper gives no position (points E and F) the window is the best-placed run of
FREE_WINDOW_TAUS consecutive tau. A point's score is the mean of its features' values; the
standard error of a feature's value is the binomial one, summed over its window's tau, with
q = (count + 1/2) / (n + 1) so that no count gives a zero error.

Decision rule.
1. Candidates: a point under (a_A, C) only where its beta >= 3 (the paper ran nothing below);
   an a_A only where every point has a candidate.
2. Coarse pass (COARSE_A_GRID x both C, 10 realisations, seed 2): the finalists are the a_A with
   the largest total (the sum over points of the best score any admissible C gives there) and
   its two grid neighbours.
3. Finalists (those a_A x both C, every point, 90 realisations, seed 3; these datasets ship):
   a_A = the finalist with the largest total; then at each point the admissible C with the
   larger score. Exact ties go to the a_A nearer the coarse choice and to the smaller C.
4. Every decision is reported with its margin in standard errors (independent runs: the errors
   add in quadrature); a margin under 2 is reported as not decided beyond 2 sigma, and the rule's
   choice stands.
"""

from __future__ import annotations

import math

import numpy as np
import xarray as xr

from hom.analysis import CLASSES, probabilities
from hom.paper import FEATURES, PAPER_HELD_OUT

#: Lowest beta of a candidate: "All simulations were performed for beta >= 3" (the paper).
MIN_BETA = 3.0
COARSE_A_GRID = (1.4, 1.55, 1.7, 1.85, 2.0, 2.2, 2.4, 2.6, 2.8)
DRAGS = (0.17, 0.33)
#: A window of unstated position spans this many consecutive tau of the paper's grid (0.48 lambda_F).
FREE_WINDOW_TAUS = 4
#: A margin below this many standard errors is reported as undecided by the data.
DECIDED_SIGMA = 2.0

def _feature(tau, prob_counts, n, classes, window):
    """(value, standard error, window used) of one feature from counts [tau, class]."""
    counts = sum(prob_counts[c] for c in classes)
    q = counts / n
    q_err = (counts + 0.5) / (n + 1.0)
    var = q_err * (1.0 - q_err) / n
    if window is None:
        k = min(FREE_WINDOW_TAUS, tau.size)
        means = np.convolve(q, np.ones(k) / k, mode="valid")
        start = int(np.argmax(means))
        sel = np.arange(start, start + k)
    else:
        sel = np.flatnonzero((tau >= window[0] - 1e-9) & (tau <= window[1] + 1e-9))
        if sel.size == 0:  # a coarse tau grid (never the paper's): the tau nearest the window
            sel = np.array([int(np.argmin(np.abs(tau - 0.5 * (window[0] + window[1]))))])
    value = float(np.mean(q[sel]))
    err = float(math.sqrt(np.sum(var[sel])) / sel.size)
    return value, err, (float(tau[sel[0]]), float(tau[sel[-1]]))


def point_score(prob: xr.Dataset, letter: str) -> dict:
    """Score of one point's probabilities (one point of :func:`hom.analysis.probabilities`)."""
    tau = prob.tau.values
    n = prob["n"].values.astype(float)
    counts = {c: prob["count"].sel(outcome_class=c).values.astype(float) for c in prob.outcome_class.values}
    values, errors, windows = [], [], []
    for classes, window in FEATURES[letter]:
        v, e, w = _feature(tau, counts, n, classes, window)
        values.append(v)
        errors.append(e)
        windows.append(w)
    k = len(values)
    return {"score": float(np.mean(values)), "error": float(math.sqrt(sum(e * e for e in errors)) / k),
            "features": values, "feature_errors": errors, "windows": windows}


def score_table(ds: xr.Dataset) -> list[dict]:
    """One row per candidate point of a calibration sweep (names "LETTER C=... aA=..."): its
    constants, beta and score."""
    prob = probabilities(ds)
    rows = []
    for k in range(ds.sizes["point"]):
        name = str(ds.point_name.values[k])
        letter = name.split()[0]
        if letter not in FEATURES:
            continue
        rows.append({"paper_point": letter, "name": name, "index": k, "drag": float(ds.drag[k]),
                     "a_A": float(ds.a_A[k]), "beta": float(ds.beta[k]), "kappa": float(ds.kappa[k]),
                     **point_score(prob.isel(point=k), letter)})
    return rows


def _admissible(rows):
    return [r for r in rows if r["beta"] >= MIN_BETA]


def _best(rows, letter, a_A):
    cands = [r for r in rows if r["paper_point"] == letter and abs(r["a_A"] - a_A) < 1e-9]
    return max(cands, key=lambda r: (r["score"], -r["drag"])) if cands else None


def totals(rows: list[dict]) -> dict[float, dict]:
    """{a_A: {"total", "error", "picks"}} over the admissible a_A (every point has a candidate)."""
    rows = _admissible(rows)
    letters = sorted({r["paper_point"] for r in rows})
    out = {}
    for a_A in sorted({r["a_A"] for r in rows}):
        picks = {letter: _best(rows, letter, a_A) for letter in letters}
        if any(p is None for p in picks.values()):
            continue
        out[a_A] = {"total": sum(p["score"] for p in picks.values()),
                    "error": math.sqrt(sum(p["error"] ** 2 for p in picks.values())), "picks": picks}
    return out


def finalists(coarse_rows: list[dict], grid=COARSE_A_GRID) -> tuple[float, list[float]]:
    """Rule step 2: (the coarse choice, the finalist a_A: it and its grid neighbours)."""
    table = totals(coarse_rows)
    chosen = max(table, key=lambda a: table[a]["total"])
    values = sorted(a for a in grid if any(abs(a - t) < 1e-9 for t in table))
    k = min(range(len(values)), key=lambda i: abs(values[i] - chosen))
    return chosen, values[max(0, k - 1): k + 2]


def _margin(a: dict | float, b: dict | float, ea: float, eb: float) -> float:
    return (a - b) / math.sqrt(ea * ea + eb * eb) if (ea or eb) else math.inf


def choose(final_rows: list[dict], coarse_choice: float) -> dict:
    """Rule steps 3 and 4 on the finalists' rows: the constants, with margins in sigma."""
    table = totals(final_rows)
    order = sorted(table, key=lambda a: (-table[a]["total"], abs(a - coarse_choice)))
    a_A = order[0]
    best = table[a_A]
    out = {"a_A": a_A, "total": best["total"], "error": best["error"],
           "totals": {a: (t["total"], t["error"]) for a, t in table.items()}, "points": {}}
    if len(order) > 1:
        second = table[order[1]]
        out["runner_up_a_A"] = order[1]
        out["a_A_margin_sigma"] = _margin(best["total"], second["total"], best["error"], second["error"])
    rows = _admissible(final_rows)
    for letter, pick in best["picks"].items():
        others = [r for r in rows if r["paper_point"] == letter and abs(r["a_A"] - a_A) < 1e-9 and r is not pick]
        entry = {"drag": pick["drag"], "score": pick["score"], "error": pick["error"], "beta": pick["beta"],
                 "features": pick.get("features"), "windows": pick.get("windows"), "name": pick["name"]}
        if others:
            o = max(others, key=lambda r: r["score"])
            entry["other_drag"] = o["drag"]
            entry["other_score"] = o["score"]
            entry["drag_margin_sigma"] = _margin(pick["score"], o["score"], pick["error"], o["error"])
        else:
            entry["drag_margin_sigma"] = math.inf  # the other C has beta < 3
        out["points"][letter] = entry
    return out


def undecided(choice: dict) -> list[str]:
    """The decisions of :func:`choose` whose margin is under DECIDED_SIGMA."""
    notes = []
    if choice.get("a_A_margin_sigma", math.inf) < DECIDED_SIGMA:
        notes.append(f"a_A = {choice['a_A']:g} over {choice['runner_up_a_A']:g} by {choice['a_A_margin_sigma']:.1f} sigma")
    for letter, p in choice["points"].items():
        if p["drag_margin_sigma"] < DECIDED_SIGMA:
            notes.append(f"{letter}: C = {p['drag']:g} over {p['other_drag']:g} by {p['drag_margin_sigma']:.1f} sigma")
    return notes


def held_out_table(ds: xr.Dataset) -> list[dict]:
    """For each of the paper's named trajectory cases: the nearest tau of the sweep, how often
    that class occurs there, and the most frequent class there."""
    prob = probabilities(ds)
    names = [str(n) for n in ds.point_name.values]
    rows = []
    for letter, tau, cls in PAPER_HELD_OUT:
        if letter not in names:
            continue
        k = names.index(letter)
        t = int(np.argmin(np.abs(ds.tau.values - tau)))
        pk = prob.isel(point=k, tau=t)
        count = int(pk["count"].sel(outcome_class=cls))
        rows.append({"point": letter, "paper_tau": tau, "grid_tau": float(ds.tau.values[t]), "paper_class": cls,
                     "count": count, "n": int(pk["n"]), "probability": float(pk.probability.sel(outcome_class=cls)),
                     "appears": count > 0, "most_frequent": CLASSES[int(np.argmax(pk["count"].values))]})
    return rows
