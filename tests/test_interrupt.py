"""Interrupts and resumes as documented: Ctrl-C with two threads keeps the chunks in flight,
the command exits 130 with one line, --resume refuses another config, and every shipped preset
loads and plans."""

import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
import xarray as xr

import hom.sweep as sweep
from hom.analysis import open_sweep
from hom.config import load_preset, preset_names
from hom.errors import ConfigError
from hom.plan import plan_chunks

ROOT = Path(__file__).resolve().parents[1]


def _without_history(ds):
    ds = ds.copy()
    ds.attrs.pop("history", None)
    return ds


def test_ctrl_c_with_two_threads_keeps_the_chunks_in_flight(tmp_path):
    cfg = load_preset("tiny").with_overrides(run={"realisations": 6})
    saved = []

    def interrupt_at_first(chunk):
        saved.append(chunk)
        if len(saved) == 1:
            raise KeyboardInterrupt

    out = tmp_path / "int.nc"
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(cfg, out, progress=False, threads=2, on_chunk_saved=interrupt_at_first)
    parts = sorted(Path(str(out) + ".parts").glob("*.npz"))
    # the chunk that was interrupted and the other thread's launch, finished and stored
    assert len(parts) >= 2 and len(saved) == len(parts) and not out.exists()
    again = []
    sweep.run_sweep(cfg, out, resume=True, progress=False, threads=2, on_chunk_saved=again.append)
    assert len(again) == len(plan_chunks(cfg)) - len(parts)
    clean = sweep.run_sweep(cfg, tmp_path / "clean.nc", progress=False, threads=1)
    xr.testing.assert_identical(_without_history(open_sweep(out)), _without_history(open_sweep(clean)))


def test_resume_with_another_config_is_refused(tmp_path):
    out = tmp_path / "r.nc"
    cfg = load_preset("tiny")
    with pytest.raises(KeyboardInterrupt):
        sweep.run_sweep(cfg, out, progress=False, threads=1,
                        on_chunk_saved=lambda c: (_ for _ in ()).throw(KeyboardInterrupt))
    with pytest.raises(ConfigError, match="different config"):
        sweep.run_sweep(cfg.with_overrides(**{"": {"seed": 7}}), out, resume=True, progress=False)
    assert Path(str(out) + ".parts").exists()  # nothing already computed is lost


def test_sigint_exits_130_with_one_line(tmp_path):
    cfg = tmp_path / "slow.toml"
    cfg.write_text((ROOT / "data/presets/tiny.toml").read_text()
                   .replace("realisations = 2", "realisations = 60").replace("t_end = 12.0", "t_end = 40.0")
                   # one chunk per launch, so the first stored part leaves over a hundred launches to interrupt
                   .replace("dt = 0.0625", "dt = 0.0625\nlaunch_trajectories = 1"))
    out = tmp_path / "s.nc"
    # A job started in the background (cmd &) inherits SIGINT ignored, and Python then installs no
    # KeyboardInterrupt handler: the child gets the default disposition, as at a terminal.
    proc = subprocess.Popen([sys.executable, "-m", "hom.sweep", str(cfg), "--out", str(out), "--quiet"], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    parts = Path(str(out) + ".parts")
    deadline = time.time() + 120
    while time.time() < deadline and not any(parts.glob("*.npz")) and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert lines[-1].endswith("interrupted; finished chunks are kept, rerun with --resume to finish")
    assert "Traceback" not in err and any(parts.glob("*.npz")) and not out.exists()


@pytest.mark.parametrize("name", preset_names())
def test_every_shipped_preset_loads_and_plans(name):
    cfg = load_preset(name)
    chunks = plan_chunks(cfg)
    assert chunks and sum(c.size for c in chunks) == (
        len(cfg.points) * max(1, len(cfg.angles or [])) * max(1, len(cfg.noises or [])) * len(cfg.taus)
        * cfg.section("run")["realisations"])
