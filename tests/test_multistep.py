"""The order-5 exponential Adams-Bashforth steps (hom.multistep, run.integrator = "etd5") against
independent truth: scipy's quadrature of the drag equation, the closed-form free walker, and the
same scheme driven from numpy through the engine's force evaluation (the Ornstein-Uhlenbeck
closed form for a droplet without a wave: tests/test_noise.py)."""

import math

import numpy as np
import pytest

from hom.engine import Ensemble, Numerics
from hom.launch import hom_launch
from hom.multistep import etd_step
from hom.numerics import DEFAULT_TOL
from hom.params import ModelParams

ETD = Numerics(dt=1 / 8, integrator="etd5")


def _drag_solution(a, h, kappa, v0):
    """v(h), r(h) - r(0) of v' = -v / kappa + a(t), r' = v from v(0) = v0, by scipy's quadrature."""
    from scipy.integrate import quad

    def v(t):
        return np.exp(-t / kappa) * v0 + quad(lambda s: np.exp(-(t - s) / kappa) * a(s), 0.0, t, epsabs=1e-14,
                                              epsrel=1e-13)[0]

    return v(h), quad(v, 0.0, h, epsabs=1e-14, epsrel=1e-13)[0]


def test_scheme_is_exact_for_polynomial_forcing_and_of_its_order():
    from hom import multistep as so
    kappa = np.array([0.4, 1.3])
    # a force polynomial in time of degree order - 1: one step exact (against scipy's quadrature)
    for order, a in ((1, lambda t: 0.7 + 0.0 * t), (3, lambda t: 1.0 + 2.0 * t - 0.5 * t * t),
                     (5, lambda t: 0.3 - t + 0.4 * t ** 3 + 0.2 * t ** 4)):
        h = 0.2
        accel = [np.full((2, 2), a(-n * h)) for n in range(order)]
        r, v = so.etd_step(np.zeros((2, 2)), np.full((2, 2), 0.5), accel, h, kappa)
        for i, k in enumerate(kappa):
            v_h, dr = _drag_solution(a, h, k, 0.5)
            assert v[i] == pytest.approx(np.full(2, v_h), abs=1e-12)
            assert r[i] == pytest.approx(np.full(2, dr), abs=1e-12)

    # a(t) = cos t from rest, stepped to t = 2 (the first order - 1 steps exact): the error falls as h^order
    def error(order, h):
        n = int(round(2.0 / h))
        r, v, accel = np.zeros((1, 2)), np.zeros((1, 2)), []
        exact = [_drag_solution(np.cos, m * h, 0.5, 0.0) for m in range(1, order)]
        for m in range(n):
            accel = [np.full((1, 2), np.cos(m * h))] + accel[: order - 1]
            if m + 1 < order:
                v, r = (np.full((1, 2), x) for x in exact[m])
            else:
                r, v = so.etd_step(r, v, accel, h, np.array([0.5]))
        return abs(r[0, 0] - _drag_solution(np.cos, 2.0, 0.5, 0.0)[1])

    for order in (3, 5):
        ratio = error(order, 0.1) / error(order, 0.05)
        assert 0.7 * 2 ** order < ratio < 1.4 * 2 ** order


def _launch(point_c, n=4):
    pos, vel = hom_launch(6.0, point_c.speed, d_hat=0.126, seed=3, realisations=np.arange(n))
    return pos * 0.12, vel


def _numpy_driven(p, pos, vel, numerics, steps, draws=None, eps=0.0):
    """The scheme in numpy, each force from the engine's own evaluation (evaluate_force, the
    reference rules' per-droplet sum), its first steps through the lower orders as the kernel's."""
    ens = Ensemble(p, pos, vel, numerics=Numerics(dt=numerics.dt))
    kappa = np.asarray(ens.droplets.kappa, dtype=float)
    h, r, v, accel = numerics.dt, pos.copy(), vel.copy(), []
    for n in range(steps):
        ens.pos.assign(r)
        accel = [ens.force() / kappa[None, :, None]] + accel[:4]
        ens.step += 1
        if draws is not None:
            e = np.exp(-h / kappa)[None, :, None]
            var_v = eps / kappa * (1 - e ** 2)
            var_r = 2 * eps * (h - 2 * kappa * (1 - e) + kappa / 2 * (1 - e ** 2))
            c = eps * (1 - e) ** 2 / np.sqrt(var_v)
            noise_r = c * draws[:, n, :, :2] + np.sqrt(var_r - c ** 2) * draws[:, n, :, 2:]
            noise_v = np.sqrt(var_v) * draws[:, n, :, :2]
        r, v = etd_step(r, v, accel, h, kappa)
        if draws is not None:
            r, v = r + noise_r, v + noise_v
    return r, v


