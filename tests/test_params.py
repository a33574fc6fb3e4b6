import math

import numpy as np
import pytest
from scipy import integrate, special

from hom.errors import ParameterError
from hom.paper import PAPER_POINTS
from hom.params import AlphaModel, ModelParams, free_speed, from_bath, walking_threshold


@pytest.mark.parametrize("beta, v", [(3.0, 0.8350), (4.0, 1.1994), (10.0, 2.5097)])
def test_closed_form_speed_matches_model_md(beta, v):
    assert ModelParams(kappa=1.0, beta=beta).speed == pytest.approx(v, abs=1e-4)


def test_speed_solves_the_steady_walker_equation_alpha_zero():
    # independent check: V = beta * int_0^inf J1(V z) exp(-z) dz by scipy quadrature
    for beta in (2.5, 4.0, 12.0):
        v = free_speed(beta)
        rhs, _ = integrate.quad(lambda z: special.j1(v * z) * math.exp(-z), 0, 80, limit=500)
        assert v == pytest.approx(beta * rhs, rel=1e-9)


def test_speed_with_spatial_damping_is_a_root_and_slower():
    p = ModelParams(kappa=0.9, beta=3.4, alpha_hat=0.0017, memory=6.07)
    v, eps = p.speed, 1 / 6.07

    def integrand(z):
        return (special.j1(v * z) + 2 * 0.0017 * v * z * special.j0(v * z) / (z + eps)) * math.exp(
            -0.0017 * v * v * z * z / (z + eps) - z)

    rhs, _ = integrate.quad(integrand, 0, 80, limit=500)
    assert v == pytest.approx(3.4 * rhs, rel=1e-8)
    assert v != pytest.approx(free_speed(3.4), rel=1e-3)


def test_walking_threshold():
    assert walking_threshold() == 2.0
    assert ModelParams(kappa=1, beta=1.99).speed == 0.0
    assert not ModelParams(kappa=1, beta=1.99).walks
    thr = walking_threshold(0.01, 5.0)
    assert free_speed(thr * 0.999, 0.01, 5.0) == 0.0
    assert free_speed(thr * 1.01, 0.01, 5.0) > 0.0


@pytest.mark.parametrize(
    "kwargs, field",
    [
        (dict(kappa=-1, beta=3), "kappa"),
        (dict(kappa=float("nan"), beta=3), "kappa"),
        (dict(kappa=1, beta=float("inf")), "beta"),
        (dict(kappa=1, beta=3, alpha_hat=-0.1), "alpha_hat"),
        (dict(kappa=1, beta=3, memory=0.5), "memory"),
        (dict(kappa="x", beta=3), "kappa"),
    ],
)
def test_validation_names_the_field(kwargs, field):
    with pytest.raises(ParameterError) as err:
        ModelParams(**kwargs)
    msg = str(err.value)
    assert msg.startswith(field) and "\n" not in msg


def test_require_walking_message():
    with pytest.raises(ParameterError, match=r"beta = 1\.5 .*allowed beta > 2"):
        ModelParams(kappa=1, beta=1.5).require_walking()


def test_kappa2_beta_constant_along_a_bath_curve():
    values = []
    for gamma in (0.7, 0.8, 0.88, 0.95):
        p = from_bath(diameter_mm=0.7, gamma_ratio=gamma, drag=0.17).params
        values.append(p.kappa**2 * p.beta)
    np.testing.assert_allclose(values, values[0], rtol=1e-12)


def test_beta_rises_and_kappa_falls_with_gamma():
    ps = [from_bath(d_hat=0.19, gamma_ratio=g, drag=0.33).params for g in (0.8, 0.85, 0.9)]
    assert ps[0].beta < ps[1].beta < ps[2].beta
    assert ps[0].kappa > ps[1].kappa > ps[2].kappa
    # beta ~ (1 - Gamma)^-2, kappa ~ (1 - Gamma)
    assert ps[2].beta / ps[0].beta == pytest.approx((0.2 / 0.1) ** 2, rel=1e-12)
    assert ps[2].kappa / ps[0].kappa == pytest.approx(0.1 / 0.2, rel=1e-12)


def test_point_c_by_hand():
    # docs/model.md section 3 evaluated by hand (SI) for d_hat = 0.13, Gamma = 0.88, C = 0.17, a_A = sqrt 2
    lam, rho, sig, f, td = 4.75e-3, 949.0, 20.6e-3, 80.0, 1 / 54.9
    g, mu, rho_a = 9.81, 1.84e-5, 1.2
    k = 2 * math.pi / lam
    R = 0.13 * lam / 2
    m = 4 / 3 * math.pi * R**3 * rho
    D = 0.17 * m * g * math.sqrt(rho * R / sig) + 6 * math.pi * mu * R * (1 + math.pi * rho_a * g * R / (6 * mu * 2 * math.pi * f))
    nu = 1 / (2 * td * k * k)
    A = math.sqrt(2) * math.sqrt(nu * (2 / f) / (2 * math.pi)) * k**3 * R**2 / (3 * k * k * R * R + rho * g * R * R / sig) * m * g * 0.2 / sig
    me = td / ((2 / f) * 0.12)
    bp = from_bath(d_hat=0.13, gamma_ratio=0.88, drag=0.17, a_A=math.sqrt(2))
    assert bp.params.memory == pytest.approx(me, rel=1e-12)
    assert bp.params.kappa == pytest.approx(m / (D * (2 / f) * me), rel=1e-12)
    assert bp.params.beta == pytest.approx(m * g * A * k * k * (2 / f) * me**2 / D, rel=1e-12)
    assert bp.effective_viscosity == pytest.approx(0.784 * 20e-6, rel=1e-3)
    assert bp.params.alpha_hat * bp.params.memory == pytest.approx(0.0104, rel=0.01)


def test_alpha_models():
    viscous = from_bath(d_hat=0.19, gamma_ratio=0.86, drag=0.17, alpha_model="viscous").params
    assert viscous.alpha_hat == pytest.approx((1 - 0.86) / 2, rel=1e-12)
    assert from_bath(d_hat=0.19, gamma_ratio=0.86, drag=0.17, alpha_model=AlphaModel.NONE).params.alpha_hat == 0.0
    with pytest.raises(ParameterError, match="alpha_model"):
        from_bath(d_hat=0.19, gamma_ratio=0.86, drag=0.17, alpha_model="bogus")
    with pytest.raises(ParameterError, match="gamma_ratio"):
        from_bath(d_hat=0.19, gamma_ratio=1.2, drag=0.17)


def test_paper_points_walk_with_default_constants():
    for name, pt in PAPER_POINTS.items():
        p = from_bath(**pt, drag=0.17).params
        assert p.beta >= 3.0, name


def test_bath_point_reports_dimensional_intermediates():
    bp = from_bath(diameter_mm=0.7, gamma_ratio=0.85, drag=0.17)
    inter = bp.intermediates()
    assert set(inter) == {"mass", "drag_coefficient", "amplitude", "effective_viscosity", "alpha"}
    assert inter["mass"] == pytest.approx(4 / 3 * math.pi * (0.35e-3) ** 3 * 949.0)
    assert bp.d_hat == pytest.approx(0.7 / 4.75)
