"""Sweeps over points x tau x realisations: ``python -m hom.sweep``.

Work is cut into chunks (one point, one tau, a block of realisations). A chunk's launches are
seeded by global indices only, so any split, worker count or scheduler gives the same numbers.
Finished chunks are saved to ``OUT.parts/`` as they complete; ``--resume`` computes only what is
missing, and the final netCDF is written atomically (temporary file, then rename).
"""

from __future__ import annotations

import argparse
import contextlib
import datetime as _dt
import functools
import hashlib
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from hom import __version__
from hom.classify import classify, flag_attrs
from hom.cf import LENGTH, MODEL_UNITS, SPEED, TIME, WAVELENGTH, model_attrs
from hom.config import LAMBDA_F, SweepConfig, load, load_preset, preset_names
from hom.errors import ConfigError, HomError, ParameterError, StorageError
from hom.params import ModelParams

#: The paper hom follows. A journal reference could not be checked here, so only the arXiv one.
REFERENCE = ("R. N. Valani, A. C. Slim and T. Simula, Hong-Ou-Mandel-like two-droplet correlations, "
             "arXiv:1806.03759")


@dataclass(frozen=True)
class Chunk:
    """One point, one tau (and one angle of an angle axis; -1 without one), realisations
    start..stop-1."""

    point: int
    tau: int
    start: int
    stop: int
    angle: int = -1

    @property
    def key(self) -> str:
        angle = f"-a{self.angle:03d}" if self.angle >= 0 else ""
        return f"p{self.point:03d}{angle}-t{self.tau:04d}-r{self.start:07d}-{self.stop:07d}"

    @property
    def size(self) -> int:
        return self.stop - self.start


def plan_chunks(cfg: SweepConfig) -> list[Chunk]:
    n_real = cfg.section("run")["realisations"]
    size = cfg.section("output")["chunk_size"]
    angles = range(len(cfg.angles)) if cfg.angles else [-1]
    return [Chunk(p, t, a, min(a + size, n_real), angle=g)
            for p in range(len(cfg.points)) for g in angles for t in range(len(cfg.taus))
            for a in range(0, n_real, size)]


def chunk_angle(cfg: SweepConfig, chunk: Chunk) -> float:
    """The crossing angle [degree] of a chunk; on an angle axis the chunk must name its index."""
    if cfg.angles is None:
        return cfg.section("launch")["angle_deg"]
    if not 0 <= chunk.angle < len(cfg.angles):
        raise ParameterError(f"angle index {chunk.angle} is out of range for this sweep's angle axis; "
                             f"allowed [0, {len(cfg.angles) - 1}] ({', '.join(f'{a:g}' for a in cfg.angles)} degrees)")
    return cfg.angles[chunk.angle]


def splitter_halfwidth(cfg: SweepConfig) -> float:
    """Half width [1/k_F] of the beam splitter's strip, 0 when it is off (docs/model.md 5.4)."""
    splitter = cfg.section("splitter")
    return splitter["halfwidth"] * LAMBDA_F if splitter["enabled"] else 0.0


def phase_signs(cfg: SweepConfig) -> np.ndarray:
    """Bounce sign of each droplet (docs/model.md section 5.5)."""
    return np.array([1.0, 1.0 if cfg.section("launch")["phase"] == "in" else -1.0])


def point_params(cfg: SweepConfig, point: int) -> ModelParams:
    """The model parameters of a resolved config's point."""
    pt = cfg.points[point]
    return ModelParams(kappa=pt["kappa"], beta=pt["beta"], alpha_hat=pt["alpha_hat"], memory=pt["memory"])


def run_numerics(cfg: SweepConfig):
    """The integration settings of a resolved config's [run] section."""
    from hom.engine import Numerics

    run = cfg.section("run")
    return Numerics(dt=run["dt"], history=run["history"], tiers=run["tiers"], tol=run["tol"], bessel=run["bessel"])


def early_stop_notes(cfg: SweepConfig) -> list[str]:
    """One line naming the points where the early stop's bound does not hold (it is off there)."""
    from hom.early_stop import covers

    if not cfg.section("run")["early_stop"]:
        return []
    off = [f"{p['name']} ({why})" for k, p in enumerate(cfg.points) if (why := covers(point_params(cfg, k)))]
    return [f"early stop off at {len(off)} point(s), where its bound does not hold: " + "; ".join(off)] if off else []


