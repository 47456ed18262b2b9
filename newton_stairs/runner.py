"""Training runs: our config -> rsl-rl's dict, run folders, atomic checkpoints, resume, export.

A run folder ``runs/<task>/<algo>/<name>/`` holds ``config.json`` (the resolved config), rsl-rl's
TensorBoard logs and ``model_<iteration>.pt`` checkpoints (written to a temporary file and renamed, so an
interrupted run never leaves a truncated checkpoint). Starting ``train`` again on the same folder resumes
from its newest checkpoint and continues the iteration count.
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
from dataclasses import dataclass
from pathlib import Path

from newton_stairs.config import REPO_ROOT, TASKS, AlgoCfg, AlgoName, ConfigError, EnvCfg, check

ALGO_TASK = {"teacher": "wheeled-stairs-teacher"}
"""Algorithms that train on a task of their own: the teacher learns with the wheels held."""


@dataclass(frozen=True)
class TrainCfg:
    """One training run."""

    task: str = "wheeled-stairs"
    algo: AlgoName = "ppo"
    num_envs: int = 4096
    max_iterations: int = 1500
    seed: int = 0
    device: str = "auto"
    """"auto" takes cuda:0 when a GPU is present, else cpu."""
    teacher_checkpoint: Path | None = None
    """Frozen teacher for ppo-bc / gated-ppo-bc (a checkpoint of a teacher run)."""
    run_dir: Path | None = None
    """None: runs/<task>/<algo>/seed<seed>; an existing folder with checkpoints is resumed."""
    save_interval: int = 100
    algo_cfg: AlgoCfg = AlgoCfg()

    def __post_init__(self):
        check(self.task in TASKS, "task", f"must be one of {', '.join(TASKS)}, got {self.task!r}")
        check(self.num_envs > 0, "num_envs", f"must be > 0, got {self.num_envs}")
        check(self.max_iterations > 0, "max_iterations", f"must be > 0, got {self.max_iterations}")
        check(self.save_interval > 0, "save_interval", f"must be > 0, got {self.save_interval}")
        if self.algo in ("ppo-bc", "gated-ppo-bc"):
            check(
                self.task == "wheeled-stairs", "task", f"{self.algo} trains the wheeled-stairs student, got {self.task}"
            )
            check(self.teacher_checkpoint is not None, "teacher_checkpoint", f"is required by --algo {self.algo}")
            check(
                Path(self.teacher_checkpoint).is_file(),
                "teacher_checkpoint",
                f"no such file: {self.teacher_checkpoint}",
            )
        if self.algo == "teacher":
            check(
                self.task in ("wheeled-stairs", "wheeled-stairs-teacher"), "task", "the teacher is the wheeled biped's"
            )

    @property
    def env_task(self) -> str:
        return ALGO_TASK.get(self.algo, self.task)

    @property
    def resolved_run_dir(self) -> Path:
        if self.run_dir is not None:
            return Path(self.run_dir)
        return REPO_ROOT / "runs" / self.env_task / self.algo / f"seed{self.seed}"


@dataclasses.dataclass(frozen=True)
class Distributed:
    """This process's place in a torchrun launch (torch.distributed's environment variables)."""

    rank: int
    local_rank: int
    world_size: int


def distributed_context() -> Distributed | None:
    """The torchrun launch this process belongs to (WORLD_SIZE > 1), else None. rsl-rl's runner reads the
    same variables: it broadcasts rank 0's parameters, all-reduces the gradients, and only rank 0 logs and
    saves."""
    world_size = int(os.getenv("WORLD_SIZE", "1"))
    if world_size <= 1:
        return None
    return Distributed(int(os.getenv("RANK", "0")), int(os.getenv("LOCAL_RANK", "0")), world_size)


def resolve_device(device: str) -> str:
    """ "auto": cuda:<local rank> under torchrun (cuda:0 alone) when a GPU is present, else cpu."""
    if device != "auto":
        return device
    import warp as wp

    dist = distributed_context()
    return f"cuda:{dist.local_rank if dist else 0}" if wp.is_cuda_available() else "cpu"


def env_cfg_for(cfg: TrainCfg) -> EnvCfg:
    return dataclasses.replace(TASKS[cfg.env_task](), num_envs=cfg.num_envs, seed=cfg.seed)


def to_rsl_rl_cfg(cfg: TrainCfg, env_cfg: EnvCfg) -> dict:
    """The one conversion of our config to rsl-rl-lib 5.5.1's runner dictionary."""
    a = cfg.algo_cfg
    algorithm = {
        "class_name": "PPO",
        "num_learning_epochs": a.num_learning_epochs,
        "num_mini_batches": a.num_mini_batches,
        "learning_rate": a.learning_rate,
        "entropy_coef": a.entropy_coef,
        "gamma": a.gamma,
        "lam": a.lam,
        "clip_param": a.clip_param,
        "desired_kl": a.desired_kl,
        "max_grad_norm": a.max_grad_norm,
        "schedule": "adaptive",
        "use_mixed_precision": a.use_mixed_precision,
    }
    if cfg.algo in ("ppo-bc", "gated-ppo-bc"):
        algorithm |= {
            "class_name": "newton_stairs.algorithms.ppo_bc:PPOBC",
            "lambda_ppo": a.lambda_ppo,
            "lambda_bc": a.lambda_bc,
            "bc_mode": "gated" if cfg.algo == "gated-ppo-bc" else "uniform",
            "teacher_checkpoint": str(cfg.teacher_checkpoint),
        }
    if a.symmetry:
        algorithm["symmetry_cfg"] = {
            "data_augmentation_func": "newton_stairs.algorithms.symmetry:mirror_augmentation",
            "use_data_augmentation": False,
            "use_mirror_loss": True,
            "mirror_loss_coeff": a.symmetry_coef,
        }
    model = {"hidden_dims": list(a.hidden_dims), "activation": a.activation, "obs_normalization": a.obs_normalization}
    return {
        "algorithm": algorithm,
        "actor": model
        | {
            "class_name": "MLPModel",
            "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": a.init_noise_std},
        },
        "critic": model | {"class_name": "MLPModel"},
        # asymmetric actor-critic: the critic also reads the privileged groups
        "obs_groups": {"actor": ["policy"], "critic": ["policy", "critic", "contact"]},
        "num_steps_per_env": a.num_steps_per_env,
        "torch_compile_mode": a.torch_compile_mode,
        "save_interval": cfg.save_interval,
        "logger": "tensorboard",
        "seed": cfg.seed,
    }


