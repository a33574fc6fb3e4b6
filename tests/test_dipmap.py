"""hom.dipmap on a shipped dataset: the table counts each point's dips and keeps the most
visible one, and both figures draw every point with A-F marked."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from hom import dipmap  # noqa: E402
from hom.analysis import dip_table, open_sweep  # noqa: E402

DATA = Path(__file__).resolve().parents[1] / "data"


def test_map_table_counts_dips_and_keeps_the_most_visible():
    ds = open_sweep(DATA / "paper.nc")
    rows = dip_table(ds, resamples=10)
    table = dipmap.map_table(ds, rows)
    for name in table.point.values:
        mine = [r for r in rows if r["point"] == name and r["depth"] > 0]
        assert int(table.n_dips.sel(point=name)) == len(mine)
        best = max(mine, key=lambda r: r["visibility"])
        assert float(table.deepest_visibility.sel(point=name)) == best["visibility"]
        code = int(table.deepest_family.sel(point=name))
        assert dipmap.FAMILY_CODES[code] == dipmap.family_of(best["classes"])
    assert dipmap.family_of(["orbit_large"]) == "orbiting" and dipmap.family_of([]) == "other"
    numbers = dipmap.where_dips_live(table)
    assert sum(v["points"] for v in numbers.values()) == ds.sizes["point"]


def test_dip_map_figures_mark_the_paper_points():
    ds = open_sweep(DATA / "paper.nc")
    table = dipmap.map_table(ds, dip_table(ds, resamples=0))
    for axes in ("bath", "beta_kappa"):
        fig = dipmap.dip_map_figure(table, axes=axes)
        letters = {t.get_text() for ax in fig.axes for t in ax.texts}
        assert letters == set(dipmap.PAPER_LETTERS)
        drawn = sum(len(c.get_offsets()) for ax in fig.axes for c in ax.collections)
        assert drawn >= 3 * ds.sizes["point"]
        matplotlib.pyplot.close(fig)
    assert np.all(table.deepest_visibility.values <= 1.0)
