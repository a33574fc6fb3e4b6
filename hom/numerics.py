"""Integration settings and their defaults, Warp-free (the config schema reads them from here).

Units: time in T_F * M_e (docs/model.md section 5.2).
"""

from __future__ import annotations

import functools
import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy import special

from hom.errors import ParameterError
from hom.params import ModelParams
from hom.lagrule import NodeTable, gauss_table
from hom.quadrature import auto_tiers, history_plan

#: [T_F M_e] Heun's step: converged for class probabilities (docs/numerics.md, data/convergence).
HEUN_DT = 1.0 / 16.0
#: Time step per droplet relaxation time kappa above which a sweep names the point, and below
#: which :func:`step_for` keeps a point's step. At dt = 0.43 kappa halving the step moved the dip
#: map's classes by 2.5 sigma; by the paired 120-run rule (docs/beyond.md, "Numerics across the
#: map") the step is converged at 0.124, 0.13, 0.18, 0.196 and 0.22 kappa but not at 0.248 kappa.
MAX_DT_PER_KAPPA = 0.2
#: History quadrature: "gauss" (Gauss-Legendre panels on fixed lags, hom.lagrule: what sweeps
#: use), and the two reference rules on the step grid, "auto" (Gregory tiers from the tolerance,
#: hom.quadrature) and "brute" (every step).
DEFAULT_TIERS = "gauss"
#: Target relative force error of the history rule. Set by what the class probabilities need
#: (docs/numerics.md: 1e-4 moved 2-3 of 760 paired outcomes at C and F for the tiers, at most
#: 1.0 sigma, like any rounding change does). For "gauss" it sets the panels' error budget
#: (tol / 100) and the window's cut, z = ln(1000 / tol).
DEFAULT_TOL = 1e-4
#: Heun's predictor: "shared" (the far nodes from the previous corrector, with their Jacobian:
#: kernels/walker.py), "full" (summed afresh), or "auto": shared with the Gauss rule, full with
#: the reference rules (so that they stay the plain Heun scheme they were checked as).
DEFAULT_PREDICTOR = "auto"
PREDICTORS = ("auto", "shared", "full")
#: Time stepping: "heun" (modified Euler, Heun's predictor-corrector) or "etd5" (exponential
#: Adams-Bashforth of order 5: the drag exact over a step, one force per step; hom.multistep).
DEFAULT_INTEGRATOR = "etd5"
INTEGRATORS = ("heun", "etd5")
#: Steps of past forces the "etd5" scheme keeps (its order less one).
ETD_DEPTH = 4
#: [T_F M_e] The step at which "etd5" is closer to the converged trajectory than "heun" at
#: HEUN_DT at every paper point, in the median and the largest error (tools/step_order.py;
#: docs/performance.md); at 1/4 it is not.
ETD_DT = 1.0 / 8.0
#: The etd5 step rule: ETD_DT halved until dt <= this x kappa (step_for). Proposed from the
#: trajectory checks at six of the dip map's points (docs/performance.md, kappa 0.145-1.753) and
#: passed by the 120-run paired rule at the map's nine checked points (kappa 0.145-1.753;
#: tools/dip_map_convergence.py --bias --integrator etd5; docs/numerics.md). The kappa / 5 rule
#: below (MAX_DT_PER_KAPPA) is Heun's.
ETD_MAX_DT_PER_KAPPA = 0.37
#: Each scheme's step rule, (its run.dt, largest dt / kappa): a droplet's step is
#: step_for(kappa, integrator).
STEP_RULES = {"heun": (HEUN_DT, MAX_DT_PER_KAPPA), "etd5": (ETD_DT, ETD_MAX_DT_PER_KAPPA)}
#: [T_F M_e] The default scheme's step (run.dt when neither it nor run.integrator is given).
DEFAULT_DT = STEP_RULES[DEFAULT_INTEGRATOR][0]
#: [1/k_F] The shared predictor sums afresh where the position moved farther than this from the
#: corrector's prediction (its error is second order in that distance).
SHARED_GUARD = 0.05
#: Bessel functions in the history sum: "table" (cubic Hermite, spacing 1/32) or "exact".
DEFAULT_BESSEL = "table"
BESSEL_TABLE_SPACING = 1.0 / 32.0
BESSEL_TABLE_RANGE = 512.0  # [1/k_F]; beyond it the exact functions are used
#: History window [T_F M_e]; exp(-20) ~ 2e-9 of the force is cut (docs/model.md section 5).
DEFAULT_HISTORY = 20.0
#: A trajectory faster than this many free speeds (or NaN) is marked diverged and frozen.
SPEED_LIMIT_FACTOR = 20.0
#: Trajectories per kernel launch when run.launch_trajectories is 0 (auto): whole chunks of one
#: point batched up to this many. On the CPU a launch's segments between early-stop checks and
#: records each cost Python time, so a few chunks per launch amortise it (a point-C sweep of 760
#: runs: 6.3 s instead of 7.9 s; the dataset is the same for any batching).
CPU_LAUNCH_TRAJECTORIES = 96
GPU_LAUNCH_TRAJECTORIES = 65536
#: Allowed ranges (the config schema and Numerics check the same).
DT_RANGE = (0.0, 0.5)
HISTORY_RANGE = (1.0, 100.0)
TOL_RANGE = (1e-14, 1e-2)
TIERS = ("gauss", "auto", "brute")
BESSEL = ("table", "exact")