def checkpoint_iteration(path: Path) -> int | None:
    """The iteration an rsl-rl checkpoint's name ``model_<iteration>.pt`` says, else None."""
    m = re.fullmatch(r"model_(\d+)\.pt", Path(path).name)
    return None if m is None else int(m.group(1))


def latest_checkpoint(run_dir: Path) -> Path | None:
    """The ``model_<iteration>.pt`` with the highest iteration in ``run_dir``, if any."""
    found = [(it, p) for p in Path(run_dir).glob("model_*.pt") if (it := checkpoint_iteration(p)) is not None]
    return max(found)[1] if found else None


def make_runner(cfg: TrainCfg, env, log_dir: Path, device: str):
    """An rsl-rl OnPolicyRunner whose checkpoints are written atomically."""
    import torch
    from rsl_rl.runners import OnPolicyRunner

    torch.set_float32_matmul_precision(cfg.algo_cfg.matmul_precision)  # process-wide, as torch keeps it

    class AtomicRunner(OnPolicyRunner):
        wheel_init_noise_std: float | None = None
        """The wheel actions' initial std this run set (``AlgoCfg.wheel_init_noise_std``), kept in its checkpoints."""

        def _configure_multi_gpu(self) -> None:
            dist = distributed_context()
            if dist is None or self.device.startswith("cuda"):
                super()._configure_multi_gpu()  # rsl-rl's own: NCCL, one GPU per local rank
                return
            # CPU processes (the CI test of this path): rsl-rl's configuration with the gloo backend
            self.gpu_world_size, self.is_distributed = dist.world_size, True
            self.gpu_local_rank, self.gpu_global_rank = dist.local_rank, dist.rank
            self.cfg["multi_gpu"] = {
                "global_rank": dist.rank,
                "local_rank": dist.local_rank,
                "world_size": dist.world_size,
            }
            if not torch.distributed.is_initialized():
                torch.distributed.init_process_group(backend="gloo", rank=dist.rank, world_size=dist.world_size)

        def save(self, path: str, infos: dict | None = None) -> None:
            saved = self.alg.save()
            saved["iter"] = self.current_learning_iteration
            # rsl-rl's infos carry the env's curricula, so that a resume goes on from them (train)
            saved["infos"] = {**(infos or {}), CURRICULA_KEY: self.env.curriculum_state()}
            if self.wheel_init_noise_std is not None:
                saved["infos"][WHEEL_STD_KEY] = self.wheel_init_noise_std
            saved["infos"][SCAN_OFFSET_KEY] = self.env.scan_offset
            tmp = f"{path}.tmp"
            torch.save(saved, tmp)
            os.replace(tmp, path)  # atomic on POSIX: readers see the old file or the whole new one
            self.logger.save_model(path, self.current_learning_iteration)

    return AtomicRunner(
        env, to_rsl_rl_cfg(cfg, env.cfg), log_dir=None if log_dir is None else str(log_dir), device=device
    )


