"""The kernels' history quadrature on a device: :class:`hom.kernels.walker.HistoryQuadrature`
filled from a :class:`hom.lagrule.NodeTable`, and the coupling of the droplets' waves."""

from __future__ import annotations

import numpy as np
import warp as wp

from hom.errors import ParameterError
from hom.kernels import lanes, walker
from hom.numerics import BESSEL_TABLE_SPACING, Numerics, bessel_cubics
from hom.params import DropletParams, ModelParams
from hom.lagrule import NodeTable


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


def quadrature_struct(table: NodeTable, numerics: Numerics, params: ModelParams | DropletParams, device: str,
                      phase=None, n_drop: int = 2):
    """The kernels' :class:`hom.kernels.walker.HistoryQuadrature` for a node table (packed in
    blocks of lanes.LANES), on ``device``.

    phase: bounce sign of each droplet [droplet] (+1 in phase, -1 out of phase; default all +1).
    """
    lanes_ = lanes.LANES
    if np.any(table.count % lanes_) or np.any(table.near % lanes_):
        raise ParameterError(f"the node table must come in blocks of {lanes_} nodes")
    q = walker.HistoryQuadrature()
    q.period, q.width, q.stencil = table.period, table.base.shape[1] // lanes_, table.stencil
    q.blocks = wp.array(table.count // lanes_, dtype=int, device=device)
    q.near = wp.array(table.near // lanes_, dtype=int, device=device)
    q.weight = wp.array(table.weight.reshape(-1, lanes_), dtype=wp.vec4d, device=device)
    damp = float(params.alpha_hat) / (table.z + 1.0 / float(params.memory))
    q.damp = wp.array(damp.reshape(-1, lanes_), dtype=wp.vec4d, device=device)
    q.base = wp.array(table.base.reshape(-1, lanes_), dtype=wp.vec4i, device=device)
    # coef[block * 4 + s] holds, lane by lane, the weight of stencil lag base + s (four per block)
    stencil = np.zeros((table.base.size // lanes_, 4, lanes_))
    blocks = table.coef.reshape(-1, lanes_, table.stencil)
    stencil[:, : table.stencil, :] = np.transpose(blocks, (0, 2, 1))
    q.coef = wp.array(stencil.reshape(-1, lanes_), dtype=wp.vec4d, device=device)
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