@dataclass(frozen=True)
class Numerics:
    """Integration settings.

    dt: time step [T_F M_e] (None: the scheme's own, :func:`default_dt`). history: memory
    window W [T_F M_e] (the most any rule reads).
    tiers: "gauss" (Gauss-Legendre panels on fixed lags, hom.lagrule), or a reference rule on
    the step grid: "auto" (Gregory tiers, coarser for older lags, chosen by ``tol``), "brute"
    (every step), or an explicit tuple of (start z [T_F M_e], stride [steps]). tol: target
    relative force error. bessel: "table" (interpolated, error ~1e-9) or "exact" (~1e-13).
    predictor: "shared" (Heun's predictor reuses the corrector's far nodes), "full", or "auto"
    (shared for "gauss", full for the reference rules: :attr:`shares`). integrator: "heun", or
    "etd5" (exponential Adams-Bashforth of order 5, hom.multistep; it has no predictor).
    The brute-force reference is ``Numerics(tiers="brute", bessel="exact")``.
    """

    dt: float | None = None
    history: float = DEFAULT_HISTORY
    tiers: str | tuple = DEFAULT_TIERS
    tol: float = DEFAULT_TOL
    bessel: str = DEFAULT_BESSEL
    predictor: str = DEFAULT_PREDICTOR
    integrator: str = DEFAULT_INTEGRATOR

    def __post_init__(self):
        if self.integrator not in INTEGRATORS:
            raise ParameterError(f"integrator = {self.integrator!r} is not allowed; allowed: {', '.join(INTEGRATORS)}")
        if self.dt is None:
            object.__setattr__(self, "dt", default_dt(self.integrator))
        lo, hi = DT_RANGE
        if not (math.isfinite(self.dt) and lo < self.dt <= hi):
            raise ParameterError(f"dt = {self.dt!r} is out of range; allowed ({lo:g}, {hi:g}]")
        lo, hi = HISTORY_RANGE
        if not (math.isfinite(self.history) and lo <= self.history <= hi):
            raise ParameterError(f"history = {self.history!r} is out of range; allowed [{lo:g}, {hi:g}]")
        if not (isinstance(self.tiers, (tuple, list)) or self.tiers in TIERS):
            raise ParameterError(f"tiers = {self.tiers!r} is not allowed; allowed: {', '.join(TIERS)}, or (z, stride) pairs")
        if self.predictor not in PREDICTORS:
            raise ParameterError(f"predictor = {self.predictor!r} is not allowed; allowed: {', '.join(PREDICTORS)}")
        if self.bessel not in BESSEL:
            raise ParameterError(f"bessel = {self.bessel!r} is not allowed; allowed: {', '.join(BESSEL)}")
        lo, hi = TOL_RANGE
        if not (math.isfinite(self.tol) and lo <= self.tol <= hi):
            raise ParameterError(f"tol = {self.tol!r} is out of range; allowed [{lo:g}, {hi:g}]")

    @property
    def shares(self) -> bool:
        """Whether Heun's predictor takes the far nodes from the previous corrector."""
        if self.integrator != "heun":
            return False
        return self.predictor == "shared" or (self.predictor == "auto" and self.tiers == "gauss")

    def plan(self, params: ModelParams, *, lanes: int = 4) -> NodeTable:
        """The node table of this rule for a droplet of ``params`` (blocks of ``lanes`` nodes)."""
        tiers = self.tiers
        speed = max(params.speed, 0.5)
        if tiers == "gauss":
            return gauss_table(dt=self.dt, speed=speed, memory=params.memory, tol=self.tol, window=self.history,
                               lanes=lanes)
        if tiers == "auto":
            tiers = auto_tiers(dt=self.dt, window=self.history, speed=speed, tol=self.tol)
        try:
            return history_plan(dt=self.dt, window=self.history, memory=params.memory, tiers=tiers).table(lanes)
        except ValueError as exc:
            raise ParameterError(f"tiers: {exc}") from None

    def as_dict(self) -> dict:
        d = asdict(self)
        d["tiers"] = self.tiers if isinstance(self.tiers, str) else [list(t) for t in self.tiers]
        return d


