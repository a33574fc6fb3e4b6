"""Watch one run: ``hom animate FILE.nc --point C --tau 2.07 --realisation 5 --out run.gif``.

Draws the frames of :func:`hom.rerun.record_frames`, which reruns one realisation of a sweep dataset from its recorded config and seed (the same launch,
numerics and phase as the sweep, stepped to t_end without the early stop) and writes an animation
of both droplets' paths over the wave field h(x, y), evaluated by the Warp wavefield kernel on a
grid that follows the pair: one frame per ``--every`` time units. GIF through Pillow; MP4 when
the output ends in .mp4 and ffmpeg is installed.
"""

from __future__ import annotations

import argparse
import shutil
import sys
from pathlib import Path

import numpy as np

from hom.cf import LAMBDA_F

from hom.errors import DatasetError, HomError, ParameterError

#: Colour levels of the wave (a contour-like map keeps GIFs to a few hundred kB).
LEVELS = 10


def write_animation(frames, out, *, fps: int = 12, size_px: int = 280) -> Path:
    """Draw the frames (:class:`hom.rerun.Frames`: wave in a fixed colour range, droplets as
    dots, paths so far as lines) and write a GIF (Pillow) or, for .mp4 with ffmpeg installed, an MP4."""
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


DESCRIPTION = ("Rerun one realisation of a hom sweep dataset and write an animation of both droplets' paths "
               "over the wave field.")


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("dataset", help="a netCDF file written by hom sweep")
    ap.add_argument("--point", required=True, help="point label, e.g. C")
    ap.add_argument("--tau", type=float, required=True, help="path difference [lambda_F]; the nearest on the grid")
    ap.add_argument("--realisation", type=int, default=0, help="realisation index")
    ap.add_argument("--angle", type=float, default=None, help="crossing angle [degree], for a dataset with an angle axis")
    ap.add_argument("--out", type=Path, default=Path("run.gif"), help="output .gif, or .mp4 with ffmpeg")
    ap.add_argument("--every", type=float, default=1.0, help="time between frames [T_F M_e]")
    ap.add_argument("--start", type=float, default=0.0, help="time of the first frame [T_F M_e]")
    ap.add_argument("--fps", type=int, default=12, help="frames per second of the animation")
    ap.add_argument("--size", type=int, default=280, help="width and height [pixels]")
    ap.add_argument("--grid", type=int, default=81, help="wave samples per side")


def main(argv=None) -> int:
    """``python -m hom.animate ...``: the same as ``hom animate ...``."""
    ap = argparse.ArgumentParser(prog="python -m hom.animate", description=DESCRIPTION,
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    add_arguments(ap)
    return run(ap.parse_args(argv), prog="python -m hom.animate")


def run(args: argparse.Namespace, *, prog: str = "hom animate") -> int:
    """Write the animation of parsed arguments; returns the exit status."""
    try:
        from hom.rerun import find_run, record_frames
        from hom.store import open_sweep

        ds = open_sweep(args.dataset)
        which = find_run(ds, point=args.point, tau=args.tau, realisation=args.realisation, angle=args.angle)
        if args.every <= 0 or args.fps < 1 or args.size < 64 or args.grid < 8:
            raise ParameterError("--every > 0, --fps >= 1, --size >= 64 and --grid >= 8 are required")
        frames = record_frames(ds, *which[:3], angle=which[3], every=args.every, start=args.start, grid=args.grid)
        out = write_animation(frames, args.out, fps=args.fps, size_px=args.size)
    except (HomError, DatasetError) as exc:
        sys.stderr.write(f"{prog}: error: {exc}\n")
        return 2
    print(f"wrote {out} ({len(frames.times)} frames, {out.stat().st_size / 1024:.0f} kB): {frames.title}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