def _rng(seed: int, index: int, stream: int) -> np.random.Generator:
    return np.random.default_rng([int(seed), int(index), int(stream)])


def chunk_launch(cfg: SweepConfig, chunk: Chunk):
    """Positions, velocities [n, 2, 2] and beam-splitter flips [n, 2] for a chunk."""
    from hom.launch import TWO_PI, disk_jitter, hom_launch

    point = cfg.points[chunk.point]
    launch = cfg.section("launch")
    seed = cfg.data["seed"]
    index = np.arange(chunk.start, chunk.stop)
    speed = point["speed"]
    if cfg.data["experiment"] == "parallel":
        half = 0.5 * launch["separation"] * LAMBDA_F
        pos = np.broadcast_to(np.array([[-half, 0.0], [half, 0.0]]), (index.size, 2, 2)).copy()
        vel = np.broadcast_to(np.array([[0.0, speed], [0.0, speed]]), (index.size, 2, 2)).copy()
        if launch["jitter"]:
            pos += disk_jitter(seed, index, 2, TWO_PI * point["d_hat"])
    else:
        tau = cfg.taus[chunk.tau] * LAMBDA_F
        pos, vel = hom_launch(tau, speed, d_hat=point["d_hat"], seed=seed, realisations=index,
                              r1=launch["r1"], angle_deg=chunk_angle(cfg, chunk), jitter=launch["jitter"],
                              aim=launch["aim"])
    flips = np.zeros((index.size, 2), dtype=np.int32)
    if cfg.section("splitter")["enabled"]:
        for k, g in enumerate(index):
            flips[k] = _rng(seed, g, 1).random(2) < 0.5
    return pos, vel, flips


def _marks(cfg: SweepConfig):
    """Record steps: the classifier window and, if asked, the saved trajectory samples."""
    run, cls, out = cfg.section("run"), cfg.section("classify"), cfg.section("output")
    dt = run["dt"]
    n_total = int(round(run["t_end"] / dt))
    every = max(1, int(round(cls["sample_every"] / dt)))
    first = n_total - every * int(math.floor(cls["window"] / (every * dt) + 1e-9))
    window = list(range(first, n_total + 1, every))
    traj = []
    if out["save_trajectories"]:
        t_every = max(1, int(round(out["trajectory_every"] / dt)))
        traj = list(range(0, n_total + 1, t_every))
        if traj[-1] != n_total:
            traj.append(n_total)
    marks = sorted(set(window) | set(traj))
    return marks, window, traj


def run_chunk(config_json: str, chunk: Chunk, threads: int | None = None) -> dict:
    """Simulate and classify one chunk; returns plain numpy arrays (picklable, for dask)."""
    from hom.config import resolve
    from hom.engine import run_batch

    cfg = resolve(json.loads(config_json)["raw"])
    run = cfg.section("run")
    numerics = run_numerics(cfg)
    params = point_params(cfg, chunk.point)
    pos0, vel0, flips = chunk_launch(cfg, chunk)
    marks, window, traj = _marks(cfg)
    pos, vel, status, decided_at = run_batch(
        params, pos0, vel0, t_end=run["t_end"], numerics=numerics, marks=marks, device=run["device"],
        threads=threads, split_flip=flips, early_stop=run["early_stop"], return_decided=True, phase=phase_signs(cfg),
        split_halfwidth=splitter_halfwidth(cfg))
    index = {m: k for k, m in enumerate(marks)}
    w = [index[m] for m in window]
    sample_dt = (window[1] - window[0]) * run["dt"]
    result = classify(pos[:, :, w], vel[:, :, w], sample_dt=sample_dt, status=status)
    result["status"] = status.astype(np.int8)
    result["decided_at"] = decided_at
    result["final_position"] = pos[:, :, -1]
    result["final_velocity"] = vel[:, :, -1]
    if traj:
        t = [index[m] for m in traj]
        result["trajectory_position"] = pos[:, :, t]
        result["trajectory_velocity"] = vel[:, :, t]
    return result


#: Arrays every stored part holds, one row per realisation of its chunk.
PART_KEYS = ("outcome", "mean_separation", "min_separation", "max_separation", "settled", "status",
             "final_position", "final_velocity")


