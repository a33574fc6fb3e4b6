"""Reruns of stored realisations, above the driver: a dataset's recorded config and seed give
the same launch, numerics, phase and splitter as the sweep, so any of its runs can be stepped
again by hand: whole trajectories, the wave field at a time, the frames of a film, and the
classifier's view of chosen runs (``hom explain``).
"""

from __future__ import annotations

import collections
from dataclasses import dataclass

import numpy as np
import xarray as xr

from hom import classify
from hom.cf import LAMBDA_F
from hom.config import SweepConfig, resolve
from hom.engine import Ensemble
from hom.errors import ParameterError
from hom.params import DropletParams
from hom.plan import (Chunk, chunk_launch, chunk_noise, noise_keys, phase_signs, point_params, record_marks,
                      run_numerics, sample_step, splitter_halfwidth, trajectory_times)
from hom.runner import run_chunk, step_chunks
from hom.store import config_of


def chunk_ensemble(cfg: SweepConfig, chunk: Chunk):
    """An :class:`hom.engine.Ensemble` at t = 0 of a chunk's runs: the same launch, numerics,
    phase and beam splitter as the sweep, for stepping them by hand (films, wavefields)."""
    pos, vel, flips = chunk_launch(cfg, chunk)
    return Ensemble(point_params(cfg, chunk.point), pos, vel, numerics=run_numerics(cfg, chunk.point),
                    device=cfg.section("run")["device"], phase=phase_signs(cfg), split_flip=flips,
                    split_halfwidth=splitter_halfwidth(cfg), noise=chunk_noise(cfg, chunk),
                    noise_key=noise_keys(cfg, chunk))


def _one_noise(ds: xr.Dataset) -> xr.Dataset:
    """Reruns take (point[, angle], tau, realisation) indices: a noise axis is not among them."""
    if "noise" in ds.dims:
        raise ParameterError("reruns of a dataset with a noise axis are not supported; run the noise value "
                             "wanted as a sweep of its own (run.noise = that number)")
    return ds


def resimulate(ds: xr.Dataset, point: int, tau: int, realisation: int, *, every: float = 0.5,
               angle: int = -1, full: bool = False):
    """Rerun one realisation of a sweep from its recorded config, keeping the whole trajectory.

    Args:
        ds: a sweep dataset; point, tau, realisation (and angle on an angle axis): indices.
        every: sampling of the returned trajectory [T_F M_e].
    Returns:
        x, y [droplet, time] in 1/k_F and the times [time] in T_F M_e.
    Trajectories are independent of the batch they ran in, so this reproduces the sweep's run
    exactly. With ``full`` the whole chunk result of :func:`hom.runner.run_chunk` is returned
    instead (trajectory_position and _velocity [1, droplet, time, 2], outcome, ...) with "times".
    """
    _one_noise(ds)
    cfg = resolve(config_of(ds)["raw"]).with_overrides(output={"save_trajectories": True, "trajectory_every": every})
    r = run_chunk(cfg.to_json(), Chunk(point, tau, realisation, realisation + 1, angle=angle))
    times = trajectory_times(cfg, point)
    if full:
        return {**r, "times": times}
    pos = r["trajectory_position"][0]
    return pos[..., 0], pos[..., 1], times


def wavefield_at(ds: xr.Dataset, point: int, tau: int, realisation: int, *, time: float,
                 half_width: float = 4 * LAMBDA_F, n: int = 121, angle: int = -1):
    """Rerun one realisation to ``time`` and evaluate its wave h(x, y) around the pair.

    Args:
        ds: a sweep dataset; point, tau, realisation (and angle on an angle axis): indices.
        time: [T_F M_e]; half_width: half the view [1/k_F]; n: grid points per side.
    Returns:
        x, y: 1-D grids [n] in 1/k_F centred on the pair's midpoint; h [n, n] (y, x), the wave in
        the model's units; the droplet positions [droplet, 2] in 1/k_F.
    """
    _one_noise(ds)
    cfg = resolve(config_of(ds)["raw"])
    ens = chunk_ensemble(cfg, Chunk(point, tau, realisation, realisation + 1, angle=angle))
    ens.advance(int(round(time / cfg.points[point]["dt"])))
    p, _, _ = ens.state()
    centre = p[0].mean(axis=0)
    x = centre[0] + np.linspace(-half_width, half_width, n)
    y = centre[1] + np.linspace(-half_width, half_width, n)
    return x, y, ens.wavefield(x, y), p[0]


