import json
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_bench_runs_and_reports_every_number(tmp_path):
    # a smoke test of the command only: speed itself is never asserted in tests
    out = tmp_path / "bench.json"
    res = subprocess.run([sys.executable, "-m", "hom.bench", "--trajectories", "4", "--steps", "4",
                          "--reference-steps", "1", "--repeats", "1", "--json", str(out)],
                         capture_output=True, text=True, timeout=300, cwd=ROOT)
    assert res.returncode == 0, res.stderr
    data = json.loads(out.read_text())
    for row in ("brute", "tiers", "gauss", "numpy"):
        assert data["rows"][row]["trajectories_per_s_t250"] > 0
    for key in ("terms_per_s", "kernel_share", "ratio_to_numpy", "ceiling_fraction"):
        assert key in data["rows"]["gauss"]
    assert "ceiling" in res.stdout and "x numpy" in res.stdout


def test_bench_rejects_bad_numerics_in_one_line_before_any_output():
    res = subprocess.run([sys.executable, "-m", "hom.bench", "--dt", "-1"], capture_output=True, text=True,
                         timeout=120, cwd=ROOT)
    assert res.returncode == 2
    assert res.stdout == ""
    assert res.stderr.strip().splitlines() == ["python -m hom.bench: error: dt = -1.0 is out of range; allowed (0, 0.5]"]


def test_bench_in_process_with_scaling_and_breakdown(tmp_path, capsys, monkeypatch):
    """The same command in this process (so its lines are covered): every table and the JSON."""
    from hom import bench

    # the scaling table's batches shrink to keep this a smoke test; what is printed is checked
    monkeypatch.setattr(bench, "_launch", _small_launch(bench._launch))
    out = tmp_path / "b.json"
    assert bench.main(["--trajectories", "4", "--steps", "2", "--brute-steps", "2", "--reference-steps", "1",
                       "--repeats", "1", "--scaling", "--breakdown", "--json", str(out)]) == 0
    text = capsys.readouterr().out
    data = json.loads(out.read_text())
    assert [row["batch"] for row in data["scaling"]] == [100, 1000, 10000]
    assert data["breakdown"] and "bytes / traj" in text and "x numpy" in text
    assert bench.main(["--trajectories", "0"]) == 2
    assert "--trajectories = 0 is out of range" in capsys.readouterr().err


def _small_launch(launch):
    def small(n):
        return launch(min(n, 8))
    return small
