"""A plain-numpy reference implementation of the two-droplet model, independent of hom.

Same model (docs/model.md section 1), same discretisation as hom's brute-force path: Heun steps of
dt, the history integral as a trapezoid sum over every stored step with end corrections, cut at
the window. The end corrections are derived here from scratch (exactness on polynomials), and
the Bessel functions come from scipy, so agreement checks hom's kernels, weights and stepping.
Vectorised over history lags (and over trajectories), as a careful numpy script would be.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from scipy import special


def gregory_numbers(count: int) -> list[Fraction]:
    """G_0..G_{count-1} of x / ln(1 + x) = sum G_n x^n, from ln(1+x)/x = sum (-1)^n x^n/(n+1)."""
    g = [Fraction(1)]
    for n in range(1, count):
        g.append(-sum(Fraction((-1) ** k, k + 1) * g[n - k] for k in range(1, n + 1)))
    return g


def end_corrections(order: int = 5) -> np.ndarray:
    """Gregory's start correction: add -sum_{k=1}^{order} G_{k+1} Delta^k f_0 to the trapezoid
    rule; returned as the change of the unit weights at points 0..order (incl. the half weight)."""
    g = gregory_numbers(order + 2)
    c = np.zeros(order + 1)
    c[0] = -0.5
    for k in range(1, order + 1):
        for j in range(k + 1):
            c[j] += float(-g[k + 1] * (-1) ** (k - j) * math.comb(k, j))
    return c


def history_weights(dt: float, window: float) -> np.ndarray:
    """Weights of lags 0..n with exp(-z) folded in; start corrected, far end cut."""
    n = max(8, int(math.ceil(window / dt)))
    w = np.ones(n + 1)
    c = end_corrections()
    w[: len(c)] += c
    return dt * w * np.exp(-np.arange(n + 1) * dt)


class ReferenceWalkers:
    """Trajectories [traj, droplet, 2] stepped with numpy; history as a growing list.

    kappa: a number, or one per droplet; beta: a number, or a matrix [receiver i, source j]
    (beta_ij: droplet j's wave on droplet i; unequal droplets, docs/model.md section 1.1).
    noise: eps of the stochastic forcing (docs/model.md section 5.6) with ``draws`` [step, traj,
    droplet, 2] the N(0, 1) numbers of each step: the stochastic Heun scheme, the same kick
    sqrt(2 eps dt) N / kappa in the predictor and the corrector.
    """

    def __init__(self, kappa, beta, alpha_hat, memory, positions, velocities, *, dt, window, noise=0.0,
                 draws=None):
        kappa = np.asarray(kappa, dtype=float)
        self.kappa = kappa[None, :, None] if kappa.ndim == 1 else kappa
        self.beta = np.asarray(beta, dtype=float)
        self.alpha_hat = alpha_hat
        self.eps = 1.0 / memory
        self.dt = dt
        self.w = history_weights(dt, window)
        self.n_lags = len(self.w)
        self.z = np.arange(self.n_lags) * dt
        self.r = np.array(positions, dtype=float)
        self.v = np.array(velocities, dtype=float)
        # past[l - 1] = positions at lag l (straight line at the initial velocity)
        lags = np.arange(1, self.n_lags)[:, None, None, None]
        self.past = self.r[None] - self.v[None] * lags * dt  # [lag-1, traj, droplet, 2]
        self.sigma = math.sqrt(2.0 * noise * dt)
        self.draws = draws
        self.n = 0

    def force(self, r_eval, past, sign=None):
        """F [traj, droplet, 2] on each droplet at r_eval, lags 1.. from ``past``; ``sign``
        [i, j] multiplies source j's wave acting on droplet i (default all 1: in phase)."""
        pts = np.concatenate([r_eval[None], past[: self.n_lags - 1]])  # [lag, traj, src, 2]
        d = r_eval[None, :, :, None, :] - pts[:, :, None, :, :]  # [lag, traj, i, j, 2]
        rho = np.sqrt((d**2).sum(-1))
        safe = np.where(rho > 0, rho, 1.0)
        j1x = np.where(rho > 0, special.j1(safe) / safe, 0.5)
        a = self.alpha_hat / (self.z + self.eps)
        a = a[:, None, None, None]
        g = (j1x + 2 * a * special.j0(rho)) * np.exp(-a * rho**2)
        weighted = (self.w[:, None, None, None] * g)[..., None] * d
        if sign is not None:
            weighted = weighted * np.asarray(sign, dtype=float)[None, None, :, :, None]
        if self.beta.ndim == 2:
            return (weighted * self.beta[None, None, :, :, None]).sum(axis=(0, 3))
        return self.beta * weighted.sum(axis=(0, 3))

    def step(self):
        dt, k = self.dt, self.kappa
        kick = 0.0 if self.draws is None else self.sigma * self.draws[self.n] / k
        f0 = self.force(self.r, self.past)
        a0 = (f0 - self.v) / k
        rp, vp = self.r + dt * self.v, self.v + dt * a0 + kick
        past = np.concatenate([self.r[None], self.past[:-1]])
        f1 = self.force(rp, past)
        a1 = (f1 - vp) / k
        self.r = self.r + 0.5 * dt * (self.v + vp)
        self.v = self.v + 0.5 * dt * (a0 + a1) + kick
        self.past = past
        self.n += 1

    def run(self, n_steps):
        for _ in range(n_steps):
            self.step()
        return self.r, self.v
