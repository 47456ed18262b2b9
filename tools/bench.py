"""One benchmark, one run, one table: raw Newton stepping, ``StairsEnv.step`` and rsl-rl training, per world count.

    python tools/bench.py --device cuda:0 --cold --json results/bench_gpu.json                 # GPU run
    python tools/bench.py --device cuda:0 --teacher-checkpoint runs/wheeled-stairs-teacher/teacher/seed0/model_1499.pt
    python tools/bench.py --device cpu --worlds 4 --steps 5 --iterations 1 --tiny               # CPU smoke

For each task and world count one env is built and measured, all in env-steps/s (worlds x control steps / s):

- raw: ``env.scene.step()`` (physics substeps + contact sensors, no env kernels);
- env: ``StairsEnv.step`` with random torch actions (action copy + graph replay + torch log);
- train: ``make_runner(...).learn(k)``: whole rsl-rl PPO iterations (collection + update), once per algorithm
  (ppo; gated-ppo-bc too when ``--teacher-checkpoint`` is given).

A second, instrumented ``learn`` splits one iteration (seconds per iteration) into simulation (raw step time x
steps, capped at the measured env-step time), env kernels (measured ``env.step`` minus simulation), policy
inference (``alg.act``), learner (``alg.compute_returns`` + ``alg.update``) and other (storage, logging, the
rest); each wrapped call is closed by a device sync, for this measurement only. Peak memory is torch's
``max_memory_allocated`` and Warp's mempool high-water mark (process-wide) on CUDA, "n/a" on CPU. ``--cold``
times two subprocesses from start to their first finished training iteration (1 iteration at the smallest
world count): one with ``WARP_CACHE_PATH`` at a fresh empty folder (cold kernel cache), one with the normal
cache (warm).
"""

from __future__ import annotations

import contextlib
import dataclasses
import io
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import tyro

from newton_stairs.config import AlgoCfg

TINY = {"hidden_dims": (32, 32), "num_steps_per_env": 4}
"""--tiny: a small model and short rollouts, for the CPU smoke run."""

LEARNER_LEVERS = {
    "tf32": {"matmul_precision": "high"},
    "bf16": {"use_mixed_precision": True},
    "tf32_bf16": {"matmul_precision": "high", "use_mixed_precision": True},
    "minibatch2": {"num_mini_batches": 2},
    "epochs3": {"num_learning_epochs": 3},
    "compile": {"torch_compile_mode": "default"},
    "bc_separate": {},
}
"""--levers that change the learner only: extra training rows on the same env (AlgoCfg fields). ``bc_separate``
turns off PPO-BC's fused BC gradient (``PPOBC.fuse_bc``), the lever's before."""

SIM_LEVERS = {
    "ls20": {"ls_iterations": 20},
    "no_multiccd": {"enable_multiccd": False},
    "ncon16": {"nconmax": 16, "njmax": 96},
}
"""--levers that change the solver: a new env per lever (SimCfg fields), raw / env / training rows."""


@dataclass
class Args:
    worlds: tuple[int, ...] = (1024, 4096, 8192)
    tasks: tuple[str, ...] = ("wheeled-stairs",)
    steps: int = 200
    """Timed control steps per raw / env measurement."""
    iterations: int = 5
    """Timed training iterations per algorithm (after --warmup-iterations untimed ones)."""
    warmup: int = 20
    """Untimed control steps before each raw / env measurement."""
    warmup_iterations: int = 1
    device: str | None = None
    """Warp device; default Warp's preferred one."""
    height_scan_px: float | None = None
    """Override the policy's height-scan P_x [m] (e.g. 1.25; the wheeled task has none by default)."""
    teacher_checkpoint: Path | None = None
    """Adds a gated-ppo-bc training row (wheeled-stairs only)."""
    ls_iterations: int | None = None
    """Override SimCfg.ls_iterations (MuJoCo line-search iterations; the task's default 10)."""
    nconmax: int | None = None
    """Override SimCfg.nconmax (MuJoCo contacts per world; default: Newton / MuJoCo-Warp size it)."""
    njmax: int | None = None
    """Override SimCfg.njmax (constraint rows per world)."""
    multiccd: bool | None = None
    """Override SimCfg.enable_multiccd (default on: two contact points per wheel-box pair)."""
    levers: tuple[str, ...] = ()
    """Speed levers measured against the baseline rows in the same run (LEARNER_LEVERS, SIM_LEVERS)."""
    lever_worlds: tuple[int, ...] | None = None
    """World counts the levers run at (default: all of --worlds)."""
    cold: bool = False
    """Also time cold (empty kernel cache) and warm start to the first iteration, in subprocesses."""
    tiny: bool = False
    """Hidden dims (32, 32) and 4 steps per env (overrides --algo-cfg)."""
    algo_cfg: AlgoCfg = AlgoCfg()
    json: Path | None = None


