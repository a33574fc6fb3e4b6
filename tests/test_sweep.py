import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import hom.sweep as sweep
from hom.analysis import open_sweep, probabilities
from hom.config import load_preset
from hom.errors import DatasetError

ROOT = Path(__file__).resolve().parents[1]


def _cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "hom.sweep", *args], capture_output=True, text=True,
                          timeout=timeout, cwd=ROOT)


def _same_data(a: xr.Dataset, b: xr.Dataset):
    a = a.copy()
    b = b.copy()
    for ds in (a, b):
        ds.attrs.pop("history", None)
    xr.testing.assert_identical(a, b)


def _stop_after(n_saved: int):
    """A run_sweep hook that raises KeyboardInterrupt, as a Ctrl-C would, once n_saved chunks are stored."""
    saved = []

    def hook(chunk):
        saved.append(chunk)
        if len(saved) == n_saved:
            raise KeyboardInterrupt

    return hook


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("tiny") / "tiny.nc"
    cfg = load_preset("tiny")
    sweep.run_sweep(cfg, out, progress=False)
    return out


def test_tiny_dataset_layout(tiny_run):
    ds = open_sweep(tiny_run)
    assert ds.outcome.dims == ("point", "tau", "realisation")
    assert ds.x_final.dims == ("point", "tau", "realisation", "droplet")
    for name in list(ds.data_vars) + list(ds.coords):
        assert "long_name" in ds[name].attrs, name
        assert ds[name].dtype.kind in "OUS" or "units" in ds[name].attrs, name
    for key in ("Conventions", "title", "source", "history", "references", "hom_version", "warp_version",
                "git_commit", "config_json"):
        assert key in ds.attrs, key
    for coord in ("d_hat", "gamma_ratio", "drag", "kappa", "beta", "alpha_hat", "memory", "speed"):
        assert coord in ds.coords
    assert ds.tau.attrs["units"] == "1" and ds.tau.attrs["model_unit"] == "lambda_F"
    assert ds.outcome.attrs["flag_meanings"].split()[0] == "uncorrelated"
    cfg = json.loads(ds.attrs["config_json"])
    assert cfg["run"]["realisations"] == 2
    enc = xr.open_dataset(tiny_run, engine="netcdf4").outcome.encoding
    assert enc.get("zlib") or enc.get("compression") == "zlib"


def test_probabilities_sum_to_one(tiny_run):
    p = probabilities(open_sweep(tiny_run))
    np.testing.assert_allclose(p.probability.sum("outcome_class"), 1.0)
    assert set(p.data_vars) >= {"probability", "error", "wilson_low", "wilson_high", "count"}
    assert np.all(p.wilson_low <= p.probability + 1e-12) and np.all(p.probability <= p.wilson_high + 1e-12)


def test_same_result_with_a_two_worker_local_cluster(tiny_run, tmp_path):
    out = tmp_path / "dask.nc"
    sweep.run_sweep(load_preset("tiny"), out, workers=2, progress=False)
    _same_data(open_sweep(tiny_run), open_sweep(out))


def test_same_result_for_any_thread_count_and_chunking(tiny_run, tmp_path):
    cfg = load_preset("tiny").with_overrides(output={"chunk_size": 2})
    out = tmp_path / "chunks.nc"
    sweep.run_sweep(cfg, out, progress=False, threads=1)
    a, b = open_sweep(tiny_run), open_sweep(out)
    for name in ("outcome", "x_final", "vy_final", "mean_separation"):
        assert np.array_equal(a[name].values, b[name].values, equal_nan=True)


def test_interrupt_then_resume_equals_uninterrupted(tiny_run, tmp_path):
    out = tmp_path / "resume.nc"
    one_chunk_launches = load_preset("tiny").with_overrides(run={"launch_trajectories": 1})
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(one_chunk_launches, out, progress=False, threads=1, on_chunk_saved=_stop_after(2))
    parts = Path(str(out) + ".parts")
    assert len(list(parts.glob("*.npz"))) == 2 and not out.exists()
    with pytest.raises(sweep.ConfigError, match="--resume"):
        sweep.run_sweep(one_chunk_launches, out, progress=False)
    computed = []
    sweep.run_sweep(one_chunk_launches, out, resume=True, progress=False, on_chunk_saved=computed.append)
    assert len(computed) == 2  # only the missing chunks
    assert not parts.exists()
    clean = sweep.run_sweep(one_chunk_launches, tmp_path / "clean.nc", progress=False)
    _same_data(open_sweep(clean), open_sweep(out))