class OutputLock:
    """``OUT.lock`` beside the output, holding the writer's pid, so that two sweeps never write
    the same output. A lock left by a process that no longer runs is taken over."""

    def __init__(self, out: Path):
        self.path = Path(str(out) + ".lock")
        self.held = False

    def acquire(self) -> None:
        for _ in range(2):
            try:
                fd = os.open(self.path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                pid = self._holder()
                if pid is not None and _alive(pid):
                    raise ConfigError(f"--out {self.path.name[:-5]}: another hom.sweep (pid {pid}) is writing it; "
                                      f"wait for it to finish or stop it (lock {self.path})")
                self.path.unlink(missing_ok=True)  # stale: its process is gone
                continue
            with os.fdopen(fd, "w") as fh:
                fh.write(f"{os.getpid()}\n")
            self.held = True
            return
        raise ConfigError(f"cannot take the lock {self.path}")

    def _holder(self) -> int | None:
        try:
            return int(self.path.read_text().split()[0])
        except (OSError, ValueError, IndexError):
            return None

    def release(self) -> None:
        if self.held:
            self.path.unlink(missing_ok=True)
            self.held = False


def _alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def chunk_ensemble(cfg: SweepConfig, chunk: Chunk):
    """An :class:`hom.engine.Ensemble` at t = 0 of a chunk's runs: the same launch, numerics,
    phase and beam splitter as the sweep, for stepping them by hand (films, wavefields)."""
    from hom.engine import Ensemble

    pos, vel, flips = chunk_launch(cfg, chunk)
    return Ensemble(point_params(cfg, chunk.point), pos, vel, numerics=run_numerics(cfg),
                    device=cfg.section("run")["device"], phase=phase_signs(cfg), split_flip=flips,
                    split_halfwidth=splitter_halfwidth(cfg))


class PartStore:
    """Finished chunks of one sweep, kept beside the output as ``OUT.parts/KEY.npz``."""

    def __init__(self, out: Path, cfg: SweepConfig):
        self.dir = Path(str(out) + ".parts")
        self.digest = hashlib.sha256(cfg.to_json().encode()).hexdigest()

    def open(self, *, resume: bool) -> None:
        manifest = self.dir / "manifest.json"
        if self.dir.exists():
            if not resume:
                raise ConfigError(f"{self.dir} holds an unfinished run; add --resume to continue it "
                                  "(or delete that folder to start again)")
            try:
                found = json.loads(manifest.read_text())["config_sha256"]
            except (OSError, ValueError, KeyError):
                raise ConfigError(f"{self.dir} is not a hom parts folder (no readable manifest.json)") from None
            if found != self.digest:
                raise ConfigError(f"--resume: {self.dir} was made with a different config; "
                                  "use the same config and seed, or delete that folder")
            return
        try:
            self.dir.mkdir(parents=True)
            _atomic_write_text(manifest, json.dumps({"config_sha256": self.digest}))
        except OSError as exc:
            raise storage_error(self.dir, exc) from None

    def path(self, chunk: Chunk) -> Path:
        return self.dir / f"{chunk.key}.npz"

    def has(self, chunk: Chunk) -> bool:
        """Whether a sound part of ``chunk`` is stored. A part that cannot be read back whole
        (truncated, corrupt, wrong size) is removed, with one line on stderr, to be recomputed."""
        path = self.path(chunk)
        if not path.exists():
            return False
        try:
            data = self.load(chunk)
            sound = all(np.shape(data[k])[:1] == (chunk.size,) for k in PART_KEYS)
        except Exception:  # zipfile.BadZipFile, EOFError, ValueError, KeyError, OSError ...
            sound = False
        if not sound:
            sys.stderr.write(f"hom.sweep: part {path.name} is damaged; recomputing it\n")
            path.unlink(missing_ok=True)
        return sound

    def save(self, chunk: Chunk, result: dict) -> None:
        """Store a finished chunk atomically; a full disk or a vanished folder is a StorageError."""
        tmp = None
        try:
            fd, tmp = tempfile.mkstemp(dir=self.dir, suffix=".tmp")
            with os.fdopen(fd, "wb") as fh:
                np.savez(fh, **result)
            os.replace(tmp, self.path(chunk))
        except OSError as exc:
            if tmp is not None:
                with contextlib.suppress(OSError):
                    os.remove(tmp)
            raise storage_error(self.dir, exc) from None

    def load(self, chunk: Chunk) -> dict:
        with np.load(self.path(chunk)) as data:
            return {k: data[k] for k in data.files}

    def remove(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)


def storage_error(path: Path, exc: OSError) -> StorageError:
    """One line for an output that cannot be written: the path, the cause and what to do."""
    why = exc.strerror or exc.__class__.__name__
    return StorageError(f"cannot write {str(path)!r} ({why}); finished parts are kept: free space or restore "
                        f"the folder, then rerun with --resume")


def _atomic_write_text(path: Path, text: str) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".tmp")
    with os.fdopen(fd, "w") as fh:
        fh.write(text)
    os.replace(tmp, path)


