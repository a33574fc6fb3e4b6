"""The stochastic forcing (docs/model.md section 5.6) against independent truth: the Ornstein-
Uhlenbeck closed form for a droplet with no wave, and the plain-numpy reference fed the same
random numbers for a noisy pair."""

import math

import numpy as np
import pytest
import warp as wp

from hom.batch import simulate
from hom.engine import Ensemble, Numerics
from hom.kernels import walker
from hom.launch import nominal_launch
from hom.params import ModelParams
from hom.reference import ReferenceWalkers


def _draws(keys, n_steps, n_drop):
    out = wp.zeros((len(keys), n_steps, n_drop, 2), dtype=wp.float64)
    wp.launch(walker.noise_draws, dim=(len(keys), n_steps, n_drop),
              inputs=[wp.array(np.asarray(keys, np.int32), dtype=int), n_steps, n_drop, out])
    return out.numpy()


@pytest.mark.parametrize("numerics", [Numerics(dt=1 / 32, integrator="heun"), Numerics(dt=1 / 8, integrator="etd5")],
                         ids=["heun", "etd5"])
def test_a_droplet_without_a_wave_diffuses_as_ornstein_uhlenbeck(numerics):
    """kappa r'' + r' = eta from rest: <x^2> = 2 eps [t - kappa (1 - e^(-t/kappa))]
    - eps kappa (1 - e^(-t/kappa))^2 per component, <v^2> -> eps / kappa and <x v> = eps (1 -
    e^(-t/kappa))^2 (half the rate of <x^2>); the etd5 scheme's increments are exact at its step
    of kappa / 4."""
    kappa, eps, t, n = 0.5, 0.1, 5.0, 3000
    p = ModelParams(kappa=kappa, beta=1e-12, alpha_hat=0.0, memory=10.0)
    ens = Ensemble(p, np.zeros((n, 1, 2)), np.zeros((n, 1, 2)), numerics=numerics, noise=eps,
                   noise_key=np.arange(n) * 7919 + 3)
    ens.advance(int(round(t / numerics.dt)))
    pos, vel, _ = ens.state()
    decay = 1.0 - math.exp(-t / kappa)
    msd = 2 * eps * (t - kappa * decay) - eps * kappa * decay ** 2
    x2 = pos[:, 0, :].ravel() ** 2
    assert x2.mean() == pytest.approx(msd, abs=4 * x2.std() / math.sqrt(x2.size))
    v2 = vel[:, 0, :].ravel() ** 2
    assert v2.mean() == pytest.approx(eps / kappa * (1 - math.exp(-2 * t / kappa)), abs=4 * v2.std() / math.sqrt(v2.size))
    xv = (pos[:, 0, :] * vel[:, 0, :]).ravel()
    assert xv.mean() == pytest.approx(eps * decay ** 2, abs=4 * xv.std() / math.sqrt(xv.size))


def test_noise_draws_are_standard_normal_and_independent():
    g = _draws(np.arange(200), 50, 2).reshape(-1, 2)
    assert abs(g.mean()) < 0.02 and abs(g.std() - 1.0) < 0.02
    assert abs(np.corrcoef(g[:, 0], g[:, 1])[0, 1]) < 0.03
    assert not np.array_equal(_draws([1], 5, 2), _draws([2], 5, 2))
    np.testing.assert_array_equal(_draws([5, 6], 7, 2)[1], _draws([6], 7, 2)[0])  # a draw is its key's alone


def test_noisy_pair_matches_the_numpy_reference_fed_the_same_numbers():
    p = ModelParams(kappa=0.9, beta=3.4, alpha_hat=0.0017, memory=6.07)
    pos, vel = nominal_launch(1.0, p.speed, r1=8.0)
    pos, vel = pos[None], vel[None]
    dt, window, steps, eps, key = 1 / 32, 10.0, 320, 0.02, 12345
    ref = ReferenceWalkers(p.kappa, p.beta, p.alpha_hat, p.memory, pos, vel, dt=dt, window=window, noise=eps,
                           draws=_draws([key], steps, 2).transpose(1, 0, 2, 3))
    r, v = ref.run(steps)
    num = Numerics(dt=dt, history=window, tiers="brute", bessel="exact", integrator="heun")
    ens = Ensemble(p, pos, vel, numerics=num, noise=eps, noise_key=np.array([key]))
    ens.advance(steps)
    r_hom, v_hom, _ = ens.state()
    assert np.max(np.abs(r_hom - r)) <= 1e-8 and np.max(np.abs(v_hom - v)) <= 1e-8
    quiet = simulate(p, pos, vel, t_end=10.0, dt=dt, history=window, tiers="brute", bessel="exact", integrator="heun")
    assert np.max(np.abs(quiet.x.isel(time=-1).values - r_hom[..., 0])) > 1e-3  # the noise mattered


