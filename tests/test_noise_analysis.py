"""hom.noise: the followed visibility against a hand count, the halving strength against the
log-linear closed form, the noise axis through a real sweep, and the figure."""

import math

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
import xarray as xr  # noqa: E402

from hom import noise, noiseplots  # noqa: E402
from hom.classify import Outcome, flag_attrs  # noqa: E402


def test_halving_is_log_linear_between_the_strengths_around_it():
    eps = np.array([0.0, 1e-4, 1e-3, 1e-2])
    vis = np.array([0.8, 0.7, 0.3, 0.1])
    # 0.4 lies 3/4 of the way from 0.7 to 0.3: log eps = log 1e-4 + 0.75 (log 1e-3 - log 1e-4)
    assert noise.halving(eps, vis) == pytest.approx(10 ** (-4 + 0.75))
    assert math.isnan(noise.halving(eps, np.array([0.8, 0.3, 0.2, 0.1])))  # somewhere in (0, 1e-4]: not placed
    assert math.isnan(noise.halving(eps, np.array([0.8, 0.8, 0.7, 0.6])))


def _noisy_sweep():
    """Point P: at eps = 0 a dip at the middle tau (all runs orbit there), at eps = 0.01 a
    third of them still orbit, at 0.1 none."""
    n_tau, n_real = 7, 30
    codes = np.full((1, 3, n_tau, n_real), Outcome.UNCORRELATED.value, dtype=np.int8)
    codes[0, 0, 3, :] = Outcome.ORBIT_SMALL.value
    codes[0, 1, 3, :10] = Outcome.ORBIT_SMALL.value
    return xr.Dataset({"outcome": (("point", "noise", "tau", "realisation"), codes, flag_attrs())},
                      coords={"tau": np.linspace(0, 2, n_tau), "noise": [0.0, 0.01, 0.1],
                              "point_name": ("point", ["P"]), "memory": ("point", [5.0])})


def test_followed_visibility_counts_the_runs_left_in_the_dip():
    f = noise.followed_dips(_noisy_sweep(), resamples=400)
    assert f.sizes["dip"] == 1 and str(f.classes.values[0]) == "orbit_small"
    np.testing.assert_allclose(f.visibility.values[0], [1.0, 1 / 3, 0.0])
    # the 68 % interval of 10 of 30 spans about one binomial sigma each side
    sigma = math.sqrt((1 / 3) * (2 / 3) / 30)
    assert f.visibility_low.values[0, 1] == pytest.approx(1 / 3 - sigma, abs=0.04)
    assert f.visibility_high.values[0, 1] == pytest.approx(1 / 3 + sigma, abs=0.04)
    assert np.isnan(f.halving_noise.values[0])  # below half (1/3 < 1/2) already at the smallest strength
    assert noise.halving_text(float(f.halving_noise[0])) == noise.NOT_HALVED
    assert any("not halved in range" in line for line in noise.noise_table(f))
    fig = noiseplots.noise_figure(f, predicted=f.visibility.values)
    assert fig.axes[0].lines and fig.axes[0].get_title().startswith("point P")


def test_jittered_curve_is_the_hand_convolution():
    """A step P = 0 below tau = 1, 1 above, smeared by jitter samples -0.2 and +0.2: at tau = 1.1
    one sample lands in the dip (P(0.9) = 0) and one out (P(1.3) = 1), so 0.5; at 0.1 both fold
    to 0.1 and 0.3 (P(tau) = P(-tau)): 0."""
    tau = np.linspace(0.0, 2.0, 2001)
    p = (tau >= 1.0).astype(float)
    out = noise.jittered(tau, p, np.array([0.1, 1.1, 1.5]), np.array([-0.2, 0.2]))
    np.testing.assert_allclose(out, [0.0, 0.5, 1.0])


