"""The kernels build for a CUDA GPU: Warp's bundled NVRTC compiles every kernel module to an
sm_90 (H100) binary with no GPU and no driver, through Warp's public ahead-of-time API and into
Warp's own kernel cache (a second run finds it there)."""

import pytest
import warp as wp

from hom.device import init_warp
from hom.kernels import multistep, probe, walker

#: Compute capability of the CUDA card the build targets (an NVIDIA H100).
CUDA_ARCH = 90


def _cuda_arch_available() -> bool:
    init_warp("cpu")
    return CUDA_ARCH in wp.get_cuda_supported_archs()


@pytest.mark.skipif(not _cuda_arch_available(), reason="this Warp build has no NVRTC for sm_90")
@pytest.mark.parametrize("module", [walker, multistep, probe], ids=lambda m: m.__name__.rsplit(".", 1)[-1])
def test_kernel_module_compiles_to_a_cuda_binary(module):
    paths = wp.compile_aot_module(module, arch=CUDA_ARCH, use_ptx=False)
    assert len(paths) == 1 and paths[0].stat().st_size > 0
    binary = paths[0].read_bytes()
    found = list(vars(module).values())
    found += [v for d in found if isinstance(d, dict) for v in d.values()]  # kernels kept in a table
    kernels = [k for k in found if isinstance(k, wp.Kernel)]
    assert kernels
    for kernel in kernels:  # every kernel of the module is in the binary under its own name
        assert kernel.key.encode() in binary, kernel.key
