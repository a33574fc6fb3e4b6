"""From a resolved config to work: chunks (one point, one tau, one angle, a block of
realisations), their launches, the record steps and each point's parameters and numerics.

A chunk's launches are seeded by global indices only, so any split, worker count or scheduler
gives the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hom.cf import LAMBDA_F
from hom.config import SweepConfig, point_droplets
from hom.early_stop import covers
from hom.errors import ParameterError
from hom.launch import disk_jitter, hom_launch
from hom.numerics import STEP_RULES, Numerics
from hom.params import DropletParams, ModelParams


@dataclass(frozen=True)
class Chunk:
    """One point, one tau (and one angle of an angle axis, one noise of a noise axis; -1 without
    one), realisations start..stop-1."""

    point: int
    tau: int
    start: int
    stop: int
    angle: int = -1
    noise: int = -1

    @property
    def key(self) -> str:
        angle = f"-a{self.angle:03d}" if self.angle >= 0 else ""
        noise = f"-n{self.noise:03d}" if self.noise >= 0 else ""
        return f"p{self.point:03d}{angle}{noise}-t{self.tau:04d}-r{self.start:07d}-{self.stop:07d}"

    @property
    def size(self) -> int:
        return self.stop - self.start


def plan_chunks(cfg: SweepConfig) -> list[Chunk]:
    """Every chunk of a sweep, point by point (angle by angle), tau by tau.

    Args:
        cfg: a resolved config.
    Returns:
        Chunks of at most output.chunk_size realisations; together they cover every
        (point[, angle], tau, realisation) once.
    """
    n_real = cfg.section("run")["realisations"]
    size = cfg.section("output")["chunk_size"]
    angles = range(len(cfg.angles)) if cfg.angles else [-1]
    noises = range(len(cfg.noises)) if cfg.noises else [-1]
    return [Chunk(p, t, a, min(a + size, n_real), angle=g, noise=e)
            for p in range(len(cfg.points)) for g in angles for e in noises for t in range(len(cfg.taus))
            for a in range(0, n_real, size)]


def scan_axes(cfg: SweepConfig) -> list[tuple[str, list[float]]]:
    """The dataset dimensions between point and tau: ("angle", degrees) and ("noise", eps), each
    only where the config gives a list."""
    return [(name, values) for name, values in (("angle", cfg.angles), ("noise", cfg.noises)) if values]


def chunk_noise(cfg: SweepConfig, chunk: Chunk) -> float:
    """The noise strength eps of a chunk; on a noise axis the chunk must name its index."""
    if cfg.noises is None:
        return float(cfg.section("run")["noise"])
    if not 0 <= chunk.noise < len(cfg.noises):
        raise ParameterError(f"noise index {chunk.noise} is out of range for this sweep's noise axis; "
                             f"allowed [0, {len(cfg.noises) - 1}]")
    return cfg.noises[chunk.noise]


#: Stream of the counter-based generator that keys each realisation's noise.
NOISE_STREAM = 2


def noise_keys(cfg: SweepConfig, chunk: Chunk) -> np.ndarray:
    """One int32 key per realisation of a chunk, from (seed, global realisation index): the
    noise a realisation sees is the same in any chunk, batch, thread or worker."""
    seed = int(cfg.data["seed"])
    keys = [np.random.SeedSequence([seed, int(g), NOISE_STREAM]).generate_state(1, dtype=np.uint32)[0]
            for g in range(chunk.start, chunk.stop)]
    return np.asarray(keys, dtype=np.uint32).view(np.int32)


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


def point_params(cfg: SweepConfig, point: int) -> ModelParams | DropletParams:
    """The model parameters of a resolved config's point (DropletParams for unequal droplets)."""
    return point_droplets(cfg.points[point])



def run_numerics(cfg: SweepConfig, point: int) -> Numerics:
    """The integration settings of a resolved config's point: the [run] section's, with the
    point's own time step."""
    run = cfg.section("run")
    return Numerics(dt=cfg.points[point]["dt"], history=run["history"], tiers=run["tiers"], tol=run["tol"],
                    bessel=run["bessel"], predictor=run["predictor"], integrator=run["integrator"])


def step_per_kappa(point: dict) -> float:
    """A resolved point's time step over the relaxation time kappa of its faster-relaxing droplet
    (dimensionless): what MAX_DT_PER_KAPPA bounds."""
    return point["dt"] / min(point["droplet_kappa"])


