"""The free walker of the stroboscopic model (docs/model.md sections 4 and 5.3): its steady
speed, the walking threshold and its sideways effective mass. Functions of plain numbers (or of
anything with kappa, beta, alpha_hat, memory and speed)."""

from __future__ import annotations

import functools
import math

import numpy as np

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


#: Impulse responses are followed to this time [T_F M_e]; a walker whose response has not
#: settled by then is treated as not covered by the early stop's bound.
RESPONSE_HORIZON = 100.0
#: Lag window [T_F M_e] of the linearised memory (e^-20 of the kernel is left out).
_RESPONSE_WINDOW = 20.0


def _chord_force(rho, z, alpha_hat: float, eps: float):
    """f(rho, z) and its rho-derivative: the force along the chord to a past point (without e^-z)."""
    c = alpha_hat / (z + eps)
    damp = np.exp(-c * rho * rho)
    j0, j1 = special.j0(rho), special.j1(rho)
    f = (j1 + 2.0 * c * rho * j0) * damp
    with np.errstate(divide="ignore", invalid="ignore"):
        j1_over = np.where(rho > 1e-8, j1 / np.where(rho > 1e-8, rho, 1.0), 0.5)
    j1_prime = j0 - j1_over
    df = (j1_prime + 2.0 * c * j0 - 2.0 * c * rho * j1) * damp - 2.0 * c * rho * f
    f_over_rho = (j1_over + 2.0 * c * j0) * damp
    return f_over_rho, df


def impulse_responses(params, *, dt: float | None = None):
    """Velocity responses of a straight free walker to a unit impulse at t = 0, from the
    memory equation linearised about steady walking (docs/model.md section 5.3).

    A sideways displacement eta(t) of a walker along x at speed V pushes it sideways with
    beta int_0^inf [eta(t) - eta(t - z)] f(Vz, z) / (Vz) e^-z dz, and an in-line displacement
    xi(t) with beta int_0^inf [xi(t) - xi(t - z)] f'(Vz, z) e^-z dz (f' = df/drho), so that
    kappa u' + u = that force + the push, u the velocity perturbation. Returns (t [n] in T_F M_e,
    sideways [n], in-line [n]), both in 1/(k_F T_F M_e) per unit impulse; each starts at 1/kappa,
    the sideways one tends to 1/M (:func:`sideways_mass`) and the in-line one to 0.
    """
    v = params.speed
    kappa = params.kappa
    if dt is None:
        dt = min(1.0 / 32.0, kappa / 8.0)
    eps = 1.0 / params.memory
    z = np.arange(1, int(round(_RESPONSE_WINDOW / dt)) + 1) * dt
    f_over_rho, df = _chord_force(v * z, z, params.alpha_hat, eps)
    weights = np.full(z.size, dt)
    weights[-1] *= 0.5  # trapezoid on (0, W]; the z = 0 node multiplies p(t) - p(t) = 0
    sideways = params.beta * weights * np.exp(-z) * f_over_rho / v
    # a turned straight walker is a steady walker too (sum of kernel * z = 1 exactly); the
    # quadrature misses that by O(dt^2), enough to grow a spurious slow mode over the horizon
    sideways /= sideways @ z
    kernels = (sideways, params.beta * weights * np.exp(-z) * df)
    n = int(round(RESPONSE_HORIZON / dt)) + 1
    lag = z.size
    out = []
    for kernel in kernels:
        # p[lag + k] is the displacement at step k; p before the push is 0
        p = np.zeros(lag + n)
        u = np.empty(n)
        u[0] = 1.0 / kappa
        for k in range(n - 1):
            past = p[k:lag + k][::-1]  # p(t - z_1), ..., p(t - z_W)
            here = p[lag + k]
            accel = (kernel @ (here - past) - u[k]) / kappa
            p_pred = here + dt * u[k]
            u_pred = u[k] + dt * accel
            past_next = p[k + 1:lag + k + 1][::-1]  # the past one step on: p(t), ..., p(t + dt - z_W)
            accel_pred = (kernel @ (p_pred - past_next) - u_pred) / kappa
            p[lag + k + 1] = here + 0.5 * dt * (u[k] + u_pred)
            u[k + 1] = u[k] + 0.5 * dt * (accel + accel_pred)
        out.append(u)
    return np.arange(n) * dt, out[0], out[1]