@dataclass
class Frames:
    """An animation's data: times [n] (T_F M_e), droplet positions [n, droplet, 2] (1/k_F), and
    per frame the grid x, y [n, grid] and the wave h [n, grid, grid]; ``title`` names the run."""

    times: np.ndarray
    positions: np.ndarray
    x: np.ndarray
    y: np.ndarray
    h: np.ndarray
    title: str


def find_run(ds, *, point: str, tau: float, realisation: int, angle: float | None = None):
    """Indices (point, tau, realisation, angle or -1) of a run named by point label, tau
    [lambda_F] (the nearest on the grid), realisation index and, on an angle axis, angle [degree]."""
    _one_noise(ds)
    names = [str(n) for n in ds.point_name.values]
    if point not in names:
        raise ParameterError(f"--point {point!r} is not in this dataset; allowed: {', '.join(names)}")
    taus = ds.tau.values
    if not (taus.min() - 0.2 <= tau <= taus.max() + 0.2):
        raise ParameterError(f"--tau {tau:g} is out of range; allowed [{taus.min():.2f}, {taus.max():.2f}] lambda_F")
    n_real = ds.sizes["realisation"]
    if not (0 <= realisation < n_real):
        raise ParameterError(f"--realisation {realisation} is out of range; allowed [0, {n_real - 1}]")
    g = -1
    if "angle" in ds.dims:
        if angle is None:
            raise ParameterError(f"--angle is required: this dataset has angles {ds.angle.values.tolist()}")
        g = int(np.argmin(np.abs(ds.angle.values - angle)))
    return names.index(point), int(np.argmin(np.abs(taus - tau))), realisation, g


def record_frames(ds, point: int, tau: int, realisation: int, *, angle: int = -1, every: float = 1.0,
                  start: float = 0.0, grid: int = 81, margin: float = 2.5 * LAMBDA_F,
                  min_half_width: float = 3.0 * LAMBDA_F) -> Frames:
    """Rerun one realisation and sample the wave around the pair every ``every`` time units from
    ``start``. The view is centred on the pair's midpoint and wide enough to hold both droplets
    with ``margin`` [1/k_F] to spare."""
    _one_noise(ds)
    cfg = resolve(config_of(ds)["raw"])
    run = cfg.section("run")
    dt = cfg.points[point]["dt"]
    ens = chunk_ensemble(cfg, Chunk(point, tau, realisation, realisation + 1, angle=angle))
    step_every = max(1, int(round(every / dt)))
    n_total = int(round(run["t_end"] / dt))
    first = int(round(start / dt))
    times, positions, xs, ys, hs = [], [], [], [], []
    done = 0
    for step in range(first, n_total + 1, step_every):
        ens.advance(step - done)
        done = step
        p = ens.state()[0][0]
        centre = p.mean(axis=0)
        half = max(min_half_width, 0.5 * float(np.abs(p[1] - p[0]).max()) + margin)
        x = centre[0] + np.linspace(-half, half, grid)
        y = centre[1] + np.linspace(-half, half, grid)
        times.append(step * dt)
        positions.append(p.copy())
        xs.append(x)
        ys.append(y)
        hs.append(ens.wavefield(x, y))
    name = str(ds.point_name.values[point])
    label = f"point {name}, tau = {float(ds.tau.values[tau]):.2f} lambda_F, realisation {realisation}"
    if angle >= 0:
        label += f", angle {float(ds.angle.values[angle]):g} deg"
    return Frames(np.array(times), np.array(positions), np.array(xs), np.array(ys), np.array(hs), label)