def _pair(noise_start, steps, *, eps=0.02, split=None):
    """A noisy pair launched 40 from the crossing, stepped ``steps`` at dt 1/32 (one launch, or
    ``split`` launches), with its noise from ``noise_start``: (positions, onset time)."""
    p = ModelParams(kappa=0.9, beta=3.4, alpha_hat=0.0017, memory=6.07)
    pos, vel = nominal_launch(1.0, p.speed, r1=40.0)
    ens = Ensemble(p, pos[None], vel[None], numerics=Numerics(dt=1 / 32, history=10.0), noise=eps,
                   noise_key=np.array([777]), noise_start=noise_start)
    for part in (split or [steps]):
        ens.advance(part)
    return ens.state()[0].copy(), ens.noise_onset()[0]


def test_noise_from_a_time_is_noise_free_until_then_and_the_launchs_draws_after():
    """Noise from t = 2: identical to the noise-free pair until t = 2; with eps = 0 it would stay so;
    the draws after it are those the launch's noise has at the same steps (same key, same step
    counter), so a start at t = 0 is the launch."""
    quiet, _ = _pair("launch", 64, eps=0.0)
    early, onset = _pair(2.0, 64)
    assert onset == 2.0 and np.array_equal(early, quiet)  # it starts with the step after t = 2
    assert np.isnan(_pair(2.0, 60)[1])
    late, onset = _pair(2.0, 200)
    assert onset == pytest.approx(2.0) and not np.array_equal(late, _pair("launch", 200, eps=0.0)[0])
    np.testing.assert_array_equal(_pair(0.0, 120)[0], _pair("launch", 120)[0])


def test_noise_from_the_encounter_starts_within_the_encounter_distance_in_any_chunking():
    from hom.engine import ENCOUNTER_DISTANCE

    whole, onset = _pair("encounter", 1200)
    parts, onset_parts = _pair("encounter", 1200, split=[37, 500, 663])
    np.testing.assert_array_equal(whole, parts)
    assert onset == onset_parts and 5 < onset < 1200 / 32
    before, _ = _pair("encounter", int(round(onset * 32)))
    quiet, _ = _pair("launch", int(round(onset * 32)), eps=0.0)
    np.testing.assert_array_equal(before, quiet)  # noise-free up to the onset
    assert np.linalg.norm(before[0, 0] - before[0, 1]) < ENCOUNTER_DISTANCE


def test_effective_path_difference_of_two_lines_is_the_arrival_gap():
    """Two walkers at speed 1 on perpendicular lines: one 5 from the crossing, the other 3 and
    offset sideways by 0.5 (which moves the crossing 0.5 along the first line): V (t1 - t2) = 5.5 - 3."""
    from hom.jitter import effective_path_difference

    p = np.array([[[0.0, -5.0], [-3.0, 0.5]]])
    v = np.array([[[0.0, 1.0], [1.0, 0.0]]])
    assert effective_path_difference(p, v, 1.0)[0] == pytest.approx(5.5 - 3.0)


def test_lone_walkers_without_noise_have_no_jitter_and_with_it_sqrt_eps():
    from hom.jitter import effective_path_difference, lone_walkers

    p = ModelParams(kappa=0.9, beta=3.4, alpha_hat=0.0017, memory=6.07)
    spreads = []
    for eps in (0.0, 1e-6, 1e-4):
        pos, vel, _ = lone_walkers(p, eps=eps, r1=40.0, pairs=120)
        spreads.append(effective_path_difference(pos, vel, p.speed).std())
    assert spreads[0] == 0.0
    assert spreads[2] / spreads[1] == pytest.approx(10.0, rel=0.2)  # linear response: sigma ~ sqrt(eps)
