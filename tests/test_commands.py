"""What a newcomer tries at the command line: hom --version, hom presets, hom plot, hom compare on
mismatched or unpaired datasets, a config with several mistakes or a droplet outside the model's
range, output paths checked before the work, and every tool's --help without side effects."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
HOM = [sys.executable, "-m", "hom.cli"]


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    from hom import sweep
    from hom.config import load_preset

    out = tmp_path_factory.mktemp("tiny") / "tiny.nc"
    sweep.run_sweep(load_preset("tiny"), out, progress=False)
    return out


def _hom(*args, timeout=300):
    return subprocess.run([*HOM, *args], capture_output=True, text=True, timeout=timeout, cwd=ROOT)


def test_version_and_presets():
    from hom import __version__
    from hom.config import preset_names

    res = _hom("--version")
    assert res.returncode == 0 and res.stdout.strip() == f"hom {__version__}"
    res = _hom("presets")
    assert res.returncode == 0
    lines = res.stdout.strip().splitlines()
    assert [line.split()[0] for line in lines] == preset_names()
    paper = next(line for line in lines if line.startswith("paper "))
    assert "10,260 runs to t = 250" in paper and "dip figure" in paper


def test_a_config_with_three_mistakes_names_all_three(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('seed = -1\n[[points]]\nname = "X"\ndiameter_mm = 5\ngamma_ratio = 0.88\n[run]\nrealisations = 0\n')
    res = _hom("sweep", str(bad), "--dry-run")
    assert res.returncode == 2 and "Traceback" not in res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 3 and all(line.startswith("hom sweep: error: bad.toml: ") for line in lines)
    assert any("seed" in line for line in lines) and any("run.realisations" in line for line in lines)
    # a diameter is checked on its d_hat, as d_hat is
    assert any("diameter_mm = 5.0 gives d_hat = 1.053" in line and "allowed d_hat (0, 1]" in line for line in lines)


@pytest.mark.parametrize("derived", ["d_hat", "beta"])
def test_a_bath_point_outside_the_models_range_is_rejected(derived):
    from hom.config import resolve
    from hom.errors import ConfigError

    point = {"name": "X", "gamma_ratio": 0.88, "drag": 0.17}
    point.update({"diameter_mm": 4.9} if derived == "d_hat" else {"diameter_mm": 0.6, "a_A": 99.0, "gamma_ratio": 0.999})
    with pytest.raises(ConfigError, match=rf"points\[0\] \(X\): diameter_mm = .* gives {derived} = .*out of"):
        resolve({"points": [point]})


def test_output_paths_are_checked_before_any_work(tmp_path):
    res = _hom("summary", "data/paper.nc", "--dips", "/no/such/dir/dips.csv")
    assert res.returncode == 2 and res.stdout == "" and "does not exist" in res.stderr
    res = _hom("plot", "data/paper.nc", "--out", str(tmp_path / "x.jpg"))
    assert res.returncode == 2 and res.stdout == "" and "allowed endings .png, .pdf, .svg" in res.stderr


def test_plot_draws_the_figure_that_fits(tmp_path, tiny_run):
    res = _hom("plot", str(tiny_run), "--out", str(tmp_path / "t.png"))
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "t.png").stat().st_size > 1000 and "P(class | tau)" in res.stdout


def test_compare_names_shape_and_seed_differences(tmp_path, tiny_run):
    from hom import sweep
    from hom.config import load_preset

    res = _hom("compare", "data/paper.nc", "data/splitter.nc")
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "different runs" in res.stderr
    other = tmp_path / "seed2.nc"
    sweep.run_sweep(load_preset("tiny").with_overrides(**{"": {"seed": 2}}), other, progress=False)
    res = _hom("compare", str(tiny_run), str(other))
    assert res.returncode == 0 and "warning: the seeds differ (1 and 2)" in res.stderr
    assert "outcomes differ" in res.stdout and "max |dP|/sigma" in res.stdout
    res = _hom("compare", str(tiny_run), str(tiny_run), "--json")
    import json

    assert json.loads(res.stdout)["outcomes_differ"] == 0 and res.stderr == ""


@pytest.mark.parametrize("tool", sorted(p.name for p in (ROOT / "tools").glob("*.py")))
def test_every_tool_honours_help_without_side_effects(tool):
    before = subprocess.run(["git", "status", "--porcelain"], capture_output=True, text=True, cwd=ROOT).stdout
    res = subprocess.run([sys.executable, f"tools/{tool}", "--help"], capture_output=True, text=True, timeout=120,
                         cwd=ROOT)
    assert res.returncode == 0 and res.stdout.startswith("usage:"), res.stderr
    after = subprocess.run(["git", "status", "--porcelain"], capture_output=True, text=True, cwd=ROOT).stdout
    assert after == before


def test_kernel_profile_sorts_mnemonics_into_kinds(tool_module):
    kernel_profile = tool_module("kernel_profile")
    shuffles = "shuffles, broadcasts and extracts"
    got = [kernel_profile.kind_of(m) for m in ("vmovupd", "mov", "movabs", "vmovq", "vmovddup", "vshufpd",
                                               "vbroadcastsd", "vpmovzxdq", "vfmadd231pd", "vfnmadd213pd",
                                               "vsqrtpd", "vdivpd", "kortestb", "jne")]
    assert got == ["moves"] * 4 + [shuffles] * 4 + ["arithmetic"] * 4 + ["other"] * 2


def test_far_extrapolation_is_exact_where_its_predictors_are(tool_module):
    far = tool_module("far_extrapolation")
    steps = np.arange(40.0)[:, None, None, None]
    at = np.stack([0.3 * steps[..., 0] + 1.0, -0.2 * steps[..., 0]], axis=-1) * np.ones((1, 2, 2, 1))
    jac = np.broadcast_to(np.array([[2.0, 0.5], [0.5, -1.0]]), (40, 2, 2, 2, 2))
    quadratic = {"sum": (1.0 + 0.1 * steps - 0.02 * steps ** 2) * np.ones((1, 2, 2, 2)), "jac": jac, "at": at,
                 "scale": np.ones((40, 2, 2))}
    linear_field = dict(quadratic, sum=np.einsum("stdij,stdj->stdi", jac, at))
    valid = np.array([True, False])
    # a quadratic in time: order 2 (and 4) exact, order 1 not
    assert np.abs(far.errors(quadratic, valid, 2, 2)).max() < 1e-12
    assert np.abs(far.errors(quadratic, valid, 3, 4)).max() < 1e-9
    assert far.errors(quadratic, valid, 2, 1).min() > 1e-3
    # a field linear in the position and constant in time: the Jacobian carry exact
    assert np.abs(far.errors(linear_field, valid, 2, None)).max() < 1e-12
    assert far.errors(quadratic, valid, 2, None).min() > 1e-3
    # one error per skipped step and droplet of a valid trajectory
    assert far.errors(quadratic, valid, 2, 1).size == 2 * len([s for s in range(6, 40) if s % 2])


@pytest.mark.parametrize("preset", ["angles", "noise"])
def test_dry_run_estimates_sweeps_with_an_axis(preset):
    res = _hom("sweep", "--preset", preset, "--dry-run")
    assert res.returncode == 0, res.stderr
    assert "# estimated wall time:" in res.stdout and "probe" in res.stdout


def test_dips_table_names_both_commits(tmp_path, tiny_run):
    import xarray as xr

    out = tmp_path / "dips.nc"
    res = _hom("summary", str(tiny_run), "--dips", str(out))
    assert res.returncode == 0, res.stderr
    with xr.open_dataset(tiny_run) as sweep_ds, xr.open_dataset(out) as dips:
        assert dips.attrs["source_git_commit"] == sweep_ds.attrs["git_commit"]
        assert dips.attrs["git_commit"] not in ("", "?") and dips.attrs["hom_version"]
