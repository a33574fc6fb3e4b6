"""The config schema: every key's type, unit, allowed range, default and meaning
(docs/user-guide/config.md). Defaults and ranges come from the modules that own them (hom.launch,
hom.numerics, hom.classify, hom.params); the words for point quantities from hom.variables.
"""

from __future__ import annotations

from dataclasses import dataclass

from hom import classify, launch, numerics
from hom.params import CALIBRATED_A_A, AlphaModel
from hom.variables import POINT_VARIABLES


@dataclass(frozen=True)
class Key:
    kind: type | tuple
    default: object
    unit: str
    allowed: str
    doc: str
    lo: float | None = None
    hi: float | None = None
    choices: tuple | None = None


_NUM = (int, float)


def _interval(bounds: tuple, brackets: str) -> str:
    return f"{brackets[0]}{bounds[0]:g}, {bounds[1]:g}{brackets[1]}"


def _words(name: str) -> str:
    """The dataset's description of a point quantity (hom.variables), for the schema."""
    return POINT_VARIABLES[name].long_name

#: Section -> key -> Key. ``points`` is a list of tables with the POINT keys.
SCHEMA: dict[str, dict[str, Key]] = {
    "": {
        "title": Key(str, "hom sweep", "", "text", "title of the dataset"),
        "seed": Key(int, 1, "", "integer >= 0", "seed of the launch jitter", 0, 2**63 - 1),
        "experiment": Key(str, "hom", "", "hom, parallel", "hom: the paper's crossing launch; "
                          "parallel: two walkers side by side (unbinding test)", choices=("hom", "parallel")),
    },
    "tau": {
        "start": Key(_NUM, 0.0, "lambda_F", "[-15, 15]", "first path difference r1 - r2 (negative: droplet 2 "
                     "starts farther out)", -15.0, 15.0),
        "stop": Key(_NUM, launch.TAU_MAX, "lambda_F", "[-15, 15]", "last path difference (inclusive)", -15.0, 15.0),
        "count": Key(int, launch.TAU_COUNT, "", "[1, 10000]", "number of path differences", 1, 10000),
        "values": Key(list, None, "lambda_F", "list of numbers in [-15, 15]", "explicit path differences "
                      "(replaces start/stop/count)"),
    },
    "run": {
        "realisations": Key(int, launch.REALISATIONS, "", "[1, 1000000]", "jittered launches per (point, tau)",
                            1, 1_000_000),
        "t_end": Key(_NUM, launch.T_END, "T_F M_e", "(0, 100000]", "end of each run", 0.0, 1e5),
        "dt": Key(_NUM, None, "T_F M_e", _interval(numerics.DT_RANGE, "(]"),
                  "time step (default: the scheme's own, " + ", ".join(f"1/{1 / dt:g} for {name}" for name, (dt, _)
                  in numerics.STEP_RULES.items()) + "; see the numerics page)", *numerics.DT_RANGE),
        "history": Key(_NUM, numerics.DEFAULT_HISTORY, "T_F M_e", _interval(numerics.HISTORY_RANGE, "[]"),
                       "memory window of the history sum", *numerics.HISTORY_RANGE),
        "tiers": Key(str, numerics.DEFAULT_TIERS, "", ", ".join(numerics.TIERS),
                     "history rule (gauss: Gauss-Legendre panels on fixed lags; auto, brute: the reference rules "
                     "on the step grid, Gregory tiers to tol and every step)", choices=numerics.TIERS),
        "tol": Key(_NUM, numerics.DEFAULT_TOL, "", _interval(numerics.TOL_RANGE, "[]"),
                   "target relative force error of the history rule (1e-4: converged for the classes, see the "
                   "numerics page)", *numerics.TOL_RANGE),
        "predictor": Key(str, numerics.DEFAULT_PREDICTOR, "", ", ".join(numerics.PREDICTORS),
                         "Heun's predictor: shared (the far nodes from the previous corrector, with their "
                         "Jacobian), full, or auto (shared with gauss, full with the reference rules)",
                         choices=numerics.PREDICTORS),
        "integrator": Key(str, numerics.DEFAULT_INTEGRATOR, "", ", ".join(numerics.INTEGRATORS),
                          "time stepping: heun (modified Euler) or etd5 (exponential Adams-Bashforth of order 5: the "
                          "drag exact over a step, one force per step; no predictor)", choices=numerics.INTEGRATORS),
        "bessel": Key(str, numerics.DEFAULT_BESSEL, "", ", ".join(numerics.BESSEL), "Bessel functions in the history sum",
                      choices=numerics.BESSEL),
        "device": Key(str, "cpu", "", "cpu, cuda:N", "Warp device"),
        "launch_trajectories": Key(int, 0, "", "[0, 10000000]", "trajectories per kernel launch, whole chunks of one "
                                   f"point batched (0: up to {numerics.CPU_LAUNCH_TRAJECTORIES} on the CPU, "
                                   f"{numerics.GPU_LAUNCH_TRAJECTORIES} on a GPU)", 0, 10_000_000),
        "noise": Key((int, float, list), 0.0, "(1/k_F)^2/(T_F M_e)", "[0, 100], or a list of such",
                     "noise strength eps of the stochastic forcing (docs/model.md section 5.6); a list adds a "
                     "dataset dimension noise", 0.0, 100.0),
        "noise_start": Key((str, int, float), "launch", "T_F M_e", "launch, encounter, or [0, 100000]",
                           "when the noise starts: at the launch, at the encounter (the step after the droplets first "
                           "come within 30 1/k_F, the classifier's unbound separation), or at a time", 0.0, 1e5,
                           choices=("launch", "encounter")),
        "early_stop": Key(bool, True, "", "true, false", "stop pairs that can no longer rebind "
                          "(docs/model.md section 5.3; outcomes unchanged)"),
    },
    "launch": {
        "r1": Key(_NUM, launch.R1, "1/k_F", "(0, 10000]", "start distance of droplet 1", 0.0, 1e4),
        "angle_deg": Key((int, float, list), launch.ANGLE_DEG, "degree", "(0, 180), or a list of such",
                         "angle between the two paths; a list adds a dataset dimension angle", 0.0, 180.0),
        "phase": Key(str, "in", "", "in, out", "bounce phase of the pair: in phase, or half a Faraday period "
                     "apart (docs/model.md section 5.5)", choices=("in", "out")),
        "jitter": Key(bool, True, "", "true, false", "jitter start points in a disk of diameter d_hat"),
        "aim": Key(bool, True, "", "true, false", "after the jitter, aim each velocity from its start at the origin "
                   "(the paper; docs/model.md section 5.1)"),
        "separation": Key(_NUM, launch.PARALLEL_SEPARATION, "lambda_F", "(0, 20]", "parallel experiment: initial distance", 0.0, 20.0),
    },
    "splitter": {
        "enabled": Key(bool, False, "", "true, false", "the ad hoc beam splitter (docs/model.md section 5.4)"),
        "halfwidth": Key(_NUM, launch.SPLITTER_HALFWIDTH, "lambda_F", "(0, 10]", "half width of the strip |x| < halfwidth", 0.0, 10.0),
    },
    "classify": {
        "window": Key(_NUM, classify.WINDOW, "T_F M_e", "(0, t_end]", "late-time window read by the classifier", 0.0, 1e5),
        "sample_every": Key(_NUM, classify.SAMPLE_EVERY, "T_F M_e", "(0, window/8]", "sampling of the window", 0.0, 1e4),
    },
    "grid": {
        "kappa": Key(list, None, "T_F M_e", "list of numbers in (0, 1e6]", "direct points on a kappa x beta grid "
                     "(added to [[points]]), e.g. for the parallel experiment"),
        "beta": Key(list, None, "1", "list of numbers in (0, 1e4]", "beta values of the grid"),
        "alpha_hat": Key(_NUM, 0.0, "1", "[0, 10]", "alpha_hat of every grid point", 0.0, 10.0),
        "memory": Key(_NUM, 10.0, "1", "(1, 1e6]", "memory of every grid point", 1.0, 1e6),
        "d_hat_jitter": Key(_NUM, 0.19, "1", "(0, 1]", "jitter disk diameter / lambda_F of grid points", 0.0, 1.0),
    },
    "output": {
        "chunk_size": Key(int, 30, "", "[1, 100000]", "realisations per chunk (unit of work and of resume)", 1, 100000),
        "save_trajectories": Key(bool, False, "", "true, false", "store whole trajectories"),
        "trajectory_every": Key(_NUM, 1.0, "T_F M_e", "(0, t_end]", "sampling of saved trajectories", 0.0, 1e5),
    },
}

