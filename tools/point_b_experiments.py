"""Point B by experiment: why hom's B shows symmetric promenaders where the paper has the
asymmetric mode at tau ~ 0. Four experiments at the paper preset's B (its kappa, beta, M_e),
written to data/point_b/ and summarised as markdown tables (README, "Point B by experiment"):

1. damping: alpha_hat x {0, 0.5, 1, 2, 4}, kappa and beta held fixed (19 tau x 30);
2. beta scan: beta x {1, 1.15, 1.3, 1.45, 1.6, 1.75} with kappa, alpha_hat, M_e fixed (tau <= 1.6, x 30);
3. window: runs to t = 350 at tau = 0 and 0.16 (90 each), classified on the 60-unit windows
   ending at t = 150, 200, 250 and 350 (is the symmetric mode a transient?);
4. aim: the paper's B with the launch not aimed at the origin (19 tau x 90), beside data/paper.nc.

    python tools/point_b_experiments.py [--only damping,beta,window,aim] [--realisations N]
"""

import argparse
import copy
import json
import pathlib

import numpy as np

from hom.analysis import open_sweep, probabilities
from hom.classify import Outcome, classify
from hom.config import load_preset, resolve
from hom.runner import run_sweep

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "data" / "point_b"
DAMPING = (0.0, 0.5, 1.0, 2.0, 4.0)
BETA = (1.0, 1.15, 1.3, 1.45, 1.6, 1.75)
WINDOW_ENDS = (150.0, 200.0, 250.0, 350.0)


def _paper_b():
    cfg = load_preset("paper")
    k = [p["name"] for p in cfg.points].index("B")
    return cfg, cfg.points[k]


def _direct(point, name, **changes):
    out = {"name": name, "kappa": point["kappa"], "beta": point["beta"], "alpha_hat": point["alpha_hat"],
           "memory": point["memory"], "d_hat_jitter": point["d_hat"]}
    out.update(changes)
    return out


def _base(cfg, title, realisations):
    raw = copy.deepcopy(cfg.data["raw"])
    raw["title"] = title
    raw.setdefault("run", {})["realisations"] = realisations
    raw.setdefault("output", {})["chunk_size"] = min(30, realisations)
    return raw


def damping(realisations):
    cfg, b = _paper_b()
    raw = _base(cfg, "hom: point B, spatial damping scaled (kappa, beta fixed)", realisations)
    raw["points"] = [_direct(b, f"B alpha x{f:g}", alpha_hat=b["alpha_hat"] * f) for f in DAMPING]
    return raw


def beta(realisations):
    cfg, b = _paper_b()
    raw = _base(cfg, "hom: point B, beta scaled (kappa, alpha_hat, M_e fixed)", realisations)
    raw["points"] = [_direct(b, f"B beta x{f:g}", beta=b["beta"] * f) for f in BETA]
    raw["tau"] = {"values": [t for t in cfg.taus.tolist() if t <= 1.6]}
    return raw


def aim(realisations):
    cfg, b = _paper_b()
    raw = _base(cfg, "hom: point B, launch not aimed at the origin", max(realisations, 90))
    raw["points"] = [p for p in raw["points"] if p["name"] == "B"]
    raw.setdefault("launch", {})["aim"] = False
    return raw


def run(name, raw):
    OUT.mkdir(parents=True, exist_ok=True)
    path = OUT / f"{name}.nc"
    parts = pathlib.Path(str(path) + ".parts")
    if not path.exists():
        run_sweep(resolve(raw), path, resume=parts.exists(), progress=True)
    return open_sweep(path)


def windows(realisations=90):
    """Classes of the same runs read on windows ending at WINDOW_ENDS (saved trajectories)."""
    cfg, b = _paper_b()
    raw = _base(cfg, "hom: point B to t = 350", realisations)
    raw["points"] = [p for p in raw["points"] if p["name"] == "B"]
    raw["tau"] = {"values": [0.0, float(cfg.taus[1])]}
    raw["run"]["t_end"] = max(WINDOW_ENDS)
    raw["output"].update(save_trajectories=True, trajectory_every=cfg.section("classify")["sample_every"])
    ds = run("window_runs", raw)
    window = cfg.section("classify")["window"]
    t = ds.time.values
    table = {}
    for end in WINDOW_ENDS:
        sel = (t >= end - window - 1e-9) & (t <= end + 1e-9)
        pos = np.stack([ds.x.values[..., sel], ds.y.values[..., sel]], axis=-1)[0]  # [tau, real, droplet, time, 2]
        vel = np.stack([ds.vx.values[..., sel], ds.vy.values[..., sel]], axis=-1)[0]
        for k, tau in enumerate(ds.tau.values):
            codes = classify(pos[k], vel[k], sample_dt=float(t[1] - t[0]), status=ds.status.values[0, k])["outcome"]
            table[(end, round(float(tau), 2))] = {o.label: int(np.sum(codes == o.value)) for o in Outcome}
    (OUT / "windows.json").write_text(json.dumps({f"{e:g} {tau}": v for (e, tau), v in table.items()}, indent=1))
    return table


def _row(prob, k, taus):
    p = prob.isel(point=k).probability
    cells = []
    for cls in ("promenade_asymmetric", "promenade_symmetric"):
        cells.append(", ".join(f"{float(p.sel(outcome_class=cls).isel(tau=t)):.2f}" for t in taus))
    return cells


def report(results):
    for name in ("damping", "beta", "aim"):
        if name not in results:
            continue
        ds = results[name]
        prob = probabilities(ds)
        taus = [0, 1, 7]  # tau 0, 0.16, 1.11 lambda_F
        head = ", ".join(f"{float(ds.tau.values[t]):.2f}" for t in taus)
        print(f"\n{ds.attrs['title']} (P at tau = {head} lambda_F)\n")
        print("| run | kappa | beta | alpha_hat | P(asymmetric) | P(symmetric) |")
        print("|---|---|---|---|---|---|")
        for k in range(ds.sizes["point"]):
            asym, sym = _row(prob, k, taus)
            print(f"| {ds.point_name.values[k]} | {float(ds.kappa[k]):.3f} | {float(ds.beta[k]):.3f} | "
                  f"{float(ds.alpha_hat[k]):.5f} | {asym} | {sym} |")
    if "window" in results:
        print("\nB to t = 350: classes on the 60-unit window ending at t (90 runs per tau)\n")
        print("| window ends at t | tau | asymmetric | symmetric | uncorrelated | other |")
        print("|---|---|---|---|---|---|")
        for (end, tau), counts in sorted(results["window"].items(), key=lambda kv: (kv[0][1], kv[0][0])):
            other = sum(counts.values()) - counts["promenade_asymmetric"] - counts["promenade_symmetric"] - counts["uncorrelated"]
            print(f"| {end:g} | {tau} | {counts['promenade_asymmetric']} | {counts['promenade_symmetric']} | "
                  f"{counts['uncorrelated']} | {other} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", default="damping,beta,window,aim")
    ap.add_argument("--realisations", type=int, default=30)
    args = ap.parse_args(argv)
    results = {}
    for name in args.only.split(","):
        if name == "window":
            results[name] = windows()
        else:
            results[name] = run(name, globals()[name](args.realisations))
    report(results)


if __name__ == "__main__":
    main()
