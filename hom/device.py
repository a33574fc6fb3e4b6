"""Warp start-up: initialise once, compile the kernels in the main thread, keep the CPU terminal
clean, and say where a run executes."""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
import threading

import warp as wp

from hom.errors import ParameterError

_INIT_LOCK = threading.Lock()
_LOADED: set[str] = set()
#: What Warp's native library prints on a machine without an NVIDIA driver (not an error there).
CUDA_DRIVER_WARNING = "Could not find or load the NVIDIA CUDA driver"
#: Set by :func:`init_warp` when that message was seen: the run is CPU-only.
CUDA_DRIVER_MISSING = False


@contextlib.contextmanager
def _native_stderr_filtered(drop: str):
    """Capture what native code writes to file descriptor 2, pass every line on except those
    containing ``drop``; yields a list that receives the dropped lines."""
    dropped: list[str] = []
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            yield dropped
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)
            tmp.seek(0)
            for line in tmp.read().decode(errors="replace").splitlines(keepends=True):
                if drop in line:
                    dropped.append(line)
                else:
                    sys.stderr.write(line)
            sys.stderr.flush()


def default_threads(device: str = "cpu") -> int:
    """Host threads a run on ``device`` uses by default: every core on the CPU, one on a GPU
    (a single thread launches there)."""
    return max(1, os.cpu_count() or 1) if device == "cpu" else 1


def device_summary(device: str, threads: int | None = None) -> str:
    """One plain line on where a run executes, e.g. for the top of a sweep's output."""
    if device == "cpu":
        n = threads or default_threads()
        why = " (no NVIDIA CUDA driver on this machine)" if CUDA_DRIVER_MISSING else ""
        return f"running on the CPU with {n} thread{'s' if n != 1 else ''}{why}"
    return f"running on {device}"


def init_warp(device: str = "cpu") -> None:
    """Initialise Warp and compile the stepping kernels (walker, multistep) once, in the calling (main) thread."""
    with _INIT_LOCK:
        if device in _LOADED:
            return
        wp.config.quiet = True
        if hasattr(wp, "LOG_WARNING"):  # Warp >= 1.12 reads log_level instead of quiet
            wp.config.log_level = wp.LOG_ERROR if hasattr(wp, "LOG_ERROR") else wp.LOG_WARNING
        cache = os.environ.get("HOM_KERNEL_CACHE")
        if cache:  # CI gives a versioned path; it must be set before the first wp.init()
            wp.config.kernel_cache_dir = cache
        with _native_stderr_filtered(CUDA_DRIVER_WARNING) as seen:
            wp.init()
        global CUDA_DRIVER_MISSING
        CUDA_DRIVER_MISSING = CUDA_DRIVER_MISSING or bool(seen)
        from hom.kernels import multistep, walker

        try:
            wp.get_device(device)
        except Exception:
            raise ParameterError(f"device = {device!r} is not available here; allowed: "
                                 + ", ".join(str(d) for d in wp.get_devices())) from None
        wp.load_module(walker, device=device)
        wp.load_module(multistep, device=device)
        _LOADED.add(device)