@functools.lru_cache(maxsize=1)
def git_commit() -> str:
    """The source tree's commit, with "+dirty" when it has uncommitted changes ("unknown" outside
    a git checkout). Read once per process, at the first sweep: the code that process runs (a
    later commit in the same tree does not change the code already loaded)."""
    root = Path(__file__).resolve().parents[1]
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=5)
        commit = out.stdout.strip()
        if not commit or out.returncode != 0:
            return "unknown"
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                               capture_output=True, text=True, timeout=5).stdout.strip()
        return commit + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


POINT_COORDS = {
    "d_hat": ("1", "droplet diameter / Faraday wavelength"),
    "diameter_mm": ("mm", "droplet diameter"),
    "gamma_ratio": ("1", "forcing acceleration / Faraday threshold"),
    "drag": ("1", "drag coefficient C"),
    "a_A": ("1", "wave amplitude prefactor"),
    "kappa": ("1", "dimensionless mass kappa"),
    "beta": ("1", "wave-force strength beta"),
    "alpha_hat": ("1", "spatial damping alpha_hat"),
    "memory": ("1", "memory M_e"),
    "speed": ("speed", "free walking speed V"),
}




def assemble(cfg: SweepConfig, parts: PartStore, chunks: list[Chunk], *, command: str = "",
             commit: str | None = None) -> xr.Dataset:
    """Gather every chunk into one Dataset with dims (point[, angle], tau, realisation[, droplet,
    time]); ``commit``: the code's git commit when the sweep started."""
    n_p, n_t, n_r = len(cfg.points), len(cfg.taus), cfg.section("run")["realisations"]
    angles = cfg.angles
    shape = (n_p, len(angles), n_t, n_r) if angles else (n_p, n_t, n_r)
    outcome = np.full(shape, -1, dtype=np.int8)
    arrays = {k: np.full(shape, np.nan) for k in ("mean_separation", "min_separation", "max_separation")}
    settled = np.zeros(shape, dtype=np.int8)
    status = np.zeros(shape, dtype=np.int8)
    decided_at = np.full(shape, np.nan)
    final_pos = np.full(shape + (2, 2), np.nan)
    final_vel = np.full(shape + (2, 2), np.nan)
    marks, _, traj = _marks(cfg)
    dt = cfg.section("run")["dt"]
    traj_pos = traj_vel = None
    if traj:
        traj_pos = np.full(shape + (2, len(traj), 2), np.nan)
        traj_vel = np.full_like(traj_pos, np.nan)
    for c in chunks:
        r = parts.load(c)
        sl = (c.point, c.angle, c.tau, slice(c.start, c.stop)) if angles else (c.point, c.tau, slice(c.start, c.stop))
        outcome[sl] = r["outcome"]
        for k in arrays:
            arrays[k][sl] = r[k]
        settled[sl] = r["settled"]
        status[sl] = r["status"]
        if "decided_at" in r:
            decided_at[sl] = r["decided_at"]
        final_pos[sl] = r["final_position"]
        final_vel[sl] = r["final_velocity"]
        if traj:
            traj_pos[sl] = r["trajectory_position"]
            traj_vel[sl] = r["trajectory_velocity"]
    dims = ("point", "angle", "tau", "realisation") if angles else ("point", "tau", "realisation")
    ddims = dims + ("droplet",)
    data_vars = {
        "outcome": (dims, outcome, {"long_name": "late-time outcome class", "units": "1", **flag_attrs()}),
        "settled": (dims, settled, {"long_name": "outcome settled over the classifier window", "units": "1",
                                    "flag_values": np.array([0, 1], dtype=np.int8),
                                    "flag_meanings": "unsettled settled"}),
        "status": (dims, status, {"long_name": "integration status", "units": "1",
                                  "flag_values": np.array([0, 1], dtype=np.int8), "flag_meanings": "ok diverged"}),
        "decided_at": (dims, decided_at, model_attrs(
            "time at which the pair was stopped as unable to rebind (NaN: stepped to t_end); after it the "
            "pair continues as two straight free walkers", TIME)),
        "mean_separation": (dims, arrays["mean_separation"], model_attrs("mean droplet separation over the classifier window", LENGTH)),
        "min_separation": (dims, arrays["min_separation"], model_attrs("least droplet separation over the classifier window", LENGTH)),
        "max_separation": (dims, arrays["max_separation"], model_attrs("largest droplet separation over the classifier window", LENGTH)),
        "x_final": (ddims, final_pos[..., 0], model_attrs("final x position", LENGTH)),
        "y_final": (ddims, final_pos[..., 1], model_attrs("final y position", LENGTH)),
        "vx_final": (ddims, final_vel[..., 0], model_attrs("final x velocity", SPEED)),
        "vy_final": (ddims, final_vel[..., 1], model_attrs("final y velocity", SPEED)),
    }
    coords = {
        "point": ("point", np.arange(n_p), {"long_name": "parameter point index", "units": "1"}),
        "point_name": ("point", np.array([p["name"] for p in cfg.points], dtype=object),
                       {"long_name": "parameter point label"}),
        "alpha_model": ("point", np.array([p["alpha_model"] for p in cfg.points], dtype=object),
                        {"long_name": "spatial damping model"}),
        "tau": ("tau", cfg.taus, model_attrs("path difference r1 - r2", WAVELENGTH)),
        "realisation": ("realisation", np.arange(n_r), {"long_name": "global realisation index", "units": "1"}),
        "droplet": ("droplet", np.arange(2), {"long_name": "droplet index", "units": "1"}),
    }
    if angles:
        coords["angle"] = ("angle", np.array(angles, dtype=float),
                           {"long_name": "angle between the two droplets' paths", "units": "degree"})
    for k, (unit, name) in POINT_COORDS.items():
        attrs = model_attrs(name, unit) if unit in MODEL_UNITS else {"long_name": name, "units": unit}
        coords[k] = ("point", np.array([p[k] for p in cfg.points], dtype=float), attrs)
    if traj:
        tdims = ddims + ("time",)
        coords["time"] = ("time", np.array(traj) * dt, model_attrs("time", TIME))
        data_vars.update({
            "x": (tdims, traj_pos[..., 0], model_attrs("droplet x position", LENGTH)),
            "y": (tdims, traj_pos[..., 1], model_attrs("droplet y position", LENGTH)),
            "vx": (tdims, traj_vel[..., 0], model_attrs("droplet x velocity", SPEED)),
            "vy": (tdims, traj_vel[..., 1], model_attrs("droplet y velocity", SPEED)),
        })
    import warp

    now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    attrs = {
        "Conventions": "CF-1.8",
        "title": cfg.data["title"],
        "institution": "hom",
        "source": f"hom {__version__} (python -m hom.sweep), NVIDIA Warp {warp.config.version}",
        "history": f"{now} {command or 'hom.sweep'}",
        "references": REFERENCE,
        "hom_version": __version__,
        "warp_version": warp.config.version,
        "git_commit": commit or git_commit(),
        "experiment": cfg.data["experiment"],
        "phase": cfg.section("launch")["phase"],
        "angle_deg": (" ".join(f"{a:g}" for a in angles) if angles else f"{cfg.section('launch')['angle_deg']:g}"),
        "config_json": cfg.to_json(),
    }
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


