"""Sweep configuration: a TOML file, validated against :data:`SCHEMA` (documented in docs/user-guide/config.md).

Each key has a type, a unit, an allowed range and a default; unknown keys are errors. Parameter
points come either from bath inputs (d_hat or diameter_mm, gamma_ratio, drag, a_A, alpha_model)
or directly as (kappa, beta, alpha_hat, memory).
"""

from __future__ import annotations

import copy
import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from hom import classify
from hom.cf import LAMBDA_F
from hom.errors import ConfigError, HomError, ParameterError
from hom.numerics import default_dt
from hom.params import DropletParams, ModelParams, droplets_from_bath, from_bath
from hom.schema import _NUM, DIRECT_KEYS, POINT, SCHEMA, Key, schema_markdown  # noqa: F401


def _preset_dir() -> Path:
    """The shipped presets: data/presets/ of a source tree, else the installed hom.presets."""
    here = Path(__file__).resolve().parent
    source = here.parent / "data" / "presets"
    return source if source.is_dir() else here / "presets"  # an install maps them to hom/presets


PRESET_DIR = _preset_dir()


def _check_value(where: str, key: Key, value):
    if key.kind is bool or (isinstance(key.kind, type) and key.kind is bool):
        if not isinstance(value, bool):
            raise ConfigError(f"{where} must be true or false, got {value!r}")
        return value
    if isinstance(key.kind, tuple) and list in key.kind:  # a number, or a list of numbers
        values = value if isinstance(value, list) else [value]
        if not values:
            raise ConfigError(f"{where} must be a number or a non-empty list; allowed {key.allowed}")
        scalar = Key(_NUM, key.default, key.unit, key.allowed.split(", or")[0], key.doc, key.lo, key.hi)
        checked = [_check_value(where, scalar, v) for v in values]
        return checked if isinstance(value, list) else checked[0]
    if isinstance(key.kind, tuple) and str in key.kind:  # a word of the choices, or a number in range
        if isinstance(value, str):
            if value not in key.choices:
                raise ConfigError(f"{where} = {value!r} is not allowed; allowed: {key.allowed}")
            return value
        return _check_value(where, Key(_NUM, key.default, key.unit, key.allowed.split("or ")[-1], key.doc, key.lo,
                                       key.hi), value)
    if key.kind is list:
        if not isinstance(value, list) or not value:
            raise ConfigError(f"{where} must be a non-empty list; allowed {key.allowed}")
        return value
    if isinstance(value, bool) or not isinstance(value, key.kind):
        kind = "an integer" if key.kind is int else ("a number" if key.kind == _NUM else "text")
        raise ConfigError(f"{where} must be {kind}, got {value!r}; allowed {key.allowed}")
    if key.choices is not None and value not in key.choices:
        raise ConfigError(f"{where} = {value!r} is not allowed; allowed: {key.allowed}")
    if key.lo is not None and not _in_range(key, float(value)):
        raise ConfigError(f"{where} = {value!r} is out of range; allowed {key.allowed}")
    return float(value) if key.kind == _NUM else value


def _in_range(key: Key, v: float) -> bool:
    """v lies in key's range [lo, hi], each end open or closed as ``key.allowed`` writes it
    (integers: both closed)."""
    closed_lo = key.kind is int or key.allowed.startswith("[")
    closed_hi = key.kind is int or key.allowed.endswith("]")
    lo_ok = v >= key.lo if closed_lo else v > key.lo
    hi_ok = v <= key.hi if closed_hi else v < key.hi
    return math.isfinite(v) and lo_ok and hi_ok


def _merge_section(name: str, given: dict, errors: list | None = None) -> dict:
    """A section with its defaults filled in; each bad key's error goes to ``errors`` (the key
    keeps its default) or, without a list, is raised."""
    schema = SCHEMA[name]
    out = {k: copy.deepcopy(v.default) for k, v in schema.items()}
    for k, v in given.items():
        try:
            if k not in schema:
                raise ConfigError(f"unknown key {(name + '.' if name else '') + k!r}; allowed: {', '.join(schema)}")
            out[k] = _check_value((name + "." if name else "") + k, schema[k], v) if v is not None else None
        except ConfigError as exc:
            if errors is None:
                raise
            errors.append(str(exc))
    return out