def classifier_windows(ds: xr.Dataset, cases):
    """Rerun the given runs (index tuples (point, tau, realisation), or (point, angle, tau,
    realisation) on an angle axis) without the early stop and return the classifier's window:
    pos, vel [n, droplet, time, 2] and the sample step [T_F M_e]. The runs of one point are
    stepped in one batch (every trajectory is independent of its batch, so each is the sweep's)."""
    _one_noise(ds)
    cfg = resolve(config_of(ds)["raw"])
    cases = [c if len(c) == 4 else (c[0], -1, c[1], c[2]) for c in cases]
    n_drop = 2
    samples = len(record_marks(cfg, 0)[1])  # the same at every point: sample_every is a multiple of each dt
    pos = np.empty((len(cases), n_drop, samples, 2))
    vel = np.empty_like(pos)
    for point in sorted({c[0] for c in cases}):
        _, window, _ = record_marks(cfg, point)
        rows = [k for k, c in enumerate(cases) if c[0] == point]
        chunks = [Chunk(p, t, r, r + 1, angle=g) for p, g, t, r in (cases[k] for k in rows)]
        pos[rows], vel[rows], _, _, _ = step_chunks(cfg, chunks, window, early_stop=False)
        sample_dt = sample_step(cfg, point)  # as the sweep's classifier had it
    return pos, vel, sample_dt


def reason(why: dict) -> str:
    """Why a run is unresolved, from one entry of :func:`hom.classify.explain`."""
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




