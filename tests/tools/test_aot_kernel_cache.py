"""tools/aot_kernel_cache.py: CUDA binaries compiled on CPU land where a CUDA device looks them up."""

import pytest
import warp as wp


@pytest.fixture(scope="module")
def tool(load_tool):
    return load_tool("aot_kernel_cache")


def nvrtc_available() -> bool:
    wp.init()
    return bool(wp._src.context.runtime.nvrtc_supported_archs)


@wp.kernel
def _double(x: wp.array[float]):
    i = wp.tid()
    x[i] = 2.0 * x[i]


@wp.kernel
def _double_tiled(x: wp.array[float]):
    i, lane = wp.tid()
    if lane == 0:
        x[i] = 2.0 * x[i]


def test_records_the_block_size_each_cuda_launch_would_use(tool):
    x = wp.ones(4, dtype=float, device="cpu")
    launch, launch_tiled = wp.launch, wp.launch_tiled
    with tool.recorded_block_dims() as seen:
        wp.launch(_double, 4, inputs=[x], device="cpu")  # none asked: CUDA runs it at 256
        wp.launch(_double, 4, inputs=[x], device="cpu", block_dim=0)  # <= 0: also 256
        wp.launch(_double, 4, inputs=[x], device="cpu", block_dim=64)
        wp.launch_tiled(_double_tiled, dim=[4], inputs=[x], device="cpu", block_dim=32)
    module, sizes = seen[_double.module.name]
    assert module is _double.module and _double_tiled.module is module
    assert sizes == {256, 64, 32}
    # the launches ran (CPU, block size 1) and Warp's own functions are back
    assert x.numpy().tolist() == [16.0] * 4
    assert (wp.launch, wp.launch_tiled) == (launch, launch_tiled)


@pytest.mark.skipif(not nvrtc_available(), reason="this Warp build has no NVRTC")
def test_compiles_a_module_into_the_path_a_cuda_device_loads(tool, tmp_path):
    import newton_stairs.kernels.contact_gate as contact_gate

    module = wp.get_module(contact_gate.__name__)
    compiled, kept = tool.compile_modules([(module, [64])], tmp_path, 90)
    assert (compiled, kept) == (1, 0)
    # Module.load on an sm_90 device launching at block size 64 reads
    # <cache>/<identifier at 64>/<output name at 64>
    ident = module.get_module_identifier(64)
    name = module._get_compile_output_name(None, output_arch=90, use_ptx=False, block_dim=64)
    assert name == f"{ident}.sm90.cubin"
    cubin = tmp_path / ident / name
    assert cubin.stat().st_size > 0
    assert (tmp_path / ident / f"{ident}.meta").is_file()
    # the identifiers at the default CUDA block size and on CPU (block size 1) are other folders: not written
    assert len({ident, module.get_module_identifier(256), module.get_module_identifier(1)}) == 3
    assert [p.name for p in tmp_path.iterdir()] == [ident]
    # a second pass keeps what is there
    assert tool.compile_modules([(module, [64])], tmp_path, 90) == (0, 1)


@pytest.mark.parametrize(
    ("flags", "field"),
    [
        (["--out", "x.tar.xz", "--tasks", "walking"], "--tasks"),
        (["--out", "x.tar.gz"], "--out"),
        (["--out", "x.tar.xz", "--base", "missing.tar.xz"], "--base"),
        (["--out", "x.tar.xz", "--arch", "9"], "--arch"),
    ],
)
def test_bad_input_exits_2_naming_the_flag(flags, field, tmp_path, run_tool):
    result = run_tool("aot_kernel_cache", flags, tmp_path)
    assert result.returncode == 2
    lines = result.stderr.strip().splitlines()
    assert lines[-1].startswith(f"error: {field}:"), result.stderr