def test_sigkill_then_resume(tmp_path):
    """A process killed (SIGKILL, no clean-up) right after its third stored chunk keeps exactly
    those three; --resume then gives the uninterrupted dataset."""
    cfg = tmp_path / "slow.toml"
    text = (ROOT / "data/presets/tiny.toml").read_text().replace("realisations = 2", "realisations = 12")
    cfg.write_text(text)
    out = tmp_path / "killed.nc"
    script = (
        "import os, signal\n"
        "from hom.config import load\nfrom hom.runner import run_sweep\n"
        "saved = []\n"
        "def hook(chunk):\n"
        "    saved.append(chunk)\n"
        "    if len(saved) == 3:\n"
        "        os.kill(os.getpid(), signal.SIGKILL)\n"
        f"run_sweep(load({str(cfg)!r}), {str(out)!r}, progress=False, threads=1, on_chunk_saved=hook)\n")
    proc = subprocess.run([sys.executable, "-c", script], cwd=ROOT, capture_output=True, timeout=300)
    assert proc.returncode == -signal.SIGKILL, proc.stderr
    parts = Path(str(out) + ".parts")
    assert len(list(parts.glob("*.npz"))) == 3 and not out.exists()
    res = _cli(str(cfg), "--out", str(out), "--resume", "--quiet")
    assert res.returncode == 0, res.stderr
    clean = tmp_path / "clean.nc"
    assert _cli(str(cfg), "--out", str(clean), "--quiet").returncode == 0
    _same_data(open_sweep(clean), open_sweep(out))


def test_cli_preset_and_dry_run():
    res = _cli("--preset", "tiny", "--dry-run")
    assert res.returncode == 0
    assert '"realisations": 2' in res.stdout and "4 trajectories" in res.stdout


def test_cli_writes_file_and_seed_changes_jitter(tmp_path):
    a, b = tmp_path / "a.nc", tmp_path / "b.nc"
    assert _cli("--preset", "tiny", "--out", str(a), "--quiet").returncode == 0
    assert _cli("--preset", "tiny", "--out", str(b), "--quiet", "--seed", "7", "--save-trajectories").returncode == 0
    da, db = open_sweep(a), open_sweep(b)
    assert not np.array_equal(da.x_final.values, db.x_final.values)
    assert db.x.dims == ("point", "tau", "realisation", "droplet", "time")
    assert json.loads(db.attrs["config_json"])["seed"] == 7


BAD_TOML = {
    "unknown_key": ('[[points]]\nd_hat = 0.13\ngamma_ratio = 0.88\n[run]\nbogus = 1\n', "unknown key 'run.bogus'"),
    "wrong_type": ('[[points]]\nd_hat = 0.13\ngamma_ratio = 0.88\n[run]\nrealisations = "many"\n', "run.realisations must be an integer"),
    "out_of_range": ('[[points]]\nd_hat = 0.13\ngamma_ratio = 1.5\n', "gamma_ratio = 1.5 is out of range"),
    "not_walking": ('[[points]]\nkappa = 1.0\nbeta = 1.5\n', "does not give a walker"),
    "not_toml": ("this is = = not toml", "is not valid TOML"),
    "no_points": ("seed = 3\n", "at least one [[points]]"),
    "negative_dt": ('[[points]]\nd_hat = 0.13\ngamma_ratio = 0.88\n[run]\ndt = -0.1\n', "run.dt = -0.1 is out of range"),
    "window_too_coarse": ('[[points]]\nd_hat = 0.13\ngamma_ratio = 0.88\n[run]\ndt = 0.5\nt_end = 20.0\n'
                          '[classify]\nwindow = 2.0\n', "classify.window = 2 sampled every classify.sample_every = 0.25 "
                          "at run.dt = 0.5 gives 5 samples; allowed >= 8"),
    "repeated_tau": ('[[points]]\nd_hat = 0.13\ngamma_ratio = 0.88\n[tau]\nvalues = [0.5, 1.0, 0.5]\n',
                     "tau: 0.5 lambda_F is given twice; allowed: distinct values"),
    "repeated_angle": ('[[points]]\nd_hat = 0.13\ngamma_ratio = 0.88\n[launch]\nangle_deg = [60, 90, 60.0]\n',
                       "launch.angle_deg: 60 degree is given twice"),
    "trajectory_every": ('[[points]]\nd_hat = 0.13\ngamma_ratio = 0.88\n[output]\nsave_trajectories = true\n'
                         'trajectory_every = 0.1\n', "output.trajectory_every = 0.1 is not allowed; allowed: a positive "
                         "multiple of run.dt = 0.125"),
}


