"""Compile, on this CPU machine, the CUDA kernels a GPU run needs into a Warp kernel cache to carry there.

A fresh device machine compiles every Warp module it loads that its cache lacks: with the ../shared/gpu
cache of Newton's kernels, this project's modules and the Newton kernels its scenes build still compile
(docs/performance.md: 65.9 s to the first training iteration then, 21 s with every kernel cached).
Warp's NVRTC compiles CUBINs without a GPU, and a module's cache name depends on its code and block size,
not on the machine, so this tool builds each task's environment on CPU Warp (a few worlds, a few steps),
takes every module that ran, compiles it for the GPU architecture with ``wp.compile_aot_module`` and
writes the cache as a .tar.xz that ``tools/gpu_bundle_recut.sh``'s part 3 restores into /root/.cache/warp:

    python tools/aot_kernel_cache.py --base .gpu_bundle/part3/warp-kernel-cache-sm90.tar.xz \
        --out .gpu_bundle/part3/warp-kernel-cache-sm90.tar.xz

``--base`` merges an existing cache (modules already in it are not compiled again). A module Newton builds
only on CUDA (another code path or block size) is not in it and still compiles there. Exit 2 on bad input.
"""

from __future__ import annotations

import dataclasses
import lzma
import sys
import tarfile
import tempfile
import time
from pathlib import Path

import tyro

from newton_stairs.config import TASKS, ConfigError, check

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


def run_modules(args: Args) -> list:
    """Build and step each environment on CPU; the Warp modules that were loaded, in name order."""
    import torch
    import warp as wp

    from newton_stairs.env.stairs_env import StairsEnv

    for cfg in env_configs(args):
        env = StairsEnv(cfg, "cpu")
        env.reset(seed=0)
        generator = torch.Generator().manual_seed(0)
        for _ in range(args.steps):
            env.step(torch.rand((env.num_envs, env.num_actions), generator=generator) * 2 - 1)
    modules = wp._src.context.user_modules.values()
    return sorted((m for m in modules if m.execs), key=lambda m: m.name)


def compile_modules(modules, cache: Path, arch: int) -> tuple[int, int]:
    """Compile each Warp module for ``arch`` into ``cache/<its identifier>/``, where a CUDA device of that
    architecture looks it up (the identifier at the module's block size, as launches use); modules whose
    CUBIN is there already are kept. Returns (compiled, kept)."""
    import warp as wp

    compiled = kept = 0
    for module in modules:
        ident = module.get_module_identifier(module.options["block_dim"])
        if list((cache / ident).glob(f"*.sm{arch}.cubin")):
            kept += 1
            continue
        wp.compile_aot_module(module, arch=arch, module_dir=cache / ident)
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
            f"{len(modules)} modules ran on CPU: {compiled} compiled for sm{args.arch} in {seconds:.1f} s, "
            f"{kept} already in the cache; wrote {args.out} ({args.out.stat().st_size / 2**20:.1f} MiB)"
        )


if __name__ == "__main__":
    try:
        main(tyro.cli(Args))
    except ConfigError as err:
        print(f"error: --{err.field}: {err.message}", file=sys.stderr)
        raise SystemExit(2) from None
