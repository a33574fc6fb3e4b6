"""hom.distinguish on the shipped distinguishability sweep: the two shift rules against their
closed forms, and the dips they are compared with."""

import json
from pathlib import Path

import numpy as np
import pytest

from hom.analysis import open_sweep
from hom.cf import LAMBDA_F
from hom.distinguish import arrival_offset, arrival_shift, mismatch_points, shift_rules

DATA = Path(__file__).resolve().parents[1] / "data"


@pytest.fixture(scope="module")
def ds():
    return open_sweep(DATA / "distinguishability.nc")


def test_arrival_offset_keeps_the_equal_pairs_delay(ds):
    r1 = json.loads(ds.attrs["config_json"])["launch"]["r1"] / LAMBDA_F
    for ratio, k in mismatch_points(ds, "C"):
        v1, v2 = ds.droplet_speed.values[k]
        tau = arrival_offset(ds, k, 0.95)
        # droplet 1 needs r1 / V1, droplet 2 (r1 - tau) / V2: the delay is the equal pair's 0.95 / V1
        assert r1 / v1 - (r1 - tau) / v2 == pytest.approx(0.95 / v1, rel=1e-12)
        assert arrival_shift(ds, k) == pytest.approx(r1 * (1 - v2 / v1), rel=1e-12)
        if ratio == 1.0:
            assert tau == pytest.approx(0.95)


def test_shift_rules_compare_each_found_dip_with_both_predictions(ds):
    rows = shift_rules(ds, "C")
    assert rows and sorted({round(r["ratio"], 9) for r in rows}) == [1.01, 1.02, 1.05, 1.1, 1.2]
    for r in rows:
        if r["closer"] is None:
            assert np.isnan(r["tau"])
            continue
        nearer = "arrival" if abs(r["tau"] - r["arrival"]) < abs(r["tau"] - r["additive"]) else "additive"
        assert r["closer"] == nearer and r["depth"] > 0
        assert min(abs(r["tau"] - r["arrival"]), abs(r["tau"] - r["additive"])) <= 1.0
