"""The kernels build for a CUDA GPU: Warp's bundled NVRTC compiles every kernel module to an H100
(sm_90) binary here, with no GPU and no driver. Running there is not tested (no GPU is lent)."""

import re

import pytest
import warp as wp

from hom.device import init_warp
from hom.kernels import probe, walker

#: NVIDIA H100's compute capability, the card a lent device machine has.
H100_ARCH = 90


def _cuda_arch_available() -> bool:
    init_warp("cpu")
    return H100_ARCH in wp.get_cuda_supported_archs()


@pytest.mark.skipif(not _cuda_arch_available(), reason="this Warp build has no NVRTC for sm_90")
@pytest.mark.parametrize("module", [walker, probe], ids=lambda m: m.__name__.rsplit(".", 1)[-1])
def test_kernel_module_compiles_to_an_h100_binary(module, tmp_path):
    paths = wp.compile_aot_module(module, arch=H100_ARCH, module_dir=tmp_path, use_ptx=False)
    assert len(paths) == 1 and paths[0].suffix == ".cubin" and paths[0].stat().st_size > 0
    # every kernel of the module is in the binary as a CUDA entry point
    entries = set(re.findall(rb"\.text\.(\w+?)_[0-9a-f]{8}_cuda_kernel_forward\x00", paths[0].read_bytes()))
    kernels = set(wp.get_module(module.__name__).kernels)
    assert kernels and {k.encode() for k in kernels} <= entries, (kernels, entries)
