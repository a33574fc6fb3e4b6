import numpy as np
import pytest
import warp as wp
from scipy import special

from hom.device import init_warp
from hom.kernels.bessel import bessel_j0, bessel_j0_j1x, bessel_j1


@wp.kernel
def _eval(x: wp.array(dtype=wp.float64), j0: wp.array(dtype=wp.float64), j1: wp.array(dtype=wp.float64),
          j1x: wp.array(dtype=wp.float64)):
    i = wp.tid()
    j0[i] = bessel_j0(x[i])
    j1[i] = bessel_j1(x[i])
    j1x[i] = bessel_j0_j1x(wp.abs(x[i]))[1]


def _run(x):
    init_warp("cpu")
    xa = wp.array(x, dtype=wp.float64)
    outs = [wp.zeros_like(xa) for _ in range(3)]
    wp.launch(_eval, dim=len(x), inputs=[xa, *outs])
    return [o.numpy() for o in outs]


def test_bessel_absolute_error_below_1e10_on_0_500():
    # irregular points, none of them the fit's Chebyshev nodes
    rng = np.random.default_rng(7)
    x = np.concatenate([np.linspace(0, 500, 400_001), rng.uniform(0, 500, 100_000), [8.0, 8.0 + 1e-12, 7.999999]])
    j0, j1, _ = _run(x)
    assert np.max(np.abs(j0 - special.j0(x))) <= 1e-10
    assert np.max(np.abs(j1 - special.j1(x))) <= 1e-10


def test_j1_over_x_is_regular_at_zero_and_j1_is_odd():
    x = np.array([0.0, 1e-8, 1e-3, -2.5, 2.5])
    j0, j1, j1x = _run(x)
    assert j1x[0] == pytest.approx(0.5, abs=1e-14)
    np.testing.assert_allclose(j1x[1:3], special.j1(x[1:3]) / x[1:3], rtol=1e-12)
    assert j1[3] == -j1[4]
    assert j0[3] == j0[4]


#: A float literal of the generated file (wp.float64(...) arguments and constants).
_NUMBER = r"-?\d+\.\d*(?:e[-+]?\d+)?"


def test_generated_kernel_file_equals_its_generator_output(tool_module):
    """kernels/bessel.py is what tools/gen_bessel.py writes (no hand edits, no stale fit): the
    same text with every number masked, and the numbers within 2e-15 of a fresh fit. (numpy's
    BLAS picks other kernels on other CPUs, and the least-squares fit moves in the last bits.)"""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    gen = tool_module("gen_bessel")
    fresh, shipped = gen.render(), (root / "kernels" / "bessel.py").read_text()
    assert re.sub(_NUMBER, "N", fresh) == re.sub(_NUMBER, "N", shipped)
    a = np.array([float(v) for v in re.findall(_NUMBER, fresh)])
    b = np.array([float(v) for v in re.findall(_NUMBER, shipped)])
    assert a.size == b.size > 70
    np.testing.assert_allclose(b, a, rtol=0, atol=2e-15)
