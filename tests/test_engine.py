import numpy as np
import pytest

from hom.batch import simulate
from hom.engine import Numerics
from hom.errors import ParameterError
from hom.launch import hom_launch, nominal_launch
from hom.params import ModelParams
from hom.reference import ReferenceWalkers


def _final(ds):
    return np.stack([ds.x.isel(time=-1).values, ds.y.isel(time=-1).values], -1)


def _speed(ds):
    return np.hypot(ds.vx, ds.vy).values


@pytest.mark.parametrize("alpha_hat", [0.0, 0.0017])
def test_free_walker_relaxes_to_V(alpha_hat):
    p = ModelParams(kappa=0.9, beta=3.4, alpha_hat=alpha_hat, memory=6.07)
    # start slower than V, with a straight past at that slower speed
    v0 = 0.7 * p.speed
    ds = simulate(p, [[[0.0, 0.0]]], [[[v0, 0.0]]], t_end=60.0, record_every=1.0)
    v = _speed(ds)[0, 0]
    assert abs(v[-1] - p.speed) / p.speed <= 1e-3
    assert abs(v[0] - p.speed) / p.speed > 0.2


@pytest.mark.parametrize("tol, bound", [(2e-7, 1e-6), (None, None)])
def test_free_walker_at_V_stays_at_V_and_straight(tol, bound):
    from hom.numerics import DEFAULT_TOL

    p = ModelParams(kappa=0.9, beta=5.0, alpha_hat=0.002, memory=5.0)
    kw = {} if tol is None else {"tol": tol}
    ds = simulate(p, [[[1.0, 2.0]]], [[[0.0, p.speed]]], t_end=20.0, record_every=5.0, **kw)
    # the speed settles where the summed force balances drag: off V by about the quadrature's error
    assert np.max(np.abs(_speed(ds) - p.speed)) / p.speed <= (bound or DEFAULT_TOL)
    np.testing.assert_allclose(ds.x.values, 1.0, atol=1e-9)


def _encounter(p):
    # two droplets 8 and 5 from the origin on crossing paths: they interact at once
    pos, vel = nominal_launch(3.0, p.speed, r1=8.0)
    return pos[None], vel[None]


def _against_reference(params, kappa, beta, pos, vel):
    """hom's brute-force path and hom.reference over 10 time units: positions and velocities
    within 1e-8, and the droplets interacted (not straight lines)."""
    dt, window = 1 / 32, 10.0
    ref = ReferenceWalkers(kappa, beta, params.alpha_hat, params.memory, pos, vel, dt=dt, window=window)
    r, v = ref.run(320)
    ds = simulate(params, pos, vel, t_end=10.0, dt=dt, history=window, tiers="brute", bessel="exact", threads=1,
                  integrator="heun")
    assert np.max(np.abs(_final(ds) - r)) <= 1e-8
    vel_hom = np.stack([ds.vx.isel(time=-1).values, ds.vy.isel(time=-1).values], -1)
    assert np.max(np.abs(vel_hom - v)) <= 1e-8
    assert np.max(np.abs(r - (pos + vel * 10.0))) > 0.5


def test_matches_plain_numpy_reference(point_c):
    pos, vel = _encounter(point_c)
    _against_reference(point_c, point_c.kappa, point_c.beta, pos, vel)


def test_second_order_convergence_in_dt(point_c):
    p = point_c
    pos, vel = _encounter(p)
    x = [_final(simulate(p, pos, vel, t_end=8.0, dt=dt, history=12.0, tiers="brute", integrator="heun"))
         for dt in (1 / 8, 1 / 16, 1 / 32, 1 / 64)]
    d = [np.max(np.abs(x[k] - x[k + 1])) for k in range(3)]
    orders = np.log2([d[0] / d[1], d[1] / d[2]])
    assert np.all((orders > 1.8) & (orders < 2.3)), orders