def teacher_command_frame_of(teacher: Path) -> str | None:
    """The command frame a teacher checkpoint's run trained with (its run folder's config.json, found by
    ``evaluation.run_folder_of``); None for a file outside a run folder."""
    from newton_stairs.evaluation import run_folder_of

    run = run_folder_of(Path(teacher))
    return None if run is None else load_run_config(run)[1].commands.frame


def _with_teacher_command_frame(cfg: TrainCfg, env_cfg: EnvCfg) -> EnvCfg:
    """A BC student's env config with the command frame its teacher trained with
    (:func:`teacher_command_frame_of`), unless the config already sets one."""
    if cfg.algo not in ("ppo-bc", "gated-ppo-bc") or cfg.teacher_checkpoint is None:
        return env_cfg
    if env_cfg.teacher_command_frame is not None:
        return env_cfg
    frame = teacher_command_frame_of(Path(cfg.teacher_checkpoint))
    return env_cfg if frame is None else dataclasses.replace(env_cfg, teacher_command_frame=frame)


def _with_checkpoint_scan_offset(env_cfg: EnvCfg, checkpoint: Path, infos: dict | None, progress) -> EnvCfg:
    """``env_cfg`` with the height-scan offset the checkpoint's policy read (its ``infos``; 0 when it predates the
    offset): the readings are part of what the policy learned, so a resume keeps them whatever the config asks."""
    infos = infos or {}
    offset = float(infos.get(SCAN_OFFSET_KEY, 0.0))
    asked = env_cfg.obs.height_scan_offset
    if asked != offset:
        # asked None (the default) with the offset saved is the ordinary resume of a run begun with the default
        if asked is not None or SCAN_OFFSET_KEY not in infos:
            progress(
                f"{checkpoint} read its height scan with offset {offset:g} m"
                f"{'' if SCAN_OFFSET_KEY in infos else ' (saved before the offset existed)'}: the resumed run keeps it"
            )
        env_cfg = dataclasses.replace(env_cfg, obs=dataclasses.replace(env_cfg.obs, height_scan_offset=offset))
    return env_cfg