def _commit() -> str:
    """NEWTON_STAIRS_COMMIT when set (the GPU machine's copy of the tree has a stale .git), else git's HEAD."""
    if os.getenv("NEWTON_STAIRS_COMMIT"):
        return os.environ["NEWTON_STAIRS_COMMIT"]
    try:
        return subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "unknown"


def _sync(device) -> None:
    import torch
    import warp as wp

    wp.synchronize_device(device)
    if device.is_cuda:
        torch.cuda.synchronize()


def _rate(step, args: Args, n: int, device) -> float:
    """env-steps/s of ``step(k)`` over ``args.steps`` calls after ``args.warmup`` untimed ones."""
    for k in range(args.warmup):
        step(k)
    _sync(device)
    start = time.perf_counter()
    for k in range(args.steps):
        step(args.warmup + k)
    _sync(device)
    return args.steps * n / (time.perf_counter() - start)


def _env_cfg(task: str, n: int, args: Args, lever: dict | None = None):
    from newton_stairs.config import TASKS

    cfg = dataclasses.replace(TASKS[task](), num_envs=n)
    if args.height_scan_px is not None:
        cfg = dataclasses.replace(cfg, obs=dataclasses.replace(cfg.obs, height_scan_px=args.height_scan_px))
    return dataclasses.replace(cfg, sim=dataclasses.replace(cfg.sim, **(_sim_overrides(args) | (lever or {}))))


def _sim_overrides(args: Args) -> dict:
    """The solver levers set on the command line, as SimCfg fields."""
    given = {"ls_iterations": args.ls_iterations, "nconmax": args.nconmax, "njmax": args.njmax}
    given["enable_multiccd"] = args.multiccd
    return {k: v for k, v in given.items() if v is not None}


def _algo_cfg(args: Args, lever: str | None = None) -> AlgoCfg:
    cfg = dataclasses.replace(args.algo_cfg, **TINY) if args.tiny else args.algo_cfg
    return dataclasses.replace(cfg, **LEARNER_LEVERS[lever]) if lever else cfg


def check_levers(levers: tuple[str, ...]) -> None:
    """A one-line error for an unknown lever name, listing the known ones."""
    unknown = [name for name in levers if name not in LEARNER_LEVERS | SIM_LEVERS]
    if unknown:
        known = ", ".join([*LEARNER_LEVERS, *SIM_LEVERS])
        raise SystemExit(f"--levers: unknown {', '.join(unknown)}; choose from {known}")


def _timed(fn, bucket: list, device):
    """``fn`` whose synced wall time is added to ``bucket[0]``."""

    def wrapper(*a, **kw):
        _sync(device)
        start = time.perf_counter()
        out = fn(*a, **kw)
        _sync(device)
        bucket[0] += time.perf_counter() - start
        return out

    return wrapper


def _train(env, task: str, algo: str, args: Args, device, raw_rate: float, lever: str | None = None) -> dict:
    """Training rate of whole iterations, then an instrumented run for the split of one iteration."""
    import torch

    from newton_stairs.runner import TrainCfg, make_runner

    cfg = TrainCfg(
        task=task,
        algo=algo,
        num_envs=env.num_envs,
        device=str(device),
        teacher_checkpoint=args.teacher_checkpoint if algo != "ppo" else None,
        algo_cfg=_algo_cfg(args, lever),
    )
    torch.manual_seed(0)
    runner = make_runner(cfg, env, None, str(device))
    if lever == "bc_separate":
        runner.alg.fuse_bc = False
    n, steps_per_it = env.num_envs, cfg.algo_cfg.num_steps_per_env
    with contextlib.redirect_stdout(io.StringIO()):  # rsl-rl prints a block per iteration
        runner.learn(args.warmup_iterations)
        _sync(device)
        start = time.perf_counter()
        runner.learn(args.iterations)
        _sync(device)
        elapsed = time.perf_counter() - start
        buckets = {k: [0.0] for k in ("env", "act", "learn")}
        alg = runner.alg
        env.step = _timed(env.step, buckets["env"], device)
        alg.act = _timed(alg.act, buckets["act"], device)
        alg.compute_returns = _timed(alg.compute_returns, buckets["learn"], device)
        alg.update = _timed(alg.update, buckets["learn"], device)
        _sync(device)
        start = time.perf_counter()
        try:
            runner.learn(args.iterations)
            _sync(device)
        finally:
            del env.step  # the timing wrapper goes; StairsEnv.step is back
        total = (time.perf_counter() - start) / args.iterations
    per_it = {k: v[0] / args.iterations for k, v in buckets.items()}
    sim = min(steps_per_it * n / raw_rate, per_it["env"])
    split = {
        "simulation_s": sim,
        "env_kernels_s": per_it["env"] - sim,
        "policy_s": per_it["act"],
        "learner_s": per_it["learn"],
        "other_s": max(0.0, total - per_it["env"] - per_it["act"] - per_it["learn"]),
        "iteration_s": total,
    }
    return {
        "algo": algo,
        "train_env_steps_per_s": round(args.iterations * steps_per_it * n / elapsed),
        "split": {k: round(v, 6) for k, v in split.items()},
    }


