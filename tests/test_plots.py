"""Every figure function of hom.plots draws what it is given, in-process, on small data: shipped
datasets cut to a few points, or arrays made here."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from hom import plots  # noqa: E402
from hom.analysis import open_sweep  # noqa: E402

DATA = Path(__file__).resolve().parents[1] / "data"


def _drawn(fig) -> int:
    """Artists that carry data in a figure (lines, collections, images)."""
    return sum(len(ax.lines) + len(ax.collections) + len(ax.images) for ax in fig.axes)


def _saves(fig, tmp_path):
    path = tmp_path / "fig.png"
    fig.savefig(path, dpi=40)
    matplotlib.pyplot.close(fig)
    return path.stat().st_size > 1000


@pytest.fixture(scope="module")
def paper():
    return open_sweep(DATA / "paper.nc")


def test_dip_figure_draws_every_point(paper, tmp_path):
    ds = paper.isel(point=[0, 2])
    fig = plots.dip_figure(ds)
    panels = [ax for ax in fig.axes if ax.lines]
    assert len(panels) == 2 and "C" in panels[1].get_title()
    assert _saves(fig, tmp_path)


def test_angle_figure_gives_each_class_its_own_colour(tmp_path):
    ds = open_sweep(DATA / "angles.nc")
    fig = plots.angle_figure(ds)
    assert _drawn(fig) > 0
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert labels
    assert len(set(plots.CLASS_COLOUR.values())) == len(plots.CLASS_COLOUR)
    assert _saves(fig, tmp_path)


def test_phase_figure_matches_points_by_name(paper, tmp_path):
    fig = plots.phase_figure(paper.isel(point=[0, 1]), open_sweep(DATA / "out_of_phase.nc"))
    assert _drawn(fig) >= 2 and _saves(fig, tmp_path)


def test_distinguishability_figure(tmp_path):
    ds = open_sweep(DATA / "distinguishability.nc")
    fig = plots.distinguishability_figure(ds, out_of_phase=open_sweep(DATA / "out_of_phase.nc"))
    assert _drawn(fig) > 4 and _saves(fig, tmp_path)


def test_parameter_space_figure_with_markers_and_unbinding_region(paper, tmp_path):
    from hom.params import bath_curves

    curves = bath_curves(a_A=1.7, gammas=np.linspace(0.7, 0.95, 12))
    fig = plots.parameter_space_figure(curves, sweeps=[paper], parallel=open_sweep(DATA / "parallel.nc"))
    ax = fig.axes[0]
    assert len(ax.lines) >= len(curves) + 2 + paper.sizes["point"]
    assert {t.get_text() for t in ax.texts} >= {"A", "C", "F"}
    assert _saves(fig, tmp_path)


def test_calibration_figures(tmp_path):
    from hom import calibration

    ds = open_sweep(DATA / "calibration_final.nc")
    rows = calibration.score_table(ds)
    fig = plots.calibration_score_figure(rows, chosen=1.7)
    assert _drawn(fig) > 0 and _saves(fig, tmp_path)
    pairs = {rows[0]["paper_point"]: (rows[0]["index"], None)}
    fig = plots.candidate_dips_figure(ds, pairs)
    assert _drawn(fig) > 0 and _saves(fig, tmp_path)


def test_trajectory_and_wavefield_figures(tmp_path):
    t = np.linspace(0, 40, 200)
    walk = np.stack([np.cos(t) * 5, np.cos(t) * 5 + 8])
    cases = {"promenade_symmetric": (np.stack([t, t]), walk, 0.19), "uncorrelated": (np.stack([t, -t]), walk)}
    fig = plots.trajectory_figure(cases, d_hat=0.2)
    assert sum(len(ax.lines) for ax in fig.axes) >= 4 and _saves(fig, tmp_path)
    x = y = np.linspace(-20, 20, 41)
    h = np.cos(np.hypot(*np.meshgrid(x, y)))
    fig = plots.wavefield_figure(x, y, h, positions=np.array([[0.0, 0.0], [5.0, 0.0]]), title="h")
    assert fig.axes[0].collections and _saves(fig, tmp_path)