def train(cfg: TrainCfg, progress=print, env_cfg: EnvCfg | None = None) -> Path:
    """Trains (or resumes) a run; returns the run folder. ``env_cfg`` replaces the task preset's env config
    (e.g. a height-scan length the preset lacks); it is saved in config.json, so export and eval rebuild it."""
    import torch

    from newton_stairs.algorithms.ppo_bc import TeacherCheckpointError
    from newton_stairs.env import StairsEnv

    dist = distributed_context()
    device = resolve_device(cfg.device)
    check(
        dist is None or device in ("cpu", f"cuda:{dist.local_rank}"),
        "device",
        f"under torchrun rank {dist.rank if dist else 0} needs cuda:<LOCAL_RANK> or cpu (or auto), got {device}",
    )
    lead = dist is None or dist.rank == 0  # only rank 0 writes the run folder (rsl-rl: logs and checkpoints)
    run_dir = cfg.resolved_run_dir
    if lead:
        run_dir.mkdir(parents=True, exist_ok=True)
    env_cfg = env_cfg_for(cfg) if env_cfg is None else env_cfg
    env_cfg = _with_teacher_command_frame(cfg, env_cfg)
    if dist is not None:
        # each process simulates its own num_envs worlds with its own seed; rank 0's initial weights are
        # broadcast by rsl-rl, so the torch seed only changes the sampled actions
        env_cfg = dataclasses.replace(env_cfg, seed=env_cfg.seed + 1000 * dist.rank)
    torch.manual_seed(cfg.seed + (0 if dist is None else 1000 * dist.rank))
    resume = latest_checkpoint(run_dir)
    if resume is not None:
        saved = torch.load(resume, map_location="cpu", weights_only=False)
        env_cfg = _with_checkpoint_scan_offset(env_cfg, resume, saved.get("infos"), progress)
    env = StairsEnv(env_cfg, device)
    try:
        runner = make_runner(cfg, env, run_dir, device)
    except TeacherCheckpointError as err:
        # one line on the CLI before any training: "error: --teacher-checkpoint teacher checkpoint X: ..."
        raise ConfigError("teacher_checkpoint", str(err)) from err
    if resume is not None:
        load_cfg = None
        if OPTIMIZER_KEY not in saved:
            load_cfg = {"actor": True, "critic": True, "iteration": True, "rnd": True}
            progress(f"{resume} holds no optimizer state (a slimmed checkpoint): Adam restarts from zero moments")
        del saved  # rsl-rl's load reads the file itself (onto the device)
        infos = runner.load(str(resume), load_cfg=load_cfg, map_location=device)
        # a checkpoint stores the index of its last finished iteration: continue with the next one
        runner.current_learning_iteration += 1
        progress(f"resumed {resume}: continuing at iteration {runner.current_learning_iteration}")
        curricula = (infos or {}).get(CURRICULA_KEY)
        if curricula is None:
            progress(f"{resume} holds no curriculum state (saved before it was kept): the curricula start again")
        else:
            progress(f"continuing its curricula: {env.restore_curricula(curricula)}")
        runner.wheel_init_noise_std = (infos or {}).get(WHEEL_STD_KEY)
    wheels = slice(env.leg_count, env.num_actions) if env.num_actions > env.leg_count else None
    wheel_std = cfg.algo_cfg.wheel_init_noise_std
    if wheel_std is not None and wheels is not None and runner.wheel_init_noise_std is None:
        set_action_std(runner.alg.actor, wheels, wheel_std)
        runner.wheel_init_noise_std = wheel_std
        progress(f"wheel actions' std set to {wheel_std:g} (algo_cfg.wheel_init_noise_std)")
    cap = cfg.algo_cfg.wheel_max_noise_std
    if cap is not None and wheels is not None:
        cap_action_std(runner.alg.actor, wheels, cap, runner.alg.optimizer)
        progress(f"wheel actions' std held at or below {cap:g} (algo_cfg.wheel_max_noise_std)")
    if lead:  # rank 0's env config (its seed offset is 0)
        # the offset resolved (None: the robot's standing base height), so that a fresh run's config.json and its
        # resumed continuation's agree: eval's method_labels tells runs apart by their configs
        obs = dataclasses.replace(env_cfg.obs, height_scan_offset=env.scan_offset)
        saved_cfg = {"train": cfg, "env": dataclasses.replace(env_cfg, obs=obs)}
        (run_dir / "config.json").write_text(json.dumps(_jsonable(saved_cfg), indent=2) + "\n")
    remaining = cfg.max_iterations - runner.current_learning_iteration
    if remaining > 0:
        runner.learn(num_learning_iterations=remaining, init_at_random_ep_len=resume is None)
    else:
        progress(
            f"nothing to train: the run is at iteration {runner.current_learning_iteration} and max_iterations is "
            f"{cfg.max_iterations}, the total count (raise --max-iterations above {runner.current_learning_iteration})"
        )
    if dist is not None:
        # a checksum of the actor's weights per rank: equal on every rank when the gradients were all-reduced
        total = sum(float(p.detach().double().sum()) for p in runner.alg.get_policy().parameters())
        progress(f"rank {dist.rank}/{dist.world_size}: actor parameter sum {total:.10e}")
    return run_dir


