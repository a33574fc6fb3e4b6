"""Running a sweep: chunks stepped on this machine (threads, or whole batches of chunks in one
launch on a GPU) or on a dask.distributed cluster, saved as they finish, then assembled.

Every chunk's numbers depend only on the config and its global realisation indices, so threads,
workers, schedulers and launch batching all give the same dataset.
"""

from __future__ import annotations

import json
import sys
import threading
from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait
from pathlib import Path
from typing import Callable

import numpy as np

from hom.classify import classify
from hom.config import SweepConfig, resolve
from hom.device import default_threads, device_summary, init_warp
from hom.batch import run_batch
from hom.errors import HomError, ConfigError
from hom.numerics import CPU_LAUNCH_TRAJECTORIES, GPU_LAUNCH_TRAJECTORIES
from hom.params import DropletParams
from hom.plan import (Chunk, chunk_launch, chunk_noise, early_stop_notes, noise_keys, phase_signs, plan_chunks,
                      point_params, record_marks, run_numerics, sample_step, splitter_halfwidth,
                      step_notes)
from hom.store import OutputLock, PartStore, assemble, git_commit, load_writer, write_netcdf



def step_chunks(cfg: SweepConfig, chunks: list[Chunk], marks: list[int], *, early_stop: bool,
                threads: int | None = None):
    """Step the runs of chunks of one point in one batch with the sweep's launch, numerics, phase
    and splitter; returns positions, velocities [n, droplet, record, 2] at the absolute steps
    ``marks``, status [n], decided_at [n] (T_F M_e, NaN if never stopped) and noise_onset [n]
    (T_F M_e, NaN without noise or before it started)."""
    run = cfg.section("run")
    launches = [chunk_launch(cfg, c) for c in chunks]
    pos0, vel0, flips = (np.concatenate([launch[k] for launch in launches]) for k in range(3))
    noise = np.concatenate([np.full(c.size, chunk_noise(cfg, c)) for c in chunks])
    keys = np.concatenate([noise_keys(cfg, c) for c in chunks]) if np.any(noise > 0) else None
    return run_batch(point_params(cfg, chunks[0].point), pos0, vel0, t_end=run["t_end"],
                     numerics=run_numerics(cfg, chunks[0].point),
                     marks=marks, device=run["device"], threads=threads, split_flip=flips, early_stop=early_stop,
                     return_decided=True, phase=phase_signs(cfg), split_halfwidth=splitter_halfwidth(cfg),
                     noise=noise, noise_key=keys, noise_start=run["noise_start"])


def run_chunks(config_json: str, chunks: list[Chunk], threads: int | None = None) -> list[dict]:
    """Simulate chunks of one point in one launch and classify each; returns, per chunk, plain
    numpy arrays (picklable, for dask): outcome, separations, settled, status [n], decided_at
    [n] (T_F M_e), final_position / final_velocity [n, droplet, 2] and, when trajectories are
    saved, trajectory_position / trajectory_velocity [n, droplet, time, 2]."""
    cfg = resolve(json.loads(config_json)["raw"])
    if len({c.point for c in chunks}) != 1:
        raise ValueError("run_chunks: the chunks of one launch must share their point")
    run = cfg.section("run")
    marks, window, traj = record_marks(cfg, chunks[0].point)
    pos, vel, status, decided_at, onset = step_chunks(cfg, chunks, marks, early_stop=run["early_stop"], threads=threads)
    unequal = isinstance(point_params(cfg, chunks[0].point), DropletParams)
    index = {m: k for k, m in enumerate(marks)}
    w = [index[m] for m in window]
    t = [index[m] for m in traj]
    sample_dt = sample_step(cfg, chunks[0].point)
    results, start = [], 0
    for c in chunks:
        sl = slice(start, start + c.size)
        start += c.size
        result = classify(pos[sl][:, :, w], vel[sl][:, :, w], sample_dt=sample_dt, status=status[sl],
                          unequal=unequal, noisy=chunk_noise(cfg, c) > 0)
        result.update(status=status[sl].astype(np.int8), decided_at=decided_at[sl], noise_onset=onset[sl],
                      final_position=pos[sl][:, :, -1], final_velocity=vel[sl][:, :, -1])
        if traj:
            result.update(trajectory_position=pos[sl][:, :, t], trajectory_velocity=vel[sl][:, :, t])
        results.append(result)
    return results