def _resolve_point(k: int, given: dict) -> dict:
    if not isinstance(given, dict):
        raise ConfigError(f"points[{k}] must be a table")
    out = {}
    for key, v in given.items():
        if key not in POINT:
            raise ConfigError(f"unknown key 'points[{k}].{key}'; allowed: {', '.join(POINT)}")
        out[key] = _check_value(f"points[{k}].{key}", POINT[key], v)
    out["name"] = out.get("name") or (chr(ord("A") + k) if k < 26 else f"P{k}")
    direct = [key for key in DIRECT_KEYS if key in out]
    bath = [key for key in ("d_hat", "diameter_mm", "gamma_ratio") if key in out]
    where = f"points[{k}] ({out['name']})"
    if direct and bath:
        raise ConfigError(f"{where}: give bath inputs (d_hat, gamma_ratio, ...) or kappa/beta/alpha_hat/memory, not both")
    if direct:
        missing = [key for key in ("kappa", "beta") if key not in out]
        if missing:
            raise ConfigError(f"{where}: direct points need {', '.join(missing)}")
        params = ModelParams(kappa=out["kappa"], beta=out["beta"], alpha_hat=out.get("alpha_hat", 0.0),
                             memory=out.get("memory", 10.0))
        resolved = {"name": out["name"], "source": "direct", "d_hat": out.get("d_hat_jitter", 0.19),
                    "diameter_mm": math.nan, "gamma_ratio": math.nan, "drag": math.nan, "a_A": math.nan,
                    "alpha_model": "given"}
    else:
        if "gamma_ratio" not in out:
            raise ConfigError(f"{where}: gamma_ratio is required (or give kappa and beta directly)")
        if ("d_hat" in out) == ("diameter_mm" in out):
            raise ConfigError(f"{where}: give exactly one of d_hat or diameter_mm")
        kw = {key: out.get(key, POINT[key].default) for key in ("gamma_ratio", "drag", "a_A", "alpha_model")}
        key = "d_hat" if "d_hat" in out else "diameter_mm"
        sizes = _two_sizes(where, key, out[key])
        try:
            points = [from_bath(**{key: size}, **kw) for size in sizes]
        except ParameterError as exc:  # a derived quantity the model cannot take
            raise ConfigError(f"{where}: {key} = {out[key]!r} with these bath inputs gives {exc}") from None
        bp = points[0]
        params = bp.params
        for size, point in zip(sizes, points):
            _require_derived(where, key, size, point)
        resolved = {"name": out["name"], "source": "bath", "d_hat": bp.d_hat, "diameter_mm": bp.diameter_mm,
                    "gamma_ratio": bp.gamma_ratio, "drag": bp.drag, "a_A": bp.a_A,
                    "alpha_model": bp.alpha_model.value}
        if len(points) == 2:
            drops = droplets_from_bath(points)
            drops.require_walking(where)
            resolved.update(_droplet_entries(drops, [p.d_hat for p in points], [p.diameter_mm for p in points]))
    params.require_walking(where)
    resolved.update(params.as_dict())
    resolved["speed"] = params.speed
    resolved["dt"] = out.get("dt")  # None: run.dt, filled in by resolve
    if "droplet_kappa" not in resolved:
        resolved.update(_droplet_entries(params.per_droplet(2), [resolved["d_hat"]] * 2, [resolved["diameter_mm"]] * 2))
    return resolved


#: Derived quantities of a bath point checked against the range a direct point may have.
DERIVED = ("d_hat", "kappa", "beta", "alpha_hat", "memory")


def _require_derived(where: str, key: str, size, point) -> None:
    """The model's range holds however a droplet is given: a bath point's d_hat, kappa, beta,
    alpha_hat and M_e must lie where those keys may (a diameter_mm is checked on its d_hat)."""
    values = {"d_hat": point.d_hat, **point.params.as_dict()}
    for name in DERIVED:
        k = POINT[name]
        v = float(values[name])
        if not _in_range(k, v):
            raise ConfigError(f"{where}: {key} = {size!r} gives {name} = {v:.4g}, out of the model's range; allowed "
                              f"{name} {k.allowed.split(', or')[0]}")


def _two_sizes(where: str, key: str, value) -> list:
    """[size] for equal droplets (a number, or a list of two equal numbers), else [d1, d2]."""
    if not isinstance(value, list):
        return [value]
    if len(value) != 2:
        raise ConfigError(f"{where}: {key} = {value} is not allowed; allowed: a number, or [droplet 1, droplet 2]")
    return [value[0]] if value[0] == value[1] else list(value)


def _droplet_entries(drops, d_hat: list, diameter_mm: list) -> dict:
    """Per-droplet numbers of a resolved point (lists over droplet 1, 2; docs/model.md 1.1)."""
    return {"droplet_d_hat": list(d_hat), "droplet_diameter_mm": list(diameter_mm),
            "droplet_kappa": list(drops.kappa), "droplet_speed": list(drops.speeds),
            "beta_matrix": [list(row) for row in drops.beta],
            "diameter_ratio": d_hat[1] / d_hat[0]}


