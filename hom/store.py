"""Where a sweep's results live: finished chunks beside the output (``OUT.parts/``), the output
lock, the assembled Dataset, its netCDF file (written atomically) and reading it back.

xarray is imported where a Dataset is built or read, so a sweep starts stepping without it
(:func:`load_writer` loads it on a spare thread meanwhile).
"""

from __future__ import annotations

import contextlib
import datetime as _dt
import functools
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from hom import __version__, variables
from hom.classify import Outcome
from hom.config import SweepConfig
from hom.errors import ConfigError, DatasetError, StorageError
from hom.plan import Chunk, record_marks, scan_axes, trajectory_times

if TYPE_CHECKING:
    import xarray as xr

#: The paper hom follows. A journal reference could not be checked here, so only the arXiv one.
REFERENCE = ("R. N. Valani, A. C. Slim and T. Simula, Hong-Ou-Mandel-like two-droplet correlations, "
             "arXiv:1806.03759")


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
        if resume:
            sys.stderr.write(f"hom: --resume: nothing to resume at {self.dir}; computing every chunk\n")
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


#: The files a sweep's numbers depend on: a change anywhere else (a notebook autosaved, the
#: docs, a tool) leaves the recorded commit clean.
RESULT_PATHS = ("hom", "kernels", "data/presets", "pyproject.toml")


@functools.lru_cache(maxsize=1)
def git_commit() -> str:
    """The source tree's commit, with "+dirty" when files the results depend on (RESULT_PATHS)
    have uncommitted changes ("unknown" outside a git checkout). Read once per process, at the
    first sweep: the code that process runs (a later commit in the same tree does not change the
    code already loaded)."""
    root = Path(__file__).resolve().parents[1]
    try:
        out = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=5)
        commit = out.stdout.strip()
        if not commit or out.returncode != 0:
            return "unknown"
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--", *RESULT_PATHS],
                               cwd=root, capture_output=True, text=True, timeout=5).stdout.strip()
        return commit + ("+dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def assemble(cfg: SweepConfig, parts: PartStore, chunks: list[Chunk], *, command: str = "",
             commit: str | None = None) -> xr.Dataset:
    """Gather every chunk into one Dataset with dims (point[, angle][, noise], tau, realisation[, droplet,
    time]) and the attributes of :mod:`hom.variables`; ``commit``: the code's git commit when
    the sweep started."""
    import xarray as xr

    n_p, n_t, n_r = len(cfg.points), len(cfg.taus), cfg.section("run")["realisations"]
    axes = scan_axes(cfg)
    shape = (n_p, *(len(values) for _, values in axes), n_t, n_r)
    per_run = {"outcome": np.full(shape, -1, dtype=np.int8), "settled": np.zeros(shape, dtype=np.int8),
               "status": np.zeros(shape, dtype=np.int8), "decided_at": np.full(shape, np.nan),
               **{k: np.full(shape, np.nan) for k in ("mean_separation", "min_separation", "max_separation")}}
    final = {k: np.full(shape + (2, 2), np.nan) for k in ("final_position", "final_velocity")}
    _, _, traj = record_marks(cfg, 0)
    if traj:
        final.update({k: np.full(shape + (2, len(traj), 2), np.nan)
                      for k in ("trajectory_position", "trajectory_velocity")})
    noisy = bool(cfg.noises) or bool(cfg.noise_values()[0])
    if noisy:
        per_run["noise_onset"] = np.full(shape, np.nan)
    for c in chunks:
        r = parts.load(c)
        sl = (c.point, *(getattr(c, name) for name, _ in axes), c.tau, slice(c.start, c.stop))
        for k, array in (per_run | final).items():
            array[sl] = r[k]
    dims = ("point", *(name for name, _ in axes), "tau", "realisation")
    ddims = dims + ("droplet",)
    data_vars = {k: (dims, v, variables.attrs(k)) for k, v in per_run.items()}
    for prefix, key in (("", "final_position"), ("v", "final_velocity")):
        for axis, name in enumerate(("x", "y")):
            data_vars[f"{prefix}{name}_final"] = (ddims, final[key][..., axis], variables.attrs(f"{prefix}{name}_final"))
    coords = {
        "point": ("point", np.arange(n_p), variables.attrs("point")),
        "point_name": ("point", np.array([p["name"] for p in cfg.points], dtype=object), variables.attrs("point_name")),
        "alpha_model": ("point", np.array([p["alpha_model"] for p in cfg.points], dtype=object),
                        variables.attrs("alpha_model")),
        "tau": ("tau", cfg.taus, variables.attrs("tau")),
        "realisation": ("realisation", np.arange(n_r), variables.attrs("realisation")),
        "droplet": ("droplet", np.arange(2), variables.attrs("droplet")),
    }
    for name, values in axes:
        coords[name] = (name, np.array(values, dtype=float), variables.attrs(name))
    for k in variables.POINT_VARIABLES:
        coords[k] = ("point", np.array([p[k] for p in cfg.points], dtype=float), variables.attrs(k))
    for k in variables.DROPLET_VARIABLES:
        coords[k] = (("point", "droplet"), np.array([p[k] for p in cfg.points], dtype=float), variables.attrs(k))
    if traj:
        tdims = ddims + ("time",)
        coords["time"] = ("time", trajectory_times(cfg), variables.attrs("time"))
        for prefix, key in (("", "trajectory_position"), ("v", "trajectory_velocity")):
            for axis, name in enumerate(("x", "y")):
                data_vars[prefix + name] = (tdims, final[key][..., axis], variables.attrs(prefix + name))
    return xr.Dataset(data_vars, coords=coords, attrs=provenance(cfg, command=command, commit=commit))


