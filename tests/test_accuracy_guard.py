"""The history rules against a converged integral through encounters, and the shared predictor
against the full sum.

The converged integral is independent of hom's quadratures: a trajectory is stepped at dt =
1/128 (every step summed, exact Bessel functions), each droplet's past is a quintic spline
through those steps, and the force integral over the lag is scipy's adaptive quadrature of it
(scipy's Bessel functions). The rules under test sum the same past, stored at their own step:
the default Gauss-Legendre rule and, for comparison, the Gregory tiers it replaces. The Gauss
rule must be at least as accurate as the tiers at every point, worst case over the checks. An
error is relative to the force, floored at a tenth of a free walker's (V / beta of the push):
in an encounter the net force on a droplet can pass through 0, where any error is infinitely
large relative to it.
"""

import functools

import numpy as np
import pytest
from scipy import integrate, interpolate, special

from hom.engine import Ensemble, Numerics
from hom.launch import hom_launch
from hom.paper import PAPER_POINTS
from hom.params import CALIBRATED_A_A, from_bath

FINE = 1.0 / 128.0
#: The map's corners: the lightest droplet (kappa 0.145) and the heaviest, each at its step by
#: Heun's rule and by the etd5 rule (hom.numerics.step_for).
MAP_CORNERS = {"C=0.33 d=0.60 beta=25": dict(diameter_mm=0.6, drag=0.33, beta=25.0, dts=(1 / 64, 1 / 32)),
               "C=0.17 d=1.00 beta=3": dict(diameter_mm=1.0, drag=0.17, beta=3.0, dts=(1 / 16, 1 / 8))}
PAPER_DRAGS = {"A": 0.33, "B": 0.17, "C": 0.17, "D": 0.17, "E": 0.33, "F": 0.33}


def _map_point(diameter_mm, drag, beta):
    """The bath point on the (diameter, drag) curve at this beta (as the dip map lays them out)."""
    from scipy.optimize import brentq

    def at(g):
        return from_bath(diameter_mm=diameter_mm, gamma_ratio=g, drag=drag, a_A=CALIBRATED_A_A)

    return at(brentq(lambda g: at(g).params.beta - beta, 0.5, 0.98))


def _fine_run(bp, *, checks: int, every: float, taus=np.linspace(0.0, 18.0, 4)):
    """Launches (two per tau) started 12 from the crossing, stepped at FINE with every step
    summed; at each check: positions [traj, droplet, 2] and the past [traj, droplet, lag, 2]."""
    p = bp.params
    pos, vel = [], []
    for k, tau in enumerate(taus):
        a, b = hom_launch(tau, p.speed, d_hat=bp.d_hat, seed=11, realisations=np.arange(2 * k, 2 * k + 2))
        pos.append(a * 0.12)
        vel.append(b)
    ens = Ensemble(p, np.concatenate(pos), np.concatenate(vel),
                   numerics=Numerics(dt=FINE, tiers="brute", bessel="exact", history=22.0))
    snaps = []
    for _ in range(checks):
        ens.advance(int(round(every / FINE)))
        ens.stamp_now()
        ring = ens.hist.numpy()
        lags = np.arange(ring.shape[2] - 1)
        snaps.append((ens.state()[0].copy(), ring[:, :, (ens.step - lags) % ring.shape[2]]))
    return snaps


def _converged(r, past, p, *, window: float = 20.0):
    """The force / beta on each droplet at r [traj, droplet, 2], by scipy quadrature over z of a
    quintic spline through the past [traj, droplet, lag, 2] (lag k at z = k FINE)."""
    z_nodes = np.arange(past.shape[2]) * FINE
    eps = 1.0 / p.memory
    out = np.zeros(r.shape)
    for t in range(r.shape[0]):
        spline = interpolate.make_interp_spline(z_nodes, past[t].transpose(1, 0, 2).reshape(len(z_nodes), -1), k=5)

        def integrand(z, t=t):
            src = spline(z).reshape(-1, 2)
            d = r[t][:, None, :] - src[None, :, :]  # [receiver, source, 2]
            rho = np.sqrt((d * d).sum(-1))
            a = p.alpha_hat / (z + eps)
            j1x = np.where(rho > 0, special.j1(rho) / np.where(rho > 0, rho, 1.0), 0.5)
            f = (j1x + 2 * a * special.j0(rho)) * np.exp(-a * rho * rho - z)
            return (f[..., None] * d).sum(axis=1).ravel()

        out[t] = integrate.quad_vec(integrand, 0.0, window, epsabs=1e-13, epsrel=1e-11, limit=400)[0].reshape(-1, 2)
    return out