@functools.lru_cache(maxsize=4)
def bessel_table(spacing: float = BESSEL_TABLE_SPACING, x_max: float = BESSEL_TABLE_RANGE) -> np.ndarray:
    """Nodes x_k = k * spacing of (J0, J0', J1/x, (J1/x)') [n, 4] for cubic Hermite lookup."""
    x = np.arange(int(round(x_max / spacing)) + 1) * spacing
    safe = np.where(x > 0, x, 1.0)
    j0, j1, j2 = special.j0(x), special.j1(x), special.jv(2, x)
    j1x = np.where(x > 0, j1 / safe, 0.5)
    dj1x = np.where(x > 0, -j2 / safe, 0.0)  # d/dx (J1/x) = -J2/x
    return np.stack([j0, -j1, j1x, dj1x], axis=1)


@functools.lru_cache(maxsize=4)
def bessel_cubics(spacing: float = BESSEL_TABLE_SPACING, x_max: float = BESSEL_TABLE_RANGE) -> np.ndarray:
    """[n, 8]: row k holds the cubic Hermite interpolants of J0 (even columns) and J1(x)/x (odd
    columns) on [x_k, x_k + spacing], x_k = k * spacing, as coefficients of t^0 .. t^3, x = x_k +
    t * spacing (values and slopes from :func:`bessel_table` at both ends): columns 2m and 2m + 1
    are the two functions' coefficients of t^m, side by side, as hom.kernels.lanes.horner_pair
    reads them."""
    node = bessel_table(spacing, x_max)
    out = np.empty((len(node) - 1, 8))
    for col, (f, df) in enumerate(((0, 1), (2, 3))):
        f0, f1 = node[:-1, f], node[1:, f]
        d0, d1 = spacing * node[:-1, df], spacing * node[1:, df]
        out[:, col::2] = np.stack([f0, d0, 3.0 * (f1 - f0) - 2.0 * d0 - d1, 2.0 * (f0 - f1) + d0 + d1], axis=1)
    return out


def default_dt(integrator: str = DEFAULT_INTEGRATOR) -> float:
    """[T_F M_e] A scheme's own step (STEP_RULES): run.dt when the config does not give one."""
    return STEP_RULES[integrator][0]


def step_for(kappa: float, integrator: str = DEFAULT_INTEGRATOR, *, dt: float | None = None,
             per_kappa: float | None = None) -> float:
    """The time step for a droplet of relaxation time kappa [T_F M_e] by the scheme's rule
    (STEP_RULES): its step ``dt`` halved until it is at most ``per_kappa`` * kappa (dt itself
    where it already is), so every coarser step is a whole multiple of it."""
    base, rule = STEP_RULES[integrator]
    dt = base if dt is None else dt
    per_kappa = rule if per_kappa is None else per_kappa
    if not (math.isfinite(kappa) and kappa > 0):
        raise ParameterError(f"kappa = {kappa!r} is out of range; allowed (0, inf)")
    while dt > per_kappa * kappa * (1 + 1e-12):
        dt /= 2.0
    return dt


def record_schedule(t_end: float, dt: float, record_every: float):
    """(total steps, record steps): every ``record_every`` from t = 0, and the last step."""
    n_total = int(round(t_end / dt))
    if not math.isclose(n_total * dt, t_end, rel_tol=0, abs_tol=1e-9 * max(1.0, t_end)):
        raise ParameterError(f"t_end = {t_end} must be a multiple of dt = {dt}")
    every = max(1, int(round(record_every / dt)))
    marks = sorted(set(range(0, n_total + 1, every)) | {n_total})
    return n_total, marks
