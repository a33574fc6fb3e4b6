"""The paper's HOM launch geometry (docs/model.md section 5).

Droplet 1 starts at distance r1 from the origin, droplet 2 at r2 = r1 - tau, both below the
x-axis on lines at +-angle/2 to the y-axis, walking at the free speed V straight at the origin.
Each start point is jittered uniformly in a disk of diameter d_hat * lambda_F = 2 pi d_hat and,
as the paper states ("the initial velocities have constant magnitude V and are always oriented
toward the origin"), each droplet's velocity is then aimed from its own start point at the
origin, so its straight past lies on that line too. Lengths in 1/k_F. The jitter of a realisation depends only on (seed, global realisation index),
so any split of a sweep into chunks draws the same numbers.
"""

from __future__ import annotations

import math

import numpy as np

from hom.errors import ParameterError

from hom.cf import LAMBDA_F

#: The paper's experiment (docs/model.md section 5.1): droplet 1 starts R1 [1/k_F] from the origin
#: (the paper's 100/2pi lambda_F), the paths cross at ANGLE_DEG, tau runs over [0, TAU_MAX]
#: [lambda_F] in TAU_COUNT steps, REALISATIONS jittered launches per tau, runs end at T_END [T_F M_e].
R1 = 100.0
ANGLE_DEG = 90.0
TAU_MAX = 18.0 / LAMBDA_F
TAU_COUNT = 19
REALISATIONS = 90
T_END = 250.0
#: Half width [lambda_F] of the ad hoc beam splitter's strip |x| < halfwidth (section 5.4).
SPLITTER_HALFWIDTH = 0.5
#: Initial distance [lambda_F] of the parallel-walker experiment.
PARALLEL_SEPARATION = 1.2


def _column(value):
    """A per-droplet sequence as a column [droplet, 1] (broadcasts over x, y); a number unchanged."""
    return value if np.ndim(value) == 0 else np.asarray(value, dtype=np.float64)[:, None]


def nominal_launch(tau: float, speed, *, r1: float = R1, angle_deg: float = ANGLE_DEG):
    """Positions and velocities [droplet, 2] without jitter for path difference tau [1/k_F];
    speed [1/(k_F T_F M_e)]: one number, or one per droplet."""
    if not (-r1 < tau < r1):
        raise ParameterError(f"tau = {tau:g} is out of range; allowed (-r1, r1) = ({-r1:g}, {r1:g})")
    if not (0.0 < angle_deg < 180.0):
        raise ParameterError(f"angle_deg = {angle_deg:g} is out of range; allowed (0, 180)")
    half = math.radians(angle_deg) / 2.0
    # unit vectors from the origin to each start point
    u1 = np.array([-math.sin(half), -math.cos(half)])
    u2 = np.array([math.sin(half), -math.cos(half)])
    pos = np.stack([r1 * u1, (r1 - tau) * u2])
    vel = -_column(speed) * np.stack([u1, u2])
    return pos, vel


def disk_jitter(seed: int, index: np.ndarray, n_droplets: int, diameter) -> np.ndarray:
    """Uniform offsets in a disk of the given diameter [1/k_F] (one number, or one per droplet),
    shape [len(index), droplet, 2].

    Each realisation has its own generator seeded by (seed, global index): reproducible and
    independent of chunking.
    """
    index = np.atleast_1d(np.asarray(index, dtype=np.int64))
    out = np.empty((index.size, n_droplets, 2))
    for k, g in enumerate(index):
        rng = np.random.default_rng([int(seed), int(g)])
        u = rng.random((n_droplets, 2))
        radius = 0.5 * (diameter if np.ndim(diameter) == 0 else np.asarray(diameter, dtype=np.float64)) * np.sqrt(u[:, 0])
        theta = 2.0 * math.pi * u[:, 1]
        out[k, :, 0] = radius * np.cos(theta)
        out[k, :, 1] = radius * np.sin(theta)
    return out


def aimed_at_origin(positions: np.ndarray, speed) -> np.ndarray:
    """Velocities [..., droplet, 2] of magnitude ``speed`` (one number, or one per droplet)
    pointing from each position [..., droplet, 2] at the origin."""
    norm = np.linalg.norm(positions, axis=-1, keepdims=True)
    if np.any(norm == 0.0):
        raise ParameterError("a start point lies at the origin: no direction to aim at; allowed r2 = r1 - tau > d_hat lambda_F / 2")
    return -_column(speed) * positions / norm


def hom_launch(
    tau: float,
    speed,
    *,
    d_hat,
    seed: int,
    realisations: np.ndarray,
    r1: float = R1,
    angle_deg: float = ANGLE_DEG,
    jitter: bool = True,
    aim: bool = True,
):
    """Positions and velocities [realisation, droplet, 2] for one tau [1/k_F].

    speed [1/(k_F T_F M_e)] and d_hat (the jitter disk's diameter / lambda_F): one number for
    equal droplets, or one per droplet (docs/model.md section 1.1).
    ``realisations`` are global realisation indices; jitter is drawn per (seed, index, tau-free),
    so the same index gets the same jitter at every tau (common random numbers across the curve).
    aim: after the jitter, point each velocity from its start at the origin (the paper); False
    keeps the nominal direction of the unjittered path (hom before it followed the paper here).
    """
    pos, vel = nominal_launch(tau, speed, r1=r1, angle_deg=angle_deg)
    realisations = np.atleast_1d(realisations)
    n = realisations.size
    positions = np.broadcast_to(pos, (n, 2, 2)).copy()
    velocities = np.broadcast_to(vel, (n, 2, 2)).copy()
    if jitter:
        positions += disk_jitter(seed, realisations, 2, LAMBDA_F * (d_hat if np.ndim(d_hat) == 0 else np.asarray(d_hat)))
        if aim:
            velocities = aimed_at_origin(positions, speed)
    return positions, velocities