def run_chunk(config_json: str, chunk: Chunk, threads: int | None = None) -> dict:
    """Simulate and classify one chunk (:func:`run_chunks` of one)."""
    return run_chunks(config_json, [chunk], threads)[0]


def launch_groups(cfg: SweepConfig, todo: list[Chunk], *, threads: int = 1) -> list[list[Chunk]]:
    """Chunks batched into launches: consecutive chunks of one point, up to run.launch_trajectories
    trajectories (0: CPU_LAUNCH_TRAJECTORIES on the CPU, GPU_LAUNCH_TRAJECTORIES on a GPU). With
    several threads the last ``threads`` launches are split into one chunk each, so the threads
    finish closer together (a thread that runs out of launches idles until the others end)."""
    run = cfg.section("run")
    size = run["launch_trajectories"] or (GPU_LAUNCH_TRAJECTORIES if run["device"] != "cpu" else CPU_LAUNCH_TRAJECTORIES)
    groups: list[list[Chunk]] = []
    for c in todo:
        last = groups[-1] if groups else None
        if last and size and last[0].point == c.point and sum(x.size for x in last) + c.size <= size:
            last.append(c)
        else:
            groups.append([c])
    if threads > 1 and len(groups) > threads:
        groups = groups[:-threads] + [[c] for group in groups[-threads:] for c in group]
    return groups


def run_sweep(cfg: SweepConfig, out, *, workers: int | None = None, scheduler: str | None = None,
              resume: bool = False, progress: bool = True, threads: int | None = None, command: str = "",
              on_chunk_saved: Callable[[Chunk], None] | None = None, connect_timeout: float | None = None) -> Path:
    """Run (or finish) a sweep and write its netCDF.

    Args:
        cfg: a resolved config (:func:`hom.config.load`, :func:`hom.config.load_preset`).
        out: the netCDF file to write; finished chunks are kept in ``OUT.parts/`` meanwhile.
        workers: run on a local dask cluster of this many processes; scheduler: or on an
            existing dask scheduler (an address); neither: on this machine. connect_timeout: seconds
            to wait for that scheduler (default :data:`CONNECT_TIMEOUT`) before a one-line error;
            nothing is written before it answers.
        resume: finish an interrupted run from ``OUT.parts/``.
        progress: show a progress bar (tqdm) and notes on stderr.
        threads: CPU threads (embedded mode; default every core).
        command: the command line, for the dataset's history attribute.
        on_chunk_saved: called with each chunk once its part is stored (e.g. to stop a run).
    Returns:
        The output path.
    """
    out = Path(out)
    if out.is_dir():
        raise ConfigError(f"--out {str(out)!r} is a folder; give a file, e.g. {str(out / 'sweep.nc')!r}")
    if not out.parent.exists():
        raise ConfigError(f"--out: folder {str(out.parent)!r} does not exist")
    client = connect(scheduler, connect_timeout or CONNECT_TIMEOUT) if scheduler else None  # before anything is written
    lock = OutputLock(out)
    try:
        lock.acquire()
        return _run_locked(cfg, out, workers=workers, client=client, resume=resume, progress=progress,
                           threads=threads, command=command, on_saved=on_chunk_saved or (lambda c: None))
    finally:
        lock.release()
        if client is not None:
            client.close()


#: Seconds to wait for a dask scheduler before giving up (``--connect-timeout``).
CONNECT_TIMEOUT = 4.0


def connect(scheduler: str, timeout: float = CONNECT_TIMEOUT):
    """A dask Client on ``scheduler``, or a one-line ConfigError within ``timeout`` seconds."""
    from dask.distributed import Client

    try:
        return Client(scheduler, timeout=f"{timeout}s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise ConfigError(f"--scheduler {scheduler!r}: no scheduler answered within {timeout:g} s "
                          f"({exc.__class__.__name__}); start one with 'dask scheduler' and workers with "
                          f"'dask worker {scheduler}', or leave out --scheduler") from None