def _std_parameter(distribution):
    """An rsl-rl Gaussian's std parameter (either parameterisation) and the map of a std into its space."""
    import math

    if distribution.std_type == "scalar":
        return distribution.std_param, lambda std: std
    return distribution.log_std_param, math.log


def set_action_std(actor, actions: slice, std: float) -> None:
    """Sets the std of some actions of an rsl-rl actor's Gaussian (either parameterisation) in place."""
    import torch

    param, to_param = _std_parameter(actor.distribution)
    with torch.no_grad():
        param[actions] = to_param(std)


def cap_action_std(actor, actions: slice, cap: float, optimizer) -> None:
    """Bounds the std of some actions of an rsl-rl actor's Gaussian (either parameterisation) from above by ``cap``:
    lowers the parameter to the bound now where it is above (a resume of a run trained without it) and again after
    every step of ``optimizer`` (torch's step post-hook), so the policy acts with at most ``cap``, its checkpoints
    hold what it acted with, and the optimiser can still lower it."""
    import torch

    param, to_param = _std_parameter(actor.distribution)
    bound = to_param(cap)

    def lower(*_):
        with torch.no_grad():
            param[actions] = torch.clamp(param[actions], max=bound)

    lower()
    optimizer.register_step_post_hook(lower)


WHEEL_STD_KEY = "wheel_init_noise_std"
"""Where a checkpoint's ``infos`` keep the wheel actions' initial std a run set (``AlgoCfg.wheel_init_noise_std``),
so that a resume does not set it again."""

SCAN_OFFSET_KEY = "height_scan_offset"
"""Where a checkpoint's ``infos`` keep the height-scan offset [m] its policy read (``StairsEnv.scan_offset``); a
checkpoint without it was saved before the offset existed and read 0."""

CURRICULA_KEY = "curricula"
"""Where a checkpoint's ``infos`` keep :meth:`StairsEnv.curriculum_state` (terrain levels, command range, random
stream), which a resumed run restores."""

OPTIMIZER_KEY = "optimizer_state_dict"
"""Where rsl-rl's OnPolicyRunner.save keeps Adam's state: two moments per weight, 2/3 of a checkpoint."""


def slim_checkpoint(src: Path, dst: Path) -> tuple[int, int]:
    """Writes ``src`` without the policy's optimizer state to ``dst`` (atomically; ``dst`` may be ``src``; its
    folder is created): the weights, iteration and infos that evaluation, export, a teacher and a resume need,
    at a third of the size, for committing. A run resumed from it restarts Adam's moments. Returns (bytes
    before, after)."""
    import torch

    src, dst = Path(src), Path(dst)
    check(src.is_file(), "checkpoint", f"{src} is not a file")
    saved = torch.load(src, map_location="cpu", weights_only=False)
    check(isinstance(saved, dict) and "actor_state_dict" in saved, "checkpoint",
          f"{src} is not an rsl-rl checkpoint (no actor_state_dict)")  # fmt: skip
    before = src.stat().st_size
    slim = {k: v for k, v in saved.items() if k != OPTIMIZER_KEY}
    dst.parent.mkdir(parents=True, exist_ok=True)
    tmp = dst.with_name(dst.name + ".tmp")
    torch.save(slim, tmp)
    os.replace(tmp, dst)
    return before, dst.stat().st_size


