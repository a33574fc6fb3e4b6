"""The early stop's bound (docs/model.md section 5.3, hom.early_stop) against independent truth:
scipy's Bessel functions, the closed-form added mass, the engine's own partner force and the
engine's own response of a walker to a small kick."""

import math

import numpy as np
import pytest
from scipy import integrate, special

from hom import early_stop
from hom.batch import run_batch
from hom.engine import Ensemble, Numerics
from hom.free_walker import impulse_responses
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


def test_j1_maximum_is_below_its_bound():
    x = np.linspace(0.0, 50.0, 500_001)
    assert 0.58 < np.max(np.abs(special.j1(x))) < early_stop.BESSEL_J1_MAX


def test_sideways_response_settles_at_the_added_mass_closed_form():
    """The sideways impulse response starts at 1/kappa and settles at 1/M (closed form at
    alpha_hat = 0); its total variation is at least the monotone path's 2/kappa - 1/M."""
    for p in (UNDAMPED, ModelParams(kappa=0.2, beta=3.2, alpha_hat=0.0, memory=6.07)):
        t, side, inline = impulse_responses(p)
        m = p.kappa + p.beta / (2 * (1 + p.speed ** 2) ** 1.5)
        assert side[0] == pytest.approx(1 / p.kappa) and inline[0] == pytest.approx(1 / p.kappa)
        assert side[-1] == pytest.approx(1 / m, rel=1e-3)
        assert abs(inline[-1]) < 1e-6  # the speed comes back
        r = early_stop.walker_response(p)
        assert 2 / p.kappa - 1 / m <= r.sideways <= 1.05 * (2 / p.kappa - 1 / m)
        assert r.settled


@pytest.mark.parametrize("direction", ["sideways", "inline"])
def test_impulse_responses_match_the_engine_kicked_walker(direction):
    """A lone walker with a straight past whose velocity is kicked by dv at t = 0 (an impulse
    kappa dv) answers, in the engine, with dv kappa h(t) at linear order."""
    p = POINT
    v = p.speed
    dv = 1e-4 * v
    kick = np.array([0.0, dv]) if direction == "sideways" else np.array([dv, 0.0])
    ens = Ensemble(p, np.zeros((1, 1, 2)), np.array([[[v, 0.0]]]))  # a straight past at V along x
    ens.vel.assign(np.array([[[v, 0.0]]]) + kick)
    samples = []
    for _ in range(21):
        samples.append(ens.state()[1][0, 0].copy())
        ens.advance(int(round(0.5 / ens.numerics.dt)))
    out_vel = np.array(samples)[None, None]
    if direction == "sideways":
        heading = np.arctan2(out_vel[0, 0, :, 1], out_vel[0, 0, :, 0])
        engine = v * heading / (p.kappa * dv)
    else:
        engine = (np.linalg.norm(out_vel[0, 0], axis=-1) - v) / (p.kappa * dv)
    t, side, inline = impulse_responses(p)
    linear = np.interp(np.arange(21) * 0.5, t, side if direction == "sideways" else inline)
    np.testing.assert_allclose(engine, linear, atol=0.02 * np.max(np.abs(linear)))


def test_a_receding_pair_stops_only_after_the_sustained_interval():
    pos, vel = _parting_pair(POINT, 70.0, 90.0)
    watch = early_stop.StopWatch(POINT, 1)
    first = None
    for k in range(1, 12):
        t = k * early_stop.STOP_CHECK_EVERY
        if watch.check(t, pos + vel * t, vel)[0]:
            first = t
            break
    assert first == pytest.approx(early_stop.STOP_CHECK_EVERY + early_stop.STOP_SUSTAIN)
    # approaching: never watched, never stopped
    watch = early_stop.StopWatch(POINT, 1)
    assert not any(watch.check(k * 5.0, pos - vel * k * 5.0, -vel)[0] for k in range(1, 5))


def test_a_pair_that_turns_back_is_watched_anew():
    pos, vel = _parting_pair(POINT, 70.0, 90.0)
    watch = early_stop.StopWatch(POINT, 1)
    for t in (5.0, 10.0, 15.0):
        assert not watch.check(t, pos, vel)[0]
    assert not watch.check(20.0, pos, -vel)[0]  # approaching for one check: the watch restarts
    passed = [watch.check(t, pos, vel)[0] for t in (25.0, 30.0, 35.0, 40.0, 45.0)]
    assert passed == [False, False, False, False, True]


