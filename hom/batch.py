"""Batches of runs on the engine: :func:`run_batch` (shards on threads, records, the early stop)
and :func:`simulate` (trajectories as a Dataset).

Units: lengths in 1/k_F, time in T_F * M_e, velocities in 1/(k_F T_F M_e).
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor
from typing import TYPE_CHECKING

import numpy as np
import warp as wp

from hom import early_stop as early_stop_rule
from hom import variables
from hom.device import default_threads, init_warp
from hom.engine import Ensemble
from hom.errors import ParameterError
from hom.kernels import status as status_codes
from hom.numerics import (DEFAULT_BESSEL, DEFAULT_HISTORY, DEFAULT_INTEGRATOR, DEFAULT_PREDICTOR,
                          DEFAULT_TIERS, DEFAULT_TOL, Numerics, record_schedule)
from hom.params import DropletParams, ModelParams

if TYPE_CHECKING:  # imported where used: a sweep steps without it (hom.store.load_writer)
    import xarray as xr

__all__ = ["run_batch", "simulate", "trajectories_dataset"]


def _run_shard(params, positions, velocities, numerics, device, marks, split_flip, split_halfwidth, early_stop,
               phase, noise, noise_key, noise_start):
    ens = Ensemble(params, positions, velocities, numerics=numerics, device=device,
                   split_flip=split_flip, split_halfwidth=split_halfwidth, phase=phase, noise=noise,
                   noise_key=noise_key, noise_start=noise_start)
    n_traj = positions.shape[0]
    n_rec = len(marks)
    pos_rec = np.empty((n_traj, positions.shape[1], n_rec, 2))
    vel_rec = np.empty_like(pos_rec)
    decided_step = np.full(n_traj, -1, dtype=np.int64)
    checks = set()
    if early_stop:
        watch = early_stop_rule.StopWatch(params, n_traj, history=numerics.history, split_halfwidth=split_halfwidth)
        every = max(1, int(round(early_stop_rule.STOP_CHECK_EVERY / numerics.dt)))
        checks = set(range(every, marks[-1], every))
    record = {m: k for k, m in enumerate(marks)}
    done = 0
    for step in sorted(checks | set(marks)):
        if np.all(decided_step >= 0):
            done = step  # every pair stopped: nothing left to integrate
        else:
            ens.advance(step - done)
            done = step
        pos, vel, status = ens.state()
        if step in checks:
            split_done = ens.split_done.numpy() if split_halfwidth > 0.0 else None
            new = (decided_step < 0) & (status == 0) & (noise == 0) & watch.check(step * numerics.dt, pos, vel,
                                                                                  split_done)
            if np.any(new):
                decided_step[new] = step
                status[new] = status_codes.DECIDED
                wp.copy(ens.status, wp.array(status, dtype=int, device=ens.device))
        if step in record:
            k = record[step]
            stopped = decided_step >= 0
            # a stopped pair goes on as two straight free walkers at their velocities then
            ahead = ((step - decided_step) * numerics.dt)[:, None, None]
            pos = np.where(stopped[:, None, None], pos + vel * ahead, pos)
            pos_rec[:, :, k], vel_rec[:, :, k] = pos, vel
    status = np.where(status == status_codes.DECIDED, 0, status)
    decided_at = np.where(decided_step >= 0, decided_step * numerics.dt, np.nan)
    onset = np.where(noise > 0, ens.noise_onset(), np.nan)
    return pos_rec, vel_rec, status, decided_at, onset


def run_batch(
    params: ModelParams,
    positions: np.ndarray,
    velocities: np.ndarray,
    *,
    t_end: float,
    numerics: Numerics = Numerics(),
    marks: list[int] | None = None,
    device: str = "cpu",
    threads: int | None = None,
    split_flip: np.ndarray | None = None,
    split_halfwidth: float = 0.0,
    early_stop: bool = False,
    return_decided: bool = False,
    phase=None,
    noise=0.0,
    noise_key: np.ndarray | None = None,
    noise_start="launch",
):
    """Integrate a batch; return positions, velocities [trajectory, droplet, record, 2], status
    (and, with ``return_decided``, decided_at [trajectory] in T_F M_e, NaN if never stopped, and
    noise_onset [trajectory] in T_F M_e, NaN without noise or before its start).

    With ``early_stop`` a pair that can no longer rebind (:class:`hom.early_stop.StopWatch`) stops
    stepping; its records after that continue it as two straight free walkers. Where the bound
    does not cover the parameters (:func:`hom.early_stop.covers`), and for noisy trajectories
    (the bound does not cover noise), nothing stops. noise, noise_key, noise_start: as
    :class:`Ensemble`. On the CPU the batch is split
    into ``threads`` contiguous shards stepped concurrently (Warp releases the GIL during a CPU
    launch). Shards share nothing, so the result is bit-identical for any thread count.
    """
    init_warp(device)
    positions = np.asarray(positions, dtype=np.float64)
    n_traj = positions.shape[0]
    if marks is None:
        _, marks = record_schedule(t_end, numerics.dt, t_end)
    if threads is None:
        threads = default_threads(device)
    if threads < 1:
        raise ParameterError(f"threads = {threads} is out of range; allowed >= 1")
    threads = min(threads, n_traj)
    bounds = np.linspace(0, n_traj, threads + 1).astype(int)
    flips = np.zeros(positions.shape[:2], dtype=np.int32) if split_flip is None else np.asarray(split_flip)
    eps = np.broadcast_to(np.asarray(noise, dtype=np.float64), (n_traj,))
    keys = None if noise_key is None else np.asarray(noise_key)

    def shard(k):
        a, b = bounds[k], bounds[k + 1]
        return _run_shard(params, positions[a:b], np.asarray(velocities)[a:b], numerics, device,
                          marks, flips[a:b], split_halfwidth, early_stop, phase, eps[a:b],
                          None if keys is None else keys[a:b], noise_start)

    if threads == 1:
        parts = [shard(0)]
    else:
        with ThreadPoolExecutor(max_workers=threads) as pool:
            parts = list(pool.map(shard, range(threads)))
    pos = np.concatenate([p[0] for p in parts])
    vel = np.concatenate([p[1] for p in parts])
    status = np.concatenate([p[2] for p in parts])
    if return_decided:
        return pos, vel, status, np.concatenate([p[3] for p in parts]), np.concatenate([p[4] for p in parts])
    return pos, vel, status


def simulate(
    params: ModelParams,
    positions,
    velocities,
    *,
    t_end: float,
    dt: float | None = None,
    history: float = DEFAULT_HISTORY,
    tiers=DEFAULT_TIERS,
    tol: float = DEFAULT_TOL,
    bessel: str = DEFAULT_BESSEL,
    predictor: str = DEFAULT_PREDICTOR,
    integrator: str = DEFAULT_INTEGRATOR,
    record_every: float | None = None,
    device: str = "cpu",
    threads: int | None = None,
    split_flip=None,
    split_halfwidth: float = 0.0,
    phase=None,
) -> xr.Dataset:
    """Integrate trajectories of any number of droplets and return them as a Dataset.

    Args:
        params: the model's kappa, beta, alpha_hat, M_e.
        positions: [trajectory, droplet, 2] (or [droplet, 2]) in 1/k_F.
        velocities: the same shape in 1/(k_F T_F M_e); the droplets are already walking
            (straight past at the initial velocity).
        t_end: end time [T_F M_e], a multiple of dt.
        dt, history, tiers, tol, bessel, predictor, integrator: the numerics (:class:`hom.numerics.Numerics`;
            dt None: the integrator's own step).
        record_every: sampling of the returned trajectories [T_F M_e] (default: t = 0 and t_end).
        device, threads: Warp device; CPU threads (default every core).
        split_flip, split_halfwidth: the beam splitter (as :class:`Ensemble`).
        phase: bounce sign per droplet (+1 in phase, -1 out of phase; docs/model.md 5.5).
    Returns:
        Dataset with ``x``, ``y`` [1/k_F], ``vx``, ``vy`` [1/(k_F T_F M_e)], dims (trajectory,
        droplet, time), and ``status`` [trajectory] (0 ok, 1 diverged); the parameters and the
        numerics are attributes.
    """
    numerics = Numerics(dt=dt, history=history, tiers=tiers, tol=tol, bessel=bessel, predictor=predictor,
                        integrator=integrator)
    positions = np.asarray(positions, dtype=np.float64)
    velocities = np.asarray(velocities, dtype=np.float64)
    if positions.ndim == 2:
        positions, velocities = positions[None], velocities[None]
    if not np.all(np.isfinite(positions)) or not np.all(np.isfinite(velocities)):
        raise ParameterError("positions and velocities must be finite")
    if not (math.isfinite(t_end) and t_end > 0):
        raise ParameterError(f"t_end = {t_end!r} is out of range; allowed > 0")
    _, marks = record_schedule(t_end, numerics.dt, record_every or t_end)
    pos, vel, status = run_batch(params, positions, velocities, t_end=t_end, numerics=numerics,
                                 marks=marks, device=device, threads=threads,
                                 split_flip=split_flip, split_halfwidth=split_halfwidth, phase=phase)
    return trajectories_dataset(pos, vel, status, np.array(marks) * numerics.dt, params, numerics)


def _params_attrs(params) -> dict:
    """netCDF-safe attributes of the parameters (unequal droplets: per-droplet lists, beta row by row)."""
    if isinstance(params, DropletParams):
        return {"kappa": list(params.kappa), "beta": [b for row in params.beta for b in row],
                "alpha_hat": float(params.alpha_hat), "memory": float(params.memory), "speed": list(params.speeds)}
    return {**{k: float(v) for k, v in params.as_dict().items()}, "speed": float(params.speed)}


def trajectories_dataset(pos, vel, status, times, params: ModelParams, numerics: Numerics) -> xr.Dataset:
    """Trajectories as a Dataset: x, y, vx, vy [trajectory, droplet, time] and status
    [trajectory] (attributes from :mod:`hom.variables`); parameters and numerics as attributes."""
    import xarray as xr

    dims = ("trajectory", "droplet", "time")
    data = {"x": pos[..., 0], "y": pos[..., 1], "vx": vel[..., 0], "vy": vel[..., 1]}
    return xr.Dataset(
        {name: (dims, value, variables.attrs(name)) for name, value in data.items()}
        | {"status": ("trajectory", status.astype(np.int8), variables.attrs("status"))},
        coords={
            "trajectory": ("trajectory", np.arange(pos.shape[0]), variables.attrs("trajectory")),
            "droplet": ("droplet", np.arange(pos.shape[1]), variables.attrs("droplet")),
            "time": ("time", np.asarray(times, dtype=float), variables.attrs("time")),
        },
        attrs={**_params_attrs(params), **{f"numerics_{k}": v for k, v in numerics.as_dict().items()}},
    )