def test_mirror_symmetry_at_tau_zero(point_c):
    p = point_c
    pos, vel = hom_launch(0.0, p.speed, d_hat=0.13, seed=0, realisations=np.arange(1), jitter=False)
    ds = simulate(p, pos, vel, t_end=120.0, record_every=10.0)
    x, y = ds.x.values[0], ds.y.values[0]
    np.testing.assert_allclose(x[1], -x[0], atol=1e-9)
    np.testing.assert_allclose(y[1], y[0], atol=1e-9)


def test_thread_count_invariance_is_bitwise(point_c):
    p = point_c
    pos, vel = hom_launch(2.0, p.speed, d_hat=0.13, seed=3, realisations=np.arange(5))
    pos = pos * 0.2  # start near the origin so they interact within a short run
    runs = [simulate(p, pos, vel, t_end=4.0, record_every=1.0, threads=t) for t in (1, 2, 3)]
    for other in runs[1:]:
        for name in ("x", "y", "vx", "vy"):
            assert np.array_equal(runs[0][name].values, other[name].values)


def test_slot_major_ring_gives_the_same_numbers_bitwise(point_c):
    """The GPU's ring layout (trajectory fastest), run on the CPU: the kernels read the ring
    through its strides, so stepping with the splitter and noise, the force, the shared
    predictor's force and the wave height are the same bit for bit."""
    from hom.engine import Ensemble

    p = point_c
    pos, vel = hom_launch(1.0, p.speed, d_hat=0.13, seed=5, realisations=np.arange(6))
    pos = pos * 0.2
    flips = np.array([[1, 0], [0, 1], [1, 1], [0, 0], [1, 0], [0, 1]])
    runs = {}
    for layout in ("trajectory", "slot"):
        ens = Ensemble(p, pos, vel, split_flip=flips, split_halfwidth=0.5, noise=1e-3,
                       noise_key=np.arange(6) + 11, ring_layout=layout)
        ens.advance(150)
        ens.advance(37)
        assert ens.hist.is_contiguous == (layout == "trajectory")
        runs[layout] = (*ens.state(), ens.force(), ens.predictor_force(),
                        ens.wavefield(np.linspace(-8, 8, 5), np.linspace(-4, 4, 3), trajectory=2))
    for a, b in zip(runs["trajectory"], runs["slot"]):
        assert np.array_equal(a, b)
    assert np.ptp(runs["slot"][0][:, :, 0]) > 1.0  # the runs moved
    with pytest.raises(ParameterError, match="ring_layout"):
        Ensemble(p, pos, vel, ring_layout="diagonal")


def test_any_number_of_droplets(point_c):
    p = point_c
    pos = np.array([[[0.0, 0.0], [6.0, 0.0], [3.0, 5.0]]])
    vel = np.array([[[0.0, p.speed], [0.0, p.speed], [0.0, p.speed]]])
    ds = simulate(p, pos, vel, t_end=2.0, record_every=1.0)
    assert ds.x.shape == (1, 3, 3)
    assert np.all(np.isfinite(ds.x.values))


def test_dataset_has_units_and_attributes(point_c):
    ds = simulate(point_c, [[[0.0, 0.0]]], [[[point_c.speed, 0.0]]], t_end=1.0, record_every=0.5)
    for name in list(ds.data_vars) + list(ds.coords):
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name
    assert ds.attrs["beta"] == point_c.beta
    assert ds.attrs["numerics_dt"] == Numerics().dt
    assert ds.time.values.tolist() == [0.0, 0.5, 1.0]


def test_divergence_is_marked_and_isolated(point_c):
    p = point_c
    # trajectory 0 is launched far faster than any walker: it is flagged and frozen
    pos = np.array([[[0.0, 0.0], [30.0, 0.0]], [[0.0, 0.0], [30.0, 0.0]]])
    vel = np.array([[[500.0, 0.0], [0.0, p.speed]], [[p.speed, 0.0], [0.0, p.speed]]])
    ds = simulate(p, pos, vel, t_end=2.0, record_every=1.0)
    assert ds.status.values.tolist() == [1, 0]
    alone = simulate(p, pos[1:], vel[1:], t_end=2.0, record_every=1.0)
    assert np.array_equal(ds.x.values[1], alone.x.values[0])


