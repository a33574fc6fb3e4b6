"""The kernels' history quadrature on a device: :class:`hom.kernels.walker.HistoryQuadrature`
filled from a :class:`hom.quadrature.HistoryPlan`, and the coupling of the droplets' waves."""

from __future__ import annotations

import numpy as np
import warp as wp

from hom.errors import ParameterError
from hom.kernels import lanes, walker
from hom.numerics import BESSEL_TABLE_SPACING, Numerics, bessel_cubics
from hom.params import DropletParams, ModelParams
from hom.quadrature import HistoryPlan


def coupling(params: ModelParams | DropletParams, phase=None, n_drop: int = 2):
    """(coupling [receiver, source], source_weight [source]) of the kernels' HistoryQuadrature:
    phase_i phase_j beta_ij / beta_ii and phase_j beta_0j / beta_00 (exactly +-1 for equal
    droplets). phase: bounce sign of each droplet [droplet] (+1 in phase, -1 out of phase)."""
    signs = np.ones(n_drop) if phase is None else np.asarray(phase, dtype=np.float64)
    if signs.shape != (n_drop,) or not np.all(np.abs(signs) == 1.0):
        raise ParameterError(f"phase must be +1 or -1 for each of the {n_drop} droplets, got {phase!r}")
    beta = np.array(params.per_droplet(n_drop).beta, dtype=np.float64)
    ratio = beta / np.diag(beta)[:, None]
    return signs[:, None] * signs[None, :] * ratio, signs * (beta[0] / beta[0, 0])


#: exp(-n / EXP_PER_UNIT) for n up to EXP_PER_UNIT x the cut of kernels/lanes.exp_neg4, and one more.
EXP_TABLE_SIZE = int(lanes.EXP_PER_UNIT * lanes.EXP_CUT) + 1


def quadrature_struct(plan: HistoryPlan, numerics: Numerics, params: ModelParams | DropletParams, device: str,
                      phase=None, n_drop: int = 2):
    """The kernels' :class:`hom.kernels.walker.HistoryQuadrature` for a plan, on ``device``.

    phase: bounce sign of each droplet [droplet] (+1 in phase, -1 out of phase; default all +1).
    """
    q = walker.HistoryQuadrature()
    count, lag, weight = plan.residue_terms(lanes=lanes.LANES)
    q.period, q.width = plan.period, lag.shape[1] // lanes.LANES
    q.blocks = wp.array(count // lanes.LANES, dtype=int, device=device)
    q.weight = wp.array(weight.reshape(-1, lanes.LANES), dtype=wp.vec4d, device=device)
    q.damp = wp.array((float(params.alpha_hat) * plan.inv_zeps[lag]).reshape(-1, lanes.LANES), dtype=wp.vec4d, device=device)
    q.lag = wp.array(lag.reshape(-1, lanes.LANES), dtype=wp.vec4i, device=device)
    q.dt = float(numerics.dt)
    q.exp_table = wp.array(np.exp(-np.arange(EXP_TABLE_SIZE) / lanes.EXP_PER_UNIT), dtype=wp.float64, device=device)
    if numerics.bessel == "table":
        cubics = bessel_cubics()
        q.bessel = wp.array(cubics, dtype=lanes.vec8d, device=device)
        q.inv_delta = 1.0 / BESSEL_TABLE_SPACING
        q.x_table = len(cubics) * BESSEL_TABLE_SPACING
    else:
        q.bessel = wp.zeros(1, dtype=lanes.vec8d, device=device)
        q.inv_delta = 0.0
        q.x_table = 0.0  # every argument goes to the exact functions
    matrix, weight = coupling(params, phase, n_drop)
    q.coupling = wp.array(matrix, dtype=wp.float64, device=device)
    q.source_weight = wp.array(weight, dtype=wp.float64, device=device)
    return q