def _start_time(args: Args, cold: bool) -> float:
    """Seconds from a fresh process's start to its first finished training iteration."""
    n = min(args.worlds)
    env_cfg = dataclasses.asdict(_env_cfg(args.tasks[0], n, args).obs)
    algo = dataclasses.asdict(_algo_cfg(args))
    code = (
        "import dataclasses, sys, json\n"
        "from newton_stairs.config import AlgoCfg\n"
        "from newton_stairs.runner import TrainCfg, env_cfg_for, train\n"
        "a = json.loads(sys.argv[1])\n"
        "algo = AlgoCfg(**{k: tuple(v) if isinstance(v, list) else v for k, v in a['algo'].items()})\n"
        "cfg = TrainCfg(task=a['task'], num_envs=a['n'], max_iterations=1, device=a['device'],"
        " run_dir=a['run_dir'], algo_cfg=algo)\n"
        "env = env_cfg_for(cfg)\n"
        "env = dataclasses.replace(env, obs=dataclasses.replace(env.obs, height_scan_px=a['px']))\n"
        "train(cfg, progress=lambda s: None, env_cfg=env)\n"
    )
    with tempfile.TemporaryDirectory() as tmp:
        payload = {
            "task": args.tasks[0],
            "n": n,
            "device": args.device or "auto",
            "run_dir": str(Path(tmp) / "run"),
            "algo": algo,
            "px": env_cfg["height_scan_px"],
        }
        environ = dict(os.environ)
        if cold:
            environ["WARP_CACHE_PATH"] = str(Path(tmp) / "kernel_cache")
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-c", code, json.dumps(payload)], env=environ, check=True, stdout=subprocess.DEVNULL
        )
        return round(time.perf_counter() - start, 1)


def _mem(device) -> tuple[float | None, float | None]:
    """Peak torch / Warp-mempool GPU memory [GiB] (None on the CPU)."""
    if not device.is_cuda:
        return None, None
    import torch
    import warp as wp

    gib = 1024**3
    torch_peak = torch.cuda.max_memory_allocated(torch.device("cuda", device.ordinal)) / gib
    warp_peak = wp.get_mempool_used_mem_high(device) / gib if wp.is_mempool_enabled(device) else None
    return round(torch_peak, 2), None if warp_peak is None else round(warp_peak, 2)


def _measure(task: str, n: int, algos: list[str], args: Args, device, sim_lever, learner_levers) -> list[dict]:
    """One env: raw and env rates, then a training row per algorithm, baseline learner and each learner lever."""
    import torch

    from newton_stairs.env import StairsEnv

    if device.is_cuda:
        torch.zeros(1, device=f"cuda:{device.ordinal}")  # torch's CUDA state exists before the reset
        torch.cuda.reset_peak_memory_stats(torch.device("cuda", device.ordinal))
    t0 = time.perf_counter()
    env = StairsEnv(_env_cfg(task, n, args, SIM_LEVERS.get(sim_lever)), str(device))
    build = time.perf_counter() - t0
    gen = torch.Generator(device=env.device).manual_seed(0)
    actions = torch.randn(args.steps + args.warmup, n, env.num_actions, device=env.device, generator=gen)
    raw = _rate(lambda k, env=env: env.scene.step(), args, n, device)
    full = _rate(lambda k, env=env, actions=actions: env.step(actions[k]), args, n, device)
    del actions
    rows = []
    for learner_lever in [None, *learner_levers]:
        for algo in algos:
            if learner_lever == "bc_separate" and algo == "ppo":
                continue  # PPO has no BC term
            trained = _train(env, task, algo, args, device, raw, learner_lever)
            torch_gib, warp_gib = _mem(device)
            rows.append(
                {
                    "task": task,
                    "worlds": n,
                    "lever": sim_lever or learner_lever or "baseline",
                    "build_s": round(build, 1),
                    "raw_env_steps_per_s": round(raw),
                    "env_env_steps_per_s": round(full),
                    **trained,
                    "env_over_raw": round(full / raw, 3),
                    "train_over_env": round(trained["train_env_steps_per_s"] / full, 3),
                    "torch_peak_gib": torch_gib,
                    "warp_mempool_peak_gib": warp_gib,
                }
            )
            print(rows[-1], flush=True)
    del env
    return rows


