"""``hom explain`` on promenaders and on an angle axis: its measures agree with the sweep it
reruns (same classes, same separations) and with the geometry of mirror-symmetric walkers."""

import numpy as np
import pytest

from hom import sweep
from hom.analysis import open_sweep
from hom.cf import LAMBDA_F
from hom.classify import Outcome
from hom.config import resolve

PROMENADERS = {
    "title": "promenaders on an angle axis", "seed": 1,
    "points": [{"name": "F", "diameter_mm": 0.9, "gamma_ratio": 0.9, "drag": 0.33}],
    "tau": {"values": [0.0]}, "launch": {"r1": 30.0, "angle_deg": [90.0, 120.0]},
    "run": {"realisations": 3, "t_end": 100.0}, "classify": {"window": 40.0}, "output": {"chunk_size": 3},
}


@pytest.fixture(scope="module")
def promenaders(tmp_path_factory):
    out = tmp_path_factory.mktemp("explain") / "prom.nc"
    return open_sweep(sweep.run_sweep(resolve(PROMENADERS), out, progress=False))


def test_explain_reruns_reproduce_the_sweeps_promenaders(promenaders):
    from hom.rerun import explain_report, explain_text

    codes = promenaders.outcome.values
    symmetric = int((codes == Outcome.PROMENADE_SYMMETRIC).sum())
    asymmetric = int((codes == Outcome.PROMENADE_ASYMMETRIC).sum())
    assert symmetric + asymmetric >= 4  # the fixture is a promenading case at both angles
    report = explain_report(promenaders)
    assert report["runs"] == codes.size
    assert report["promenading"]["split"]["1"] == {"symmetric": symmetric, "asymmetric": asymmetric, "other": 0}
    f = report["promenading"]["F"]
    assert f["n"] == symmetric + asymmetric and f["symmetric"] == symmetric
    # the window's median separation is the sweep's own mean separation over its window
    stored = np.median(promenaders.mean_separation.values[(codes == Outcome.PROMENADE_SYMMETRIC)
                                                          | (codes == Outcome.PROMENADE_ASYMMETRIC)])
    assert f["d_median_lambda"] == pytest.approx(stored / LAMBDA_F, rel=0.02)
    # mirror-symmetric promenaders: no lead, and a centre of mass on a straight line
    if symmetric:
        assert f["lead_over_d_median"] < 0.05 and f["com_dev_over_d_median"] < 0.05
    assert "promenaders" in explain_text(report)


def test_explain_selects_one_point_on_an_angle_axis(promenaders):
    from hom.rerun import explain_report

    one = explain_report(promenaders, point="F")
    assert one["promenading"]["F"]["n"] == explain_report(promenaders)["promenading"]["F"]["n"]
    with pytest.raises(Exception, match="allowed: F"):
        explain_report(promenaders, point="Z")


def _changed(ds, path, index, code):
    """A copy of ds with one outcome changed, written to path."""
    other = ds.copy(deep=True)
    values = other.outcome.values.copy()
    values[index] = code
    other["outcome"] = other.outcome.copy(data=values)
    other.to_netcdf(path)
    return path


def test_compare_finds_real_differences_on_an_angle_axis(promenaders, tmp_path, capsys):
    import json

    from hom import cli
    from hom.analysis import compare_sweeps

    a = tmp_path / "a.nc"
    promenaders.to_netcdf(a)
    b = _changed(promenaders, tmp_path / "b.nc", (0, 1, 0, 2), Outcome.ORBIT_LARGE)
    result = compare_sweeps(open_sweep(a), open_sweep(b))
    assert result["outcomes_differ"] == 1
    (diff,) = result["differences"]
    assert diff["angle"] == 120.0 and diff["realisation"] == 2 and diff["b"] == "orbit_large"
    assert result["max_abs_dp"] == pytest.approx(1 / 3)
    assert cli.main(["compare", str(a), str(b), "--strict", "--json"]) == 1
    assert json.loads(capsys.readouterr().out)["outcomes_differ"] == 1
    assert cli.main(["compare", str(a), str(b)]) == 0
    assert cli.main(["compare", str(a), str(a), "--strict"]) == 0