def provenance(cfg: SweepConfig, *, command: str = "", commit: str | None = None) -> dict:
    """The global attributes of a sweep dataset: CF conventions, versions, commit and config."""
    import warp

    now = _dt.datetime.now(_dt.timezone.utc).replace(microsecond=0).isoformat()
    angles = cfg.angles
    return {
        "Conventions": "CF-1.8",
        "title": cfg.data["title"],
        "institution": "hom",
        "source": f"hom {__version__} (hom sweep), NVIDIA Warp {warp.config.version}",
        "history": f"{now} {command or 'hom sweep'}",
        "references": REFERENCE,
        "hom_version": __version__,
        "warp_version": warp.config.version,
        "git_commit": commit or git_commit(),
        "experiment": cfg.data["experiment"],
        "phase": cfg.section("launch")["phase"],
        "angle_deg": (" ".join(f"{a:g}" for a in angles) if angles else f"{cfg.section('launch')['angle_deg']:g}"),
        "config_json": cfg.to_json(),
    } | ({"noise": " ".join(f"{e:g}" for e in cfg.noise_values()), "noise_start": str(cfg.section("run")["noise_start"])}
         if cfg.noises or cfg.noise_values()[0] else {})


def load_writer() -> None:
    """Build and write a one-value Dataset to a scratch file: the first Dataset a process builds
    and writes costs about a second of imports (xarray, pandas, netCDF4, and, when dask is
    installed, dask.array and distributed, which xarray consults on first use), which a sweep
    pays on a spare thread while its kernels step (they release the GIL), not after them."""
    import xarray as xr

    with tempfile.TemporaryDirectory() as scratch:
        write_netcdf(xr.Dataset({"x": ("x", np.zeros(1), {"long_name": "scratch", "units": "1"})}),
                     Path(scratch) / "scratch.nc")


def write_netcdf(ds: xr.Dataset, out: Path) -> None:
    """Write a Dataset as compressed netCDF4 (text as char arrays), to a temporary file beside
    ``out`` renamed into place, so a reader never sees half a file.

    Args:
        ds: the Dataset (:func:`assemble`).
        out: the file to write; a full disk or a missing folder raises a one-line StorageError.
    """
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


def open_sweep(path) -> xr.Dataset:
    """Read a sweep dataset written by ``hom sweep`` fully into memory.

    Args:
        path: a netCDF file.
    Returns:
        The Dataset (dims point[, angle][, noise], tau, realisation[, droplet, time]; see
        docs/user-guide/dataset.md). A missing, corrupt or foreign file raises a one-line
        DatasetError.
    """
    import xarray as xr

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
    classes = [o.label for o in Outcome]
    if meanings != classes[: len(meanings)] or len(meanings) < len(classes) - 1:
        # a file from before the last class was added (promenade_circular) still reads: same codes
        raise DatasetError(f"{str(path)!r}: outcome classes {meanings} differ from this hom's {classes}")
    return by_name(ds)


def by_name(ds):
    """The dataset with its points labelled by name, so ``ds.sel(point="C")`` selects point C
    (``isel(point=k)`` still takes positions)."""
    if "point_name" in ds and "point" in ds.dims:
        ds = ds.assign_coords(point=[str(n) for n in ds.point_name.values])
        ds["point"].attrs = {"long_name": "point name"}
    return ds


def config_of(ds: xr.Dataset) -> dict:
    """The resolved config a dataset was made with (its ``config_json`` attribute)."""
    return json.loads(ds.attrs["config_json"])