def _fmt(value, spec: str = ",") -> str:
    return "n/a" if value is None else format(value, spec)


def main(args: Args) -> dict:
    import warp as wp

    check_levers(args.levers)
    wp.config.log_level = wp.LOG_WARNING
    device = wp.get_device(args.device)
    meta = _meta(args, device)
    result = {"meta": meta, "rows": [], "start": None}
    for task in args.tasks:
        algos = ["ppo"] + (["gated-ppo-bc"] if args.teacher_checkpoint is not None and task == "wheeled-stairs" else [])
        for n in args.worlds:
            levers = args.levers if args.lever_worlds is None or n in args.lever_worlds else ()
            for sim_lever in [None, *(name for name in levers if name in SIM_LEVERS)]:
                # one env per solver setting; the learner levers reuse the baseline env
                learner_levers = [name for name in levers if name in LEARNER_LEVERS] if sim_lever is None else []
                result["rows"] += _measure(task, n, algos, args, device, sim_lever, learner_levers)
                _write(args, result)  # after every env: a run cut short keeps what it measured
    if args.cold:
        start = {"worlds": min(args.worlds), "cold_s": _start_time(args, True), "warm_s": _start_time(args, False)}
        result["start"] = start
    print(
        f"\ndevice {device} ({meta['device_name']}), commit {meta['commit']}, worlds {meta['worlds']}, "
        f"{args.steps} timed steps, {args.iterations} timed iterations x {meta['num_steps_per_env']} steps, "
        f"hidden {meta['hidden_dims']}"
    )
    print(
        "| task | worlds | lever | algo | raw [env-steps/s] | env [env-steps/s] | train [env-steps/s] | env / raw | "
        "train / env | sim [ms/it] | env kernels [ms/it] | policy [ms/it] | learner [ms/it] | other [ms/it] | "
        "torch peak [GiB] | warp peak [GiB] |"
    )
    print("|---|---:|---|---|" + "---:|" * 12)
    for r in result["rows"]:
        s = {k: f"{1e3 * v:.1f}" for k, v in r["split"].items()}
        print(
            f"| {r['task']} | {r['worlds']} | {r['lever']} | {r['algo']} | {r['raw_env_steps_per_s']:,} | "
            f"{r['env_env_steps_per_s']:,} | {r['train_env_steps_per_s']:,} | {r['env_over_raw']:.2f} | "
            f"{r['train_over_env']:.2f} | {s['simulation_s']} | {s['env_kernels_s']} | {s['policy_s']} | "
            f"{s['learner_s']} | {s['other_s']} | {_fmt(r['torch_peak_gib'])} | {_fmt(r['warp_mempool_peak_gib'])} |"
        )
    if result["start"] is not None:
        cold, warm, worlds = result["start"]["cold_s"], result["start"]["warm_s"], result["start"]["worlds"]
        print(f"\nstart to first iteration ({worlds} worlds): cold {cold} s, warm {warm} s")
    _write(args, result)
    return result


def _meta(args: Args, device) -> dict:
    a = _algo_cfg(args)
    return {
        "device": str(device),
        "device_name": device.name if device.is_cuda else (platform.processor() or platform.machine()),
        "commit": _commit(),
        "worlds": list(args.worlds),
        "steps": args.steps,
        "iterations": args.iterations,
        "num_steps_per_env": a.num_steps_per_env,
        "hidden_dims": list(a.hidden_dims),
        "height_scan_px": args.height_scan_px,
        "sim_overrides": _sim_overrides(args),
        "levers": {name: {**LEARNER_LEVERS, **SIM_LEVERS}[name] for name in args.levers},
        "matmul_precision": a.matmul_precision,
        "num_mini_batches": a.num_mini_batches,
        "num_learning_epochs": a.num_learning_epochs,
    }


def _write(args: Args, result: dict) -> None:
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main(tyro.cli(Args))
