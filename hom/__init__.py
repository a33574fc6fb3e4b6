"""hom: two walking droplets launched at each other, on NVIDIA Warp.

Host code: parameters (hom.params), launch geometry (hom.launch), ensemble stepping
(hom.engine), classification (hom.classify), sweeps (hom.sweep), analysis (hom.analysis)
and plots (hom.plots). Warp device code lives in the top-level ``kernels`` package.
"""

__version__ = "0.1.0"


def __getattr__(name):  # light imports: ``hom.simulate`` etc. without loading Warp up front
    if name in ("simulate", "Ensemble", "Numerics"):
        from hom import engine

        return getattr(engine, name)
    if name in ("ModelParams", "from_bath"):
        from hom import params

        return getattr(params, name)
    if name == "classify":
        from hom.classify import classify

        return classify
    if name in ("launch", "params", "engine", "analysis", "plots", "sweep", "config"):
        import importlib

        return importlib.import_module(f"hom.{name}")
    raise AttributeError(name)