@pytest.mark.parametrize("case", sorted(BAD_TOML))
def test_bad_config_one_line_exit_2(case, tmp_path):
    text, message = BAD_TOML[case]
    path = tmp_path / f"{case}.toml"
    path.write_text(text)
    res = _cli(str(path), "--out", str(tmp_path / "x.nc"))
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.stderr, res.stderr
    assert message in lines[0]


@pytest.mark.parametrize(
    "args, message",
    [
        (["--preset", "nope"], "unknown preset 'nope'"),
        (["/nonexistent/config.toml"], "not found"),
        (["--preset", "tiny", "--workers", "0"], "--workers"),
        (["--preset", "tiny", "--workers", "-2"], "--workers"),
        (["--preset", "tiny", "--seed", "abc"], "--seed"),
        ([], "give a CONFIG.toml or --preset"),
    ],
)
def test_bad_cli_one_line_exit_2(args, message, tmp_path):
    res = _cli(*args, "--out", str(tmp_path / "x.nc"))
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in res.stderr, res.stderr
    assert message in lines[0]


def test_unreadable_config(tmp_path):
    path = tmp_path / "binary.toml"
    path.write_bytes(b"\xff\xfe\x00bad")
    res = _cli(str(path))
    assert res.returncode == 2 and "cannot be read" in res.stderr


def test_open_sweep_rejects_foreign_and_corrupt_files(tmp_path, tiny_run):
    foreign = tmp_path / "foreign.nc"
    xr.Dataset({"a": ("x", np.arange(3))}).to_netcdf(foreign, engine="netcdf4")
    with pytest.raises(DatasetError, match="not a hom sweep"):
        open_sweep(foreign)
    corrupt = tmp_path / "corrupt.nc"
    corrupt.write_bytes(Path(tiny_run).read_bytes()[:200])
    with pytest.raises(DatasetError, match="not a readable netCDF"):
        open_sweep(corrupt)
    with pytest.raises(DatasetError, match="no such file"):
        open_sweep(tmp_path / "missing.nc")


def test_diverging_chunk_is_marked_not_fatal(tmp_path, monkeypatch):
    # one realisation launched absurdly fast diverges; the other finishes normally
    from hom import plan

    real = plan.hom_launch

    def fast_first(*a, **k):
        pos, vel = real(*a, **k)
        if k["realisations"][0] == 0:
            vel = vel.copy()
            vel[0] *= 500.0
        return pos, vel

    monkeypatch.setattr(plan, "hom_launch", fast_first)
    out = tmp_path / "div.nc"
    sweep.run_sweep(load_preset("tiny"), out, progress=False)
    ds = open_sweep(out)
    assert ds.status.values[0, :, 0].tolist() == [1, 1]
    assert ds.status.values[0, :, 1].tolist() == [0, 0]
    assert np.all(ds.outcome.values[0, :, 0] == 7)


def test_same_result_via_scheduler_address(tiny_run, tmp_path):
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster:
        out = tmp_path / "sched.nc"
        sweep.run_sweep(load_preset("tiny"), out, scheduler=cluster.scheduler_address, progress=False)
    _same_data(open_sweep(tiny_run), open_sweep(out))


def test_paper_presets_have_beta_at_least_3():
    from hom.config import preset_names

    for name in preset_names():
        if name == "paper" or name.startswith("point_"):
            for p in load_preset(name).points:
                assert p["beta"] >= 3.0, (name, p["name"], p["beta"])
    assert len(load_preset("paper").points) == 6