def explain_report(ds: xr.Dataset, *, point: str | None = None) -> dict:
    """What the classifier sees in a sweep's unresolved and promenading runs (``hom explain``).

    Reruns them from the dataset's config and reports, per unresolved run, why it is unresolved
    (:func:`reason`), and for the promenaders their two mirror-symmetry measures (COM line
    deviation and lead over the separation) and how the symmetric / asymmetric split moves when
    hom.classify.STRAIGHT_COM_FRACTION is halved and doubled. Works on angle axes too.
    """
    _one_noise(ds)
    names = [str(n) for n in ds.point_name.values]
    if point is not None and point not in names:
        raise ParameterError(f"--point {point!r} is not in this dataset; allowed: {', '.join(names)}")
    codes = ds.outcome.values
    angles = "angle" in ds.dims
    tau_axis = 2 if angles else 1

    def runs(mask):
        return [tuple(int(v) for v in idx) for idx in np.argwhere(mask) if point is None or names[idx[0]] == point]

    def label(idx):
        out = {"point": names[idx[0]], "tau": float(ds.tau.values[idx[tau_axis]]), "realisation": idx[-1]}
        if angles:
            out["angle"] = float(ds.angle.values[idx[1]])
        return out

    report = {"runs": int(codes.size), "unresolved": [], "tally": {}, "promenading": {}}
    cfg = resolve(config_of(ds)["raw"])
    unequal = [isinstance(point_params(cfg, k), DropletParams) for k in range(len(names))]
    noisy = cfg.noise_values()[0] > 0

    def explained(cases):
        """classify.explain of the cases, each with its point's rules (equal or unequal droplets)."""
        pos, vel, sdt = classifier_windows(ds, cases)
        flags = np.array([unequal[c[0]] for c in cases])
        out = [None] * len(cases)
        for flag in (False, True):
            sel = np.flatnonzero(flags == flag)
            if sel.size:
                for k, why in zip(sel, classify.explain(pos[sel], vel[sel], sample_dt=sdt, unequal=flag)):
                    out[k] = why
        return out, pos, vel, sdt, flags

    unresolved = runs(codes == classify.Outcome.UNRESOLVED)
    if unresolved:
        whys = explained(unresolved)[0]
        tally = collections.Counter()
        for idx, why in zip(unresolved, whys):
            text = "diverged" if ds.status.values[idx] else reason(why)
            tally[f"{names[idx[0]]}: {text.split(' (')[0]}"] += 1
            report["unresolved"].append({**label(idx), "reason": text, "halves": [why["first_half"]["label"],
                                         why["second_half"]["label"]], "drift": why["drift"],
                                         "d_mean_lambda": why["window"]["d_mean"] / LAMBDA_F})
        report["tally"] = dict(sorted(tally.items()))
    prom = runs((codes == classify.Outcome.PROMENADE_SYMMETRIC) | (codes == classify.Outcome.PROMENADE_ASYMMETRIC))
    if prom:
        _, pos, vel, sdt, flags = explained(prom)
        f = {key: np.empty(len(prom)) for key in ("com_line_deviation", "lead", "d_mean")}
        for flag in (False, True):
            sel = np.flatnonzero(flags == flag)
            if sel.size:
                part = classify.window_features(pos[sel], vel[sel], sdt, unequal=flag)
                for key in f:
                    f[key][sel] = part[key]
        base = classify.STRAIGHT_COM_FRACTION
        split = {}
        for factor in (0.5, 1.0, 2.0):
            classify.STRAIGHT_COM_FRACTION = base * factor
            try:
                out = np.empty(len(prom), dtype=np.int8)
                for flag in (False, True):
                    sel = np.flatnonzero(flags == flag)
                    if sel.size:
                        out[sel] = classify.classify(pos[sel], vel[sel], sample_dt=sdt, unequal=flag, noisy=noisy)["outcome"]
            finally:
                classify.STRAIGHT_COM_FRACTION = base
            sym = int((out == classify.Outcome.PROMENADE_SYMMETRIC).sum())
            asym = int((out == classify.Outcome.PROMENADE_ASYMMETRIC).sum())
            split[f"{factor:g}"] = {"symmetric": sym, "asymmetric": asym, "other": len(out) - sym - asym}
        report["promenading"]["split"] = split
        per_point = collections.defaultdict(list)
        for k, idx in enumerate(prom):
            per_point[names[idx[0]]].append((int(codes[idx]), f["com_line_deviation"][k] / f["d_mean"][k],
                                             f["lead"][k] / f["d_mean"][k], f["d_mean"][k] / LAMBDA_F))
        for name, vals in sorted(per_point.items()):
            v = np.array(vals)
            sym = v[:, 0] == classify.Outcome.PROMENADE_SYMMETRIC
            report["promenading"][name] = {"n": int(len(v)), "symmetric": int(sym.sum()),
                                           "d_median_lambda": float(np.median(v[:, 3])),
                                           "com_dev_over_d_median": float(np.median(v[:, 1])),
                                           "lead_over_d_median": float(np.median(v[:, 2]))}
    return report


def explain_text(report: dict) -> str:
    """The report of :func:`explain_report` as lines of text."""
    lines = [f"{len(report['unresolved'])} unresolved of {report['runs']} runs"]
    lines += [f"  {n:4d}  {key}" for key, n in report["tally"].items()]
    prom = report["promenading"]
    n_prom = sum(v["n"] for k, v in prom.items() if k != "split")
    lines.append(f"{n_prom} promenading runs")
    for factor, counts in prom.get("split", {}).items():
        lines.append(f"  STRAIGHT_COM_FRACTION x {factor}: {counts}")
    for name, v in prom.items():
        if name != "split":
            lines.append(f"  {name}: {v['n']} promenaders ({v['symmetric']} symmetric), d = {v['d_median_lambda']:.2f} "
                         f"lambda_F; COM deviation / d median {v['com_dev_over_d_median']:.4f}; lead / d median "
                         f"{v['lead_over_d_median']:.4f}")
    return "\n".join(lines)