def _run_locked(cfg, out, *, workers, client, resume, progress, threads, command, on_saved) -> Path:
    from tqdm.auto import tqdm

    commit = git_commit()
    parts = PartStore(out, cfg)
    parts.open(resume=resume)
    chunks = plan_chunks(cfg)
    todo = [c for c in chunks if not parts.has(c)]
    total = sum(c.size for c in chunks)
    device = cfg.section("run")["device"]
    if not (client or workers):
        init_warp(device)  # compiled once, in the main thread, and before the bar: no start-up text inside it
        if progress:
            sys.stderr.write(f"hom: {device_summary(device, threads)}\n")
    for note in step_notes(cfg) + early_stop_notes(cfg):
        sys.stderr.write(f"hom: {note}\n")
    bar = tqdm(total=total, initial=total - sum(c.size for c in todo), unit="traj", disable=not progress,
               desc=out.name, smoothing=0.1, dynamic_ncols=True, file=sys.stderr)

    def save(chunk, result):
        parts.save(chunk, result)
        bar.update(chunk.size)
        on_saved(chunk)

    config_json = cfg.to_json()
    # the writer's imports run beside the kernels (which release the GIL), not after them
    writer = threading.Thread(target=_load_writer_quietly, name="hom-load-writer", daemon=True)
    writer.start()
    try:
        if client or workers:
            _run_dask(config_json, todo, save, workers=workers, client=client, device=device)
        else:
            threads = threads or default_threads(device)
            _run_embedded(config_json, launch_groups(cfg, todo, threads=threads), save, threads=threads)
    finally:
        bar.close()
    writer.join()
    write_netcdf(assemble(cfg, parts, chunks, command=command, commit=commit), out)
    parts.remove()
    return out


def _load_writer_quietly() -> None:
    try:
        load_writer()
    except Exception:  # noqa: BLE001  (assemble imports again and reports what is missing)
        pass


def _run_embedded(config_json, groups, save, *, threads: int):
    """Launches on this machine, on ``threads`` threads. With at least as many launches as
    threads, each thread steps whole launches of its own (no thread waits for a slower shard of a
    shared one); otherwise each launch is split over the threads. Either way every chunk's
    numbers are the same."""
    # the kernels were compiled in the main thread already (_run_locked), before any worker thread
    if threads == 1 or len(groups) < threads:
        for group in groups:
            _save_group(group, run_chunks(config_json, group, threads), save)
        return
    with ThreadPoolExecutor(max_workers=threads) as pool:
        queue = iter(groups)
        running = {}
        for group in queue:
            running[pool.submit(run_chunks, config_json, group, 1)] = group
            if len(running) == threads:
                break
        try:
            while running:
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for fut in finished:
                    group = running.pop(fut)
                    _save_group(group, fut.result(), save)
                    nxt = next(queue, None)
                    if nxt is not None:
                        running[pool.submit(run_chunks, config_json, nxt, 1)] = nxt
        except BaseException:
            # keep what the other threads finish: wait for the launches in flight (no new ones)
            for fut in list(running):
                try:
                    _save_group(running[fut], fut.result(), save)
                except BaseException:
                    pass
            raise


def _save_group(group, results, save):
    """Store every finished chunk of a launch, even when storing one is interrupted (Ctrl-C):
    the interruption is raised again once the others are kept."""
    stopped = None
    for c, r in zip(group, results):
        try:
            save(c, r)
        except BaseException as exc:  # noqa: BLE001  (KeyboardInterrupt included)
            if isinstance(exc, HomError) or stopped is not None:
                raise
            stopped = exc
    if stopped is not None:
        raise stopped


class _WarpInit:
    """dask worker plugin: compile the kernels once in the worker before tasks use threads."""

    def __init__(self, device: str):
        self.device = device

    def setup(self, worker=None):
        init_warp(self.device)


def _run_dask(config_json, todo, save, *, workers, client, device):
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if client is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
        client = Client(cluster)
    try:
        client.run(_WarpInit(device).setup)
        futures = {client.submit(run_chunk, config_json, c, 1, pure=False, key=f"hom-{c.key}"): c for c in todo}
        for fut in as_completed(futures):
            save(futures[fut], fut.result())
    finally:
        if cluster is not None:
            client.close()
            cluster.close()
