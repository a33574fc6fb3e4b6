"""Approach noise as a path-difference jitter (docs/beyond.md, "Noise"): lone walkers launched as
the HOM experiment launches each droplet, with noise, and their effective path difference at the
aimed crossing. Runs simulations (hom.engine); the analysis of what it writes is in hom.noise.

A walker's heading is a neutral mode: sideways kicks accumulate in it, and the path drifts off
the aimed line. For two droplets launched at tau = 0, each stepped alone (no partner wave) to
the time T = r1 / V it would reach the crossing, the state (p_i, v_i) of each is extended along
its velocity; where the two lines cross, each droplet's arrival time t_i follows, and the
effective path difference is V (t_1 - t_2) [1/k_F]. Its spread sigma_tau(eps) over independent
pairs is the jitter that noise from the launch adds to tau; noise-free it is exactly 0.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from hom.cf import LAMBDA_F
from hom.engine import Ensemble
from hom.launch import ANGLE_DEG, nominal_launch
from hom.numerics import Numerics
from hom.params import ModelParams

#: Lone-walker pairs per (point, eps, r1), and the seed of their noise keys.
JITTER_PAIRS = 300
JITTER_SEED = 4099


def lone_walkers(params: ModelParams, *, eps: float, r1: float, pairs: int, seed: int = JITTER_SEED,
                 angle_deg: float = ANGLE_DEG, numerics: Numerics = Numerics()):
    """Each droplet of ``pairs`` tau = 0 launches stepped alone with noise eps to T = r1 / V:
    (positions, velocities) [pair, droplet, 2] at T, and T."""
    pos, vel = nominal_launch(0.0, params.speed, r1=r1, angle_deg=angle_deg)
    steps = int(round(r1 / params.speed / numerics.dt))
    out_p, out_v = np.empty((pairs, 2, 2)), np.empty((pairs, 2, 2))
    for droplet in (0, 1):
        keys = (seed + 2 * np.arange(pairs) + droplet) * 7919 % (2**31 - 1)
        ens = Ensemble(params, np.broadcast_to(pos[droplet], (pairs, 1, 2)).copy(),
                       np.broadcast_to(vel[droplet], (pairs, 1, 2)).copy(), numerics=numerics, noise=eps,
                       noise_key=keys.astype(np.int32))
        ens.advance(steps)
        p, v, _ = ens.state()
        out_p[:, droplet], out_v[:, droplet] = p[:, 0], v[:, 0]
    return out_p, out_v, steps * numerics.dt


def effective_path_difference(p: np.ndarray, v: np.ndarray, speed: float) -> np.ndarray:
    """V (t_1 - t_2) [1/k_F] per pair: p, v [pair, droplet, 2] extended along v to where the two
    lines cross, t_i the time droplet i takes to get there."""
    # p1 + t1 v1 = p2 + t2 v2: solve [v1, -v2] (t1, t2) = p2 - p1 for every pair
    m = np.stack([v[:, 0], -v[:, 1]], axis=-1)  # [pair, 2, 2], columns v1 and -v2
    t = np.linalg.solve(m, (p[:, 1] - p[:, 0])[..., None])[..., 0]
    return speed * (t[:, 0] - t[:, 1])


def jitter_dataset(points: dict[str, ModelParams], *, eps: list[float], r1: list[float], pairs: int = JITTER_PAIRS,
                   numerics: Numerics = Numerics()) -> xr.Dataset:
    """delta_tau [point, noise, r1, pair] (lambda_F) of lone-walker pairs at each point, eps and r1."""
    out = np.full((len(points), len(eps), len(r1), pairs), np.nan)
    for a, params in enumerate(points.values()):
        for b, e in enumerate(eps):
            for c, r in enumerate(r1):
                p, v, _ = lone_walkers(params, eps=e, r1=r, pairs=pairs, numerics=numerics)
                out[a, b, c] = effective_path_difference(p, v, params.speed) / LAMBDA_F
    return xr.Dataset(
        {"delta_tau": (("point", "noise", "r1", "pair"), out,
                       {"units": "lambda_F", "long_name": "effective path difference of a lone-walker pair at the aimed "
                                                          "crossing, noise from the launch"}),
         "speed": ("point", np.array([p.speed for p in points.values()]), {"units": "1", "long_name": "free speed V"})},
        coords={"point": list(points), "noise": ("noise", np.asarray(eps, float),
                                                 {"units": "1", "long_name": "noise strength eps [(1/k_F)^2/(T_F M_e)]"}),
                "r1": ("r1", np.asarray(r1, float), {"units": "1", "long_name": "launch distance r1 [1/k_F]"}),
                "pair": ("pair", np.arange(pairs), {"long_name": "lone-walker pair"})},
        attrs={"Conventions": "CF-1.8", "title": "hom: approach noise as a path-difference jitter (hom.jitter)",
               "numerics": str(numerics.as_dict())},
    )