POINT: dict[str, Key] = {
    "name": Key(str, None, "", "text", "label of the point (e.g. A)"),
    "d_hat": Key((int, float, list), None, "1", "(0, 1], or [d1, d2]",
                 _words("d_hat") + "; a list gives droplet 1 and droplet 2", 0.0, 1.0),
    "diameter_mm": Key((int, float, list), None, "mm", "(0, 5], or [d1, d2]",
                       _words("diameter_mm") + " (instead of d_hat); a list gives droplet 1 and droplet 2", 0.0, 5.0),
    "gamma_ratio": Key(_NUM, None, "1", "(0, 1)", _words("gamma_ratio"), 0.0, 1.0),
    "drag": Key(_NUM, 0.17, "1", "(0, 10]", _words("drag"), 0.0, 10.0),
    "a_A": Key(_NUM, CALIBRATED_A_A, "1", "(0, 100]", f"wave amplitude prefactor (uncertain; {CALIBRATED_A_A:g}: calibrated)", 0.0, 100.0),
    "alpha_model": Key(str, "growth_rate", "", ", ".join(m.value for m in AlphaModel), "spatial damping model",
                       choices=tuple(m.value for m in AlphaModel)),
    "kappa": Key(_NUM, None, "T_F M_e", "(0, 1e6]", "direct: mass / drag", 0.0, 1e6),
    "beta": Key(_NUM, None, "1", "(0, 1e4]", "direct: wave-force strength", 0.0, 1e4),
    "alpha_hat": Key(_NUM, None, "1", "[0, 10]", "direct: spatial damping", 0.0, 10.0),
    "memory": Key(_NUM, None, "1", "(1, 1e6]", "direct: memory M_e", 1.0, 1e6),
    "d_hat_jitter": Key(_NUM, None, "1", "(0, 1]", "direct points: jitter disk diameter / lambda_F "
                        "(default 0.19)", 0.0, 1.0),
    "dt": Key(_NUM, None, "T_F M_e", _interval(numerics.DT_RANGE, "(]"), _words("dt") + " (default run.dt; "
              "a note when it exceeds its scheme's rule, " + ", ".join(f"{rule:g} kappa for {name}" for name, (_, rule)
                                                                      in numerics.STEP_RULES.items())
              + "; see the numerics page)", *numerics.DT_RANGE),
}
BATH_KEYS = ("d_hat", "diameter_mm", "gamma_ratio", "drag", "a_A", "alpha_model")
DIRECT_KEYS = ("kappa", "beta", "alpha_hat", "memory")


def schema_markdown() -> str:
    """The table of every key (docs/user-guide/config.md)."""
    lines = ["| key | type | unit | allowed | default | meaning |", "|---|---|---|---|---|---|"]

    def kind(k: Key) -> str:
        if isinstance(k.kind, tuple) and str in k.kind:
            return "string or number"
        if isinstance(k.kind, tuple) and list in k.kind:
            return "number or list"
        return {int: "integer", bool: "boolean", str: "string", list: "list"}.get(k.kind, "number")

    for section, keys in SCHEMA.items():
        for name, k in keys.items():
            full = f"{section}.{name}" if section else name
            default = "—" if k.default is None else (f"{k.default:.6g}" if isinstance(k.default, float) else str(k.default).lower() if isinstance(k.default, bool) else str(k.default))
            lines.append(f"| `{full}` | {kind(k)} | {k.unit} | {k.allowed} | {default} | {k.doc} |")
    for name, k in POINT.items():
        default = "—" if k.default is None else (f"{k.default:.6g}" if isinstance(k.default, float) else str(k.default))
        lines.append(f"| `points[].{name}` | {kind(k)} | {k.unit} | {k.allowed} | {default} | {k.doc} |")
    return "\n".join(lines)