def test_without_damping_the_bound_never_passes_in_the_far_field():
    """At alpha_hat = 0 the partner's wave decays as d^-1/2: the whole response to it stays above
    the recession speed far beyond any separation a run reaches."""
    d = np.array([60.0, 200.0, 1000.0])
    w = np.full(3, 2 * UNDAMPED.speed)
    assert not early_stop.bound_holds(d, w, UNDAMPED).any()
    assert early_stop.bound_holds(d, w, POINT).all()


def test_the_whole_response_is_in_the_bound():
    """The overshoot and the in-line term: the pending change is 2 (R_side + R_inline) times the
    impulse bound plus the settled tail, so a lighter walker (larger 1/kappa) needs more room."""
    d, w = np.array([80.0]), np.array([1.0])
    change, _ = early_stop.pending_changes(d, w, POINT, 20.0)
    r = early_stop.walker_response(POINT)
    a = early_stop.partner_envelope(d, np.array([POINT.speed]), POINT.beta, POINT.alpha_hat, POINT.memory, 20.0)
    f_max = early_stop.largest_partner_force(POINT.beta, POINT.alpha_hat, POINT.memory)
    expected = 2 * (r.sideways + r.inline) * 2 * a / 0.5 + f_max * (r.sideways_tail + r.inline_tail)
    np.testing.assert_allclose(change[:, 0], expected, rtol=1e-12)
    light = ModelParams(kappa=0.3, beta=3.4, alpha_hat=0.0017, memory=6.07)
    assert early_stop.pending_changes(d, w, light, 20.0)[0][0, 0] > change[0, 0]


def test_no_droplet_stops_before_its_splitter_crossing():
    """A pair the bound lets stop (checked first) is held while a droplet heads for the strip."""
    v = POINT.speed
    pos = np.array([[[-40.0, 0.0], [40.0, 0.0]]])
    # droplet 0 drifts towards the strip about x = 0 while the pair parts at 0.7 V
    vel = np.array([[[0.1 * v, -math.sqrt(0.99) * v], [0.8 * v, 0.6 * v]]])
    hw = 0.5 * 2 * math.pi

    def passes(split_done):
        watch = early_stop.StopWatch(POINT, 1, split_halfwidth=hw)
        return [watch.check(t, pos, vel, split_done)[0] for t in (5.0, 10.0, 15.0, 20.0, 25.0)]

    plain = early_stop.StopWatch(POINT, 1)
    assert [plain.check(t, pos, vel)[0] for t in (5.0, 10.0, 15.0, 20.0, 25.0)][-1]  # the bound decides
    assert not any(passes(np.zeros((1, 2), int)))
    assert passes(np.ones((1, 2), int))[-1]


def test_covered_for_pairs_of_walkers():
    assert early_stop.covers(POINT) is None
    assert "droplets" in early_stop.covers(POINT, 3)
    assert "walk" in early_stop.covers(ModelParams(kappa=0.9, beta=1.5, alpha_hat=0.0017, memory=6.07))


def test_receding_pair_stops_and_continues_straight():
    pos, vel = _parting_pair(POINT, 70.0, 90.0)
    marks = [0, 640, 1280, 1920, 2560]
    kw = dict(t_end=40.0, numerics=Numerics(), marks=marks, threads=1)
    full = run_batch(POINT, pos, vel, **kw, return_decided=True)
    stop = run_batch(POINT, pos, vel, **kw, early_stop=True, return_decided=True)
    assert np.isnan(full[3][0]) and stop[3][0] == pytest.approx(early_stop.STOP_CHECK_EVERY + early_stop.STOP_SUSTAIN)
    # the straight continuation stays within a small fraction of lambda_F of the integrated path
    np.testing.assert_allclose(stop[0], full[0], atol=0.05)
    assert stop[2].tolist() == [0]


def test_tabulated_envelope_bounds_the_envelope_from_above():
    """partner_envelope_bound reads a table at the node below d: since the envelope falls with
    d, that is never below the envelope itself, and it is the envelope at the nodes."""
    d = np.concatenate([np.linspace(60.0, 300.0, 977), [60.0, 61.0, 5000.0]])
    v = np.full(d.size, POINT.speed)
    exact = early_stop.partner_envelope(d, v, POINT.beta, POINT.alpha_hat, POINT.memory, 20.0)
    table = early_stop.partner_envelope_bound(d, POINT.speed, POINT.beta, POINT.alpha_hat, POINT.memory, 20.0)
    assert np.all(np.diff(exact[:977]) <= 0)  # the envelope falls with d
    assert np.all(table >= exact)
    assert table[-3] == exact[-3] and table[-2] == exact[-2] and table[-1] == exact[-1]
    assert np.max(table[:977] / exact[:977]) < 1.05  # one node below costs at most a few per cent