def write_netcdf(ds: xr.Dataset, out: Path) -> None:
    """Compressed netCDF4, written to a temporary file beside ``out`` and renamed into place."""
    out = Path(out)
    encoding = {name: {"zlib": True, "complevel": 4} for name in ds.data_vars}
    for name, var in ds.variables.items():  # text as fixed-width char arrays: any CF reader takes them
        if var.dtype.kind in "OU":
            encoding[name] = {"dtype": "S1"}
    try:
        fd, tmp = tempfile.mkstemp(dir=out.parent if str(out.parent) else ".", suffix=".nc.tmp")
        os.close(fd)
    except OSError as exc:
        raise storage_error(out, exc) from None
    try:
        ds.to_netcdf(tmp, engine="netcdf4", encoding=encoding)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600 files; a shared dataset is readable
        os.replace(tmp, out)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.remove(tmp)
        if isinstance(exc, OSError):
            raise storage_error(out, exc) from None
        raise


class _WarpInit:
    """dask worker plugin: compile the kernels once in the worker before tasks use threads."""

    def __init__(self, device: str):
        self.device = device

    def setup(self, worker=None):
        from hom.engine import init_warp

        init_warp(self.device)


def run_sweep(cfg: SweepConfig, out, *, workers: int | None = None, scheduler: str | None = None,
              resume: bool = False, progress: bool = True, threads: int | None = None,
              command: str = "") -> Path:
    """Run (or finish) a sweep and write its netCDF; returns the output path."""
    out = Path(out)
    if not out.parent.exists():
        raise ConfigError(f"--out: folder {str(out.parent)!r} does not exist")
    lock = OutputLock(out)
    lock.acquire()
    try:
        return _run_locked(cfg, out, workers=workers, scheduler=scheduler, resume=resume, progress=progress,
                           threads=threads, command=command)
    finally:
        lock.release()


