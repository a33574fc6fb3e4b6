"""Exponential Adams-Bashforth steps for kappa r'' + r' = F (docs/model.md section 5.2), Warp-free:
the weights the kernels read (hom.kernels.multistep.advance_etd) and the same step in numpy.

Over a step [t_n, t_n + h] the drag is integrated exactly and a = F / kappa is the polynomial
through its values at t_n, t_n - h, ..., t_n - (p - 1) h, so the step is exact for a force
polynomial in time of degree p - 1 and its error is of order h^p, with one force per step.
Units: time in T_F M_e, kappa in T_F M_e.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.polynomial.legendre import leggauss

from hom.lagrule import lagrange_weights

#: Gauss-Legendre nodes for the weights' integrals over one step (smooth integrands: exact to
#: rounding for any order used here).
WEIGHT_NODES = 32


def etd_weights(h: float, kappa: float, order: int) -> tuple[float, np.ndarray, np.ndarray]:
    """The step of ``order`` p for v' = -v / kappa + a(t), r' = v over [0, h], a(s) the
    polynomial through a_n, a_(n-1), ... at s = 0, -h, ...:

        v_(n+1) = E v_n + sum_m wv[m] a_(n-m),   r_(n+1) = r_n + kappa (1 - E) v_n + sum_m wr[m] a_(n-m)

    Returns (E, wv [p], wr [p]); E = exp(-h / kappa)."""
    x, w = leggauss(WEIGHT_NODES)
    s, w = 0.5 * h * (x + 1.0), 0.5 * h * w
    basis = np.array([lagrange_weights(x, -h * np.arange(order)) for x in s]).T  # [m, node]
    wv = basis @ (w * np.exp(-(h - s) / kappa))
    wr = basis @ (w * kappa * (1.0 - np.exp(-(h - s) / kappa)))
    return float(np.exp(-h / kappa)), wv, wr


@functools.lru_cache(maxsize=64)
def _tables(h: float, kappas: tuple, order: int):
    kappas = np.asarray(kappas, dtype=float)
    wv = np.zeros((len(kappas), order, order))
    wr = np.zeros_like(wv)
    for i, kappa in enumerate(kappas):
        for p in range(1, order + 1):
            _, wv[i, p - 1, :p], wr[i, p - 1, :p] = etd_weights(h, float(kappa), p)
    decay = np.exp(-h / kappas)
    return decay, kappas * (1.0 - decay), wv, wr


def etd_tables(h: float, kappas, order: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """What the kernel reads for droplets of relaxation times ``kappas``: decay E [droplet],
    drift kappa (1 - E) [droplet], and wv, wr [droplet, p - 1, m] the weights of every order p =
    1 .. ``order`` (zeros beyond m = p - 1)."""
    return tuple(x.copy() for x in _tables(float(h), tuple(float(k) for k in kappas), int(order)))


def ou_increments(h: float, kappas) -> np.ndarray:
    """[droplet, 3]: the noise's exact increments over a step for kappa r'' + r' = sqrt(2 eps)
    xi (white noise xi; docs/model.md section 5.6) per component, as (s_v, c, s_r) with
    Delta v = s_v N and Delta r = c N + s_r N' for independent N(0, 1) numbers N, N', at eps = 1 and
    divided by sqrt(2 h), so that the kernel scales them by its sqrt(2 eps h):

        Var Delta v = (1 - E^2) / kappa,  Var Delta r = 2 [h - 2 kappa (1 - E) + kappa (1 - E^2) / 2],
        Cov = (1 - E)^2,  E = exp(-h / kappa)."""
    kappas = np.asarray(kappas, dtype=float)
    e = np.exp(-h / kappas)
    var_v = (1.0 - e * e) / kappas
    var_r = 2.0 * (h - 2.0 * kappas * (1.0 - e) + 0.5 * kappas * (1.0 - e * e))
    s_v = np.sqrt(var_v)
    c = (1.0 - e) ** 2 / s_v
    s_r = np.sqrt(np.maximum(var_r - c * c, 0.0))
    return np.stack([s_v, c, s_r], axis=1) / np.sqrt(2.0 * h)


def etd_step(r, v, accel: list, h: float, kappa) -> tuple[np.ndarray, np.ndarray]:
    """One step of :func:`etd_weights` in numpy for r, v [..., droplet, 2], with ``accel`` the
    values of a = F / kappa at the last steps, newest first ([..., droplet, 2] each; their
    count is the order), kappa [droplet]: the weights the kernel reads (:func:`etd_tables`)."""
    order = len(accel)
    decay, drift, wv, wr = _tables(float(h), tuple(float(k) for k in np.atleast_1d(kappa)), order)
    new_r, new_v = np.empty_like(r), np.empty_like(v)
    for i in range(len(decay)):
        new_v[..., i, :] = decay[i] * v[..., i, :] + sum(c * a[..., i, :] for c, a in zip(wv[i, -1], accel))
        new_r[..., i, :] = (r[..., i, :] + drift[i] * v[..., i, :]
                            + sum(c * a[..., i, :] for c, a in zip(wr[i, -1], accel)))
    return new_r, new_v
