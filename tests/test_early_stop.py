"""The early stop's bound (docs/model.md section 5.3, hom.early_stop) against independent truth:
scipy's Bessel functions, the closed-form added mass, and the engine's own partner force."""

import math

import numpy as np
import pytest
from scipy import integrate, special

from hom import early_stop
from hom.engine import Ensemble, Numerics, run_batch
from hom.params import ModelParams, sideways_mass

POINT = ModelParams(kappa=0.9, beta=3.4, alpha_hat=0.0017, memory=6.07)


def test_bessel_envelope_bounds_j0_and_j1():
    x = np.linspace(1e-6, 2000.0, 2_000_001)
    for jn in (special.j0, special.j1):
        assert np.max(np.sqrt(x) * np.abs(jn(x))) < early_stop.BESSEL_ENVELOPE
    assert np.max(np.sqrt(x) * np.abs(special.j1(x))) > 0.82  # the bound is not slack


def test_damping_only_lowers_the_integrand_bound_beyond_rho_2():
    u = np.linspace(0.0, 50.0, 50_001)
    for rho in (2.0, 5.0, 60.0, 500.0):
        assert np.max((1.0 + 2.0 * u / rho) * np.exp(-u)) <= 1.0 + 1e-15


def test_sideways_mass_closed_form_without_damping():
    p = ModelParams(kappa=0.7, beta=5.0, alpha_hat=0.0, memory=8.0)
    v = p.speed
    # Laplace transform of z J1(V z) at s = 1 is V / (1 + V^2)^(3/2)
    lap, _ = integrate.quad(lambda z: z * special.j1(v * z) * math.exp(-z), 0, 80, limit=400)
    assert lap == pytest.approx(v / (1 + v * v) ** 1.5, rel=1e-10)
    assert sideways_mass(p) == pytest.approx(0.7 + 5.0 / (2 * (1 + v * v) ** 1.5), rel=1e-12)
    damped = [sideways_mass(ModelParams(kappa=0.7, beta=5.0, alpha_hat=a, memory=8.0)) for a in (1e-3, 1e-5, 1e-7)]
    assert abs(damped[-1] - sideways_mass(p)) < 1e-5 and abs(damped[0] - sideways_mass(p)) > abs(damped[-1] - sideways_mass(p))


@pytest.mark.parametrize("heading_deg", [0.0, 90.0, 180.0])
def test_envelope_bounds_the_engine_partner_force_for_any_heading(heading_deg):
    """|force of the partner| from the engine (pair minus lone droplet) stays below step 1's A,
    whichever way the partner walks, with and without damping."""
    for params in (POINT, ModelParams(kappa=0.9, beta=3.4, alpha_hat=0.0, memory=6.07)):
        v = params.speed
        numerics = Numerics(tiers="brute", bessel="exact")
        ds = np.linspace(60.0, 66.3, 12)
        h = math.radians(heading_deg)
        pos = np.stack([np.stack([[0.0, 0.0], [d, 0.0]]) for d in ds])
        vel = np.broadcast_to(np.array([[0.0, v], [v * math.cos(h), v * math.sin(h)]]), pos.shape).copy()
        pair = Ensemble(params, pos, vel, numerics=numerics).force()[:, 0]
        alone = Ensemble(params, pos[:, :1], vel[:, :1], numerics=numerics).force()[:, 0]
        partner = np.linalg.norm(pair - alone, axis=-1)
        bound = early_stop.partner_envelope(ds, np.full(ds.size, v), params.beta, params.alpha_hat, params.memory,
                                            numerics.history)
        assert np.all(partner <= bound)
        if params.alpha_hat == 0.0:
            assert np.max(partner / bound) > 0.6  # without damping the bound is nearly reached


def _parting_pair(p, d0, opening_deg):
    """Two free walkers d0 apart, moving apart symmetrically with their velocities opening_deg apart."""
    half = math.radians(opening_deg) / 2
    v = p.speed
    pos = np.array([[[-d0 / 2, 0.0], [d0 / 2, 0.0]]])
    vel = np.array([[[-v * math.sin(half), v * math.cos(half)], [v * math.sin(half), v * math.cos(half)]]])
    return pos, vel


UNDAMPED = ModelParams(kappa=0.9, beta=3.4, alpha_hat=0.0, memory=6.07)


def test_the_turn_needed_is_half_the_opening_angle():
    pos, vel = _parting_pair(UNDAMPED, 70.0, 90.0)
    assert early_stop.decided(pos, vel, UNDAMPED).tolist() == [True]
    assert early_stop.decided(pos, -vel, UNDAMPED).tolist() == [False]  # approaching: never stopped
    pos, vel = _parting_pair(UNDAMPED, 70.0, 20.0)  # nearly parallel: a small turn would bring them back
    assert early_stop.decided(pos, vel, UNDAMPED).tolist() == [False]
    b, speeds, w, _ = early_stop.turn_bounds(pos, vel, UNDAMPED, 20.0)
    assert (speeds * b).sum() >= w[0]
    # the spatial damping shrinks the partner's wave at d = 70 so much that the same pair is safe
    assert early_stop.decided(pos, vel, POINT).tolist() == [True]
    near, vel = _parting_pair(POINT, early_stop.STOP_MIN_DISTANCE - 1.0, 90.0)
    assert early_stop.decided(near, vel, POINT).tolist() == [False]


def test_sideways_mass_enters_the_turn():
    pos, vel = _parting_pair(POINT, 80.0, 90.0)
    light = ModelParams(kappa=0.1, beta=3.4, alpha_hat=0.0017, memory=6.07)
    b_heavy = early_stop.turn_bounds(pos, vel, POINT, 20.0)[0]
    b_light = early_stop.turn_bounds(pos, vel, light, 20.0)[0]
    np.testing.assert_allclose(b_light / b_heavy, sideways_mass(POINT) / sideways_mass(light), rtol=1e-12)


def test_no_droplet_stops_before_its_splitter_crossing():
    pos, vel = _parting_pair(POINT, 70.0, 90.0)
    pos = pos + np.array([0.0, -100.0])
    vel = vel.copy()
    vel[0, 0, 0] = abs(vel[0, 0, 0])  # droplet 0 heads towards the strip about x = 0
    hw = 0.5 * 2 * math.pi
    ahead = early_stop.decided(pos, vel, POINT, split_done=np.zeros((1, 2), int), split_halfwidth=hw)
    crossed = early_stop.decided(pos, vel, POINT, split_done=np.ones((1, 2), int), split_halfwidth=hw)
    assert ahead.tolist() == [False] and crossed.tolist() == [early_stop.decided(pos, vel, POINT)[0]]


def test_not_covered_where_the_walker_is_sideways_unstable():
    assert early_stop.covers(POINT) is None
    assert "droplets" in early_stop.covers(POINT, 3)


def test_receding_pair_stops_and_continues_straight():
    pos, vel = _parting_pair(POINT, 70.0, 90.0)
    marks = [0, 160, 320, 480]
    kw = dict(t_end=30.0, numerics=Numerics(), marks=marks, threads=1)
    full = run_batch(POINT, pos, vel, **kw, return_decided=True)
    stop = run_batch(POINT, pos, vel, **kw, early_stop=True, return_decided=True)
    assert np.isnan(full[3][0]) and stop[3][0] == pytest.approx(5.0)
    # the straight continuation stays within a small fraction of lambda_F of the integrated path
    np.testing.assert_allclose(stop[0], full[0], atol=0.05)
    assert stop[2].tolist() == [0]
