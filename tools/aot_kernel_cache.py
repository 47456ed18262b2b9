"""Compile, on this CPU machine, the CUDA kernels a GPU run needs into a Warp kernel cache to carry there.

A fresh device machine compiles every Warp module it loads that its cache lacks: with the ../shared/gpu
cache of Newton's kernels, this project's modules and the Newton kernels its scenes build still compile
(docs/performance.md: 65.9 s to the first training iteration then, 21 s with every kernel cached).
Warp's NVRTC compiles CUBINs without a GPU, and a module's cache name depends on its code and block size,
not on the machine, so this tool builds each task's environment on CPU Warp (a few worlds, a few steps),
takes every module that ran, compiles it for the GPU architecture (``wp.compile_aot_module``'s compile) and
writes the cache as a .tar.xz that ``tools/gpu_bundle_recut.sh``'s part 3 restores into /root/.cache/warp:

    python tools/aot_kernel_cache.py --base .gpu_bundle/part3/warp-kernel-cache-sm90.tar.xz \
        --out .gpu_bundle/part3/warp-kernel-cache-sm90.tar.xz

The block size is part of the name, and CPU Warp launches everything at block size 1, so the tool records
the block size each ``wp.launch`` / ``wp.launch_tiled`` asks for and compiles the module at the size a CUDA
launch of the same call uses (MuJoCo-Warp's tiled Cholesky and line-search kernels ask for 32, 64 or 128;
a launch that asks for none runs at 256). ``--base`` merges an existing cache (modules already in it are
not compiled again). A module Newton builds only on CUDA (another code path) is not in it and still
compiles there. Exit 2 on bad input.
"""

from __future__ import annotations

import contextlib
import dataclasses
import lzma
import tarfile
import tempfile
import time
from pathlib import Path

from newton_stairs.config import TASKS, check, tool_main

TASK_NAMES = ("wheeled-stairs-teacher", "wheeled-stairs", "biped-stairs")


@dataclasses.dataclass(frozen=True)
class Args:
    out: Path
    """Writes the kernel cache here (.tar.xz, entries under the Warp version, as /root/.cache/warp holds them)."""
    base: Path | None = None
    """An existing cache .tar.xz to merge (e.g. the ../shared/gpu bundle's); it may be the same path as --out."""
    arch: int = 90
    """CUDA compute capability to compile for (90: H100 and H200)."""
    tasks: tuple[str, ...] = TASK_NAMES
    """Tasks whose environments are built and stepped (all their modules are compiled)."""
    height_scan_px: tuple[float, ...] = (0.0, 0.75)
    """Biped scan lengths to build: the scan's size changes no kernel code, but each one is stepped once."""
    worlds: int = 2
    """Worlds per environment (the kernels do not depend on the count)."""
    steps: int = 3
    """Control steps with random actions per environment, after its reset."""


def check_args(args: Args) -> None:
    unknown = [t for t in args.tasks if t not in TASKS]
    check(not unknown, "tasks", f"unknown task(s) {', '.join(unknown)}; choose from {', '.join(TASKS)}")
    check(
        args.base is None or args.base.is_file(),
        "base",
        f"{args.base} is not a file; give a cache .tar.xz or leave the flag out",
    )
    check(args.out.name.endswith(".tar.xz"), "out", f"must end in .tar.xz, got {args.out.name}")
    check(args.arch >= 50, "arch", f"must be a CUDA compute capability such as 90, got {args.arch}")
    check(args.worlds >= 1, "worlds", f"must be >= 1, got {args.worlds}")
    check(args.steps >= 1, "steps", f"must be >= 1, got {args.steps}")


def env_configs(args: Args) -> list:
    cfgs = []
    for name in args.tasks:
        cfg = dataclasses.replace(TASKS[name](), num_envs=args.worlds)
        if name == "biped-stairs":
            scans = [dataclasses.replace(cfg.obs, height_scan_px=p) for p in args.height_scan_px]
            cfgs += [dataclasses.replace(cfg, obs=obs) for obs in scans]
        else:
            cfgs.append(cfg)
    return cfgs


CUDA_DEFAULT_BLOCK_DIM = 256
"""Block size of a CUDA launch that asks for none (or for <= 0), as Warp 1.19 resolves it."""


