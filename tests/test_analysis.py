import numpy as np
from pathlib import Path
import pytest
import xarray as xr

from hom.analysis import classes_seen, find_dips, probabilities, wilson_interval
from hom.classify import Outcome, flag_attrs


DATA = Path(__file__).resolve().parents[1] / "data"


def test_wilson_interval_known_values():
    # k = 0, n = 90, z = 1: upper bound z^2 / (n + z^2) exactly
    lo, hi = wilson_interval(0, 90, 1.0)
    assert lo == pytest.approx(0.0, abs=1e-15) and hi == pytest.approx(1 / 91)
    # the Wilson bounds are the roots p of (k/n - p)^2 = z^2 p (1 - p) / n
    for k, n, z in ((45, 90, 1.96), (7, 90, 1.0), (88, 90, 2.0)):
        for b in wilson_interval(k, n, z):
            assert (k / n - b) ** 2 == pytest.approx(z * z * b * (1 - b) / n, abs=1e-14)


def test_find_dips_on_a_known_curve():
    tau = np.linspace(0, 3, 31)
    # P = 1 - 0.6 exp(-((tau-1)/0.3)^2): depth 0.6, FWHM = 2 * 0.3 * sqrt(ln 2); counts of 4000 runs
    p = 1 - 0.6 * np.exp(-(((tau - 1.0) / 0.3) ** 2)) - 0.3 * np.exp(-(((tau - 2.4) / 0.2) ** 2))
    n = np.full(tau.size, 4000)
    k = np.round(p * n)
    dips = find_dips(tau, k, n, class_counts={"orbit_small": n - k, "chase_straight": 0 * k})
    assert len(dips) == 2
    d = dips[0]
    assert d["tau"] == pytest.approx(1.0)
    assert d["depth"] == pytest.approx(0.6, abs=1e-3)
    assert d["visibility"] == pytest.approx(0.6, abs=2e-3)
    assert d["width"] == pytest.approx(2 * 0.3 * np.sqrt(np.log(2)), rel=0.03)
    assert d["classes"] == ["orbit_small"]
    assert d["significance"] < 0.01
    assert dips[1]["tau"] == pytest.approx(2.4) and not dips[1]["open"]


def test_dip_at_the_edge_is_open_unless_mirrored_and_a_wiggle_is_no_dip():
    tau = np.linspace(0, 2, 21)
    n = np.full(tau.size, 1000)
    k = np.round(np.where(tau < 0.5, 0.4, 0.95) * n)
    d = find_dips(tau, k, n)
    # a flat floor from 0 to 0.4: the dip sits at the centre of its bottom, open at tau = 0
    assert len(d) == 1 and d[0]["open"] and d[0]["tau"] == pytest.approx(0.2)
    # P(tau) = P(-tau): the floor runs from -0.4 to 0.4, so the dip is at 0, twice as wide, closed
    (m,) = find_dips(tau, k, n, symmetric=True)
    assert m["tau"] == 0.0 and not m["open"] and m["mirrored"]
    assert m["width"] == pytest.approx(2 * d[0]["width"], abs=1e-9)
    (neg,) = find_dips(-tau[::-1], k[::-1], n)  # not mirrored: a dip at negative tau is kept
    assert neg["tau"] == pytest.approx(-0.2) and neg["open"]
    flat = np.round((0.9 + 0.02 * np.sin(7 * tau)) * n)  # significant, but shallower than MIN_DEPTH
    assert find_dips(tau, flat, n) == []


def _synthetic_sweep(codes):
    codes = np.asarray(codes, dtype=np.int8)
    n_p, n_t, n_r = codes.shape
    return xr.Dataset(
        {"outcome": (("point", "tau", "realisation"), codes, flag_attrs())},
        coords={"tau": np.linspace(0, 18 / (2 * np.pi), n_t), "point_name": ("point", [f"P{k}" for k in range(n_p)])},
    )