def step_notes(cfg: SweepConfig) -> list[str]:
    """One line naming the points whose time step is coarser than its scheme's rule: Heun's
    MAX_DT_PER_KAPPA of a droplet's relaxation time kappa, where the step is known to move the
    classes, or the etd5 scheme's ETD_MAX_DT_PER_KAPPA, the rule its checks passed
    (hom.numerics.STEP_RULES; docs/numerics.md)."""
    integrator = cfg.section("run")["integrator"]
    etd = integrator == "etd5"
    rule = STEP_RULES[integrator][1]
    scheme = "the etd5 step rule" if etd else "Heun's step rule"
    per_kappa = [(p["name"], step_per_kappa(p)) for p in cfg.points]
    coarse = [f"{name} (dt = {r:.2f} kappa)" for name, r in per_kappa if r > rule * (1 + 1e-12)]
    if not coarse:
        return []
    shown = "; ".join(coarse[:3]) + (f"; and {len(coarse) - 3} more" if len(coarse) > 3 else "")
    why = ("beyond where its checks passed" if etd else
           "coarser than where halving it moved the dip map's classes by over 2 sigma")
    why += f" (give them a finer dt: hom.numerics.step_for(kappa, {integrator!r}))"
    return [f"time step above {rule:g} kappa ({scheme}) at {len(coarse)} point(s), {why}: {shown}"]


def early_stop_notes(cfg: SweepConfig) -> list[str]:
    """One line naming the points where the early stop's bound does not hold (it is off there),
    and one for noisy runs (the bound does not cover noise)."""
    if not cfg.section("run")["early_stop"]:
        return []
    notes = []
    off = [f"{p['name']} ({why})" for k, p in enumerate(cfg.points) if (why := covers(point_params(cfg, k)))]
    if off:
        notes.append(f"early stop off at {len(off)} point(s), where its bound does not hold: " + "; ".join(off))
    if any(e > 0 for e in cfg.noise_values()):
        notes.append("early stop off for the runs with noise > 0: its bound does not cover noise")
    return notes


def _rng(seed: int, index: int, stream: int) -> np.random.Generator:
    return np.random.default_rng([int(seed), int(index), int(stream)])


def chunk_launch(cfg: SweepConfig, chunk: Chunk):
    """Positions [1/k_F], velocities [1/(k_F T_F M_e)], both [n, 2, 2], and beam-splitter flips
    [n, 2] (0/1) for a chunk's n realisations."""
    point = cfg.points[chunk.point]
    launch = cfg.section("launch")
    seed = cfg.data["seed"]
    index = np.arange(chunk.start, chunk.stop)
    unequal = isinstance(point_droplets(point), DropletParams)
    speed = point["droplet_speed"] if unequal else point["speed"]  # each droplet at its own free speed
    d_hat = point["droplet_d_hat"] if unequal else point["d_hat"]
    if cfg.data["experiment"] == "parallel":
        half = 0.5 * launch["separation"] * LAMBDA_F
        pos = np.broadcast_to(np.array([[-half, 0.0], [half, 0.0]]), (index.size, 2, 2)).copy()
        v1, v2 = (speed, speed) if not unequal else speed
        vel = np.broadcast_to(np.array([[0.0, v1], [0.0, v2]]), (index.size, 2, 2)).copy()
        if launch["jitter"]:
            pos += disk_jitter(seed, index, 2, LAMBDA_F * (np.asarray(d_hat) if unequal else d_hat))
    else:
        tau = cfg.taus[chunk.tau] * LAMBDA_F
        pos, vel = hom_launch(tau, speed, d_hat=d_hat, seed=seed, realisations=index,
                              r1=launch["r1"], angle_deg=chunk_angle(cfg, chunk), jitter=launch["jitter"],
                              aim=launch["aim"])
    flips = np.zeros((index.size, 2), dtype=np.int32)
    if cfg.section("splitter")["enabled"]:
        for k, g in enumerate(index):
            flips[k] = _rng(seed, g, 1).random(2) < 0.5
    return pos, vel, flips


def record_marks(cfg: SweepConfig, point: int):
    """(all record steps, the classifier window's steps, the saved trajectory's steps) of a
    point's runs: absolute step indices from t = 0 at the point's time step (the trajectory's
    only if output.save_trajectories). The times they mark are the same at every point."""
    run, cls, out = cfg.section("run"), cfg.section("classify"), cfg.section("output")
    dt = cfg.points[point]["dt"]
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


def sample_step(cfg: SweepConfig, point: int) -> float:
    """The spacing [T_F M_e] of the classifier's samples of a point's runs (hom.classify)."""
    window = record_marks(cfg, point)[1]
    return (window[1] - window[0]) * cfg.points[point]["dt"]


def trajectory_times(cfg: SweepConfig, point: int = 0) -> np.ndarray:
    """The times [T_F M_e] of a saved trajectory's samples (empty without saved trajectories);
    the same at every point."""
    return np.array(record_marks(cfg, point)[2]) * cfg.points[point]["dt"]
