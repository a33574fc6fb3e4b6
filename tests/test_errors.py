"""Every documented bad input ends in one line on stderr naming the field (and the allowed range
where there is one), exit status 2 and no traceback, before any work."""

import copy

import pytest

from hom import sweep
from hom.config import load_preset

BASE = load_preset("tiny").data["raw"]


def _with(path: str, value):
    raw = copy.deepcopy(BASE)
    *parents, key = path.split(".")
    node = raw
    for p in parents:
        node = node[int(p)] if p.isdigit() else node.setdefault(p, {})
    if value is _DELETE:
        del node[key]
    else:
        node[key] = value
    return raw


_DELETE = object()

#: (what is changed, to what, words the message must hold)
BAD_CONFIGS = [
    ("run.t_end", 12.03, ["run.t_end", "multiple of run.dt"]),
    ("nonsense", 1, ["unknown key 'nonsense'", "allowed"]),
    ("run.nonsense", 1, ["unknown key 'run.nonsense'"]),
    ("points.0.colour", "red", ["unknown key 'points[0].colour'"]),
    ("run.device", "tpu", ["run.device", "allowed: cpu, cuda:N"]),
    ("run.realisations", 0, ["run.realisations", "out of range", "allowed"]),
    ("run.realisations", "many", ["run.realisations", "allowed"]),
    ("run.early_stop", "yes", ["run.early_stop", "true or false"]),
    ("run.dt", -1.0, ["run.dt", "out of range"]),
    ("points.0.gamma_ratio", 1.2, ["gamma_ratio", "out of range"]),
    ("points.0.gamma_ratio", _DELETE, ["gamma_ratio is required"]),
    ("points.0.kappa", 0.9, ["give bath inputs", "not both"]),
    ("points.0.d_hat", 0.13, ["exactly one of d_hat or diameter_mm"]),
    ("points.0.alpha_model", "magic", ["alpha_model", "allowed"]),
    ("tau.values", [0.0, 0.0], ["tau", "given twice", "distinct"]),
    ("tau.values", [99.0], ["tau.values", "out of range", "[-15, 15]"]),
    ("launch.angle_deg", [90.0, 90.0], ["launch.angle_deg", "given twice"]),
    ("classify.window", 100.0, ["classify.window", "out of range", "t_end"]),
    ("classify.sample_every", 0.03, ["classify.sample_every", "multiple of run.dt"]),
    ("classify.window", 0.5, ["classify.window", "samples", "allowed >="]),
    ("launch.r1", 5.0, ["tau", "below launch.r1"]),
    ("grid.kappa", [0.5], ["grid: give both grid.kappa and grid.beta"]),
    ("output.chunk_size", 0, ["output.chunk_size", "out of range"]),
    ("points.0.diameter_mm", [0.6, 0.6, 0.6], ["diameter_mm", "allowed"]),
]


def _run_config(tmp_path, raw, capsys, *extra):
    path = tmp_path / "bad.toml"
    path.write_text(_toml(raw))
    status = sweep.main([str(path), "--out", str(tmp_path / "out.nc"), *extra])
    return status, capsys.readouterr().err


def _toml(raw):
    """The config as TOML text (the tiny preset's shapes: scalars, lists, tables, [[points]])."""
    lines, tables = [], []
    for k, v in raw.items():
        if k == "points":
            continue
        if isinstance(v, dict):
            tables.append((k, v))
        else:
            lines.append(f"{k} = {_value(v)}")
    for k, v in tables:
        lines += ["", f"[{k}]"] + [f"{a} = {_value(b)}" for a, b in v.items()]
    for p in raw.get("points", []):
        lines += ["", "[[points]]"] + [f"{a} = {_value(b)}" for a, b in p.items()]
    return "\n".join(lines) + "\n"


def _value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, list):
        return "[" + ", ".join(_value(x) for x in v) + "]"
    return repr(v)


@pytest.mark.parametrize("path, value, words", BAD_CONFIGS, ids=[f"{p}={v!r}"[:40] for p, v, _ in BAD_CONFIGS])
def test_bad_config_is_one_line_and_exit_2(tmp_path, capsys, path, value, words):
    status, err = _run_config(tmp_path, _with(path, value), capsys)
    assert status == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert not (tmp_path / "out.nc").exists() and not (tmp_path / "out.nc.parts").exists()


def test_duplicate_point_names(tmp_path, capsys):
    raw = copy.deepcopy(BASE)
    raw["points"].append(dict(raw["points"][0]))
    status, err = _run_config(tmp_path, raw, capsys)
    assert status == 2 and "names must be unique" in err


@pytest.mark.parametrize("text, words", [
    ("this is = = not toml", ["not valid TOML"]),
    ("[run]\nrealisations = 2\n", ["at least one [[points]]"]),
])
def test_unreadable_config(tmp_path, capsys, text, words):
    path = tmp_path / "c.toml"
    path.write_text(text)
    assert sweep.main([str(path), "--dry-run"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and all(w in err for w in words)


@pytest.mark.parametrize("argv, words", [
    (["missing.toml"], ["not found"]),
    (["--preset", "nope"], ["unknown preset 'nope'", "allowed"]),
    ([], ["exactly one"]),
    (["--preset", "tiny", "--workers", "2", "--scheduler", "tcp://127.0.0.1:1"], ["exclude each other"]),
    (["--preset", "tiny", "--threads", "0"], ["--threads", "allowed >= 1"]),
    (["--preset", "tiny", "--seed", "-3"], ["--seed", "allowed >= 0"]),
    (["--preset", "tiny", "--connect-timeout", "0"], ["--connect-timeout", "allowed > 0"]),
])
def test_bad_command_line(capsys, argv, words):
    with pytest.raises(SystemExit) as stop:
        status = sweep.main(argv)
        raise SystemExit(status)
    assert stop.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and all(w in err for w in words), err


def test_out_naming_a_folder_is_refused_before_any_work(tmp_path, capsys):
    assert sweep.main(["--preset", "tiny", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert "is a folder" in err and list(tmp_path.iterdir()) == []


def test_unreachable_scheduler_fails_fast_and_leaves_nothing(tmp_path, capsys):
    import time

    t0 = time.perf_counter()
    status = sweep.main(["--preset", "tiny", "--out", str(tmp_path / "t.nc"), "--scheduler", "tcp://127.0.0.1:9",
                         "--connect-timeout", "1"])
    elapsed = time.perf_counter() - t0
    err = capsys.readouterr().err
    assert status == 2 and elapsed < 10.0
    assert "no scheduler answered within 1 s" in err and "dask scheduler" in err
    assert list(tmp_path.iterdir()) == []  # no parts folder, no lock: the next plain run starts clean


def test_resume_with_nothing_to_resume_says_so(tmp_path, capsys):
    assert sweep.main(["--preset", "tiny", "--out", str(tmp_path / "t.nc"), "--resume", "--quiet"]) == 0
    assert "nothing to resume" in capsys.readouterr().err
    assert (tmp_path / "t.nc").exists()
