import math

import numpy as np
import pytest

from hom.quadrature import ERROR_CONSTANT, MIN_INTERVALS, auto_tiers, gregory_weights, history_plan


@pytest.mark.parametrize("n", [5, 6, 9, 40])
def test_gregory_rule_is_exact_for_quintics(n):
    x = np.linspace(0.0, 1.0, n + 1)
    w = gregory_weights(n, far_end=True) / n
    for p in range(6):
        assert w @ x**p == pytest.approx(1.0 / (p + 1), abs=1e-13)
    assert abs(w @ x**7 - 1 / 8) > 1e-12  # and no more: the rule is sixth order


@pytest.mark.parametrize("omega", [1.0, 2.0, 3.2])
@pytest.mark.parametrize("h", [1 / 16, 1 / 8, 1 / 4])
def test_error_model_bounds_the_half_line_rule(omega, h):
    # int_0^inf exp(-z) cos(w z) dz = 1 / (1 + w^2); the tiers' error model must bound the rule
    n = int(60 / h)
    z = np.arange(n + 1) * h
    approx = h * gregory_weights(n, far_end=False) @ (np.exp(-z) * np.cos(omega * z))
    exact = 1.0 / (1.0 + omega**2)
    model = ERROR_CONSTANT * (h * math.sqrt(1 + omega**2)) ** 6
    assert abs(approx - exact) <= model


def test_auto_tiers_are_valid_plans():
    for speed in (0.5, 1.0, 3.0):
        for dt in (1 / 64, 1 / 16):
            tiers = auto_tiers(dt=dt, window=20.0, speed=speed, tol=2e-7)
            strides = [m for _, m in tiers]
            assert strides[0] == 1 and all(b == 2 * a for a, b in zip(strides, strides[1:]))
            plan = history_plan(dt=dt, window=20.0, memory=6.0, tiers=tiers)
            last = plan.tier_start[-1] + plan.n_last * plan.tier_stride[-1]
            assert last * dt >= 20.0 - 1e-9 and plan.capacity > last
            assert plan.n_last >= MIN_INTERVALS


def test_tiers_too_close_are_rejected():
    with pytest.raises(ValueError, match="too soon"):
        history_plan(dt=1 / 16, window=20.0, memory=6.0, tiers=[(0.0, 1), (0.1, 2)])



@pytest.mark.parametrize("dt", [1 / 16, 1 / 64])
@pytest.mark.parametrize("omega", [0.5, 1.0, 1.7])
def test_every_residue_integrates_the_history_to_its_closed_form(dt, omega):
    # the per-residue node tables the kernels read: at every step the nodes start at lag 0, rise
    # strictly (a node shared by two tiers appears once, with both weights), sit on the grid of
    # absolute steps of their tier's stride, and integrate exp(-z) cos(w z) over the window to
    # the tiers' tolerance (closed form: Re (1 - exp(-(1 - i w) Z)) / (1 - i w))
    plan = history_plan(dt=dt, window=20.0, memory=10.0,
                        tiers=auto_tiers(dt=dt, window=20.0, speed=1.1, tol=1e-4))
    count, lag, weight = plan.residue_terms()
    padded, lag4, weight4 = plan.residue_terms(lanes=4)
    assert np.all(padded % 4 == 0) and np.all((padded >= count) & (padded < count + 4))
    for res in range(plan.period):
        lags, w = lag[res, : count[res]], weight[res, : count[res]]
        assert lags[0] == 0 and np.all(np.diff(lags) > 0) and lags[-1] < plan.capacity
        assert np.all(weight[res, count[res]:] == 0) and np.all(weight4[res, count[res]:] == 0)
        step = plan.period * 1000 + res
        gaps = np.diff(lags)
        assert set(gaps) <= set(plan.tier_stride.tolist()) and np.all((step - lags[1:]) % gaps == 0)
        c = complex(1.0, -omega)
        exact = ((1 - np.exp(-c * lags[-1] * dt)) / c).real
        assert abs(w @ np.cos(omega * lags * dt) - exact) < 1e-4 / (1 + omega**2)
