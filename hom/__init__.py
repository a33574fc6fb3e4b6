"""hom: two walking droplets launched at each other, on NVIDIA Warp.

Data flows one way: config (hom.config) -> plan (hom.plan) -> engine (hom.engine, on the Warp
kernels of hom.kernels) -> store (hom.store) -> analysis (hom.analysis) -> plots (hom.plots).
hom.runner runs a sweep; hom.rerun steps stored realisations again; hom.cli is the ``hom``
command. ``hom.simulate``, ``hom.Ensemble``, ``hom.Numerics``, ``hom.ModelParams`` and
``hom.from_bath`` are loaded on first use, so ``import hom`` does not load Warp.
"""

__version__ = "0.1.0"

_LAZY = {"simulate": "hom.engine", "Ensemble": "hom.engine", "Numerics": "hom.numerics",
         "ModelParams": "hom.params", "from_bath": "hom.params"}


def __getattr__(name):
    import importlib

    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'hom' has no attribute {name!r}")