def test_classifier_on_bound_states_found_by_the_engine():
    """Point C: the classes at these two tau were produced by the code itself (data/paper.nc,
    commit 3191c61: small orbits near tau = 0.95 lambda_F, large orbits near 2.2); what is
    checked against independent numbers is their size, the paper's d ~ 0.8 and 1.8 lambda_F.
    The tolerance, 0.1 lambda_F: the paper gives both to two figures (+-0.05), and an orbit's
    mean separation over the classifier's window moves by a few per cent with its radial
    oscillation."""
    from hom.classify import Outcome

    cfg = load_preset("quick").with_overrides(tau={"values": [0.9549, 2.2282]}, run={"realisations": 3},
                                              output={"chunk_size": 3})
    large = sweep.run_chunk(cfg.to_json(), sweep.Chunk(0, 1, 0, 3))
    assert set(large["outcome"].tolist()) == {Outcome.ORBIT_LARGE}
    assert np.all(large["settled"])
    np.testing.assert_allclose(large["mean_separation"] / (2 * np.pi), 1.8, atol=0.1)
    small = sweep.run_chunk(cfg.to_json(), sweep.Chunk(0, 0, 0, 3))
    orbits = small["outcome"] == Outcome.ORBIT_SMALL
    assert orbits.any()
    np.testing.assert_allclose(small["mean_separation"][orbits] / (2 * np.pi), 0.8, atol=0.1)


PAPER_DISTANCES = {  # the paper's bound-state distances [lambda_F] (its section on trajectories)
    "orbit_small": (0.8,), "orbit_large": (1.8,), "chase_circular": (1.3, 2.0), "chase_straight": (3.0, 4.0),
    "promenade_symmetric": None, "promenade_asymmetric": None,
}


@pytest.mark.parametrize("label", list(PAPER_DISTANCES))
def test_shipped_paper_dataset_reruns_and_has_the_papers_distances(label):
    """A settled case of each bound class in data/paper.nc, rerun from the shipped paper preset,
    gets the stored class again (the dataset matches the code and the preset), at the paper's
    distance (an independent number)."""
    import json

    from hom.analysis import representatives
    from hom.classify import Outcome

    ds = open_sweep(ROOT / "data" / "paper.nc")
    cfg = load_preset("paper")
    assert json.loads(ds.attrs["config_json"])["raw"] == cfg.data["raw"], "data/paper.nc is stale: regenerate it"
    cases = representatives(ds)
    if label not in cases:
        pytest.skip(f"no {label} in data/paper.nc")
    point, tau, realisation = cases[label]
    r = sweep.run_chunk(cfg.to_json(), sweep.Chunk(point, tau, realisation, realisation + 1))
    assert Outcome(r["outcome"][0]).label == label
    # a settled bound state is an attractor: its mean separation agrees to far better than this
    # on any CPU, while its last bits need not (another vector width reorders the sums)
    assert r["mean_separation"][0] == pytest.approx(float(ds.mean_separation[point, tau, realisation]), rel=1e-4)
    d = r["mean_separation"][0] / (2 * np.pi)
    if PAPER_DISTANCES[label]:
        assert min(abs(d - p) for p in PAPER_DISTANCES[label]) < 0.25, d
    else:
        assert 0.3 < d < 1.5  # side by side, within a wavelength or so


def test_every_units_attribute_parses_as_udunits(tiny_run):
    """cf-xarray's UDUNITS registry (pint) reads every units attribute of a fresh dataset."""
    import pint
    from cf_xarray.units import units as udunits

    ds = open_sweep(tiny_run)
    for name in list(ds.data_vars) + list(ds.coords):
        if "units" in ds[name].attrs:
            udunits.parse_units(ds[name].attrs["units"])  # raises on a non-UDUNITS string
    with pytest.raises(pint.errors.UndefinedUnitError):
        udunits.parse_units("1/k_F")  # the check can fail: the old model-unit strings do not parse


