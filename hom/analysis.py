"""Analysis of sweep datasets: class probabilities, HOM dips, widths and visibilities.

Everything takes the Dataset written by ``python -m hom.sweep`` (open it with :func:`open_sweep`).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from hom.classify import Outcome
from hom.errors import DatasetError

CLASSES = [o.label for o in Outcome]


def open_sweep(path) -> xr.Dataset:
    """Open a hom sweep netCDF; a missing, corrupt or foreign file is a one-line DatasetError."""
    path = Path(path)
    if not path.exists():
        raise DatasetError(f"{str(path)!r}: no such file")
    try:
        ds = xr.open_dataset(path, engine="netcdf4")
        ds.load()
        ds.close()
    except Exception as exc:  # netCDF4 raises OSError, ValueError, RuntimeError ... on bad files
        raise DatasetError(f"{str(path)!r} is not a readable netCDF file ({exc.__class__.__name__})") from None
    missing = [k for k in ("hom_version", "config_json") if k not in ds.attrs]
    if missing or "outcome" not in ds or "flag_meanings" not in ds["outcome"].attrs:
        raise DatasetError(f"{str(path)!r} is not a hom sweep (no {', '.join(missing) or 'outcome flags'})")
    meanings = ds["outcome"].attrs["flag_meanings"].split()
    if meanings != CLASSES:
        raise DatasetError(f"{str(path)!r}: outcome classes {meanings} differ from this hom's {CLASSES}")
    return ds


def config_of(ds: xr.Dataset) -> dict:
    return json.loads(ds.attrs["config_json"])


def wilson_interval(k, n, z: float = 1.0):
    """Wilson score interval for k successes in n trials (z = 1: a one-sigma band)."""
    if not isinstance(k, xr.DataArray):
        k = np.asarray(k, dtype=float)
    if not isinstance(n, xr.DataArray):
        n = np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = k / n
        denom = 1.0 + z * z / n
        centre = (p + z * z / (2 * n)) / denom
        half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return centre - half, centre + half


def probabilities(ds: xr.Dataset, *, z: float = 1.0) -> xr.Dataset:
    """P(class | point, tau) over realisations, with binomial (sqrt(p(1-p)/n)) errors and
    Wilson intervals at z sigma. Dims (point, tau, outcome_class)."""
    codes = ds["outcome"]
    n = (codes >= 0).sum("realisation")
    counts = xr.concat([(codes == o.value).sum("realisation") for o in Outcome], dim="outcome_class")
    counts = counts.assign_coords(outcome_class=CLASSES).transpose(..., "outcome_class")
    p = counts / n
    lo, hi = wilson_interval(counts, n, z)
    out = xr.Dataset(
        {
            "count": counts.assign_attrs(long_name="realisations in class", units="1"),
            "n": n.assign_attrs(long_name="classified realisations", units="1"),
            "probability": p.assign_attrs(long_name="probability of class", units="1"),
            "error": np.sqrt(p * (1 - p) / n).assign_attrs(long_name="binomial standard error", units="1"),
            "wilson_low": lo.assign_attrs(long_name=f"Wilson interval low ({z:g} sigma)", units="1"),
            "wilson_high": hi.assign_attrs(long_name=f"Wilson interval high ({z:g} sigma)", units="1"),
        }
    )
    return out


FAMILIES = {
    "promenading": ("promenade_symmetric", "promenade_asymmetric"),
    "orbiting": ("orbit_small", "orbit_large"),
    "chasing": ("chase_circular", "chase_straight"),
}
#: The paper's marker rule: a class "is seen" at a point when its probability exceeds this at
#: some tau with 0 <= tau <= 18/2pi lambda_F.
MARKER_THRESHOLD = 0.2
TAU_MAX_PAPER = 18.0 / (2.0 * np.pi)


def _crossing(t0, p0, t1, p1, level):
    """tau where the straight line from (t0, p0) to (t1, p1) meets ``level``."""
    if p1 == p0:
        return 0.5 * (t0 + t1)
    return t0 + (level - p0) * (t1 - t0) / (p1 - p0)


def find_dips(tau, p_unc, *, error=None, min_depth: float = 0.1, n_sigma: float = 2.0, class_probs=None):
    """Dips of an uncorrelated-probability curve P(tau) (1-D arrays).

    The reference level is P_max = max P. A dip is a maximal run of tau points with
    P <= P_max - threshold, threshold = max(min_depth, n_sigma * error at the maximum). For each:
    the tau of its minimum, depth P_max - P_min, visibility (P_max - P_min) / P_max, the full
    width at half depth (crossings interpolated linearly; ``open`` if a side runs off the grid),
    and, with ``class_probs`` {class: array}, the classes that fill it (mean share of the missing
    probability over the dip, largest first, those above 20 %).
    """
    tau = np.asarray(tau, dtype=float)
    p = np.asarray(p_unc, dtype=float)
    k_max = int(np.nanargmax(p))
    p_max = float(p[k_max])
    threshold = min_depth
    if error is not None:
        threshold = max(threshold, n_sigma * float(np.asarray(error)[k_max]))
    below = p <= p_max - threshold
    dips = []
    k = 0
    while k < len(p):
        if not below[k]:
            k += 1
            continue
        start = k
        while k < len(p) and below[k]:
            k += 1
        stop = k  # run is [start, stop)
        run = np.arange(start, stop)
        k_min = int(run[np.argmin(p[run])])
        p_min = float(p[k_min])
        half = p_max - 0.5 * (p_max - p_min)
        left = k_min
        while left > 0 and p[left - 1] < half:
            left -= 1
        right = k_min
        while right < len(p) - 1 and p[right + 1] < half:
            right += 1
        open_left = left == 0 and p[0] < half
        open_right = right == len(p) - 1 and p[-1] < half
        t_left = tau[0] if open_left else _crossing(tau[left - 1], p[left - 1], tau[left], p[left], half)
        t_right = tau[-1] if open_right else _crossing(tau[right], p[right], tau[right + 1], p[right + 1], half)
        dip = {
            "tau": float(tau[k_min]),
            "p_min": p_min,
            "p_max": p_max,
            "depth": p_max - p_min,
            "visibility": (p_max - p_min) / p_max if p_max > 0 else np.nan,
            "width": float(t_right - t_left),
            "tau_left": float(t_left),
            "tau_right": float(t_right),
            "open": bool(open_left or open_right),
            "classes": [],
        }
        if class_probs:
            missing = np.maximum(p_max - p[run], 1e-12)
            shares = {c: float(np.mean(np.asarray(v)[run] / missing)) for c, v in class_probs.items()}
            dip["classes"] = [c for c, s in sorted(shares.items(), key=lambda kv: -kv[1]) if s > 0.2]
        dips.append(dip)
    return dips


def _blocks(ds: xr.Dataset):
    """(selection, labels) for every point (and angle, on an angle axis) of a sweep."""
    for k in range(ds.sizes["point"]):
        name = str(ds.point_name.values[k])
        if "angle" in ds.dims:
            for g in range(ds.sizes["angle"]):
                yield {"point": k, "angle": g}, {"point": name, "angle": float(ds.angle.values[g])}
        else:
            yield {"point": k}, {"point": name}


def dip_table(ds: xr.Dataset, **kwargs) -> list[dict]:
    """:func:`find_dips` for every point (and angle) of a sweep; rows carry the point name (and
    the angle [degree])."""
    prob = probabilities(ds)
    rows = []
    bound = [c for c in CLASSES if c not in ("uncorrelated", "unresolved")]
    for sel, labels in _blocks(ds):
        pr = prob.isel(sel)
        p_unc = pr.probability.sel(outcome_class="uncorrelated").values
        err = pr.error.sel(outcome_class="uncorrelated").values
        cls = {c: pr.probability.sel(outcome_class=c).values for c in bound}
        dips = find_dips(ds.tau.values, p_unc, error=err, class_probs=cls, **kwargs)
        if not dips:
            rows.append({**labels, "tau": np.nan, "depth": 0.0, "visibility": 0.0, "width": np.nan,
                         "classes": [], "open": False})
        for d in dips:
            rows.append({**labels, **d})
    return rows


def classes_seen(ds: xr.Dataset, *, threshold: float = MARKER_THRESHOLD, tau_max: float = TAU_MAX_PAPER):
    """The paper's marker rule per point: {point: {"classes": [...], "families": [...]}}.

    A class (or a family: promenading, orbiting, chasing, summing its classes) is seen when its
    probability exceeds ``threshold`` at some tau in [0, tau_max]. A point with none is
    "uncorrelated only".
    """
    prob = probabilities(ds).probability
    prob = prob.sel(tau=prob.tau[(prob.tau >= -1e-12) & (prob.tau <= tau_max + 1e-9)])
    out = {}
    for k in range(ds.sizes["point"]):
        pk = prob.isel(point=k)  # on an angle axis: seen at some angle
        classes = [c for c in CLASSES if c not in ("uncorrelated", "unresolved")
                   and float(pk.sel(outcome_class=c).max()) > threshold]
        families = [f for f, members in FAMILIES.items()
                    if float(pk.sel(outcome_class=list(members)).sum("outcome_class").max()) > threshold]
        out[str(ds.point_name.values[k])] = {"classes": classes, "families": families}
    return out


def representatives(ds: xr.Dataset, *, include_unresolved: bool = False) -> dict[str, tuple[int, ...]]:
    """One (point, tau, realisation) index per class present, settled cases first
    ((point, angle, tau, realisation) on an angle axis)."""
    out = {}
    codes = ds["outcome"].values
    settled = ds["settled"].values if "settled" in ds else np.ones_like(codes)
    for o in Outcome:
        if o is Outcome.UNRESOLVED and not include_unresolved:
            continue
        hits = np.argwhere((codes == o.value) & (settled == 1))
        if hits.size == 0:
            hits = np.argwhere(codes == o.value)
        if hits.size:
            out[o.label] = tuple(int(v) for v in hits[0])
    return out


def resimulate(ds: xr.Dataset, point: int, tau: int, realisation: int, *, every: float = 0.5,
               angle: int = -1, full: bool = False):
    """Rerun one realisation of a sweep from its recorded config, keeping the whole trajectory.

    Returns x, y [droplet, time] in 1/k_F and the times (``angle``: index on an angle axis).
    Trajectories are independent of the batch they ran in, so this reproduces the sweep's run
    exactly. With ``full`` the whole chunk result of :func:`hom.sweep.run_chunk` is returned
    instead (trajectory_position and _velocity [1, droplet, time, 2], outcome, ...) with "times".
    """
    from hom.config import resolve
    from hom.sweep import Chunk, _marks, run_chunk

    cfg = resolve(config_of(ds)["raw"]).with_overrides(output={"save_trajectories": True, "trajectory_every": every})
    r = run_chunk(cfg.to_json(), Chunk(point, tau, realisation, realisation + 1, angle=angle))
    times = np.array(_marks(cfg)[2]) * cfg.section("run")["dt"]
    if full:
        return {**r, "times": times}
    pos = r["trajectory_position"][0]
    return pos[..., 0], pos[..., 1], times


def wavefield_at(ds: xr.Dataset, point: int, tau: int, realisation: int, *, time: float,
                 half_width: float = 4 * 2 * np.pi, n: int = 121, angle: int = -1):
    """Rerun one realisation to ``time`` and evaluate its wave h(x, y) around the pair.

    Returns x, y (1-D grids in 1/k_F, centred on the pair's midpoint), h [len(y), len(x)] and
    the droplet positions [droplet, 2].
    """
    from hom.config import resolve
    from hom.sweep import Chunk, chunk_ensemble

    cfg = resolve(config_of(ds)["raw"])
    ens = chunk_ensemble(cfg, Chunk(point, tau, realisation, realisation + 1, angle=angle))
    ens.advance(int(round(time / cfg.section("run")["dt"])))
    p, _, _ = ens.state()
    centre = p[0].mean(axis=0)
    x = centre[0] + np.linspace(-half_width, half_width, n)
    y = centre[1] + np.linspace(-half_width, half_width, n)
    return x, y, ens.wavefield(x, y), p[0]


#: What the paper reports at its points A-F (docs/model.md section 7), as classes of this classifier.
PAPER_CLASSES = {
    "A": {"promenade_asymmetric"},
    "B": {"promenade_asymmetric", "promenade_symmetric"},
    "C": {"orbit_small", "orbit_large"},
    "D": {"chase_straight", "chase_circular"},
    "E": {"promenade_asymmetric", "orbit_large"},
    "F": {"promenade_symmetric", "chase_circular"},
}
#: Dip locations [lambda_F] the paper names in its text, with the half width of the window a
#: found dip must fall in: A "a single dominant dip ... for 0 < tau <~ 1" (centre 0.5, +-0.5);
#: B "at tau ~ 0 and tau ~ 1.2"; C "near tau ~ 1" and "near tau ~ 2.2"; D "a single dip near
#: tau ~ 1.3"; E and F "each have two dips" at unstated positions (None: only their number counts).
PAPER_DIPS = {"A": [0.5], "B": [0.0, 1.2], "C": [1.0, 2.2], "D": [1.3], "E": [None, None], "F": [None, None]}
PAPER_DIP_WINDOW = {"A": 0.5}
#: A found dip matches a stated paper dip within this distance [lambda_F] (the goal of issue 9).
DIP_TOLERANCE = 0.3
#: Dips counted by the score: depth at least the marker threshold (a class at 20 %).
SCORE_DIP_DEPTH = MARKER_THRESHOLD


#: The paper's trajectory figure (its Fig. 3): eight named cases (point, tau [lambda_F], class).
#: They are held out of the calibration score and checked afterwards (:func:`held_out_table`).
PAPER_HELD_OUT = [
    ("B", 2.71, "uncorrelated"), ("B", 1.51, "uncorrelated"), ("F", 0.40, "promenade_symmetric"),
    ("E", 0.16, "promenade_asymmetric"), ("C", 0.95, "orbit_small"), ("C", 1.99, "orbit_large"),
    ("F", 2.71, "chase_circular"), ("D", 1.25, "chase_straight"),
]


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


def _jaccard(a: set, b: set) -> float:
    return 1.0 if not a and not b else len(a & b) / len(a | b)


def _family(classes) -> set:
    return {f for f, members in FAMILIES.items() if set(members) & set(classes)}


def dip_score(dip_taus, paper_point: str) -> float:
    """Agreement of found dip positions with the paper's (Dice coefficient, in [0, 1]).

    Each stated paper dip is matched to at most one found dip within DIP_TOLERANCE (A: within
    its stated range 0 < tau <~ 1); a paper dip at an unstated position matches any found dip
    left over. Score = 2 matched / (paper dips + found dips); 1 when both are empty.
    """
    paper = PAPER_DIPS[paper_point]
    found = sorted(float(t) for t in dip_taus)
    if not paper and not found:
        return 1.0
    left = list(found)
    matched = 0
    for target in [t for t in paper if t is not None]:
        tol = PAPER_DIP_WINDOW.get(paper_point, DIP_TOLERANCE)
        near = [t for t in left if abs(t - target) <= tol + 1e-9]
        if near:
            left.remove(min(near, key=lambda t: abs(t - target)))
            matched += 1
    free = sum(t is None for t in paper)
    matched += min(free, len(left))
    return 2.0 * matched / (len(paper) + len(found))


def agreement_score(seen_classes, paper_point: str, dip_taus=None) -> dict:
    """Agreement of a point's classes (marker rule) and dips with what the paper reports there.

    Fixed before the calibration runs (issue 9): class score = Jaccard index of the class sets;
    family score = the same on families (promenading, orbiting, chasing); dip score =
    :func:`dip_score` of the dips at least SCORE_DIP_DEPTH deep; total = class + dip score
    (0 ... 2). Without ``dip_taus`` only the class and family scores are given.
    """
    paper = PAPER_CLASSES[paper_point]
    seen = set(seen_classes)
    out = {"class_score": _jaccard(seen, paper), "family_score": _jaccard(_family(seen), _family(paper))}
    if dip_taus is not None:
        out["dip_score"] = dip_score(dip_taus, paper_point)
        out["total"] = out["class_score"] + out["dip_score"]
    return out


def calibration_table(ds: xr.Dataset) -> list[dict]:
    """One row per candidate point of a calibration sweep: constants, classes seen, dips, score.

    The paper point is the first word of the point name (A-F).
    """
    seen = classes_seen(ds)
    dips = {}
    for row in dip_table(ds, min_depth=SCORE_DIP_DEPTH):
        dips.setdefault(row["point"], []).append(row)
    rows = []
    for k in range(ds.sizes["point"]):
        name = str(ds.point_name.values[k])
        letter = name.split()[0]
        s = seen[name]
        taus = [round(d["tau"], 2) for d in dips.get(name, []) if d["depth"] > 0]
        score = agreement_score(s["classes"], letter, taus) if letter in PAPER_CLASSES else {}
        rows.append({
            "paper_point": letter, "name": name, "drag": float(ds.drag[k]), "a_A": float(ds.a_A[k]),
            "alpha_model": str(ds.alpha_model.values[k]), "beta": float(ds.beta[k]), "kappa": float(ds.kappa[k]),
            "classes_seen": sorted(s["classes"]), "paper_classes": sorted(PAPER_CLASSES.get(letter, ())),
            "dip_taus": taus, "paper_dip_taus": PAPER_DIPS.get(letter, []), **score,
        })
    return rows


#: The prior value of a_A (the convention hom shipped before the calibration): breaks exact ties.
A_PRIOR = 2.0 ** 0.5


def _best_row(rows, letter, a_A):
    cands = [r for r in rows if r["paper_point"] == letter and abs(r["a_A"] - a_A) < 1e-9]
    if not cands:
        return None
    return sorted(cands, key=lambda r: (-r["total"], -r["class_score"], -r["family_score"], r["drag"]))[0]


def choose_constants(rows: list[dict]) -> dict:
    """The decision rule, fixed before the calibration ran (issue 9).

    a_A is a constant of the model, so one value is chosen for all points: the a_A with the
    largest sum over the six points of the best total score (class + dip) any C gives there;
    ties go to the larger sum of class scores, then of family scores, then to the a_A nearest
    A_PRIOR. C may differ between points: at each point the C with the best total under the
    chosen a_A (then class score, family score, the smaller C). Reported beside it: each point's
    own best a_A, so a reader sees whether one global value exists. A point whose best total is
    below 1 is reported as not reproduced.
    """
    values = sorted({r["a_A"] for r in rows})
    letters = sorted({r["paper_point"] for r in rows})

    def totals(a_A):
        picks = [_best_row(rows, letter, a_A) for letter in letters]
        picks = [p for p in picks if p is not None]
        return (sum(p["total"] for p in picks), sum(p["class_score"] for p in picks),
                sum(p["family_score"] for p in picks), len(picks))

    table = {a: totals(a) for a in values}
    chosen = max(values, key=lambda a: (table[a][3], table[a][0], table[a][1], table[a][2], -abs(a - A_PRIOR)))
    per_point = {}
    for letter in letters:
        best = {a: r for a in values if (r := _best_row(rows, letter, a)) is not None}
        b = best.get(chosen)
        own = max(best, key=lambda a: (best[a]["total"], best[a]["class_score"], -abs(a - A_PRIOR)))
        ob = best[own]
        per_point[letter] = None if b is None else {
            "drag": b["drag"], "total": b["total"], "class_score": b["class_score"], "dip_score": b["dip_score"],
            "family_score": b["family_score"], "reproduced": b["total"] >= 1.0, "classes_seen": b["classes_seen"],
            "dip_taus": b["dip_taus"], "beta": b["beta"],
            "own_best_a_A": own, "own_best_drag": ob["drag"], "own_best_total": ob["total"]}
    return {"a_A": chosen, "totals": {f"{a:.4f}": t for a, t in table.items()}, "points": per_point}


def runner_up(rows: list[dict], letter: str, chosen: dict) -> dict | None:
    """The best candidate at a paper point other than the chosen one (by total, class score,
    family score), or None."""
    others = [r for r in rows if r["paper_point"] == letter
              and not (abs(r["a_A"] - chosen["a_A"]) < 1e-9 and abs(r["drag"] - chosen["drag"]) < 1e-9)]
    if not others:
        return None
    return sorted(others, key=lambda r: (-r["total"], -r["class_score"], -r["family_score"], r["drag"]))[0]


def chosen_and_runner_up(ds: xr.Dataset, rows: list[dict], choice: dict) -> dict:
    """{paper point: (index of its chosen candidate in ``ds``, index of its runner-up or None)}
    for a calibration sweep, its :func:`calibration_table` rows and :func:`choose_constants`."""
    names = [str(n) for n in ds.point_name.values]
    pairs = {}
    for letter, p in choice["points"].items():
        best = next(r for r in rows if r["paper_point"] == letter and abs(r["a_A"] - choice["a_A"]) < 1e-9
                    and abs(r["drag"] - p["drag"]) < 1e-9)
        second = runner_up(rows, letter, best)
        pairs[letter] = (names.index(best["name"]), names.index(second["name"]) if second else None)
    return pairs


def fine_grid(values: list[float], chosen: float) -> list[float]:
    """The pre-registered second pass: the coarse pass's chosen a_A and its two grid neighbours."""
    values = sorted(values)
    k = min(range(len(values)), key=lambda i: abs(values[i] - chosen))
    return values[max(0, k - 1): k + 2]


def _point_header(ds: xr.Dataset, k: int) -> str:
    bits = []
    for name, label, fmt in (("d_hat", "d_hat", ".3g"), ("gamma_ratio", "Gamma", ".3g"), ("drag", "C", ".3g"),
                             ("a_A", "a_A", ".4g"), ("kappa", "kappa", ".3f"), ("beta", "beta", ".3f"),
                             ("speed", "V", ".3f")):
        if name in ds.coords and np.isfinite(float(ds[name].values[k])):
            bits.append(f"{label} {float(ds[name].values[k]):{fmt}}")
    n = ds.sizes["realisation"]
    return f"point {ds.point_name.values[k]}  ({', '.join(bits)}; {n} realisations per tau)"


def summary_text(ds: xr.Dataset) -> str:
    """Per point: a row per tau [lambda_F] with the percentage of each class that occurs there,
    then the dips (tau, depth, width, visibility, classes). What a sweep prints at its end."""
    prob = probabilities(ds)
    dips = dip_table(ds)
    lines = [str(ds.attrs.get("title", "hom sweep"))]
    for sel, labels in _blocks(ds):
        k = sel["point"]
        pk = prob.probability.isel(sel)
        present = [c for c in CLASSES if float(pk.sel(outcome_class=c).max()) > 0]
        widths = [max(6, len(c)) for c in present]
        header = _point_header(ds, k) + (f", angle {labels['angle']:g} degrees" if "angle" in labels else "")
        lines += ["", header,
                  "  tau/lambda_F " + " ".join(f"{c:>{w}}" for c, w in zip(present, widths)) + "   (% of runs)"]
        for t in range(ds.sizes["tau"]):
            row = [100.0 * float(pk.isel(tau=t).sel(outcome_class=c)) for c in present]
            lines.append(f"  {float(ds.tau.values[t]):12.2f} " + " ".join(f"{v:{w}.1f}" for v, w in zip(row, widths)))
        found = [d for d in dips if all(d.get(key) == v for key, v in labels.items()) and d["depth"] > 0]
        if not found:
            lines.append("  dips: none")
        for d in found:
            width_txt = "open" if d["open"] else f"{d['width']:.2f}"
            lines.append(f"  dip at tau {d['tau']:.2f}: depth {d['depth']:.2f}, width {width_txt}, "
                         f"visibility {d['visibility']:.2f}, filled by {', '.join(d['classes']) or '-'}")
    return "\n".join(lines)


def main(argv=None) -> int:
    """``python -m hom.analysis FILE.nc``: print a dataset's class table and dips."""
    import argparse
    import sys

    ap = argparse.ArgumentParser(prog="python -m hom.analysis",
                                 description="Print the class probabilities and dips of a hom sweep dataset.")
    ap.add_argument("dataset", help="a netCDF file written by python -m hom.sweep")
    args = ap.parse_args(argv)
    try:
        ds = open_sweep(args.dataset)
    except DatasetError as exc:
        sys.stderr.write(f"hom.analysis: error: {exc}\n")
        return 2
    try:
        print(summary_text(ds))
    except BrokenPipeError:  # e.g. piped into head
        sys.stderr.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