@contextlib.contextmanager
def recorded_block_dims():
    """While open, every ``wp.launch`` / ``wp.launch_tiled`` call records, per Warp module, the block size a
    CUDA launch of that call would use: yields {module name: (module, {block sizes})}."""
    import warp as wp

    seen: dict[str, tuple] = {}
    launch, launch_tiled = wp.launch, wp.launch_tiled

    def note(args: tuple, kwargs: dict) -> None:
        kernel = kwargs["kernel"] if "kernel" in kwargs else args[0]
        module = getattr(kernel, "module", None)
        if module is not None:
            asked = kwargs.get("block_dim")
            size = asked if asked is not None and asked > 0 else CUDA_DEFAULT_BLOCK_DIM
            seen.setdefault(module.name, (module, set()))[1].add(size)

    def recording_launch(*args, **kwargs):
        note(args, kwargs)
        return launch(*args, **kwargs)

    def recording_launch_tiled(*args, **kwargs):
        note(args, kwargs)
        return launch_tiled(*args, **kwargs)

    wp.launch, wp.launch_tiled = recording_launch, recording_launch_tiled
    try:
        yield seen
    finally:
        wp.launch, wp.launch_tiled = launch, launch_tiled


def run_modules(args: Args) -> list:
    """Build and step each environment on CPU; [(module, CUDA block sizes)] of every Warp module that was
    loaded, in name order (a module launched only by Warp itself, not through ``wp.launch``, gets its own
    default block size)."""
    import torch
    import warp as wp

    from newton_stairs.env.stairs_env import StairsEnv

    with recorded_block_dims() as launched:
        for cfg in env_configs(args):
            env = StairsEnv(cfg, "cpu")
            env.reset(seed=0)
            generator = torch.Generator().manual_seed(0)
            for _ in range(args.steps):
                env.step(torch.rand((env.num_envs, env.num_actions), generator=generator) * 2 - 1)
    modules = sorted((m for m in wp._src.context.user_modules.values() if m.execs), key=lambda m: m.name)
    return [(m, sorted(launched[m.name][1]) if m.name in launched else [m.options["block_dim"]]) for m in modules]


def compile_modules(modules, cache: Path, arch: int) -> tuple[int, int]:
    """Compile each (module, block sizes) for ``arch`` into ``cache/<identifier at that block size>/`` with
    the binary and metadata names a CUDA device of that architecture looks up (``Module.load``'s); variants
    whose CUBIN is there already are kept. Returns (compiled, kept), counted per block size."""

    compiled = kept = 0
    for module, block_dims in modules:
        for block_dim in block_dims:
            ident = module.get_module_identifier(block_dim)
            if list((cache / ident).glob(f"*.sm{arch}.cubin")):
                kept += 1
                continue
            module.get_module_hash(block_dim)  # resolves this variant's options, as Module.load does
            options = module.resolved_options[block_dim]
            # what wp.compile_aot_module does, at this block size instead of the module's default
            module._compile(None, cache / ident, output_arch=arch, options=options)
            compiled += 1
    return compiled, kept


def main(args: Args) -> None:
    check_args(args)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        if args.base is not None:
            with tarfile.open(args.base, "r:xz") as tar:
                tar.extractall(root, filter="data")
        import warp as wp

        wp.init()  # CPU modules compile into (or load from) the usual cache; the CUDA ones go to root
        cache = root / wp.__version__
        modules = run_modules(args)
        start = time.perf_counter()
        compiled, kept = compile_modules(modules, cache, args.arch)
        seconds = time.perf_counter() - start
        args.out.parent.mkdir(parents=True, exist_ok=True)
        partial = args.out.with_name(args.out.name + ".partial")
        with lzma.open(partial, "wb", preset=3) as xz, tarfile.open(fileobj=xz, mode="w") as tar:
            for path in sorted(cache.rglob("*")):
                if path.is_file():
                    tar.add(path, arcname=str(path.relative_to(root)))
        partial.replace(args.out)
        print(
            f"{len(modules)} modules ran on CPU: {compiled} module variants (module x launch block size) "
            f"compiled for sm{args.arch} in {seconds:.1f} s, {kept} already in the cache; "
            f"wrote {args.out} ({args.out.stat().st_size / 2**20:.1f} MiB)"
        )


if __name__ == "__main__":
    tool_main(main, Args)