def _run_locked(cfg, out, *, workers, scheduler, resume, progress, threads, command) -> Path:
    from tqdm.auto import tqdm

    commit = git_commit()
    parts = PartStore(out, cfg)
    parts.open(resume=resume)
    chunks = plan_chunks(cfg)
    todo = [c for c in chunks if not parts.has(c)]
    total = sum(c.size for c in chunks)
    device = cfg.section("run")["device"]
    if not (scheduler or workers):
        from hom.engine import device_summary, init_warp

        init_warp(device)  # compiled once, in the main thread, and before the bar: no start-up text inside it
        if progress:
            sys.stderr.write(f"hom.sweep: {device_summary(device, threads)}\n")
    for note in early_stop_notes(cfg):
        sys.stderr.write(f"hom.sweep: {note}\n")
    bar = tqdm(total=total, initial=total - sum(c.size for c in todo), unit="traj", disable=not progress,
               desc=out.name, smoothing=0.1, dynamic_ncols=True, file=sys.stderr)
    config_json = cfg.to_json()
    try:
        if scheduler or workers:
            _run_dask(config_json, todo, parts, bar, workers=workers, scheduler=scheduler, device=device)
        else:
            _run_embedded(config_json, todo, parts, bar, threads=threads, device=device)
    finally:
        bar.close()
    ds = assemble(cfg, parts, chunks, command=command, commit=commit)
    write_netcdf(ds, out)
    parts.remove()
    return out


def _run_embedded(config_json, todo, parts, bar, *, threads, device):
    """Chunks on this machine. With at least as many chunks as threads, each thread steps whole
    chunks of its own (no thread waits for a slower shard of a shared chunk); otherwise each
    chunk is split over the threads. Either way every chunk's numbers are the same."""
    from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

    from hom.engine import default_threads

    # the kernels were compiled in the main thread already (_run_locked), before any worker thread
    threads = threads or (default_threads() if device == "cpu" else 1)
    if threads == 1 or len(todo) < threads:
        for c in todo:
            parts.save(c, run_chunk(config_json, c, threads))
            bar.update(c.size)
        return
    with ThreadPoolExecutor(max_workers=threads) as pool:
        queue = iter(todo)
        running = {}
        for c in queue:
            running[pool.submit(run_chunk, config_json, c, 1)] = c
            if len(running) == threads:
                break
        try:
            while running:
                finished, _ = wait(running, return_when=FIRST_COMPLETED)
                for fut in finished:
                    c = running.pop(fut)
                    parts.save(c, fut.result())
                    bar.update(c.size)
                    nxt = next(queue, None)
                    if nxt is not None:
                        running[pool.submit(run_chunk, config_json, nxt, 1)] = nxt
        except BaseException:
            # keep what the other threads finish: wait for the chunks in flight (no new ones)
            for fut in list(running):
                try:
                    parts.save(running[fut], fut.result())
                except BaseException:
                    pass
            raise