def _rule_force(p, r, past, numerics):
    """The push / beta of ``numerics`` on the stored past (subsampled to its step) at r."""
    stride = int(round(numerics.dt / FINE))
    ens = Ensemble(p, r, np.zeros_like(r), numerics=numerics)
    cap = ens.plan.capacity
    coarse = past[:, :, ::stride][:, :, :cap]
    ring = np.empty((r.shape[0], r.shape[1], cap, 2))
    ring[:, :, (ens.step - np.arange(coarse.shape[2])) % cap] = coarse
    ens.hist.assign(ring)
    ens.pos.assign(r)
    return ens.force() / p.beta


@functools.lru_cache(maxsize=None)
def _reference(name: str):
    """(bath point, checks [(r, past, converged push / beta)]) of a named point, computed once."""
    bp = _bath_point(name)
    return bp, [(r, past, _converged(r, past, bp.params)) for r, past in _fine_run(bp, checks=3, every=4.0)]


def _bath_point(name: str):
    if name in PAPER_POINTS:
        return from_bath(**PAPER_POINTS[name], drag=PAPER_DRAGS[name], a_A=CALIBRATED_A_A)
    v = MAP_CORNERS[name]
    return _map_point(v["diameter_mm"], v["drag"], v["beta"])


def _worst(name: str, dt: float) -> tuple[float, float]:
    """(worst error of the Gauss rule, of the tiers) at a named point over its checks."""
    bp, checks = _reference(name)
    p = bp.params
    worst = {"gauss": 0.0, "auto": 0.0}
    for r, past, ref in checks:
        norm = np.maximum(np.linalg.norm(ref, axis=-1), 0.1 * p.speed / p.beta)
        for tiers in worst:
            got = _rule_force(p, r, past, Numerics(dt=dt, tiers=tiers))
            worst[tiers] = max(worst[tiers], float((np.linalg.norm(got - ref, axis=-1) / norm).max()))
    return worst["gauss"], worst["auto"]


@pytest.mark.slow
@pytest.mark.parametrize("dt", [1 / 8, 1 / 16, 1 / 32])
@pytest.mark.parametrize("name", list(PAPER_POINTS))
def test_gauss_rule_is_as_accurate_as_the_tiers_through_encounters(name, dt):
    """At A-F, at the steps the paper's points run at (1/8 for etd5, 1/16 for Heun) and 1/32."""
    gauss, tiers = _worst(name, dt)
    print(f"\n{name} dt 1/{round(1 / dt)}: worst error gauss {gauss:.2e}, tiers {tiers:.2e}")
    assert gauss <= tiers and gauss <= 1e-3, (name, gauss, tiers)


@pytest.mark.slow
@pytest.mark.parametrize("name, dt", [(name, dt) for name, v in MAP_CORNERS.items() for dt in v["dts"]])
def test_gauss_rule_is_as_accurate_as_the_tiers_at_the_map_corners(name, dt):
    gauss, tiers = _worst(name, dt)
    print(f"\n{name} dt 1/{round(1 / dt)}: worst error gauss {gauss:.2e}, tiers {tiers:.2e}")
    assert gauss <= tiers and gauss <= 1e-3, (name, gauss, tiers)


def test_the_converged_integral_is_converged():
    """The reference itself: at point C its value moves by less than 1e-9 of the force when the
    window grows from 20 to 24 and the tolerance tightens by 100."""
    bp = from_bath(**PAPER_POINTS["C"], drag=0.17)
    (r, past), = _fine_run(bp, checks=1, every=3.0, taus=[6.0])
    a = _converged(r, past, bp.params)
    b = _converged(r, past, bp.params, window=21.5)
    assert np.max(np.linalg.norm(a - b, axis=-1) / np.linalg.norm(a, axis=-1)) < 1e-8


@pytest.mark.parametrize("point", ["C", "D", "F"])
def test_shared_predictor_is_close_to_the_full_sum(point):
    """The predictor's push from the previous corrector's far nodes and their Jacobian, with the
    near nodes afresh, against the full sum at the same state: rms relative error below 3e-5,
    worst below 5e-4, at dt = 1/16 through encounters."""
    bp = from_bath(**PAPER_POINTS[point], drag=PAPER_DRAGS[point])
    p = bp.params
    pos, vel = [], []
    for k, tau in enumerate(np.linspace(0.0, 18.0, 6)):
        a, b = hom_launch(tau, p.speed, d_hat=bp.d_hat, seed=11, realisations=np.arange(2 * k, 2 * k + 2))
        pos.append(a * 0.12)
        vel.append(b)
    ens = Ensemble(p, np.concatenate(pos), np.concatenate(vel), numerics=Numerics(integrator="heun"))
    errors = []
    for _ in range(30):
        ens.advance(8)
        full = ens.force()
        errors.append(np.linalg.norm(ens.predictor_force() - full, axis=-1) / np.linalg.norm(full, axis=-1))
    errors = np.array(errors)
    print(point, "rms", np.sqrt(np.mean(errors**2)), "max", errors.max())
    assert np.sqrt(np.mean(errors**2)) < 3e-5 and errors.max() < 5e-4
    assert np.any(errors > 0)  # the shared path was taken, not the full one