def test_probabilities_and_marker_rule():
    codes = np.zeros((2, 5, 10), dtype=np.int8)
    codes[0, 2, :3] = Outcome.ORBIT_SMALL  # 30 % at one tau: seen
    codes[0, 3, :2] = Outcome.PROMENADE_SYMMETRIC  # 20 %: not above 20 %
    codes[0, 3, 2:3] = Outcome.PROMENADE_ASYMMETRIC  # family promenading: 30 %: seen as family
    codes[1] = Outcome.UNCORRELATED  # the second point: uncorrelated only
    ds = _synthetic_sweep(codes)
    p = probabilities(ds)
    assert float(p.probability.sel(outcome_class="orbit_small")[0, 2]) == pytest.approx(0.3)
    # the error is the Wilson half-width: sqrt(p (1 - p) / n + 1 / (4 n^2)) / (1 + 1 / n) at z = 1
    assert float(p.error.sel(outcome_class="orbit_small")[0, 2]) == pytest.approx(
        np.sqrt(0.3 * 0.7 / 10 + 1 / 400) / 1.1)
    # none of 10 in a class: 1 / (2 (n + 1)), not 0
    assert float(p.error.sel(outcome_class="orbit_large")[0, 2]) == pytest.approx(1 / 22)
    for name in p.data_vars:  # flag attributes mark flag variables, and these are not
        assert "flag_values" not in p[name].attrs and "flag_meanings" not in p[name].attrs
    seen = classes_seen(ds)
    assert seen["P0"]["classes"] == ["orbit_small"]
    assert seen["P0"]["families"] == ["promenading", "orbiting"]
    assert seen["P1"] == {"classes": [], "families": []}


def test_comoving_offsets_separate_the_promenading_modes():
    from hom.analysis import comoving_offsets

    t = np.linspace(0, 60, 241)
    lf = 2 * np.pi
    s = 0.2 * lf * np.sin(0.9 * t)
    sym_x = np.stack([t, t])
    sym_y = np.stack([0.3 * lf + s, -0.3 * lf - s])
    along, across = comoving_offsets(sym_x, sym_y, last=1.0)
    assert np.max(np.abs(along)) < 1e-9
    assert np.ptp(across[0]) == pytest.approx(2 * 0.2 * lf, rel=0.05)
    lead_x = np.stack([t + s, t - s])
    lead_y = np.stack([np.full_like(t, 0.3 * lf), np.full_like(t, -0.3 * lf)])
    along, across = comoving_offsets(lead_x, lead_y, last=1.0)
    assert np.ptp(along[0]) == pytest.approx(2 * 0.2 * lf, rel=0.05)
    assert np.ptp(across[0]) < 1e-9


def test_held_out_cases_are_looked_up_at_the_nearest_tau():
    from hom.calibration import held_out_table

    codes = np.zeros((1, 19, 10), dtype=np.int8)
    tau = np.linspace(0, 18 / (2 * np.pi), 19)
    k = int(np.argmin(np.abs(tau - 0.95)))
    codes[0, k, :4] = Outcome.ORBIT_SMALL
    ds = _synthetic_sweep(codes).assign_coords(point_name=("point", ["C"]))
    rows = {(r["paper_tau"], r["paper_class"]): r for r in held_out_table(ds)}
    small = rows[(0.95, "orbit_small")]
    assert small["count"] == 4 and small["appears"] and small["most_frequent"] == "uncorrelated"
    assert small["grid_tau"] == pytest.approx(tau[k])
    assert not rows[(1.99, "orbit_large")]["appears"]


def test_follow_dips_tracks_a_fading_dip_through_the_mismatch():
    from hom.distinguish import follow_dips

    tau = np.linspace(0, 18 / (2 * np.pi), 19)
    codes = np.zeros((3, 19, 20), dtype=np.int8)
    codes[0, 6, :16] = Outcome.ORBIT_SMALL  # d2/d1 = 1: a dip of depth 0.8 at tau[6]
    codes[1, 7, :8] = Outcome.ORBIT_SMALL  # 1.05: shallower, one step over
    # 1.2: gone
    import json

    ds = _synthetic_sweep(codes).assign_coords(point_name=("point", ["C d2/d1=1", "C d2/d1=1.05", "C d2/d1=1.2"]),
                                               diameter_ratio=("point", [1.0, 1.05, 1.2]),
                                               droplet_speed=(("point", "droplet"), [[1.0, 1.0]] * 3))
    ds.attrs["config_json"] = json.dumps({"launch": {"r1": 100.0}})
    rows = {r["ratio"]: r for r in follow_dips(ds, "C")}
    assert rows[1.0]["visibility"] == pytest.approx(0.8) and rows[1.0]["tau"] == pytest.approx(tau[6])
    assert rows[1.05]["found"] and rows[1.05]["tau"] == pytest.approx(tau[7]) and rows[1.05]["visibility"] == pytest.approx(0.4)
    assert not rows[1.2]["found"] and rows[1.2]["visibility"] == 0.0