@pytest.mark.parametrize(
    "kwargs, field",
    [(dict(dt=0.0), "dt"), (dict(dt=1.0), "dt"), (dict(history=0.5), "history"), (dict(tiers="fast"), "tiers"),
     (dict(tol=1.0), "tol")],
)
def test_numerics_validation(kwargs, field):
    with pytest.raises(ParameterError, match=f"^{field}"):
        Numerics(**kwargs)


def test_simulate_validation(point_c):
    with pytest.raises(ParameterError, match="positions"):
        simulate(point_c, np.zeros((1, 2, 3)), np.zeros((1, 2, 3)), t_end=1.0)
    with pytest.raises(ParameterError, match="t_end"):
        simulate(point_c, np.zeros((1, 1, 2)), np.zeros((1, 1, 2)), t_end=-1.0)


def test_wavefield_of_a_steady_walker_matches_quadrature(point_c):
    # independent truth: h(r) = int_0^inf J0(|r - r(t - z)|) exp(-alpha rho^2/(z+eps) - z) dz, scipy quad
    from scipy import integrate, special

    from hom.engine import Ensemble

    p = point_c
    v = p.speed
    ens = Ensemble(p, np.array([[[0.0, 0.0]]]), np.array([[[v, 0.0]]]),
                   numerics=Numerics(dt=1 / 64, bessel="exact", tol=2e-7))
    xs, ys = np.array([-3.0, 0.0, 2.5]), np.array([0.0, 1.5])
    h = ens.wavefield(xs, ys)
    eps = 1 / p.memory
    for iy, y0 in enumerate(ys):
        for ix, x0 in enumerate(xs):
            def f(z):
                rho2 = (x0 + v * z) ** 2 + y0**2
                return special.j0(np.sqrt(rho2)) * np.exp(-p.alpha_hat * rho2 / (z + eps) - z)
            ref, _ = integrate.quad(f, 0, 20, limit=400, epsabs=1e-12)
            assert h[iy, ix] == pytest.approx(ref, abs=1e-7)


def test_early_stop_leaves_outcomes_of_a_small_sweep_unchanged(tmp_path):
    from hom import sweep
    from hom.analysis import open_sweep
    from hom.config import load_preset

    cfg = load_preset("quick").with_overrides(run={"realisations": 2, "t_end": 150.0},
                                               tau={"values": [0.0, 1.5, 2.5]},
                                               classify={"window": 30.0}, output={"chunk_size": 2})
    a = open_sweep(sweep.run_sweep(cfg, tmp_path / "stop.nc", progress=False))
    b = open_sweep(sweep.run_sweep(cfg.with_overrides(run={"early_stop": False}), tmp_path / "full.nc",
                                   progress=False))
    assert np.isfinite(a.decided_at).any() and np.isnan(b.decided_at).all()
    np.testing.assert_array_equal(a.outcome.values, b.outcome.values)


def _stored_past(ens, n_lags):
    """Ring contents as the reference's ``past`` [lag-1, traj, droplet, 2] (lags 1..n_lags-1)."""
    hist = ens.hist.numpy()
    cap = hist.shape[2]
    slots = [(ens.step - lag) % cap for lag in range(1, n_lags)]
    return np.moveaxis(hist[:, :, slots], 2, 0)


def test_out_of_phase_partner_force_flips_and_self_force_does_not(point_c):
    from hom.engine import Ensemble

    p = point_c
    pos, vel = nominal_launch(1.0, p.speed, r1=6.0)
    num = Numerics(tiers="brute", bessel="exact", integrator="heun")
    out = Ensemble(p, pos[None], vel[None], numerics=num, phase=[1.0, -1.0])
    out.advance(40)  # histories that curve through the encounter
    r_now = out.state()[0]
    ref = ReferenceWalkers(p.kappa, p.beta, p.alpha_hat, p.memory, r_now, r_now, dt=num.dt, window=num.history)
    past = _stored_past(out, ref.n_lags)
    self_only = ref.force(r_now, past, sign=np.eye(2))
    partner_only = ref.force(r_now, past, sign=1.0 - np.eye(2))
    assert np.max(np.abs(partner_only)) > 0.05 * np.max(np.abs(self_only))  # the partner matters here
    scale = np.max(np.abs(self_only))
    np.testing.assert_allclose(out.force(), self_only - partner_only, rtol=0, atol=1e-10 * scale)
    same = Ensemble(p, pos[None], vel[None], numerics=num)  # in phase, on the out-of-phase history
    same.hist.assign(out.hist)
    same.pos.assign(out.pos)
    same.step = out.step
    np.testing.assert_allclose(same.force(), self_only + partner_only, rtol=0, atol=1e-10 * scale)


