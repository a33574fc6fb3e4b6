"""Every notebook runs top to bottom on small data (its parameters cell overridden)."""

from pathlib import Path

import jupytext
import nbformat
import pytest
from nbclient import NotebookClient

import hom.sweep as sweep
from hom.config import load_preset

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.py"))


def _tiny(out: Path, **overrides) -> str:
    cfg = load_preset("tiny").with_overrides(**overrides) if overrides else load_preset("tiny")
    sweep.run_sweep(cfg, out, progress=False)
    return str(out)


@pytest.fixture(scope="module")
def small_data(tmp_path_factory):
    d = tmp_path_factory.mktemp("nbdata")
    base = load_preset("tiny").data["raw"]
    two_points = {**base, "points": [dict(base["points"][0], name="C"),
                                    {"name": "F", "d_hat": 0.19, "gamma_ratio": 0.9, "drag": 0.17}]}
    cal_points = [dict(base["points"][0], name=f"C C={c} aA=1.414 growth_rate", drag=c) for c in (0.17, 0.2)]
    from hom.config import resolve

    paths = {}
    for name, raw in {
        "paper": two_points,
        "calibration": {**base, "points": cal_points},
        "splitter": {**base, "splitter": {"enabled": True, "halfwidth": 0.5}},
        "out_of_phase": {**two_points, "launch": {**base.get("launch", {}), "phase": "out"}},
        "angles": {**base, "launch": {**base.get("launch", {}), "angle_deg": [60.0, 90.0]}},
        "distinguishability": {**base, "points": [dict(base["points"][0], name="C d2/d1=1"),
                                                  dict(base["points"][0], name="C d2/d1=1.1", diameter_mm=[0.6, 0.66])]},
        "noise": {**base, "run": {**base["run"], "noise": [0.0, 0.01]}},
        "noise_bound": {**base, "run": {**base["run"], "noise": [0.0, 0.01], "noise_start": "encounter"}},
        "parallel": {**{k: v for k, v in base.items() if k != "points"}, "experiment": "parallel",
                     "grid": {"kappa": [0.5, 1.0], "beta": [4.0]}, "tau": {"values": [0.0]}},
    }.items():
        out = d / f"{name}.nc"
        sweep.run_sweep(resolve(raw), out, progress=False)
        paths[name] = str(out)
    from hom.jitter import jitter_dataset
    from hom.plan import point_params

    cfg = resolve(base)
    jitter = jitter_dataset({"C": point_params(cfg, 0)}, eps=[0.01], r1=[8.0, 12.0, 16.0], pairs=4)
    paths["jitter"] = str(d / "jitter.nc")
    jitter.to_netcdf(paths["jitter"])
    return paths


def _params_for(name: str, data: dict) -> dict:
    return {
        "dips": {"DATASET": data["paper"]},
        "trajectories": {"DATASETS": [data["paper"], data["calibration"]], "EVERY": 1.0, "WAVE_TIME": 4.0},
        "parameter_space": {"SWEEPS": [data["paper"]], "PARALLEL": data["parallel"]},
        "beam_splitter": {"WITHOUT": data["paper"], "WITH": data["splitter"], "POINT": "C"},
        "calibration": {"DATASET": data["calibration"], "FINE": data["calibration"]},
        "distinguishability": {"DATASET": data["distinguishability"], "OUT_OF_PHASE": data["out_of_phase"],
                               "LETTERS": ["C"]},
        "noise": {"DATASET": data["noise"], "FINE": data["paper"], "BOUND": data["noise_bound"],
                  "JITTER": data["jitter"]},
        "dip_map": {"DATASET": data["paper"], "DIPS_OUT": data["paper"].replace(".nc", "_dips.csv")},
        "beyond": {"IN_PHASE": data["paper"], "OUT_OF_PHASE": data["out_of_phase"], "ANGLES": data["angles"],
                   "GIF": None},
    }[name]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs_on_small_data(path, small_data):
    nb = jupytext.read(path)
    params = _params_for(path.stem, small_data)
    idx = next(i for i, c in enumerate(nb.cells) if "parameters" in c.get("metadata", {}).get("tags", []))
    src = "\n".join(f"{k} = {v!r}" for k, v in params.items())
    nb.cells.insert(idx + 1, nbformat.v4.new_code_cell(src, metadata={"tags": ["injected-parameters"]}))
    client = NotebookClient(nb, timeout=600, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.get("outputs", []) if o.output_type == "error"]
    assert not errors


def test_every_notebook_has_a_test():
    assert {p.stem for p in NOTEBOOKS} == {"dips", "trajectories", "parameter_space", "beam_splitter", "calibration",
                                           "beyond", "distinguishability", "dip_map", "noise"}


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_is_paired_with_its_ipynb(path):
    paired = path.with_suffix(".ipynb")
    assert paired.exists(), f"run: jupytext --to ipynb {path.name}"
    a = [c.source.strip() for c in jupytext.read(path).cells]
    b = [c.source.strip() for c in nbformat.read(paired, as_version=4).cells]
    assert a == b, f"{paired.name} is out of date: jupytext --sync {path.name}"


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_kernelspec_matches_ipykernel(path):
    """JupyterLab marks a notebook modified when its kernelspec differs from the kernel's own."""
    from jupyter_client.kernelspec import KernelSpecManager

    spec = KernelSpecManager().get_kernel_spec("python3")
    for nb in (jupytext.read(path), nbformat.read(path.with_suffix(".ipynb"), as_version=4)):
        ks = nb.metadata["kernelspec"]
        assert (ks["name"], ks["display_name"]) == ("python3", spec.display_name)
