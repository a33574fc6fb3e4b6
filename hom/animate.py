"""Watch one run: ``python -m hom.animate FILE.nc --point C --tau 2.07 --realisation 5 --out run.gif``.

Reruns one realisation of a sweep dataset from its recorded config and seed (the same launch,
numerics and phase as the sweep, stepped to t_end without the early stop) and writes an animation
of both droplets' paths over the wave field h(x, y), evaluated by the Warp wavefield kernel on a
grid that follows the pair: one frame per ``--every`` time units. GIF through Pillow; MP4 when
the output ends in .mp4 and ffmpeg is installed.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hom.errors import DatasetError, HomError, ParameterError

LAMBDA_F = 2.0 * np.pi
#: Colour levels of the wave (a contour-like map keeps GIFs to a few hundred kB).
LEVELS = 10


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
    from hom.analysis import config_of
    from hom.config import resolve
    from hom.sweep import Chunk, chunk_ensemble

    cfg = resolve(config_of(ds)["raw"])
    run = cfg.section("run")
    dt = run["dt"]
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


def write_animation(frames: Frames, out, *, fps: int = 12, size_px: int = 280) -> Path:
    """Draw the frames (wave in a fixed colour range, droplets as dots, paths so far as lines)
    and write a GIF (Pillow) or, for .mp4 with ffmpeg installed, an MP4."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib import animation

    out = Path(out)
    if out.suffix.lower() not in (".gif", ".mp4"):
        raise ParameterError(f"--out {out.name!r}: allowed suffixes .gif, .mp4")
    if out.suffix.lower() == ".mp4" and shutil.which("ffmpeg") is None:
        raise ParameterError("--out .mp4 needs ffmpeg, which is not installed here; write a .gif instead")
    dpi = 80
    fig, ax = plt.subplots(figsize=(size_px / dpi, size_px / dpi), dpi=dpi)
    fig.subplots_adjust(0.0, 0.0, 1.0, 0.87)
    lim = float(np.percentile(np.abs(frames.h), 99.5)) or 1.0
    # a few flat colour levels: the GIF's palette compresses them to a small file
    cmap = plt.get_cmap("RdBu_r", LEVELS)
    mesh = ax.imshow(frames.h[0], origin="lower", cmap=cmap, vmin=-lim, vmax=lim, interpolation="nearest")
    path = frames.positions / LAMBDA_F
    lines = [ax.plot([], [], color=c, lw=1.2, antialiased=False)[0] for c in ("k", "tab:orange")]
    dots = ax.plot([], [], "ko", ms=4, antialiased=False)[0]
    ax.set_axis_off()
    title = ax.set_title("", fontsize=7)

    def draw(k):
        x, y = frames.x[k] / LAMBDA_F, frames.y[k] / LAMBDA_F
        mesh.set_data(frames.h[k])
        mesh.set_extent((x[0], x[-1], y[0], y[-1]))
        ax.set_xlim(x[0], x[-1])
        ax.set_ylim(y[0], y[-1])
        for j, line in enumerate(lines):
            line.set_data(path[: k + 1, j, 0], path[: k + 1, j, 1])
        dots.set_data(path[k, :, 0], path[k, :, 1])
        title.set_text(f"{frames.title}\nt = {frames.times[k]:.0f} T_F M_e   (view {x[-1] - x[0]:.1f} lambda_F wide)")
        return [mesh, dots, title, *lines]

    anim = animation.FuncAnimation(fig, draw, frames=len(frames.times), blit=False)
    writer = animation.PillowWriter(fps=fps) if out.suffix.lower() == ".gif" else animation.FFMpegWriter(fps=fps)
    anim.save(str(out), writer=writer, dpi=dpi)
    plt.close(fig)
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m hom.animate", description=(
        "Rerun one realisation of a hom sweep dataset and write an animation of both droplets' paths "
        "over the wave field."))
    ap.add_argument("dataset", help="a netCDF file written by python -m hom.sweep")
    ap.add_argument("--point", required=True, help="point label, e.g. C")
    ap.add_argument("--tau", type=float, required=True, help="path difference [lambda_F]; the nearest on the grid")
    ap.add_argument("--realisation", type=int, default=0, help="realisation index (default 0)")
    ap.add_argument("--angle", type=float, default=None, help="crossing angle [degree], for a dataset with an angle axis")
    ap.add_argument("--out", type=Path, default=Path("run.gif"), help="output .gif, or .mp4 with ffmpeg (default run.gif)")
    ap.add_argument("--every", type=float, default=1.0, help="time between frames [T_F M_e] (default 1)")
    ap.add_argument("--start", type=float, default=0.0, help="time of the first frame [T_F M_e] (default 0)")
    ap.add_argument("--fps", type=int, default=12, help="frames per second of the animation (default 12)")
    ap.add_argument("--size", type=int, default=280, help="width and height [pixels] (default 280)")
    ap.add_argument("--grid", type=int, default=81, help="wave samples per side (default 81)")
    args = ap.parse_args(argv)
    try:
        from hom.analysis import open_sweep

        ds = open_sweep(args.dataset)
        run = find_run(ds, point=args.point, tau=args.tau, realisation=args.realisation, angle=args.angle)
        if args.every <= 0 or args.fps < 1 or args.size < 64 or args.grid < 8:
            raise ParameterError("--every > 0, --fps >= 1, --size >= 64 and --grid >= 8 are required")
        frames = record_frames(ds, *run[:3], angle=run[3], every=args.every, start=args.start, grid=args.grid)
        out = write_animation(frames, args.out, fps=args.fps, size_px=args.size)
    except (HomError, DatasetError) as exc:
        sys.stderr.write(f"hom.animate: error: {exc}\n")
        return 2
    print(f"wrote {out} ({len(frames.times)} frames, {out.stat().st_size / 1024:.0f} kB): {frames.title}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
