import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import hom.sweep as sweep
from hom.analysis import open_sweep
from hom.config import load_preset

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def tiny_nc(tmp_path_factory):
    out = tmp_path_factory.mktemp("anim") / "tiny.nc"
    sweep.run_sweep(load_preset("tiny"), out, progress=False)
    return out


def test_frames_follow_the_rerun_of_the_sweep(tiny_nc):
    from hom.rerun import find_run, record_frames

    ds = open_sweep(tiny_nc)
    run = find_run(ds, point="C", tau=0.98, realisation=1)
    assert run == (0, 1, 1, -1)
    frames = record_frames(ds, *run[:3], every=2.0, grid=16)
    assert frames.times.tolist() == [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0]
    assert frames.h.shape == (7, 16, 16)
    # the last frame is where the sweep's run ended (the same launch, numerics and seed)
    np.testing.assert_allclose(frames.positions[-1, :, 0], ds.x_final.values[0, 1, 1], atol=1e-12)
    np.testing.assert_allclose(frames.positions[-1, :, 1], ds.y_final.values[0, 1, 1], atol=1e-12)
    # the view holds both droplets
    for k in range(len(frames.times)):
        for j in range(2):
            assert frames.x[k, 0] < frames.positions[k, j, 0] < frames.x[k, -1]


def test_cli_writes_a_gif_and_rejects_bad_input(tiny_nc, tmp_path):
    from PIL import Image

    out = tmp_path / "run.gif"
    cmd = [sys.executable, "-m", "hom.animate", str(tiny_nc), "--point", "C", "--tau", "0", "--every", "3",
           "--grid", "12", "--size", "96", "--out", str(out)]
    res = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert res.returncode == 0, res.stderr
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 5
    bad = subprocess.run(cmd[:5] + ["X"] + cmd[6:], capture_output=True, text=True, cwd=ROOT, timeout=300)
    assert bad.returncode == 2 and "--point 'X'" in bad.stderr and "Traceback" not in bad.stderr


def test_animate_in_process_writes_frames_and_refuses_a_missing_point(tiny_nc, tmp_path, capsys):
    from PIL import Image

    from hom import animate

    out = tmp_path / "in.gif"
    assert animate.main([str(tiny_nc), "--point", "C", "--tau", "1.0", "--realisation", "1", "--every", "4",
                         "--grid", "10", "--size", "80", "--out", str(out)]) == 0
    with Image.open(out) as im:
        assert im.n_frames == 4
    assert animate.main([str(tiny_nc), "--point", "Z", "--tau", "0", "--out", str(tmp_path / "z.gif")]) == 2
    assert "--point 'Z'" in capsys.readouterr().err
    assert animate.main([str(tiny_nc), "--point", "C", "--tau", "0", "--out", str(tmp_path / "z.webm")]) == 2