def test_out_of_phase_launch_keeps_the_mirror_symmetry(point_c):
    pos, vel = nominal_launch(0.0, point_c.speed, r1=12.0)
    ds = simulate(point_c, pos[None], vel[None], t_end=30.0, record_every=2.0, phase=[1.0, -1.0])
    x, y = ds.x.values[0], ds.y.values[0]
    np.testing.assert_allclose(x[1], -x[0], atol=1e-9)
    np.testing.assert_allclose(y[1], y[0], atol=1e-9)
    inphase = simulate(point_c, pos[None], vel[None], t_end=30.0, record_every=2.0)
    assert np.max(np.abs(inphase.x.values - ds.x.values)) > 1e-3  # the sign changed the run


def test_in_phase_is_the_default_bitwise(point_c):
    pos, vel = nominal_launch(2.0, point_c.speed, r1=8.0)
    a = simulate(point_c, pos[None], vel[None], t_end=10.0, record_every=1.0)
    b = simulate(point_c, pos[None], vel[None], t_end=10.0, record_every=1.0, phase=[1.0, 1.0])
    np.testing.assert_array_equal(a.x.values, b.x.values)
    np.testing.assert_array_equal(a.vy.values, b.vy.values)
    with pytest.raises(ParameterError, match="phase"):
        simulate(point_c, pos[None], vel[None], t_end=1.0, phase=[1.0, 0.5])


def _unequal_pair():
    from hom.params import droplets_from_bath, from_bath

    small = from_bath(diameter_mm=0.6, gamma_ratio=0.88, drag=0.17)
    big = from_bath(diameter_mm=0.72, gamma_ratio=0.88, drag=0.17)
    return droplets_from_bath([small, big])


def test_unequal_droplets_match_the_numpy_reference():
    """Per-droplet kappa and per-pair beta (droplets of 0.6 and 0.72 mm) against hom.reference."""
    drops = _unequal_pair()
    assert drops.beta[0][1] != drops.beta[1][1] and drops.kappa[0] != drops.kappa[1]
    pos, vel = nominal_launch(3.0, list(drops.speeds), r1=8.0)
    _against_reference(drops, drops.kappa, drops.beta, pos[None], vel[None])
    # the exchanged roles: the big droplet's wave pushes harder than the small one's
    assert drops.beta[0][1] > drops.beta[0][0] and drops.beta[1][0] < drops.beta[1][1]


def test_each_unequal_droplet_walks_alone_at_its_own_free_speed():
    drops = _unequal_pair()
    for i in range(2):
        pos, vel = nominal_launch(0.0, drops.speeds[i], r1=500.0)
        ds = simulate(drops.own(i), pos[:1][None], vel[:1][None], t_end=8.0, record_every=8.0)
        speed = np.hypot(ds.vx.values[0, 0, -1], ds.vy.values[0, 0, -1])
        assert speed == pytest.approx(drops.speeds[i], rel=2e-3)


def test_equal_droplets_given_per_droplet_are_bitwise_the_same(point_c):
    pos, vel = nominal_launch(1.0, point_c.speed, r1=8.0)
    a = simulate(point_c, pos[None], vel[None], t_end=4.0, threads=1)
    b = simulate(point_c.per_droplet(2), pos[None], vel[None], t_end=4.0, threads=1)
    np.testing.assert_array_equal(a.x.values, b.x.values)
    np.testing.assert_array_equal(a.vy.values, b.vy.values)