def point_droplets(point: dict):
    """The parameters of a resolved point: ModelParams for equal droplets, DropletParams else."""
    params = ModelParams(kappa=point["kappa"], beta=point["beta"], alpha_hat=point["alpha_hat"], memory=point["memory"])
    sizes = point.get("droplet_d_hat")
    if not sizes or sizes[0] == sizes[1]:
        return params
    return DropletParams(kappa=tuple(point["droplet_kappa"]), beta=tuple(tuple(r) for r in point["beta_matrix"]),
                         alpha_hat=point["alpha_hat"], memory=point["memory"])


@dataclass(frozen=True)
class SweepConfig:
    """A resolved, validated sweep: every default filled in, every point's parameters derived."""

    data: dict

    @property
    def points(self) -> list[dict]:
        return self.data["points"]

    @property
    def angles(self) -> list[float] | None:
        """Crossing angles [degree] of an angle axis, or None when the angle is one number."""
        value = self.data["launch"]["angle_deg"]
        return [float(v) for v in value] if isinstance(value, list) else None

    @property
    def noises(self) -> list[float] | None:
        """Noise strengths eps of a noise axis, or None when run.noise is one number."""
        value = self.data["run"]["noise"]
        return [float(v) for v in value] if isinstance(value, list) else None

    def noise_values(self) -> list[float]:
        """Every noise strength of the sweep (one, without a noise axis)."""
        return self.noises if self.noises is not None else [float(self.data["run"]["noise"])]

    @property
    def taus(self) -> np.ndarray:
        """Path differences [lambda_F]."""
        return np.asarray(self.data["tau"]["resolved"], dtype=float)

    def section(self, name: str) -> dict:
        return self.data[name]

    def to_json(self) -> str:
        return json.dumps(self.data, sort_keys=True, default=_json_default)

    def with_overrides(self, **sections) -> SweepConfig:
        raw = json.loads(json.dumps(self.data["raw"]))
        for section, values in sections.items():
            if section == "":
                raw.update(values)
            else:
                raw.setdefault(section, {}).update(values)
        return resolve(raw)


def _json_default(o):
    if isinstance(o, np.generic):
        return o.item()
    raise TypeError(type(o))


MIN_WINDOW_SAMPLES = classify.MIN_SAMPLES


def window_samples(window: float, sample_every: float, dt: float) -> int:
    """Samples of the classifier window [T_F M_e] at that spacing and time step (hom.sweep marks)."""
    every = max(1, int(round(sample_every / dt)))
    return int(math.floor(window / (every * dt) + 1e-9)) + 1


def _require_steps(name: str, dt: float, run: dict, cls: dict, out: dict) -> None:
    """The run's end, the classifier's samples and the saved trajectory's times fall on steps of dt."""
    def multiple(key: str, value: float) -> None:
        ratio = value / dt
        if abs(ratio - round(ratio)) > 1e-6 or round(ratio) < 1:
            raise ConfigError(f"{key} = {value:g} is not allowed; allowed: a positive multiple of {name} = {dt:g}")

    multiple("run.t_end", run["t_end"])
    samples = window_samples(cls["window"], cls["sample_every"], dt)
    if samples < MIN_WINDOW_SAMPLES:
        raise ConfigError(f"classify.window = {cls['window']:g} sampled every classify.sample_every = "
                          f"{cls['sample_every']:g} at {name} = {dt:g} gives {samples} samples; allowed "
                          f">= {MIN_WINDOW_SAMPLES} (a longer window, or a finer sample_every and dt)")
    multiple("classify.sample_every", cls["sample_every"])
    if out["save_trajectories"]:
        multiple("output.trajectory_every", out["trajectory_every"])


def _require_distinct(name: str, values, unit: str) -> None:
    seen = set()
    for v in values:
        if round(float(v), 12) in seen:
            raise ConfigError(f"{name}: {v:g} {unit} is given twice; allowed: distinct values")
        seen.add(round(float(v), 12))