def test_truncated_part_is_recomputed_on_resume(tiny_run, tmp_path, capsys):
    out = tmp_path / "heal.nc"
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(load_preset("tiny").with_overrides(run={"launch_trajectories": 1}), out, progress=False,
                        threads=1, on_chunk_saved=_stop_after(3))
    parts = sorted(Path(str(out) + ".parts").glob("*.npz"))
    assert len(parts) == 3
    data = parts[1].read_bytes()
    parts[1].write_bytes(data[: len(data) // 2])  # a part cut short, as by a full disk
    one_chunk_launches = load_preset("tiny").with_overrides(run={"launch_trajectories": 1})
    sweep.run_sweep(one_chunk_launches, out, resume=True, progress=False)
    err = capsys.readouterr().err
    assert f"part {parts[1].name} is damaged; recomputing it" in err
    _same_data(open_sweep(sweep.run_sweep(one_chunk_launches, tmp_path / "clean.nc", progress=False)),
               open_sweep(out))


def test_second_writer_is_refused_and_a_stale_lock_taken_over(tmp_path):
    out = tmp_path / "locked.nc"
    from hom.store import OutputLock

    lock = OutputLock(out)
    lock.acquire()
    try:
        res = _cli("--preset", "tiny", "--out", str(out), "--resume", "--quiet")
        assert res.returncode == 2
        assert res.stderr.strip().count("\n") == 0
        assert f"another hom.sweep (pid {os.getpid()}) is writing it" in res.stderr
    finally:
        lock.release()
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    Path(str(out) + ".lock").write_text(dead.stdout)  # left by a process that has exited
    res = _cli("--preset", "tiny", "--out", str(out), "--quiet")
    assert res.returncode == 0, res.stderr
    assert out.exists() and not Path(str(out) + ".lock").exists()


def test_cpu_run_prints_no_cuda_warning_and_shows_its_result(tmp_path):
    res = _cli("--preset", "tiny", "--out", str(tmp_path / "t.nc"))
    assert res.returncode == 0, res.stderr
    assert "CUDA warning" not in res.stderr and "CUDA warning" not in res.stdout
    assert "running on the CPU" in res.stderr
    assert "point C" in res.stdout and "tau/lambda_F" in res.stdout and "dip" in res.stdout


def test_summary_module_prints_the_table_and_rejects_a_foreign_file(tiny_run, tmp_path):
    res = subprocess.run([sys.executable, "-m", "hom.summary", str(tiny_run)], capture_output=True, text=True,
                         cwd=ROOT, timeout=120)
    assert res.returncode == 0, res.stderr
    assert "tau/lambda_F" in res.stdout and "point C" in res.stdout
    bad = tmp_path / "bad.nc"
    bad.write_text("not netcdf")
    res = subprocess.run([sys.executable, "-m", "hom.summary", str(bad)], capture_output=True, text=True,
                         cwd=ROOT, timeout=120)
    assert res.returncode == 2 and "Traceback" not in res.stderr and res.stderr.count("\n") == 1


def test_angle_axis_and_phase(tmp_path):
    from hom.analysis import dip_table
    from hom.summary import summary_text

    cfg = load_preset("tiny").with_overrides(launch={"angle_deg": [60, 90], "phase": "out"})
    assert cfg.angles == [60.0, 90.0]
    out = tmp_path / "angles.nc"
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(cfg, out, progress=False, threads=1, on_chunk_saved=_stop_after(4))
    sweep.run_sweep(cfg, out, resume=True, progress=False)
    ds = open_sweep(out)
    assert ds.outcome.dims == ("point", "angle", "tau", "realisation")
    assert ds.angle.values.tolist() == [60.0, 90.0] and ds.angle.attrs["units"] == "degree"
    assert ds.attrs["phase"] == "out"
    # the 90-degree slice is the single-angle run with the same seed
    single = open_sweep(sweep.run_sweep(load_preset("tiny").with_overrides(launch={"phase": "out"}),
                                        tmp_path / "single.nc", progress=False))
    np.testing.assert_array_equal(ds.outcome.isel(angle=1).values, single.outcome.values)
    np.testing.assert_array_equal(ds.x_final.isel(angle=1).values, single.x_final.values)
    assert not np.array_equal(ds.x_final.isel(angle=0).values, single.x_final.values)
    prob = probabilities(ds)
    assert prob.probability.dims == ("point", "angle", "tau", "outcome_class")
    np.testing.assert_allclose(prob.probability.sum("outcome_class"), 1.0)
    rows = dip_table(ds)
    assert {r["angle"] for r in rows} == {60.0, 90.0}
    from hom.rerun import resimulate
    from hom.errors import ParameterError

    with pytest.raises(ParameterError, match="angle axis"):  # an angle axis needs the angle's index
        resimulate(ds, 0, 1, 0)
    x, _, _ = resimulate(ds, 0, 1, 0, angle=1, every=12.0)
    np.testing.assert_allclose(x[:, -1], single.x_final.values[0, 1, 0], atol=1e-12)
    assert "angle 60 degrees" in summary_text(ds)
    inphase = open_sweep(sweep.run_sweep(load_preset("tiny"), tmp_path / "in.nc", progress=False))
    assert inphase.attrs["phase"] == "in"
    assert not np.array_equal(inphase.x_final.values, single.x_final.values)


def test_angle_axis_on_a_local_cluster(tmp_path):
    cfg = load_preset("tiny").with_overrides(launch={"angle_deg": [75, 90]})
    a = sweep.run_sweep(cfg, tmp_path / "emb.nc", progress=False)
    b = sweep.run_sweep(cfg, tmp_path / "dask.nc", progress=False, workers=2)
    _same_data(open_sweep(a), open_sweep(b))


@pytest.mark.parametrize("what", ["full_disk", "vanished_folder"])
def test_storage_failure_is_one_line_and_keeps_finished_parts(tmp_path, monkeypatch, capsys, what):
    """A disk that fills up, or an output folder removed, mid-sweep: one line naming the path and
    what to do, exit status 2, the parts finished before it kept; --resume then completes it."""
    import errno

    from hom import store

    out = tmp_path / "full.nc"
    real = np.savez
    calls = []

    def failing(fh, **arrays):
        calls.append(1)
        if len(calls) == 3:
            if what == "vanished_folder":
                import shutil

                shutil.rmtree(str(out) + ".parts")
            raise OSError(errno.ENOSPC if what == "full_disk" else errno.ENOENT,
                          "No space left on device" if what == "full_disk" else "No such file or directory")
        return real(fh, **arrays)

    monkeypatch.setattr(store.np, "savez", failing)
    rc = sweep.main(["--preset", "tiny", "--out", str(out), "--quiet", "--threads", "1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert rc == 2 and len(err) == 1 and "Traceback" not in err[0]
    assert str(out) + ".parts" in err[0] and "--resume" in err[0], err
    parts = Path(str(out) + ".parts")
    if what == "full_disk":
        assert len(list(parts.glob("*.npz"))) == 2
        monkeypatch.setattr(store.np, "savez", real)
        assert sweep.main(["--preset", "tiny", "--out", str(out), "--quiet", "--resume"]) == 0
        assert open_sweep(out).outcome.shape == (1, 2, 2)


def test_batched_launches_equal_chunk_by_chunk(tmp_path):
    """Chunks of one point batched into one launch (as on a GPU) give the same dataset as one
    launch per chunk."""
    from hom.runner import launch_groups
    from hom.plan import plan_chunks

    batched_cfg = load_preset("tiny").with_overrides(run={"launch_trajectories": 1000})
    single_cfg = load_preset("tiny").with_overrides(run={"launch_trajectories": 1})
    groups = launch_groups(batched_cfg, plan_chunks(batched_cfg))
    assert len(groups) == 1 and len(groups[0]) == 4
    assert [len(g) for g in launch_groups(single_cfg, plan_chunks(single_cfg))] == [1, 1, 1, 1]
    batched = open_sweep(sweep.run_sweep(batched_cfg, tmp_path / "batched.nc", progress=False, threads=1))
    single = open_sweep(sweep.run_sweep(single_cfg, tmp_path / "single.nc", progress=False, threads=1))
    for name in single.data_vars:
        np.testing.assert_array_equal(batched[name].values, single[name].values)


def test_threaded_launches_end_one_chunk_each():
    """With two threads the last two launches are split into their chunks; every chunk stays in
    one launch, in order."""
    from hom.plan import plan_chunks
    from hom.runner import launch_groups

    cfg = load_preset("tiny").with_overrides(output={"chunk_size": 1}, run={"launch_trajectories": 2})
    chunks = plan_chunks(cfg)
    one, two = launch_groups(cfg, chunks), launch_groups(cfg, chunks, threads=2)
    assert [len(g) for g in one] == [2, 2] and [len(g) for g in two] == [2, 2]  # 2 launches: nothing to split
    cfg = cfg.with_overrides(run={"launch_trajectories": 1, "realisations": 3})
    chunks = plan_chunks(cfg)
    assert [len(g) for g in launch_groups(cfg, chunks, threads=2)] == [1] * len(chunks)
    cfg = load_preset("tiny").with_overrides(output={"chunk_size": 1}, run={"realisations": 4})
    chunks = plan_chunks(cfg)  # 8 chunks of one run, up to 96 runs per launch: one launch
    assert [len(g) for g in launch_groups(cfg, chunks, threads=2)] == [8]
    three = launch_groups(cfg.with_overrides(run={"launch_trajectories": 2}), chunks, threads=2)
    assert [len(g) for g in three] == [2, 2, 1, 1, 1, 1]
    assert [c for g in three for c in g] == chunks


def test_a_sweep_starts_without_the_dataset_stack():
    """`hom sweep` and `python -m hom.sweep` import no xarray before stepping: the writer's
    imports run on a spare thread beside the kernels (hom.store.load_writer)."""
    code = ("import sys, hom.sweep, hom.cli; "
            "print(sorted(m for m in ('xarray', 'netCDF4', 'pandas', 'dask', 'matplotlib') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_the_command_line_exits_with_its_status_and_all_its_output(tiny_run):
    """`python -m hom` leaves without the interpreter's teardown: the exit status and every line
    written to stdout and stderr still arrive."""
    ok = subprocess.run([sys.executable, "-m", "hom", "summary", str(tiny_run)], capture_output=True, text=True)
    assert ok.returncode == 0 and "tau/lambda_F" in ok.stdout and ok.stdout.endswith("\n")
    bad = subprocess.run([sys.executable, "-m", "hom", "summary", str(tiny_run) + ".missing"], capture_output=True,
                         text=True)
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "no such file" in bad.stderr


def test_hom_command_subcommands(tiny_run, capsys):
    from hom import cli

    assert cli.main(["summary", str(tiny_run)]) == 0
    assert "tau/lambda_F" in capsys.readouterr().out
    assert cli.main(["compare", str(tiny_run), str(tiny_run), "--strict"]) == 0
    assert "0 of 4 outcomes differ" in capsys.readouterr().out
    assert cli.main(["compare", str(tiny_run), str(tiny_run), "--json"]) == 0
    assert '"outcomes_differ": 0' in capsys.readouterr().out
    assert cli.main(["explain", str(tiny_run)]) == 0
    assert "unresolved of 4 runs" in capsys.readouterr().out
    assert cli.main(["summary", str(tiny_run) + ".missing"]) == 2
    assert capsys.readouterr().err.count("\n") == 1
    with pytest.raises(SystemExit) as exit_:
        cli.main(["sweep", "--help"])
    assert exit_.value.code == 0 and "(default:" in capsys.readouterr().out


def test_explain_uses_the_unequal_rules_for_unequal_points(tmp_path):
    from hom.rerun import explain_report

    raw = load_preset("tiny").data["raw"]
    raw = {**raw, "points": [dict(raw["points"][0], name="C d2/d1=1.1", diameter_mm=[0.6, 0.66])]}
    from hom.config import resolve

    ds = open_sweep(sweep.run_sweep(resolve(raw), tmp_path / "uneq.nc", progress=False))
    report = explain_report(ds)
    assert report["runs"] == 4 and len(report["unresolved"]) == int((ds.outcome.values == 7).sum())


def test_commit_is_dirty_only_when_files_the_results_depend_on_change(tmp_path):
    """A notebook autosaved (or the docs edited) leaves the recorded commit clean; a change under
    hom/ makes it +dirty. In a scratch clone, so this checkout is never touched."""
    import subprocess

    root = Path(__file__).resolve().parents[1]
    clone = tmp_path / "clone"
    subprocess.run(["git", "clone", "-q", "--depth", "1", f"file://{root}", str(clone)], check=True, timeout=120)
    script = ("import importlib.util, sys; spec = importlib.util.spec_from_file_location('s', sys.argv[1]); "
              "m = importlib.util.module_from_spec(spec); spec.loader.exec_module(m); print(m.git_commit())")

    def commit():  # the clone's own store.py reads the clone's tree
        return subprocess.run([sys.executable, "-c", script, str(clone / "hom" / "store.py")], capture_output=True,
                              text=True, timeout=60, cwd=clone).stdout.strip()

    clean = commit()
    assert clean and not clean.endswith("+dirty")
    notebook = next((clone / "notebooks").glob("*.ipynb"))
    notebook.write_text(notebook.read_text() + "\n")
    (clone / "docs" / "index.md").write_text("edited\n")
    assert commit() == clean
    (clone / "hom" / "cf.py").write_text((clone / "hom" / "cf.py").read_text() + "\n# edited\n")
    assert commit() == clean + "+dirty"