def test_bound_survival_counts_families_and_their_ratio():
    codes = np.full((1, 2, 1, 20), Outcome.UNCORRELATED.value, dtype=np.int8)
    codes[0, 0, 0, :10] = Outcome.ORBIT_LARGE.value  # eps = 0: 10 of 20 orbit
    codes[0, 1, 0, :4] = Outcome.ORBIT_LARGE.value  # eps > 0: 4 orbit, 2 promenade (two modes, one family)
    codes[0, 1, 0, 4] = Outcome.PROMENADE_SYMMETRIC.value
    codes[0, 1, 0, 5] = Outcome.PROMENADE_ASYMMETRIC.value
    ds = xr.Dataset({"outcome": (("point", "noise", "tau", "realisation"), codes, flag_attrs())},
                    coords={"tau": [0.95], "noise": [0.0, 0.01], "point_name": ("point", ["C"])})
    s = noise.bound_survival(ds)
    assert float(s.share.sel(point="C", noise=0.01, tau=0.95, family="orbiting")) == pytest.approx(0.2)
    assert float(s.share.sel(point="C", noise=0.01, tau=0.95, family="promenading")) == pytest.approx(0.1)
    assert float(s.survival.sel(point="C", noise=0.01, tau=0.95, family="bound")) == pytest.approx(0.6)
    assert float(s.share_error.sel(point="C", noise=0.0, tau=0.95, family="bound")) > 0
    assert noiseplots.survival_figure(s).axes


def test_a_noise_axis_sweep_has_the_dimension_and_its_units(tmp_path):
    from hom import sweep
    from hom.analysis import dip_table, open_sweep, probabilities
    from hom.config import load_preset

    cfg = load_preset("tiny").with_overrides(run={"noise": [0.0, 0.01]})
    ds = open_sweep(sweep.run_sweep(cfg, tmp_path / "n.nc", progress=False))
    assert ds.outcome.dims == ("point", "noise", "tau", "realisation")
    assert ds.noise.values.tolist() == [0.0, 0.01] and ds.noise.attrs["model_unit"] == "(1/k_F)^2/(T_F M_e)"
    assert probabilities(ds).probability.dims == ("point", "noise", "tau", "outcome_class")
    assert {r["noise"] for r in dip_table(ds, resamples=0)} == {0.0, 0.01}
    # the noise-free slice is the sweep without noise, bit for bit
    quiet = open_sweep(sweep.run_sweep(load_preset("tiny"), tmp_path / "q.nc", progress=False))
    for name in ("outcome", "x_final", "vx_final", "decided_at"):
        np.testing.assert_array_equal(ds[name].isel(noise=0).values, quiet[name].values)
    assert not np.array_equal(ds.x_final.isel(noise=1).values, quiet.x_final.values)


def test_noisy_dataset_is_the_same_for_any_chunking_threads_and_workers(tmp_path):
    from hom import sweep
    from hom.analysis import open_sweep
    from hom.config import load_preset

    base = load_preset("tiny").with_overrides(run={"noise": 0.02})
    a = open_sweep(sweep.run_sweep(base, tmp_path / "a.nc", progress=False, threads=1))
    b = open_sweep(sweep.run_sweep(base.with_overrides(output={"chunk_size": 2}), tmp_path / "b.nc", progress=False,
                                   threads=2))
    c = open_sweep(sweep.run_sweep(base, tmp_path / "c.nc", progress=False, workers=2))
    for other in (b, c):
        for name in a.data_vars:
            np.testing.assert_array_equal(a[name].values, other[name].values)
    assert a.attrs["noise"] == "0.02"


def test_noise_out_of_range_is_one_line():
    from hom.config import load_preset

    cfg = load_preset("tiny")
    with pytest.raises(Exception, match=r"run.noise = -1.0 is out of range; allowed \[0, 100\]"):
        cfg.with_overrides(run={"noise": -1.0})
    with pytest.raises(Exception, match="run.noise.*given twice"):
        cfg.with_overrides(run={"noise": [0.0, 0.0]})


def test_summary_prints_one_compact_table_per_point_on_a_noise_axis():
    from hom.summary import summary_text

    text = summary_text(_noisy_sweep())
    assert text.count("point P") == 2  # the noise-free block, then the table
    assert "visibility of each noise-free dip against eps" in text
    assert "1.0e-02" in text and "1.0e-01" in text and "noise 0.01" not in text