def _run_dask(config_json, todo, parts, bar, *, workers, scheduler, device):
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if scheduler:
        try:
            client = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as exc:
            raise ConfigError(f"--scheduler {scheduler!r}: cannot connect ({exc.__class__.__name__})") from None
    else:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
        client = Client(cluster)
    try:
        client.run(_WarpInit(device).setup)
        futures = {client.submit(run_chunk, config_json, c, 1, pure=False, key=f"hom-{c.key}"): c for c in todo}
        for fut in as_completed(futures):
            c = futures[fut]
            parts.save(c, fut.result())
            bar.update(c.size)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit status 2
        sys.stderr.write(f"hom.sweep: error: {message}\n")
        sys.exit(2)


def _int_at_least(lo: int, what: str):
    """argparse type: an integer >= lo, else a one-line error naming the allowed range."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"must be {what} (allowed >= {lo}), got {text!r}") from None
        if value < lo:
            raise argparse.ArgumentTypeError(f"must be {what} (allowed >= {lo}), got {value}")
        return value

    return parse


_positive_int = _int_at_least(1, "a positive integer")
_seed = _int_at_least(0, "an integer")


def build_parser() -> argparse.ArgumentParser:
    ap = _Parser(prog="python -m hom.sweep", description="Run a hom sweep and write it to netCDF.")
    ap.add_argument("config", nargs="?", help="sweep config (TOML); or use --preset")
    ap.add_argument("--preset", help=f"a shipped preset: {', '.join(preset_names())}")
    ap.add_argument("--out", type=Path, help="output netCDF file (default: NAME.nc)")
    ap.add_argument("--workers", type=_positive_int, help="run on a local dask cluster of N worker processes")
    ap.add_argument("--scheduler", help="submit to an existing dask scheduler, e.g. tcp://host:8786")
    ap.add_argument("--resume", action="store_true", help="finish an interrupted run from OUT.parts/")
    ap.add_argument("--seed", type=_seed, help="override the config's seed")
    ap.add_argument("--save-trajectories", action="store_true", help="store whole trajectories")
    ap.add_argument("--threads", type=_positive_int, help="CPU threads per chunk (embedded mode; default all cores)")
    ap.add_argument("--device", help="Warp device, e.g. cpu or cuda:0 (overrides run.device)")
    ap.add_argument("--dry-run", action="store_true", help="print the resolved config and the work, then stop")
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    return ap


def main(argv=None) -> int:
    ap = build_parser()
    args = ap.parse_args(argv)
    try:
        if (args.config is None) == (args.preset is None):
            raise ConfigError("give a CONFIG.toml or --preset NAME (exactly one)")
        if args.workers and args.scheduler:
            raise ConfigError("--workers and --scheduler exclude each other")
        cfg = load_preset(args.preset) if args.preset else load(args.config)
        overrides = {}
        if args.seed is not None:
            overrides[""] = {"seed": args.seed}
        if args.save_trajectories:
            overrides["output"] = {"save_trajectories": True}
        if args.device:
            overrides["run"] = {"device": args.device}
        if overrides:
            cfg = cfg.with_overrides(**overrides)
        chunks = plan_chunks(cfg)
        if args.dry_run:
            print(json.dumps({k: v for k, v in cfg.data.items() if k != "raw"}, indent=2, default=str))
            n = sum(c.size for c in chunks)
            angles = f"{len(cfg.angles)} angles x " if cfg.angles else ""
            print(f"# {len(cfg.points)} point(s) x {angles}{len(cfg.taus)} tau x "
                  f"{cfg.section('run')['realisations']} realisations = {n} trajectories in {len(chunks)} chunks")
            return 0
        out = args.out or Path(f"{args.preset or Path(args.config).stem}.nc")
        command = "python -m hom.sweep " + " ".join(argv if argv is not None else sys.argv[1:])
        run_sweep(cfg, out, workers=args.workers, scheduler=args.scheduler, resume=args.resume,
                  progress=not args.quiet, threads=args.threads, command=command)
    except HomError as exc:
        sys.stderr.write(f"hom.sweep: error: {exc}\n")
        return 2
    except KeyboardInterrupt:
        sys.stderr.write("hom.sweep: interrupted; finished chunks are kept, rerun with --resume to finish\n")
        return 130
    if not args.quiet:
        from hom.analysis import open_sweep, summary_text

        print(summary_text(open_sweep(out)))
        print(f"\nwrote {out}  (the same table: python -m hom.analysis {out}; in Python: "
              f"hom.analysis.probabilities(hom.analysis.open_sweep('{out}')))")
    return 0


if __name__ == "__main__":
    sys.exit(main())
