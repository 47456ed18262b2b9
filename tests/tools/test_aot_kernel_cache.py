"""tools/aot_kernel_cache.py: CUDA binaries compiled on CPU land where a CUDA device looks them up."""

import subprocess
import sys

import pytest
import warp as wp

from newton_stairs.config import REPO_ROOT


@pytest.fixture(scope="module")
def tool(load_tool):
    return load_tool("aot_kernel_cache")


def nvrtc_available() -> bool:
    wp.init()
    return bool(wp._src.context.runtime.nvrtc_supported_archs)


@pytest.mark.skipif(not nvrtc_available(), reason="this Warp build has no NVRTC")
def test_compiles_a_module_into_the_path_a_cuda_device_loads(tool, tmp_path):
    import newton_stairs.kernels.contact_gate as contact_gate

    module = wp.get_module(contact_gate.__name__)
    compiled, kept = tool.compile_modules([module], tmp_path, 90)
    assert (compiled, kept) == (1, 0)
    # Module.load on an sm_90 device reads <cache>/<identifier at the launch block size>/<output name>
    ident = module.get_module_identifier(module.options["block_dim"])
    name = module._get_compile_output_name(None, output_arch=90, use_ptx=False)
    assert name == f"{ident}.sm90.cubin"
    cubin = tmp_path / ident / name
    assert cubin.stat().st_size > 0
    assert (tmp_path / ident / f"{ident}.meta").is_file()
    # the CPU identifier (block size 1) is another folder: only the CUDA one is written
    assert module.get_module_identifier(1) != ident
    assert [p.name for p in tmp_path.iterdir()] == [ident]
    # a second pass keeps what is there
    assert tool.compile_modules([module], tmp_path, 90) == (0, 1)


@pytest.mark.parametrize(
    ("flags", "field"),
    [
        (["--out", "x.tar.xz", "--tasks", "walking"], "--tasks"),
        (["--out", "x.tar.gz"], "--out"),
        (["--out", "x.tar.xz", "--base", "missing.tar.xz"], "--base"),
        (["--out", "x.tar.xz", "--arch", "9"], "--arch"),
    ],
)
def test_bad_input_exits_2_naming_the_flag(flags, field, tmp_path):
    result = subprocess.run(
        [sys.executable, str(REPO_ROOT / "tools" / "aot_kernel_cache.py"), *flags],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert lines[-1].startswith(f"error: {field}:"), result.stderr