def rescan_checkpoint(src: Path, dst: Path, px: float) -> dict:
    """Writes ``src``, a biped policy trained with a height scan of forward length P_x (its run folder's
    config.json says which), as a checkpoint of the same policy for a scan of ``px`` [m] (the same P_y): a warm
    start for a P_x the policy never saw, e.g. the perception sweep's other lengths from one trained policy.

    The scan is the last term of the ``policy`` group (``env.stairs_env.policy_terms``) and the critic reads that
    group first (``make_runner``'s obs_groups), so in both networks the rays are the policy group's last inputs,
    x-major (``kernels.height_scan.make_scan_pattern``). The first layer's input columns and the observation
    normaliser's mean / var / std of the rays at distances both scans have are copied; a ray only the new scan
    has gets a zero weight column (the networks' outputs do not change, whatever it reads) and the normaliser
    statistics of the farthest old ray at its lateral offset (mean 0, var and std 1 where the old scan had none);
    a ray only the old scan had is dropped, as if it read its normaliser mean. The optimizer state is left out (its
    moments have the old shapes): a resume restarts Adam. Returns the ray counts (kept, added, dropped) and the
    actor's input width before and after."""
    import torch

    from newton_stairs.env.stairs_env import policy_terms
    from newton_stairs.kernels.height_scan import make_scan_pattern

    src, dst = Path(src), Path(dst)
    check(src.is_file(), "checkpoint", f"{src} is not a file")
    _, env_cfg = load_run_config(src.parent)
    check(env_cfg.task == "biped-stairs", "checkpoint", f"{src} is a {env_cfg.task} run; only the biped's scan varies")
    check(0 <= px <= 1.25, "px", f"must be in [0, 1.25] m, got {px}")
    check(abs(round(px / 0.05) * 0.05 - px) < 1e-6, "px", f"must be a multiple of the scan's 0.05 m spacing, got {px}")
    saved = torch.load(src, map_location="cpu", weights_only=False)
    check(isinstance(saved, dict) and "actor_state_dict" in saved and "critic_state_dict" in saved, "checkpoint",
          f"{src} is not an rsl-rl checkpoint (no actor_state_dict / critic_state_dict)")  # fmt: skip
    o = env_cfg.obs
    old = make_scan_pattern(o.height_scan_px, o.height_scan_py)
    n_old, n_new = len(old), len(make_scan_pattern(px, o.height_scan_py))
    columns = int((old[:, 0] == 0.0).sum())  # rays per forward distance: those of the first row (x = 0)
    actor = saved["actor_state_dict"]
    std = actor.get("distribution.std_param", actor.get("distribution.log_std_param"))
    check(std is not None, "checkpoint", f"{src}'s actor has no Gaussian std (not an rsl-rl MLP actor)")
    actions = std.shape[0]  # the biped's joints are all legs: joint and action counts are equal
    proprio = sum(t.size for t in policy_terms(env_cfg, actions, actions, actions, 0))
    width = actor["mlp.0.weight"].shape[1]  # the policy group's width
    check(
        width == proprio + n_old,
        "checkpoint",
        f"{src}'s actor reads {width} inputs, not the {proprio} + {n_old} of its config's P_x {o.height_scan_px:g} m",
    )
    # each new ray's source column: for the weights the same ray or none (-1: a zero column), for the normaliser
    # the same ray or the farthest old one of its lateral offset (-1: mean 0, var and std 1)
    weight_of = [k if k < n_old else -1 for k in range(n_new)]
    stats_of = [k if k < n_old else (n_old - columns + k % columns if n_old else -1) for k in range(n_new)]

    def rebuilt(value, sources: list[int], fill: float):  # columns [0, proprio) + the new scan + the rest
        scan = torch.full((*value.shape[:-1], n_new), fill, dtype=value.dtype)
        for k, s in enumerate(sources):
            if s >= 0:
                scan[..., k] = value[..., proprio + s]
        return torch.cat([value[..., :proprio], scan, value[..., width:]], dim=-1)

    def remap(state: dict, net: str) -> dict:
        inputs = state["mlp.0.weight"].shape[1]
        check(inputs >= width, "checkpoint", f"{src}'s {net} reads {inputs} inputs, fewer than the actor's {width}")
        out = dict(state, **{"mlp.0.weight": rebuilt(state["mlp.0.weight"], weight_of, 0.0)})
        for key, fill in (("obs_normalizer._mean", 0.0), ("obs_normalizer._var", 1.0), ("obs_normalizer._std", 1.0)):
            if key in state:
                out[key] = rebuilt(state[key], stats_of, fill)
        return out

    result = {k: v for k, v in saved.items() if k != OPTIMIZER_KEY}
    result["actor_state_dict"] = remap(saved["actor_state_dict"], "actor")
    result["critic_state_dict"] = remap(saved["critic_state_dict"], "critic")
    dst.parent.mkdir(parents=True, exist_ok=True)
    tmp = dst.with_name(dst.name + ".tmp")
    torch.save(result, tmp)
    os.replace(tmp, dst)
    kept = min(n_old, n_new)
    return {"kept": kept, "added": n_new - kept, "dropped": n_old - kept, "inputs": (width, proprio + n_new)}


