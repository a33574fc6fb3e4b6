"""The history sum's default rule: composite Gauss-Legendre panels on fixed lags (docs/model.md
section 5.2), the same nodes at every step, each node's past position interpolated from the
stored steps. Warp-free; the kernels read it as a :class:`NodeTable`.

The integrand of the history force is e^-z times a smooth function of the lag z that oscillates
about as fast as the droplets move (frequency up to OMEGA_MARGIN x the free speed V) and has, through the damping alpha_hat / (z + eps) exp(-alpha_hat rho^2 /
(z + eps)), a singularity at z = -eps = -1/M_e, just left of the window. The panels start at
width FIRST_PANEL x eps and widen by PANEL_GROWTH up to MAX_PANEL; each panel gets the fewest
Gauss-Legendre nodes that integrate the model functions e^-z cos(w z), e^-z sin(w z) (0 <= w <=
OMEGA_MARGIN V) and e^-z eps / (z + eps) to within its share PANEL_BUDGET x tol x width /
window of the budget. The window is cut at z = ln(1000 / tol), where e^-z is 1e-3 tol. Unlike the step grid's
rules (:mod:`hom.quadrature`), the node count does not grow as dt shrinks.

A node at lag z = (m + f) dt reads droplet j's positions at four stored steps, lags base ..
base + 3 with base = max(0, m - 1), and combines them with Lagrange's cubic weights. Its
stencil reads lag 0 (the positions the sum is evaluated at) when base = 0: those nodes are
"near" and come first.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial.legendre import leggauss
from scipy import special

#: The integrand's fastest oscillation in z, in free speeds V: encounters drive droplets up to
#: about 2.2 V, and against the converged integral (tests/test_accuracy_guard.py) 2.2 left F
#: and the dip map's beta = 25 corner 3-5 times less accurate than the tiers; 3.5 is the least
#: margin tried that is at least as accurate as the tiers at A-F and the map's corners.
OMEGA_MARGIN = 3.5
#: First panel [0, FIRST_PANEL eps]; each next one PANEL_GROWTH times wider, at most MAX_PANEL.
FIRST_PANEL = 4.0
PANEL_GROWTH = 2.0
MAX_PANEL = 7.0
#: A panel's share of the error budget is PANEL_BUDGET x tol x its width / the window.
PANEL_BUDGET = 1e-2
#: Most Gauss-Legendre nodes a panel may have.
MAX_PANEL_NODES = 32
#: Points of each node's interpolation stencil (a cubic through four stored steps).
STENCIL = 4
#: Angular frequencies of the oscillating model functions sampled up to OMEGA_MARGIN V.
MODEL_FREQUENCIES = 12


@dataclass(frozen=True)
class NodeTable:
    """The history sum's nodes as the kernels read them (hom.history.quadrature_struct).

    dt [T_F M_e]; period: the nodes repeat with the step modulo period (1: the same nodes at
    every step); stencil: stored steps per node; count [period]: nodes of each residue, padded
    to whole blocks of ``lanes`` with nodes of weight 0; near [period]: the leading nodes whose
    stencil reads lag 0, likewise padded; base [period, K]: first lag of each node's stencil
    [steps]; coef [period, K, stencil]: the weight of lag base + s in the node's position;
    weight [period, K]: quadrature weight x exp(-z) [T_F M_e]; z [period, K]: the node's lag
    [T_F M_e]; capacity: ring length [steps], one more than the largest lag read (the slot of
    lag 0 then holds a step beyond every lag until the sum's positions are put there); real:
    nodes that are not padding, per residue.
    """

    dt: float
    period: int
    stencil: int
    count: np.ndarray
    near: np.ndarray
    base: np.ndarray
    coef: np.ndarray
    weight: np.ndarray
    z: np.ndarray
    capacity: int
    real: np.ndarray

    @property
    def terms_per_source(self) -> float:
        """Mean number of nodes summed per (droplet, source droplet) pair and stage."""
        return float(np.mean(self.real))

    @classmethod
    def pack(cls, dt: float, rows: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]], *, stencil: int,
             lanes: int) -> "NodeTable":
        """The table of one (base, coef [k, stencil], weight, z) per residue, nodes sorted near first."""
        def padded(n):
            return -(-n // lanes) * lanes

        packed, near_counts = [], []
        for base, coef, weight, z in rows:
            near = base == 0
            n_near = padded(int(near.sum()))
            order = [np.flatnonzero(near), np.flatnonzero(~near)]
            groups = []
            for idx, size in zip(order, (n_near, padded(int((~near).sum())))):
                pad = size - len(idx)
                groups.append((np.concatenate([base[idx], np.zeros(pad, int)]),
                               np.concatenate([coef[idx], np.tile(np.eye(stencil)[0], (pad, 1))]),
                               np.concatenate([weight[idx], np.zeros(pad)]),
                               np.concatenate([z[idx], np.zeros(pad)])))
            packed.append(tuple(np.concatenate(parts) for parts in zip(*groups)))
            near_counts.append(n_near)
        width = max(len(p[0]) for p in packed)
        period = len(rows)
        base = np.zeros((period, width), np.int32)
        coef = np.tile(np.eye(stencil)[0], (period, width, 1))
        weight, z = np.zeros((period, width)), np.zeros((period, width))
        count = np.zeros(period, np.int32)
        for r, (b, c, w, zz) in enumerate(packed):
            count[r] = len(b)
            base[r, : len(b)], coef[r, : len(b)], weight[r, : len(b)], z[r, : len(b)] = b, c, w, zz
        return cls(dt=dt, period=period, stencil=stencil, count=count, near=np.array(near_counts, np.int32),
                   base=base, coef=coef, weight=weight, z=z, capacity=int(base.max()) + stencil,
                   real=np.array([len(r[0]) for r in rows]))

    def describe(self) -> str:
        return f"{self.terms_per_source:.0f} nodes per source, lags to z = {self.z.max():.3g}"


def _panel_error(a: float, b: float, n: int, omegas: np.ndarray, eps: float) -> float:
    """Largest error of n-node Gauss-Legendre on [a, b] over the model functions (closed forms)."""
    x, w = leggauss(n)
    z = 0.5 * (b - a) * x + 0.5 * (a + b)
    w = 0.5 * (b - a) * w
    s = -1.0 + 1j * omegas[:, None]
    exact = (np.exp(s[:, 0] * b) - np.exp(s[:, 0] * a)) / s[:, 0]
    err = float(np.max(np.abs(np.exp(s * z) @ w - exact)))
    # int e^-z eps / (z + eps) dz = eps e^eps (E1(a + eps) - E1(b + eps))
    pole = eps * math.exp(eps) * (special.exp1(a + eps) - special.exp1(b + eps))
    return max(err, abs(float(np.sum(w * np.exp(-z) * eps / (z + eps))) - pole))


@functools.lru_cache(maxsize=64)
def gauss_panels(speed: float, memory: float, tol: float) -> tuple[tuple[float, float, int], ...]:
    """The panels (start z, end z, nodes) of the rule for a droplet of free speed ``speed`` and
    memory M_e at tolerance ``tol`` (this module's docstring)."""
    eps = 1.0 / memory
    window = math.log(1000.0 / tol)
    omegas = np.linspace(0.0, OMEGA_MARGIN * max(speed, 0.5), MODEL_FREQUENCIES)
    panels, a, width = [], 0.0, FIRST_PANEL * eps
    while a < window - 1e-9:
        b = min(a + width, window)
        budget = PANEL_BUDGET * tol * (b - a) / window
        n = next((n for n in range(2, MAX_PANEL_NODES + 1) if _panel_error(a, b, n, omegas, eps) <= budget),
                 MAX_PANEL_NODES)
        panels.append((a, b, n))
        a, width = b, min(width * PANEL_GROWTH, MAX_PANEL)
    return tuple(panels)


def lagrange_weights(x: float, points: np.ndarray) -> np.ndarray:
    """Weights of f(points) in the polynomial through them, evaluated at x."""
    c = np.ones(len(points))
    for i, xi in enumerate(points):
        for j, xj in enumerate(points):
            if i != j:
                c[i] *= (x - xj) / (xi - xj)
    return c


def gauss_table(*, dt: float, speed: float, memory: float, tol: float, window: float, lanes: int) -> NodeTable:
    """The rule's :class:`NodeTable` at time step dt: its nodes and weights (exp(-z) folded in),
    and each node's cubic stencil over the stored steps. ``window`` [T_F M_e] caps the lags."""
    z, w = [], []
    for a, b, n in gauss_panels(float(speed), float(memory), float(tol)):
        x, wx = leggauss(n)
        z.append(0.5 * (b - a) * x + 0.5 * (a + b))
        w.append(0.5 * (b - a) * wx)
    z, w = np.concatenate(z), np.concatenate(w)
    keep = z <= window
    z, w = z[keep], w[keep] * np.exp(-z[keep])
    u = z / dt
    base = np.maximum(0, np.floor(u).astype(int) - 1)
    coef = np.array([lagrange_weights(uk, bk + np.arange(STENCIL, dtype=float)) for uk, bk in zip(u, base)])
    return NodeTable.pack(dt, [(base, coef, w, z)], stencil=STENCIL, lanes=lanes)
