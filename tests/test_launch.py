"""The paper's launch: jittered start points, velocities of magnitude V aimed at the origin."""

import math

import numpy as np
import pytest

from hom.engine import Ensemble, Numerics
from hom.launch import hom_launch, nominal_launch
from hom.params import ModelParams


@pytest.mark.parametrize("angle", [60.0, 90.0, 150.0])
def test_jittered_droplets_aim_at_the_origin_with_speed_v(angle):
    v = 1.3
    pos, vel = hom_launch(2.0, v, d_hat=0.21, seed=4, realisations=np.arange(200), angle_deg=angle)
    np.testing.assert_allclose(np.linalg.norm(vel, axis=-1), v, rtol=1e-14)
    cross = pos[..., 0] * vel[..., 1] - pos[..., 1] * vel[..., 0]  # zero when vel is parallel to pos
    np.testing.assert_allclose(cross, 0.0, atol=1e-12)
    assert np.all(np.einsum("rdi,rdi->rd", pos, vel) < 0)  # towards the origin, not away
    nominal, _ = nominal_launch(2.0, v, angle_deg=angle)
    assert np.max(np.linalg.norm(pos - nominal, axis=-1)) <= 0.5 * 2 * math.pi * 0.21 + 1e-12


def test_without_aim_the_nominal_direction_is_kept():
    pos, vel = hom_launch(2.0, 1.3, d_hat=0.21, seed=4, realisations=np.arange(50), aim=False)
    _, nominal = nominal_launch(2.0, 1.3)
    np.testing.assert_array_equal(vel, np.broadcast_to(nominal, vel.shape))
    cross = pos[..., 0] * vel[..., 1] - pos[..., 1] * vel[..., 0]
    assert np.max(np.abs(cross)) > 0.1  # the old launch missed the origin sideways


def test_straight_past_lies_on_the_line_to_the_origin():
    p = ModelParams(kappa=0.9, beta=3.8, alpha_hat=0.0017, memory=6.9)
    pos, vel = hom_launch(1.0, p.speed, d_hat=0.13, seed=1, realisations=np.arange(3))
    ens = Ensemble(p, pos, vel, numerics=Numerics(dt=1 / 16))
    past = ens.hist.numpy()  # [trajectory, droplet, ring, 2]
    cross = past[..., 0] * pos[:, :, None, 1] - past[..., 1] * pos[:, :, None, 0]
    np.testing.assert_allclose(cross, 0.0, atol=1e-9)
