"""What the classifier sees in a sweep's unresolved and promenading runs (issue 9, item 5).

Reruns those runs of a dataset from its recorded config (bit-identical), keeps the classifier's
window, and reports with hom.classify.explain:

* why each unresolved run is unresolved (diverged; window halves with different labels; the
  separation's mid-range still drifting; a pair neither side by side nor in line; a pair
  crossing the unbound separation inside the window);
* the promenaders' two mirror-symmetry measures (COM line deviation and lead, as fractions of
  the separation), and how the symmetric / asymmetric split moves when STRAIGHT_COM_FRACTION is
  halved and doubled.

    python tools/classifier_report.py data/paper.nc [--json runs/classifier_report.json]
"""

import argparse
import collections
import json

import numpy as np

import hom.analysis as analysis
import hom.classify as classify
from hom.config import resolve
from hom.sweep import Chunk, _marks, run_chunk


def windows(ds, cases):
    """Classifier-window samples (pos, vel [n, 2, time, 2]) and sample step of the given runs."""
    cfg = resolve(analysis.config_of(ds)["raw"])
    every = cfg.section("classify")["sample_every"]
    cfg = cfg.with_overrides(output={"save_trajectories": True, "trajectory_every": every},
                             run={"early_stop": False})
    _, window, traj = _marks(cfg)
    keep = [traj.index(m) for m in window]
    pos, vel = [], []
    for p, t, r in cases:
        out = run_chunk(cfg.to_json(), Chunk(p, t, r, r + 1))
        pos.append(out["trajectory_position"][:, :, keep])
        vel.append(out["trajectory_velocity"][:, :, keep])
    sample_dt = (window[1] - window[0]) * cfg.section("run")["dt"]
    return np.concatenate(pos), np.concatenate(vel), sample_dt


def reason(why):
    w, a, b = why["window"], why["first_half"], why["second_half"]
    if not np.isfinite(w["d_mean"]):
        return "diverged"
    if w["d_max"] >= classify.UNBOUND_SEPARATION and w["label"] == "unresolved":
        return "separation crosses 30 inside the window"
    if w["label"] == "unresolved":
        return f"neither side by side nor in line (|cos| = {w['cos']:.2f})"
    if a["label"] != b["label"] or a["label"] != w["label"]:
        return f"halves differ: {a['label']} / {b['label']}"
    if why["drift"] >= classify.SETTLE_DRIFT:
        return f"separation still drifting ({100 * why['drift']:.0f} % between halves)"
    return "other"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dataset")
    ap.add_argument("--json", default=None)
    ap.add_argument("--point", default=None, help="only this point (its name in the dataset)")
    args = ap.parse_args(argv)
    ds = analysis.open_sweep(args.dataset)
    only = None if args.point is None else [str(n) for n in ds.point_name.values].index(args.point)
    codes = ds.outcome.values
    names = [str(n) for n in ds.point_name.values]
    report = {"dataset": args.dataset, "unresolved": [], "promenading": {}}
    unresolved = [tuple(int(v) for v in idx) for idx in np.argwhere(codes == classify.Outcome.UNRESOLVED)
                  if only is None or idx[0] == only]
    status = ds.status.values
    print(f"{len(unresolved)} unresolved of {codes.size} runs")
    if unresolved:
        pos, vel, sdt = windows(ds, unresolved)
        whys = classify.explain(pos, vel, sample_dt=sdt)
        tally = collections.Counter()
        for (p, t, r), why in zip(unresolved, whys):
            text = "diverged" if status[p, t, r] else reason(why)
            key = text.split(" (")[0]
            tally[(names[p], key)] += 1
            report["unresolved"].append({"point": names[p], "tau": float(ds.tau.values[t]), "realisation": r,
                                         "reason": text, "window": why["window"]["label"],
                                         "halves": [why["first_half"]["label"], why["second_half"]["label"]],
                                         "drift": why["drift"], "d_mean_lambda": why["window"]["d_mean"] / (2 * np.pi)})
        for (name, key), n in sorted(tally.items()):
            print(f"  {name}: {n:3d}  {key}")
    prom = [tuple(int(v) for v in idx) for idx in np.argwhere(
        (codes == classify.Outcome.PROMENADE_SYMMETRIC) | (codes == classify.Outcome.PROMENADE_ASYMMETRIC))
            if only is None or idx[0] == only]
    print(f"{len(prom)} promenading runs")
    if prom:
        pos, vel, sdt = windows(ds, prom)
        f = classify.window_features(pos, vel, sdt)
        split = {}
        base = classify.STRAIGHT_COM_FRACTION
        for factor in (0.5, 1.0, 2.0):
            classify.STRAIGHT_COM_FRACTION = base * factor
            try:
                out = classify.classify(pos, vel, sample_dt=sdt)["outcome"]
            finally:
                classify.STRAIGHT_COM_FRACTION = base
            split[factor] = {
                "symmetric": int((out == classify.Outcome.PROMENADE_SYMMETRIC).sum()),
                "asymmetric": int((out == classify.Outcome.PROMENADE_ASYMMETRIC).sum()),
                "other": int(((out != classify.Outcome.PROMENADE_SYMMETRIC)
                              & (out != classify.Outcome.PROMENADE_ASYMMETRIC)).sum())}
            print(f"  STRAIGHT_COM_FRACTION x {factor:g} = {base * factor:.3f}: {split[factor]}")
        report["promenading"]["split"] = {str(k): v for k, v in split.items()}
        per_point = {}
        for k, (p, t, r) in enumerate(prom):
            per_point.setdefault(names[p], []).append(
                (float(ds.tau.values[t]), int(codes[p, t, r]), f["com_line_deviation"][k] / f["d_mean"][k],
                 f["lead"][k] / f["d_mean"][k], f["d_mean"][k] / (2 * np.pi)))
        for name, vals in sorted(per_point.items()):
            v = np.array(vals)
            sym = v[:, 1] == classify.Outcome.PROMENADE_SYMMETRIC
            line = (f"  {name}: {len(v)} promenaders ({int(sym.sum())} symmetric), d = {np.median(v[:, 4]):.2f} lambda_F; "
                    f"COM deviation / d median {np.median(v[:, 2]):.4f} (symmetric {np.median(v[sym, 2]) if sym.any() else np.nan:.4f}); "
                    f"lead / d median {np.median(v[:, 3]):.4f} (symmetric {np.median(v[sym, 3]) if sym.any() else np.nan:.4f})")
            print(line)
            report["promenading"][name] = {"n": int(len(v)), "symmetric": int(sym.sum()),
                                           "d_median_lambda": float(np.median(v[:, 4])),
                                           "com_dev_over_d_median": float(np.median(v[:, 2])),
                                           "lead_over_d_median": float(np.median(v[:, 3])),
                                           "taus": sorted({round(x, 2) for x in v[:, 0]})}
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(report, fh, indent=1)


if __name__ == "__main__":
    main()