def test_kernel_steps_as_the_scheme_driven_from_numpy(point_c):
    pos, vel = _launch(point_c)
    ens = Ensemble(point_c, pos, vel, numerics=ETD)
    ens.advance(64)  # t = 8, through the encounter
    r, v = _numpy_driven(point_c, pos, vel, ETD, 64)
    got_r, got_v, status = ens.state()
    assert (status == 0).all() and np.abs(r - pos).max() > 5.0
    np.testing.assert_allclose(got_r, r, rtol=0, atol=1e-10)
    np.testing.assert_allclose(got_v, v, rtol=0, atol=1e-10)


def test_results_do_not_depend_on_launches_or_batches(point_c):
    pos, vel = _launch(point_c)
    whole = Ensemble(point_c, pos, vel, numerics=ETD)
    whole.advance(50)
    cut = Ensemble(point_c, pos, vel, numerics=ETD)
    for n in (1, 3, 20, 26):
        cut.advance(n)
    half = Ensemble(point_c, pos[2:], vel[2:], numerics=ETD)
    half.advance(50)
    assert np.array_equal(whole.state()[0], cut.state()[0])
    assert np.array_equal(whole.state()[0][2:], half.state()[0])


@pytest.mark.parametrize("alpha_hat", [0.0, 0.0017])
def test_free_walker_at_V_stays_at_V(alpha_hat):
    p = ModelParams(kappa=0.6, beta=4.0, alpha_hat=alpha_hat, memory=6.0)
    ens = Ensemble(p, np.zeros((1, 1, 2)), np.array([[[p.speed, 0.0]]]), numerics=ETD)
    ens.advance(400)
    _, vel, _ = ens.state()
    if alpha_hat == 0.0:  # the closed form (docs/model.md section 4)
        assert p.speed == pytest.approx(math.sqrt((2 * 4.0 - 1 - math.sqrt(1 + 16.0)) / 2), rel=1e-12)
    # the speed settles where the summed force balances drag: off V by about the quadrature's error
    assert np.hypot(*vel[0, 0]) == pytest.approx(p.speed, rel=DEFAULT_TOL)
    assert abs(vel[0, 0, 1]) < 1e-9


def test_free_walker_relaxes_to_V():
    p = ModelParams(kappa=0.9, beta=3.4, alpha_hat=0.0017, memory=6.07)
    ens = Ensemble(p, np.zeros((1, 1, 2)), np.array([[[0.7 * p.speed, 0.0]]]), numerics=ETD)
    ens.advance(480)  # t = 60
    assert np.hypot(*ens.state()[1][0, 0]) == pytest.approx(p.speed, rel=1e-3)


def test_a_noisy_pair_steps_as_the_scheme_driven_from_numpy(point_c):
    import warp as wp

    from hom.kernels import walker

    pos, vel = _launch(point_c)
    keys, eps, steps = np.arange(len(pos)) * 13 + 5, 0.02, 48
    out = wp.zeros((len(keys), steps, 2, 4), dtype=wp.float64)
    wp.launch(walker.noise_draws, dim=(len(keys), steps, 2),
              inputs=[wp.array(keys.astype(np.int32), dtype=int), steps, 2, out])
    ens = Ensemble(point_c, pos, vel, numerics=ETD, noise=eps, noise_key=keys)
    ens.advance(steps)
    r, v = _numpy_driven(point_c, pos, vel, ETD, steps, draws=out.numpy(), eps=eps)
    quiet, _ = _numpy_driven(point_c, pos, vel, ETD, steps)
    assert np.abs(r - quiet).max() > 1e-2  # the noise moved them
    np.testing.assert_allclose(ens.state()[0], r, rtol=0, atol=1e-10)
    np.testing.assert_allclose(ens.state()[1], v, rtol=0, atol=1e-10)


def test_the_splitter_mirrors_and_the_scheme_starts_again(point_c):
    pos, vel = _launch(point_c, n=2)
    runs = {}
    for flip in (0, 1):
        ens = Ensemble(point_c, pos, vel, numerics=ETD, split_flip=np.full((2, 2), flip), split_halfwidth=0.5)
        ens.advance(160)
        runs[flip] = ens
    (r0, v0, s0), (r1, v1, s1) = runs[0].state(), runs[1].state()
    assert (s0 == 0).all() and (s1 == 0).all()
    assert runs[1].split_done.numpy().any(axis=1).all() and np.abs(r1 - r0).max() > 1.0
    assert np.abs(np.hypot(v1[..., 0], v1[..., 1]) / point_c.speed - 1).max() < 0.5  # still walking
    assert runs[1].known.numpy().max() == 4  # back to the full order after the split
