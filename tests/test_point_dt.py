"""A time step per point: each point runs at its own dt, recorded in the dataset, and a point's
runs are the same as in a sweep of that point alone at that step."""

import copy

import numpy as np
import pytest

import hom.sweep as sweep
from hom.analysis import open_sweep
from hom.config import load_preset, resolve
from hom.errors import ConfigError, ParameterError
from hom.numerics import DEFAULT_INTEGRATOR, ETD_DT, ETD_MAX_DT_PER_KAPPA, HEUN_DT, MAX_DT_PER_KAPPA, step_for
from hom.plan import record_marks, step_notes

#: C = 0.33, d = 0.6 mm, beta = 25 of the dip map: kappa = 0.145, where dt = 1/16 failed its check.
FAST = {"name": "fast", "diameter_mm": 0.6, "gamma_ratio": 0.965116, "drag": 0.33, "a_A": 1.7}


def _raw(points, **run):
    raw = copy.deepcopy(load_preset("tiny").data["raw"])
    raw["points"] = points
    raw["run"].update(run)
    raw["output"].update(save_trajectories=True, trajectory_every=1.0)
    return raw


def test_heun_step_rule_halves_until_a_fifth_of_kappa():
    assert step_for(1.0, "heun") == HEUN_DT
    assert step_for(0.3125, "heun") == HEUN_DT  # exactly a fifth: kept
    assert step_for(0.25, "heun") == 1.0 / 32.0  # 1/16 = 0.25 kappa
    assert step_for(0.145, "heun") == 1.0 / 64.0  # 1/32 = 0.22 kappa
    assert step_for(0.07, "heun") == 1.0 / 128.0  # 1/64 = 0.22 kappa
    for kappa in (0.01, 0.07, 0.3, 2.0):
        dt = step_for(kappa, "heun")
        assert dt <= MAX_DT_PER_KAPPA * kappa and (dt == HEUN_DT or 2 * dt > MAX_DT_PER_KAPPA * kappa)
        assert (HEUN_DT / dt) == round(HEUN_DT / dt)
    with pytest.raises(ParameterError, match="kappa"):
        step_for(0.0)


def test_run_dt_defaults_to_the_scheme_step():
    assert DEFAULT_INTEGRATOR == "etd5"
    assert resolve(_raw([FAST])).section("run")["dt"] == ETD_DT
    assert resolve(_raw([FAST], integrator="heun")).section("run")["dt"] == HEUN_DT
    assert resolve(_raw([FAST], integrator="heun", dt=0.25)).points[0]["dt"] == 0.25


def test_point_dt_defaults_to_run_dt_and_must_divide_the_schedule():
    cfg = resolve(_raw([{"name": "C", "diameter_mm": 0.6, "gamma_ratio": 0.88}, dict(FAST, dt=1 / 32)]))
    assert [p["dt"] for p in cfg.points] == [ETD_DT, 1 / 32]
    with pytest.raises(ConfigError, match=r"run.t_end = 12 is not allowed; allowed: a positive multiple of "
                                          r"points\[1\].dt \(fast\) = 0.07"):
        resolve(_raw([{"name": "C", "diameter_mm": 0.6, "gamma_ratio": 0.88}, dict(FAST, dt=0.07)]))
    with pytest.raises(ConfigError, match=r"points\[0\].dt = 0.6 is out of range; allowed \(0, 0.5\]"):
        resolve(_raw([dict(FAST, dt=0.6)]))


def test_coarse_heun_step_gets_a_note_and_the_refined_one_none():
    coarse = resolve(_raw([FAST], integrator="heun"))
    (note,) = step_notes(coarse)
    assert "1 point(s)" in note and "fast (dt = 0.43 kappa)" in note and "Heun" in note
    fine = dict(FAST, dt=step_for(coarse.points[0]["kappa"], "heun"))
    assert step_notes(resolve(_raw([fine], integrator="heun"))) == []


def test_the_etd5_scheme_has_its_own_step_rule_and_note():
    kappa = resolve(_raw([FAST])).points[0]["kappa"]
    assert step_for(kappa) == step_for(kappa, "etd5") == 1.0 / 32.0  # 1/16 = 0.43 kappa
    assert step_for(0.36) == ETD_DT  # 1/8 = 0.35 kappa
    assert step_for(0.36, dt=ETD_DT, per_kappa=ETD_MAX_DT_PER_KAPPA / 2) == 1.0 / 16.0
    (note,) = step_notes(resolve(_raw([FAST])))
    assert "etd5" in note and "fast (dt = 0.86 kappa)" in note
    assert step_notes(resolve(_raw([dict(FAST, dt=1.0 / 32.0)]))) == []
    # Heun's kappa / 5 rule would name that step (0.22 kappa)
    assert step_notes(resolve(_raw([dict(FAST, dt=1.0 / 32.0)], integrator="heun")))


def test_record_marks_mark_the_same_times_at_every_step():
    cfg = resolve(_raw([{"name": "C", "diameter_mm": 0.6, "gamma_ratio": 0.88}, dict(FAST, dt=1 / 64)]))
    for name in range(3):
        coarse, fine = (np.array(m[name]) * cfg.points[k]["dt"] for k, m in
                        enumerate((record_marks(cfg, 0), record_marks(cfg, 1))))
        np.testing.assert_array_equal(coarse, fine)


@pytest.fixture(scope="module")
def mixed(tmp_path_factory):
    """C at 1/16 and the fast point at 1/32 in one sweep, and each alone at its step and the other."""
    tmp = tmp_path_factory.mktemp("point_dt")
    c = {"name": "C", "diameter_mm": 0.6, "gamma_ratio": 0.88}
    runs = {"mixed": _raw([c, dict(FAST, dt=1 / 32)], dt=1 / 16), "c": _raw([c], dt=1 / 16),
            "fast_32": _raw([FAST], dt=1 / 32), "fast_16": _raw([FAST], dt=1 / 16)}
    return {k: open_sweep(sweep.run_sweep(resolve(raw), tmp / f"{k}.nc", progress=False)) for k, raw in runs.items()}


def test_each_point_runs_at_its_own_step(mixed):
    ds = mixed["mixed"]
    np.testing.assert_array_equal(ds.dt.values, [1 / 16, 1 / 32])
    assert ds.dt.attrs["units"] == "1" and ds.dt.attrs["model_unit"] == "T_F M_e"
    for var in ("x", "y", "x_final", "vy_final", "outcome"):
        np.testing.assert_array_equal(ds[var].sel(point="fast").values, mixed["fast_32"][var].isel(point=0).values)
        np.testing.assert_array_equal(ds[var].sel(point="C").values, mixed["c"][var].isel(point=0).values)
    # the step matters: the same runs at 1/16 end elsewhere
    moved = np.abs(ds.x_final.sel(point="fast").values - mixed["fast_16"].x_final.isel(point=0).values)
    assert moved.max() > 1e-6
    np.testing.assert_allclose(ds.time.values, np.arange(13.0))


def test_a_rerun_steps_a_point_at_its_own_step(mixed):
    from hom.rerun import resimulate

    ds = mixed["mixed"]
    point = int(np.flatnonzero(ds.point_name.values == "fast")[0])
    x, y, times = resimulate(ds, point, 1, 0, every=1.0)
    np.testing.assert_allclose(times, ds.time.values)
    np.testing.assert_allclose(x, ds.x.isel(point=point, tau=1, realisation=0).values, rtol=0, atol=1e-12)
