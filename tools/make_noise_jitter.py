"""data/noise_jitter.nc: approach noise as a path-difference jitter (hom.jitter) at the noise
preset's points A, C and F, at its nonzero strengths and three launch distances r1 = 50, 100 and
200 (the preset's is 100), 300 lone-walker pairs each.

    python tools/make_noise_jitter.py [--pairs N] [--out data/noise_jitter.nc]
"""

import argparse
import pathlib

from hom.config import load_preset
from hom.jitter import JITTER_PAIRS, jitter_dataset
from hom.plan import point_params, run_numerics
from hom.store import git_commit

ROOT = pathlib.Path(__file__).resolve().parents[1]
R1 = (50.0, 100.0, 200.0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=JITTER_PAIRS)
    ap.add_argument("--out", type=pathlib.Path, default=ROOT / "data" / "noise_jitter.nc")
    args = ap.parse_args()
    cfg = load_preset("noise")
    points = {p["name"]: point_params(cfg, k) for k, p in enumerate(cfg.points)}
    eps = [e for e in cfg.noises if e > 0]
    ds = jitter_dataset(points, eps=eps, r1=list(R1), pairs=args.pairs, numerics=run_numerics(cfg, 0))
    ds.attrs.update(git_commit=git_commit(), source="tools/make_noise_jitter.py, preset noise")
    ds.to_netcdf(args.out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
