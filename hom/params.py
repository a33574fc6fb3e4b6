"""Model parameters (kappa, beta, alpha_hat, M_e) and their derivation from bath properties.

Units: lengths in 1/k_F (so lambda_F = 2 pi), time in T_F * M_e (docs/model.md section 1).
The bath-to-model formulas are docs/model.md section 3; every constant is a named default of
:class:`Bath`, and the two uncertain choices (the A prefactor ``a_A`` and the spatial-damping
model ``alpha_model``) are explicit settings recorded with every result.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import dataclass, field

import numpy as np


from hom.errors import ParameterError
from hom.free_walker import free_speed, sideways_mass, walking_threshold  # noqa: F401
from hom.paper import PAPER_POINTS, PAPER_PRINTED_D_HAT

G = 9.81  # gravitational acceleration [m/s^2]
#: The wave-amplitude prefactor hom decided by calibration against the paper (docs/results.md, "The
#: calibration"; data/calibration.nc and data/calibration_fine.nc).
CALIBRATED_A_A = 1.7


class AlphaModel(str, enum.Enum):
    """How the spatial damping rate alpha is set (docs/model.md section 3, uncertain)."""

    GROWTH_RATE = "growth_rate"  # curvature of the Faraday growth rate near k_F
    VISCOUS = "viscous"  # alpha = 1 / (4 nu_eff): alpha_hat = (1 - Gamma) / 2
    NONE = "none"  # alpha = 0: Oza et al. (2013)


def _check_finite(name: str, value: float) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(value):
        raise ParameterError(f"{name} must be finite, got {value!r}")
    return value


def _check_range(name: str, value: float, lo: float, hi: float, *, lo_open=True, hi_open=False):
    value = _check_finite(name, value)
    below = value <= lo if lo_open else value < lo
    above = value >= hi if hi_open else value > hi
    if below or above:
        lb = "(" if lo_open else "["
        rb = ")" if hi_open else "]"
        raise ParameterError(f"{name} = {value:g} is out of range; allowed {lb}{lo:g}, {hi:g}{rb}")
    return value


@dataclass(frozen=True)
class ModelParams:
    """The four dimensionless numbers that drive a run (docs/model.md section 1).

    kappa: droplet mass / drag [T_F M_e], > 0.
    beta: wave-force strength, > 0 (a walker needs beta above :func:`walking_threshold`).
    alpha_hat: spatial damping of the wave, >= 0.
    memory: M_e, path memory, > 1 (enters only through eps = 1/M_e when alpha_hat > 0).
    """

    kappa: float
    beta: float
    alpha_hat: float = 0.0
    memory: float = 10.0

    def __post_init__(self):
        object.__setattr__(self, "kappa", _check_range("kappa", self.kappa, 0.0, 1e6))
        object.__setattr__(self, "beta", _check_range("beta", self.beta, 0.0, 1e4))
        object.__setattr__(
            self, "alpha_hat", _check_range("alpha_hat", self.alpha_hat, 0.0, 10.0, lo_open=False)
        )
        object.__setattr__(self, "memory", _check_range("memory", self.memory, 1.0, 1e6))

    @property
    def threshold(self) -> float:
        """Walking threshold in beta for this alpha_hat and memory."""
        return walking_threshold(self.alpha_hat, self.memory)

    @property
    def walks(self) -> bool:
        return self.beta > self.threshold

    @property
    def speed(self) -> float:
        """Free walking speed V [1/(k_F T_F M_e)]; 0.0 below the walking threshold."""
        return _cached_speed(self.beta, self.alpha_hat, self.memory)

    def require_walking(self, where: str = "") -> None:
        """Raise ParameterError (one line, names beta and the allowed range) if no walker exists."""
        if not self.walks:
            at = f" at {where}" if where else ""
            raise ParameterError(
                f"beta = {self.beta:.4g}{at} does not give a walker: "
                f"allowed beta > {self.threshold:.4g} (walking threshold for alpha_hat = "
                f"{self.alpha_hat:.3g}, memory = {self.memory:.3g})"
            )

    def as_dict(self) -> dict[str, float]:
        return dataclasses.asdict(self)

    def per_droplet(self, n: int) -> DropletParams:
        """The same parameters for each of n equal droplets."""
        return DropletParams(kappa=(self.kappa,) * n, beta=((self.beta,) * n,) * n, alpha_hat=self.alpha_hat,
                             memory=self.memory)


@dataclass(frozen=True)
class DropletParams:
    """Droplets that differ (docs/model.md section 1.1): each has its own kappa_i, and the wave of
    droplet j pushes droplet i with beta_ij = m_i g A_j k_F^2 T_F M_e^2 / D_i; the bath sets
    alpha_hat and M_e for all.

    kappa: [droplet] in T_F M_e. beta: [receiver][source] (beta[i][i] is droplet i's own).
    """

    kappa: tuple
    beta: tuple
    alpha_hat: float = 0.0
    memory: float = 10.0

    def __post_init__(self):
        n = len(self.kappa)
        if n < 1 or len(self.beta) != n or any(len(row) != n for row in self.beta):
            raise ParameterError(f"beta must be a {n} x {n} matrix for {n} droplets")
        object.__setattr__(self, "kappa", tuple(_check_range("kappa", k, 0.0, 1e6) for k in self.kappa))
        object.__setattr__(self, "beta", tuple(tuple(_check_range("beta", b, 0.0, 1e4) for b in row) for row in self.beta))
        object.__setattr__(self, "alpha_hat", _check_range("alpha_hat", self.alpha_hat, 0.0, 10.0, lo_open=False))
        object.__setattr__(self, "memory", _check_range("memory", self.memory, 1.0, 1e6))

    @property
    def n_droplets(self) -> int:
        return len(self.kappa)

    def own(self, i: int) -> "ModelParams":
        """Droplet i alone: its kappa and its own wave's beta_ii."""
        return ModelParams(kappa=self.kappa[i], beta=self.beta[i][i], alpha_hat=self.alpha_hat, memory=self.memory)

    @property
    def speeds(self) -> tuple:
        """Each droplet's free walking speed V_i [1/(k_F T_F M_e)]."""
        return tuple(self.own(i).speed for i in range(self.n_droplets))

    @property
    def speed(self) -> float:
        """The fastest droplet's free speed (sets the quadrature and the speed limit)."""
        return max(self.speeds)

    @property
    def threshold(self) -> float:
        return self.own(0).threshold

    @property
    def walks(self) -> bool:
        return all(self.own(i).walks for i in range(self.n_droplets))

    def require_walking(self, where: str = "") -> None:
        for i in range(self.n_droplets):
            self.own(i).require_walking(f"{where} droplet {i + 1}".strip())

    def per_droplet(self, n: int) -> "DropletParams":
        if n != self.n_droplets:
            raise ParameterError(f"these parameters are for {self.n_droplets} droplets, not {n}")
        return self

    def as_dict(self) -> dict:
        return {"kappa": list(self.kappa), "beta": [list(r) for r in self.beta], "alpha_hat": self.alpha_hat,
                "memory": self.memory}


_SPEED_CACHE: dict[tuple[float, float, float], float] = {}


def _cached_speed(beta: float, alpha_hat: float, memory: float) -> float:
    key = (beta, alpha_hat, memory)
    if key not in _SPEED_CACHE:
        _SPEED_CACHE[key] = free_speed(beta, alpha_hat, memory)
    return _SPEED_CACHE[key]


@dataclass(frozen=True)
class Bath:
    """Bath, fluid and forcing constants (SI units) from the paper (docs/model.md section 3)."""

    frequency: float = 80.0  # forcing frequency f [Hz]; T_F = 2 / f
    density: float = 949.0  # fluid density rho [kg/m^3]
    viscosity: float = 20e-6  # kinematic viscosity nu [m^2/s] (20 cS); not used by the model
    surface_tension: float = 20.6e-3  # sigma [N/m]
    faraday_wavelength: float = 4.75e-3  # lambda_F [m]
    decay_time: float = 1.0 / 54.9  # T_d [s]
    air_viscosity: float = 1.84e-5  # mu_air [kg/(m s)]
    air_density: float = 1.2  # rho_air [kg/m^3]
    sin_phase: float = 0.2  # sin(Phi), impact phase
    faraday_threshold_g: float = 4.2  # gamma_F [g]; recorded only, the model uses Gamma = gamma/gamma_F

    @property
    def faraday_period(self) -> float:
        return 2.0 / self.frequency

    @property
    def k_faraday(self) -> float:
        return 2.0 * math.pi / self.faraday_wavelength

    @property
    def effective_viscosity(self) -> float:
        """nu_eff = 1 / (2 T_d k_F^2) [m^2/s]."""
        return 1.0 / (2.0 * self.decay_time * self.k_faraday**2)

    def diffusivity_mm2_per_s(self, eps: float, memory: float) -> float:
        """A model diffusion coefficient eps [(1/k_F)^2 / (T_F M_e)] in mm^2/s at memory M_e:
        eps / (k_F^2 T_F M_e) (docs/model.md section 5.6)."""
        return 1e6 * eps / (self.k_faraday**2 * self.faraday_period * memory)


@dataclass(frozen=True)
class BathPoint:
    """A parameter point from bath inputs: the model parameters and the dimensional steps."""

    params: ModelParams
    d_hat: float  # droplet diameter / lambda_F
    diameter_mm: float
    gamma_ratio: float  # Gamma = gamma / gamma_F
    drag: float  # dimensionless drag coefficient C
    a_A: float  # wave-amplitude prefactor (uncertain)
    alpha_model: AlphaModel
    mass: float  # m [kg]
    drag_coefficient: float  # D [kg/s]
    amplitude: float  # A [m]
    effective_viscosity: float  # nu_eff [m^2/s]
    alpha: float  # spatial damping [s/m^2]
    bath: Bath = field(default_factory=Bath)

    def intermediates(self) -> dict[str, float]:
        return {
            "mass": self.mass,
            "drag_coefficient": self.drag_coefficient,
            "amplitude": self.amplitude,
            "effective_viscosity": self.effective_viscosity,
            "alpha": self.alpha,
        }


def from_bath(
    *,
    diameter_mm: float | None = None,
    d_hat: float | None = None,
    gamma_ratio: float,
    drag: float,
    a_A: float = CALIBRATED_A_A,
    alpha_model: AlphaModel | str = AlphaModel.GROWTH_RATE,
    bath: Bath | None = None,
) -> BathPoint:
    """Model parameters for a droplet on the bath (docs/model.md section 3).

    Give the droplet either as ``diameter_mm`` [mm] or as ``d_hat`` = d / lambda_F.
    gamma_ratio: Gamma = gamma / gamma_F in (0, 1). drag: C, typically 0.17 to 0.33.
    a_A: O(1) prefactor of the wave amplitude A (uncertain; default: the calibrated 1.7, docs/results.md
    "The calibration"; sqrt 2 was the earlier choice). alpha_model: see :class:`AlphaModel`.
    """
    bath = bath or Bath()
    if (diameter_mm is None) == (d_hat is None):
        raise ParameterError("give exactly one of diameter_mm or d_hat")
    if d_hat is not None:
        d_hat = _check_range("d_hat", d_hat, 0.0, 1.0)
        diameter = d_hat * bath.faraday_wavelength
    else:
        diameter = _check_range("diameter_mm", diameter_mm, 0.0, 5.0) * 1e-3
        d_hat = diameter / bath.faraday_wavelength
    gamma_ratio = _check_range("gamma_ratio", gamma_ratio, 0.0, 1.0, hi_open=True)
    drag = _check_range("drag", drag, 0.0, 10.0)
    a_A = _check_range("a_A", a_A, 0.0, 100.0)
    try:
        alpha_model = AlphaModel(alpha_model)
    except ValueError:
        allowed = ", ".join(m.value for m in AlphaModel)
        raise ParameterError(f"alpha_model = {alpha_model!r} is unknown; allowed: {allowed}") from None

    rho, sigma, f = bath.density, bath.surface_tension, bath.frequency
    t_f, k_f, nu_eff = bath.faraday_period, bath.k_faraday, bath.effective_viscosity
    radius = diameter / 2.0
    mass = 4.0 / 3.0 * math.pi * radius**3 * rho
    bond = rho * G * radius**2 / sigma
    omega = 2.0 * math.pi * f
    drag_coefficient = drag * mass * G * math.sqrt(rho * radius / sigma) + 6.0 * math.pi * bath.air_viscosity * radius * (
        1.0 + math.pi * bath.air_density * G * radius / (6.0 * bath.air_viscosity * omega)
    )
    amplitude = (
        a_A
        * math.sqrt(nu_eff * t_f / (2.0 * math.pi))
        * k_f**3
        * radius**2
        / (3.0 * k_f**2 * radius**2 + bond)
        * mass
        * G
        * bath.sin_phase
        / sigma
    )
    memory = bath.decay_time / (t_f * (1.0 - gamma_ratio))
    if alpha_model is AlphaModel.GROWTH_RATE:
        group_velocity = (G + 3.0 * sigma * k_f**2 / rho) / (2.0 * math.pi * f)
        alpha = nu_eff * k_f**2 / group_velocity**2
    elif alpha_model is AlphaModel.VISCOUS:
        alpha = 1.0 / (4.0 * nu_eff)
    else:
        alpha = 0.0
    params = ModelParams(
        kappa=mass / (drag_coefficient * t_f * memory),
        beta=mass * G * amplitude * k_f**2 * t_f * memory**2 / drag_coefficient,
        alpha_hat=alpha / (k_f**2 * t_f * memory),
        memory=memory,
    )
    return BathPoint(
        params=params,
        d_hat=d_hat,
        diameter_mm=diameter * 1e3,
        gamma_ratio=gamma_ratio,
        drag=drag,
        a_A=a_A,
        alpha_model=alpha_model,
        mass=mass,
        drag_coefficient=drag_coefficient,
        amplitude=amplitude,
        effective_viscosity=nu_eff,
        alpha=alpha,
        bath=bath,
    )


def bath_curves(*, drags=(0.17, 0.33), diameters_mm=(0.6, 0.7, 0.8, 0.9, 1.0), gammas=None, **bath_kwargs):
    """(kappa, beta) along Gamma for each (C, d): {(C, d): (kappa array, beta array, Gamma array)}."""
    gammas = np.linspace(0.5, 0.985, 120) if gammas is None else np.asarray(gammas)
    out = {}
    for c in drags:
        for d in diameters_mm:
            ks, bs = [], []
            for g in gammas:
                p = from_bath(diameter_mm=d, gamma_ratio=float(g), drag=c, **bath_kwargs).params
                ks.append(p.kappa)
                bs.append(p.beta)
            out[(c, d)] = (np.array(ks), np.array(bs), gammas)
    return out


def droplets_from_bath(points: list[BathPoint]) -> DropletParams:
    """Unequal droplets on one bath (their from_bath points share Gamma, the bath and alpha):
    kappa_i from droplet i, beta_ij = beta_ii A_j / A_i (docs/model.md section 1.1)."""
    first = points[0].params
    for bp in points[1:]:
        if abs(bp.params.memory - first.memory) > 1e-12 * first.memory or bp.params.alpha_hat != first.alpha_hat:
            raise ParameterError("droplets of one pair must share the bath: the same gamma_ratio and alpha_model")
    beta = tuple(tuple(bi.params.beta * bj.amplitude / bi.amplitude for bj in points) for bi in points)
    return DropletParams(kappa=tuple(bp.params.kappa for bp in points), beta=beta, alpha_hat=first.alpha_hat,
                         memory=first.memory)


def paper_table(drags=(0.17, 0.33), a_As=(math.sqrt(2.0), 1.7), *, printed_d_hat: bool = False) -> list[dict]:
    """kappa, beta, alpha_hat, M_e and V at the paper's points for each (C, a_A); with
    ``printed_d_hat`` at the paper's rounded d_hat instead of its diameters (for comparison)."""
    rows = []
    for name, point in PAPER_POINTS.items():
        size = {"d_hat": PAPER_PRINTED_D_HAT[name]} if printed_d_hat else {"diameter_mm": point["diameter_mm"]}
        for drag in drags:
            for a_A in a_As:
                bp = from_bath(**size, gamma_ratio=point["gamma_ratio"], drag=drag, a_A=a_A)
                p = bp.params
                rows.append(
                    dict(point=name, d_hat=bp.d_hat, diameter_mm=bp.diameter_mm, gamma_ratio=point["gamma_ratio"],
                         drag=drag, a_A=a_A, kappa=p.kappa, beta=p.beta,
                         alpha_hat=p.alpha_hat, memory=p.memory, speed=p.speed)
                )
    return rows


if __name__ == "__main__":  # pragma: no cover - prints the paper-points table
    for r in paper_table():
        print(
            f"| {r['point']} | {r['d_hat']:.4f} | {r['gamma_ratio']} | {r['drag']} | {r['a_A']:.4f} | "
            f"{r['kappa']:.3f} | {r['beta']:.3f} | {r['alpha_hat']:.5f} | {r['memory']:.3f} | "
            f"{r['speed']:.4f} |"
        )