def test_arrival_shift_keeps_the_arrival_times_equal():
    import json

    from hom.distinguish import arrival_shift

    ds = xr.Dataset(coords={"droplet_speed": (("point", "droplet"), [[1.0, 1.1]])})
    ds.attrs["config_json"] = json.dumps({"launch": {"r1": 100.0}})
    tau = arrival_shift(ds, 0) * 2 * np.pi  # [1/k_F]
    assert 100.0 / 1.0 == pytest.approx((100.0 - tau) / 1.1)


def test_points_are_selected_by_name_in_a_shipped_dataset():
    from hom.analysis import open_sweep

    ds = open_sweep(DATA / "paper.nc")
    p = probabilities(ds)
    assert p.sel(point="C").probability.shape == (ds.sizes["tau"], len(p.outcome_class))
    np.testing.assert_array_equal(p.sel(point="C").probability.values, p.isel(point=2).probability.values)
    assert str(ds.sel(point="D").point_name.values) == "D"


def test_submodules_are_reachable_from_import_hom():
    import subprocess
    import sys

    code = "import hom; print(hom.analysis.probabilities.__name__, hom.plots.__name__, hom.dips.__name__)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["probabilities", "hom.plots", "hom.dips"]


def test_a_flat_bottomed_dip_sits_at_the_centre_of_its_floor():
    """F's equal-droplet promenading dip: P(uncorrelated) <= 0.4 from tau -1.27 to 1.27 and 0 at
    most of those; its floor is symmetric about 0, so the dip is at tau 0."""
    from hom.analysis import dip_table, open_sweep

    ds = open_sweep(DATA / "distinguishability.nc")
    rows = [r for r in dip_table(ds.sel(point=["F d2/d1=1"]), resamples=20) if r["classes"][:1] == ["promenade_symmetric"]]
    assert len(rows) == 1
    assert rows[0]["tau"] == pytest.approx(0.0, abs=1e-9)
    assert rows[0]["tau_left"] < -1.27 < 1.27 < rows[0]["tau_right"]


def test_the_line_a_sweep_prints_runs_as_printed(tmp_path, capsys):
    import re
    import subprocess
    import sys

    from hom import sweep

    out = tmp_path / "t.nc"
    assert sweep.main(["--preset", "tiny", "--out", str(out)]) == 0
    printed = re.search(r"in Python: (.*)\)$", capsys.readouterr().out.strip()).group(1)
    assert printed.startswith("hom.analysis.probabilities(")
    run = subprocess.run([sys.executable, "-c", f"import hom; P = {printed}; print(float(P.probability.sum()))"],
                         capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    assert float(run.stdout) == 2.0  # one point, two tau: the classes of each tau add up to 1


def test_paired_shift_counts_moved_runs_against_the_reference_error():
    from hom.analysis import paired_shift

    a = np.full((1, 2, 20), Outcome.UNCORRELATED, dtype=np.int8)
    a[0, 0, :6] = Outcome.ORBIT_SMALL
    b = a.copy()
    b[0, 0, 0:3] = Outcome.UNCORRELATED  # 3 runs leave orbit_small ...
    b[0, 0, 10] = Outcome.ORBIT_SMALL  # ... 1 enters: P 0.30 -> 0.20
    b[0, 1, 5] = -1  # unclassified in one sweep: the pair does not count
    s = paired_shift(_synthetic_sweep(a), _synthetic_sweep(b), reference_realisations=30)
    cell = s.sel(outcome_class="orbit_small").isel(point=0, tau=0)
    assert float(cell.change) == pytest.approx(-0.1)
    # McNemar-type variance: (e + l - (e - l)^2 / n) / n^2 with e = 1, l = 3, n = 20
    assert float(cell.paired_error) == pytest.approx(np.sqrt(4 - 4 / 20) / 20)

    def wilson(p, m):
        return np.sqrt(p * (1 - p) / m + 1 / (4 * m * m)) / (1 + 1 / m)

    assert float(cell.bound) == pytest.approx(2 * np.hypot(wilson(0.3, 30), wilson(0.2, 30)))
    assert bool(cell.within)  # 0.1 < 2 sqrt(0.082^2 + 0.072^2)
    untouched = s.sel(outcome_class="uncorrelated").isel(point=0, tau=1)
    assert float(untouched.change) == 0.0 and float(untouched.paired_error) == 0.0
    assert s.change.dims == ("point", "tau", "outcome_class") and s.change.attrs["units"] == "1"
    tight = paired_shift(_synthetic_sweep(a), _synthetic_sweep(b), reference_realisations=3000)
    assert not bool(tight.within.sel(outcome_class="orbit_small").isel(point=0, tau=0))