def _jsonable(value):
    if dataclasses.is_dataclass(value):
        return {f.name: _jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, Path):
        return str(value)
    return value


def _rebuild(template, data):
    """``template`` (a frozen dataclass) with the values saved by ``_jsonable``: nested dataclasses recursed,
    lists back to tuples, paths back to Path."""

    def value(default, saved):
        if dataclasses.is_dataclass(default):
            return _rebuild(default, saved)
        if isinstance(saved, list):
            return tuple(value(None, v) for v in saved)
        if isinstance(default, Path) and saved is not None:
            return Path(saved)
        return saved

    changes = {
        f.name: value(getattr(template, f.name), data[f.name]) for f in dataclasses.fields(template) if f.name in data
    }
    if "usd_path" in changes and changes["usd_path"] is not None:
        changes["usd_path"] = Path(changes["usd_path"])
    return dataclasses.replace(template, **changes)


def load_run_config(run_dir: Path) -> tuple[TrainCfg, EnvCfg]:
    """The TrainCfg and the EnvCfg written into a run folder's config.json."""
    path = Path(run_dir) / "config.json"
    check(path.is_file(), "run_dir", f"{run_dir} has no config.json (not a training run folder)")
    raw = json.loads(path.read_text())
    train_raw = dict(raw["train"])
    train_raw["algo_cfg"] = AlgoCfg(
        **{k: tuple(v) if isinstance(v, list) else v for k, v in train_raw["algo_cfg"].items()}
    )
    for key in ("teacher_checkpoint", "run_dir"):
        train_raw[key] = Path(train_raw[key]) if train_raw[key] is not None else None
    if train_raw["teacher_checkpoint"] is not None and not train_raw["teacher_checkpoint"].is_file():
        train_raw["teacher_checkpoint"] = None  # not needed to rebuild the student for export or evaluation
        train_raw["algo"] = "ppo"
    env_raw = dict(raw["env"])
    # runs saved before CommandCfg.frame existed tracked base-frame commands, before ObsCfg.height_scan_offset
    # read their height scans with no offset
    env_raw["commands"] = {"frame": "base"} | env_raw.get("commands", {})
    env_raw["obs"] = {"height_scan_offset": 0.0} | env_raw.get("obs", {})
    return TrainCfg(**train_raw), _rebuild(TASKS[raw["env"]["task"]](), env_raw)


def export_policy(run_dir: Path, checkpoint: Path | None = None, out: Path | None = None) -> list[Path]:
    """Writes the run's actor as TorchScript and ONNX; returns the files."""
    from newton_stairs.env import StairsEnv

    cfg, env_cfg = load_run_config(run_dir)
    checkpoint = checkpoint or latest_checkpoint(run_dir)
    check(checkpoint is not None and Path(checkpoint).is_file(), "checkpoint", f"no checkpoint found in {run_dir}")
    # a one-world CPU env gives the observation shapes the actor was built for
    cfg = dataclasses.replace(cfg, num_envs=1, device="cpu", run_dir=Path(run_dir))
    env = StairsEnv(dataclasses.replace(env_cfg, num_envs=1), "cpu")
    runner = make_runner(cfg, env, None, "cpu")
    # the actor alone: a slimmed checkpoint (tools/slim_checkpoint.py) has no optimizer state to load
    runner.load(str(checkpoint), load_cfg={"actor": True}, map_location="cpu")
    out = Path(out) if out is not None else Path(run_dir) / "exported"
    runner.export_policy_to_jit(str(out), "policy.pt")
    runner.export_policy_to_onnx(str(out), "policy.onnx")
    return [out / "policy.pt", out / "policy.onnx"]