def resolve(raw: dict) -> SweepConfig:
    """Validate a parsed TOML document and fill in every default."""
    if not isinstance(raw, dict):
        raise ConfigError("config must be a TOML table")
    raw = copy.deepcopy(raw)
    known = set(SCHEMA) | {"points"}
    errors: list[str] = []  # every mistake of the file, reported together
    top = {}
    for k, v in raw.items():
        if isinstance(v, dict) and k in SCHEMA and k != "":
            continue
        if k == "points":
            continue
        if k not in SCHEMA[""]:
            errors.append(f"unknown key {k!r}; allowed: {', '.join(sorted(known - {''}) + list(SCHEMA['']))}")
            continue
        top[k] = v
    data = {"raw": raw, **_merge_section("", top, errors)}
    for name in SCHEMA:
        if name:
            section = raw.get(name, {})
            if not isinstance(section, dict):
                errors.append(f"{name} must be a table")
                section = {}
            data[name] = _merge_section(name, section, errors)
    points = list(raw.get("points") or [])
    if not isinstance(raw.get("points", []), list):
        raise ConfigError("points must be a list of [[points]] tables")
    grid = data["grid"]
    if (grid["kappa"] is None) != (grid["beta"] is None):
        raise ConfigError("grid: give both grid.kappa and grid.beta")
    if grid["kappa"] is not None:
        for kappa in grid["kappa"]:
            for beta in grid["beta"]:
                points.append({"name": f"kappa={kappa:g},beta={beta:g}", "kappa": kappa, "beta": beta,
                               "alpha_hat": grid["alpha_hat"], "memory": grid["memory"],
                               "d_hat_jitter": grid["d_hat_jitter"]})
    if not points:
        errors.append("points: at least one [[points]] table (or a [grid]) is required")
    resolved = []
    for k, p in enumerate(points):
        try:
            resolved.append(_resolve_point(k, p))
        except HomError as exc:
            errors.append(str(exc))
    if errors:
        raise ConfigError("\n".join(errors))
    data["points"] = resolved
    names = [p["name"] for p in data["points"]]
    if len(set(names)) != len(names):
        raise ConfigError(f"points: names must be unique, got {names}")
    tau = data["tau"]
    if tau["values"] is not None:
        values = []
        for v in tau["values"]:
            if isinstance(v, bool) or not isinstance(v, _NUM) or not (-15.0 <= v <= 15.0):
                raise ConfigError(f"tau.values: {v!r} is out of range; allowed numbers in [-15, 15]")
            values.append(float(v))
        tau["resolved"] = values
    else:
        if tau["stop"] < tau["start"]:
            raise ConfigError(f"tau.stop = {tau['stop']} is out of range; allowed >= tau.start = {tau['start']}")
        tau["resolved"] = np.linspace(tau["start"], tau["stop"], tau["count"]).tolist()
    _require_distinct("tau", tau["resolved"], "lambda_F")
    if isinstance(data["launch"]["angle_deg"], list):
        _require_distinct("launch.angle_deg", data["launch"]["angle_deg"], "degree")
    if isinstance(data["run"]["noise"], list):
        _require_distinct("run.noise", data["run"]["noise"], "(1/k_F)^2/(T_F M_e)")
    run, launch, cls, out = data["run"], data["launch"], data["classify"], data["output"]
    if not (run["device"] == "cpu" or run["device"].startswith("cuda")):
        raise ConfigError(f"run.device = {run['device']!r} is not allowed; allowed: cpu, cuda:N")
    if run["dt"] is None:
        run["dt"] = default_dt(run["integrator"])
    for point in data["points"]:
        point["dt"] = run["dt"] if point["dt"] is None else point["dt"]
    steps = {"run.dt": run["dt"]}
    steps.update({f"points[{k}].dt ({p['name']})": p["dt"] for k, p in enumerate(data["points"]) if p["dt"] != run["dt"]})
    for name, dt in steps.items():
        _require_steps(name, dt, run, cls, out)
    if cls["window"] > run["t_end"]:
        raise ConfigError(f"classify.window = {cls['window']} is out of range; allowed (0, t_end = {run['t_end']}]")
    if cls["sample_every"] > cls["window"] / 8:
        raise ConfigError(f"classify.sample_every = {cls['sample_every']} is out of range; allowed (0, window/8]")
    if max(abs(t) for t in tau["resolved"]) * LAMBDA_F >= launch["r1"]:
        raise ConfigError(f"tau: largest value {max(tau['resolved'])} lambda_F must be below launch.r1 = {launch['r1']} 1/k_F")
    return SweepConfig(data)


def load(path: str | Path) -> SweepConfig:
    """Read and resolve a TOML config; every failure is a one-line ConfigError."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise ConfigError(f"config file {str(path)!r} not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"config file {str(path)!r} cannot be read: {exc.__class__.__name__}") from None
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"config file {str(path)!r} is not valid TOML: {exc}") from None
    try:
        return resolve(raw)
    except HomError as exc:
        raise ConfigError("\n".join(f"{path.name}: {line}" for line in str(exc).splitlines())) from None


def preset_names() -> list[str]:
    return sorted(p.stem for p in PRESET_DIR.glob("*.toml"))


def load_preset(name: str) -> SweepConfig:
    path = PRESET_DIR / f"{name}.toml"
    if not path.exists():
        raise ConfigError(f"unknown preset {name!r}; allowed: {', '.join(preset_names())}")
    return load(path)
