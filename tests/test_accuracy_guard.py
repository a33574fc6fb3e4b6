"""The tiered history sum and the Bessel table against the brute-force sum they replace."""

import numpy as np
import pytest

from hom.engine import Ensemble, Numerics
from hom.numerics import DEFAULT_TOL
from hom.launch import hom_launch
from hom.paper import PAPER_POINTS
from hom.params import from_bath

def _max_relative_force_error(params, pos, vel, *, checks, every, candidates, dt=1 / 64):
    # the stored history is the brute-force run's; each candidate sums the same history
    brute = Numerics(dt=dt, tiers="brute", bessel="exact")
    ens = Ensemble(params, pos, vel, numerics=Numerics(dt=dt, tiers="brute", bessel="exact", history=brute.history + 3))
    worst = {c: 0.0 for c in candidates}
    min_sep = np.inf
    for _ in range(checks):
        ens.advance(int(round(every / dt)))
        reference = ens.force(brute)
        norm = np.linalg.norm(reference, axis=-1)
        for c in candidates:
            err = np.linalg.norm(ens.force(c) - reference, axis=-1) / norm
            worst[c] = max(worst[c], float(err.max()))
        p, _, _ = ens.state()
        min_sep = min(min_sep, float(np.linalg.norm(p[:, 0] - p[:, 1], axis=-1).min()))
    return worst, min_sep


#: The tiered sum keeps its force error within this multiple of its tolerance (error model margin).
GUARD = 5.0


@pytest.mark.parametrize("dt", [1 / 16, 1 / 64])
@pytest.mark.parametrize("point", ["C", "D", "F"])
def test_tiered_quadrature_within_its_tolerance_of_brute_force_through_encounters(point, dt):
    bp = from_bath(**PAPER_POINTS[point], drag=0.17)
    p = bp.params
    taus = np.linspace(0.0, 18.0, 6)
    pos, vel = [], []
    for k, tau in enumerate(taus):
        a, b = hom_launch(tau, p.speed, d_hat=bp.d_hat, seed=11, realisations=np.arange(2 * k, 2 * k + 2))
        pos.append(a * 0.12)  # start 12 from the crossing: the encounter happens in the run
        vel.append(b)
    pos, vel = np.concatenate(pos), np.concatenate(vel)
    default = Numerics(dt=dt)
    tight = Numerics(dt=dt, tol=2e-7)
    worst, min_sep = _max_relative_force_error(p, pos, vel, checks=8, every=3.0, dt=dt,
                                               candidates=[default, tight, Numerics(dt=dt, tol=2e-7, bessel="exact")])
    assert min_sep < 8.0  # the droplets did meet
    print(point, dt, worst)
    assert worst[default] <= GUARD * DEFAULT_TOL, worst
    assert worst[tight] <= GUARD * 2e-7, worst
    assert worst[Numerics(dt=dt, tol=2e-7, bessel="exact")] <= GUARD * 2e-7, worst


def test_bessel_table_alone_is_far_more_accurate():
    bp = from_bath(**PAPER_POINTS["C"], drag=0.17)
    p = bp.params
    pos, vel = hom_launch(6.0, p.speed, d_hat=bp.d_hat, seed=2, realisations=np.arange(4))
    worst, _ = _max_relative_force_error(p, pos * 0.1, vel, checks=4, every=3.0, dt=1 / 16,
                                         candidates=[Numerics(dt=1 / 16, tiers="brute", bessel="table")])
    assert max(worst.values()) <= 1e-8


def test_tiered_quadrature_within_its_tolerance_in_bound_states():
    """Late-time bound pairs of the shipped paper dataset (the first settled large orbit,
    symmetric promenader and circular chaser of data/paper.nc), stepped with the brute-force
    sum, then the tiered sums compared with it."""
    from pathlib import Path

    from hom.analysis import open_sweep, representatives
    from hom.config import load_preset
    from hom.plan import Chunk, chunk_launch, point_params

    cfg = load_preset("paper")
    cases = representatives(open_sweep(Path(__file__).resolve().parents[1] / "data" / "paper.nc"))
    dt = cfg.section("run")["dt"]
    chosen = [cases[c] for c in ("orbit_large", "promenade_symmetric", "chase_circular") if c in cases]
    assert len(chosen) >= 2
    for point, tau, realisation in chosen:
        p = point_params(cfg, point)
        pos, vel, _ = chunk_launch(cfg, Chunk(point, tau, realisation, realisation + 1))
        worst = {}
        ens = Ensemble(p, pos, vel, numerics=Numerics(dt=dt, tiers="brute", bessel="exact", history=23.0))
        ens.advance(int(round(200.0 / dt)))
        for _ in range(3):
            ens.advance(int(round(10.0 / dt)))
            ref = ens.force(Numerics(dt=dt, tiers="brute", bessel="exact"))
            for tol in (DEFAULT_TOL, 2e-7):
                err = np.linalg.norm(ens.force(Numerics(dt=dt, tol=tol)) - ref, axis=-1) / np.linalg.norm(ref, axis=-1)
                worst[tol] = max(worst.get(tol, 0.0), float(err.max()))
            r, _, _ = ens.state()
            assert np.linalg.norm(r[0, 0] - r[0, 1]) < 30.0  # still bound
        assert all(w <= GUARD * tol for tol, w in worst.items()), (point, worst)
