import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
os.environ.setdefault("HOM_KERNEL_CACHE", str(ROOT / ".warp-cache"))
os.environ.setdefault("MPLBACKEND", "Agg")

import pytest  # noqa: E402


@pytest.fixture(scope="session")
def point_c():
    from hom.paper import PAPER_POINTS
    from hom.params import from_bath

    return from_bath(**PAPER_POINTS["C"], drag=0.17).params


@pytest.fixture(scope="session")
def tool_module():
    """tools/<name>.py loaded as a module (the tools are scripts, not a package)."""
    import importlib.util

    def load(name: str):
        spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return module

    return load
