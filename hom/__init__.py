"""hom: two walking droplets launched at each other, on NVIDIA Warp.

Data flows one way: config (hom.config) -> plan (hom.plan) -> engine (hom.engine, on the Warp
kernels of hom.kernels) -> store (hom.store) -> analysis (hom.analysis) -> plots (hom.plots).
hom.runner runs a sweep; hom.rerun steps stored realisations again; hom.cli is the ``hom``
command. ``hom.simulate``, ``hom.Ensemble``, ``hom.Numerics``, ``hom.ModelParams`` and
``hom.from_bath`` are loaded on first use, and so are the submodules (``hom.analysis``,
``hom.plots``, ...), so ``import hom`` does not load Warp and ``hom.analysis.probabilities`` works
after a plain ``import hom``.
"""

__version__ = "0.1.0"

_LAZY = {"simulate": "hom.batch", "Ensemble": "hom.engine", "Numerics": "hom.numerics",
         "ModelParams": "hom.params", "from_bath": "hom.params"}


#: The public submodules, importable as attributes of ``hom``.
SUBMODULES = ("analysis", "plots", "config", "params", "sweep", "engine", "numerics", "store", "classify",
              "early_stop", "free_walker", "distinguish", "dips", "diptable", "summary", "batch", "rerun", "animate", "calibration", "bench",
              "reference", "launch", "schema", "errors")


def __getattr__(name):
    import importlib

    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    if name in SUBMODULES:
        return importlib.import_module(f"hom.{name}")
    raise AttributeError(f"module 'hom' has no attribute {name!r}")
