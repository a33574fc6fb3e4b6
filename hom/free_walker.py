"""The free walker of the stroboscopic model (docs/model.md sections 4 and 5.3): its steady
speed, the walking threshold and its sideways effective mass. Functions of plain numbers (or of
anything with kappa, beta, alpha_hat, memory and speed)."""

from __future__ import annotations

import functools
import math

from scipy import integrate, optimize, special


def free_speed(beta: float, alpha_hat: float = 0.0, memory: float = math.inf) -> float:
    """Speed V [1/(k_F T_F M_e)] of a straight steady walker, 0.0 if it does not walk.

    alpha_hat = 0: closed form V = sqrt((2 beta - 1 - sqrt(1 + 4 beta)) / 2) (walks for beta > 2).
    alpha_hat > 0: positive root of V = beta * I(V), docs/model.md section 4, by quadrature.
    """
    if alpha_hat == 0.0:
        if beta <= 2.0:
            return 0.0
        return math.sqrt((2.0 * beta - 1.0 - math.sqrt(1.0 + 4.0 * beta)) / 2.0)
    eps = 1.0 / memory

    def drive(v: float) -> float:  # beta * I(V) / V - 1
        def integrand(z):
            decay = math.exp(-alpha_hat * v * v * z * z / (z + eps) - z)
            return (special.j1(v * z) + 2 * alpha_hat * v * z * special.j0(v * z) / (z + eps)) * decay

        value, _ = integrate.quad(integrand, 0.0, 60.0, limit=400, epsabs=1e-13, epsrel=1e-12)
        return beta * value / v - 1.0

    lo = 1e-4
    if drive(lo) <= 0.0:
        return 0.0
    hi = max(1.0, math.sqrt(beta)) * 2.0
    while drive(hi) > 0.0:
        hi *= 2.0
    return optimize.brentq(drive, lo, hi, xtol=1e-14, rtol=1e-13)


def walking_threshold(alpha_hat: float = 0.0, memory: float = math.inf) -> float:
    """Smallest beta at which a steady walker exists: 1 / lim_{V->0} I(V)/V.

    For alpha_hat = 0 this is 2. For alpha_hat > 0 the small-V limit of the integrand gives
    I(V)/V -> int_0^inf (z/2 + 2 alpha_hat z / (z + eps)) e^{-z} dz.
    """
    if alpha_hat == 0.0:
        return 2.0
    eps = 1.0 / memory
    # int_0^inf z e^{-z} / (z + eps) dz = 1 - eps e^{eps} E1(eps)
    tail = 1.0 - eps * math.exp(eps) * special.exp1(eps)
    return 1.0 / (0.5 + 2.0 * alpha_hat * tail)


def sideways_mass(params) -> float:
    """Sideways effective mass M [T_F M_e] of a free walker: kappa plus the wave's added mass.

    A steady sideways force F turns a walker of speed V at the rate F / (M V) (a wide circle
    at linear order). The chord to the past point at lag z is tilted by Omega z / 2 from the
    heading, so the wave adds (1/V) int_0^inf (z/2) f(Vz, z) e^-z dz, where f(rho, z) =
    beta [J1(rho) + 2 alpha_hat rho J0(rho) / (z + eps)] exp(-alpha_hat rho^2 / (z + eps)) is the
    force along the chord: at alpha_hat = 0 that is beta / (2 (1 + V^2)^(3/2)) (docs/model.md 5.3).
    NaN for a droplet that does not walk.
    """
    v = params.speed
    if v <= 0.0:
        return math.nan
    return _cached_mass(params.kappa, params.beta, params.alpha_hat, params.memory, v)


@functools.lru_cache(maxsize=256)
def _cached_mass(kappa: float, beta: float, alpha_hat: float, memory: float, v: float) -> float:
    if alpha_hat == 0.0:
        return kappa + beta / (2.0 * (1.0 + v * v) ** 1.5)
    eps = 1.0 / memory

    def integrand(z):
        rho = v * z
        decay = math.exp(-alpha_hat * rho * rho / (z + eps) - z)
        return 0.5 * z * (special.j1(rho) + 2.0 * alpha_hat * rho * special.j0(rho) / (z + eps)) * decay

    value, _ = integrate.quad(integrand, 0.0, 60.0, limit=400, epsabs=1e-13, epsrel=1e-12)
    return kappa + beta * value / v
