"""The four-lane pieces of the history term against independent truth (numpy, scipy)."""

import numpy as np
import warp as wp
from scipy import special

from hom.device import init_warp
from hom.engine import quadrature_struct
from hom.kernels import lanes, walker
from hom.numerics import Numerics
from hom.params import from_bath

wp.set_module_options(walker.MODULE_OPTIONS)


@wp.kernel
def _exp4(x: wp.array(dtype=wp.vec4d), q: walker.HistoryQuadrature, out: wp.array(dtype=wp.vec4d)):
    i = wp.tid()
    out[i] = lanes.exp_neg4(x[i], q.exp_table)


@wp.kernel
def _bessel4(x: wp.array(dtype=wp.vec4d), q: walker.HistoryQuadrature, j0: wp.array(dtype=wp.vec4d),
             j1x: wp.array(dtype=wp.vec4d)):
    i = wp.tid()
    b = lanes.bessel_pair4(x[i], q.bessel, q.inv_delta, q.x_table)
    j0[i] = b[0]
    j1x[i] = b[1]


def _quadrature(bessel="table"):
    init_warp("cpu")
    bp = from_bath(d_hat=0.13, gamma_ratio=0.88, drag=0.17, a_A=1.7)
    num = Numerics(bessel=bessel)
    return quadrature_struct(num.plan(bp.params), num, bp.params, "cpu")


def _lanes(values):
    """Blocks of four lanes: every value once in a block of small ones (the fast paths) and
    once beside a large one (the general paths)."""
    x = np.asarray(values, dtype=np.float64)
    x = np.concatenate([x, np.zeros((-len(x)) % 4)])
    return x.reshape(-1, 4)


def test_exp_neg4_matches_numpy_on_both_paths_and_cuts_at_40():
    q = _quadrature()
    rng = np.random.default_rng(3)
    small = rng.uniform(0.0, 0.125, 4000)  # blocks all below 1/8: the Taylor path
    general = np.concatenate([rng.uniform(0.0, 45.0, 4000), np.linspace(0.0, 39.99, 4001)])
    for x, block in ((small, _lanes(small)), (general, _lanes(general))):
        out = wp.zeros(len(block), dtype=wp.vec4d)
        wp.launch(_exp4, dim=len(block), inputs=[wp.array(block, dtype=wp.vec4d), q, out])
        got, want = out.numpy().ravel(), np.exp(-block.ravel())
        inside = block.ravel() < lanes.EXP_CUT
        assert np.max(np.abs(got[inside] / want[inside] - 1.0)) < 5e-14
        assert np.all(got[~inside] == 0.0) and np.max(want[~inside], initial=0.0) < 5e-18
    mixed = np.array([[0.01, 0.02, 0.03, 50.0]])  # one large lane sends the block down the general path
    out = wp.zeros(1, dtype=wp.vec4d)
    wp.launch(_exp4, dim=1, inputs=[wp.array(mixed, dtype=wp.vec4d), q, out])
    np.testing.assert_allclose(out.numpy()[0, :3], np.exp(-mixed[0, :3]), rtol=5e-14)
    assert _exp_zero(q) == 1.0  # alpha_hat = 0: the damping factor is exactly 1


def _exp_zero(q):
    out = wp.zeros(1, dtype=wp.vec4d)
    wp.launch(_exp4, dim=1, inputs=[wp.array(np.zeros((1, 4)), dtype=wp.vec4d), q, out])
    return float(out.numpy()[0, 0])


def test_bessel_pair4_matches_scipy_inside_and_beyond_the_table():
    x = np.concatenate([np.linspace(0.0, 511.99, 200_001), np.random.default_rng(5).uniform(0, 520, 20_000),
                        [1e-9, 511.999999, 512.0, 700.0]])
    for bessel, tol in (("table", 2e-9), ("exact", 1e-10)):
        q = _quadrature(bessel)
        block = _lanes(x)
        j0 = wp.zeros(len(block), dtype=wp.vec4d)
        j1x = wp.zeros(len(block), dtype=wp.vec4d)
        wp.launch(_bessel4, dim=len(block), inputs=[wp.array(block, dtype=wp.vec4d), q, j0, j1x])
        xs = block.ravel()
        safe = np.where(xs > 0, xs, 1.0)
        want_j1x = np.where(xs > 0, special.j1(xs) / safe, 0.5)
        assert np.max(np.abs(j0.numpy().ravel() - special.j0(xs))) < tol
        assert np.max(np.abs(j1x.numpy().ravel() - want_j1x)) < tol


def test_a_nan_lane_takes_the_exact_path_and_stays_nan():
    # a diverging partner can put one NaN separation beside finite ones; the lanes' range test
    # must not let it index the table (int(NaN) is no row), and the others must stay exact
    q = _quadrature("table")
    block = np.array([[1.0, 2.5, np.nan, 30.0], [np.nan, np.nan, np.nan, np.nan]])
    j0 = wp.zeros(len(block), dtype=wp.vec4d)
    j1x = wp.zeros(len(block), dtype=wp.vec4d)
    wp.launch(_bessel4, dim=len(block), inputs=[wp.array(block, dtype=wp.vec4d), q, j0, j1x])
    got0, got1 = j0.numpy(), j1x.numpy()
    finite = np.isfinite(block)
    assert np.all(np.isnan(got0[~finite])) and np.all(np.isnan(got1[~finite]))
    np.testing.assert_allclose(got0[finite], special.j0(block[finite]), rtol=0, atol=1e-12)
    np.testing.assert_allclose(got1[finite], special.j1(block[finite]) / block[finite], rtol=0, atol=1e-12)
