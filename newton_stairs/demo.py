"""The README's main job: a shipped policy evaluated on CPU (``run_policy_demo``), with a USD animation of one
episode (``record_usd``); and the scripted rollout that needs no policy (``run_rollout``, ``demo --scripted``).

The scripted rollout builds ``num_worlds`` worlds of the wheeled biped in front of staircases of different
riser heights, balances every robot with the scripted wheel controller (:mod:`newton_stairs.scripted`, legs held in
their default pose) and drives it at ``speed`` into the first riser. It prints, per world, what
happened: distance covered, largest tilt, whether the robot stayed upright, and the wheel contact
force at the first riser impact, the signal the contact-guided gate is built on. Without a policy the
legs never lift, so no world is expected to climb: that is the learner's job.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from newton_stairs.config import REPO_ROOT, RobotCfg, SimCfg, check

POLICIES = REPO_ROOT / "policies"
"""Shipped policies: one folder each with policy.pt (TorchScript), config.json (its run's) and card.md."""
DEFAULT_POLICY = "wheeled-ppo"
"""The demo's policy: the 8-DoF PPO student, the shipped policy that climbs 15 cm (policies/README.md lists the
others, ``--policy`` runs them)."""

UPRIGHT_TILT = 0.6
"""A base pitch above this [rad] (~34 deg) counts as fallen."""
WHEEL_REACH = 0.2
"""Base x + this [m] at or past the first riser means the wheels can touch it (wheel radius 0.09 m + margin)."""


@dataclass(frozen=True)
class DemoResult:
    riser_height: float
    distance: float
    max_tilt: float
    upright: bool
    impact_force: tuple[float, float, float] | None
    """Wheel contact force [N] at the first step whose horizontal part exceeds half the robot weight."""
    impact_time: float | None


def run_rollout(
    num_worlds: int = 4,
    seconds: float = 4.0,
    speed: float = 0.6,
    riser_heights: tuple[float, ...] = (0.05, 0.10, 0.15, 0.20),
    approach: float = 1.0,
    device: str | None = None,
) -> tuple[list[DemoResult], dict[str, float]]:
    """Runs the scripted rollout; returns one result per world and timings [s] / throughput."""
    check(num_worlds > 0, "num_worlds", f"must be > 0, got {num_worlds}")
    check(seconds > 0, "seconds", f"must be > 0, got {seconds}")
    check(len(riser_heights) > 0, "riser_heights", "must list at least one height")
    from newton_stairs.authoring.stairs import StairsParams
    from newton_stairs.scene import Scene
    from newton_stairs.scripted import WheelBalanceController, base_pitch

    heights = [riser_heights[i % len(riser_heights)] for i in range(num_worlds)]
    stairs = [StairsParams(riser_height=h, approach_length=approach) for h in sorted(heights)]
    heights = sorted(heights)
    t0 = time.perf_counter()
    scene = Scene(RobotCfg("wheeled_biped"), stairs, num_worlds, device, SimCfg())
    build = time.perf_counter() - t0
    ctrl = WheelBalanceController(scene, v_cmd=speed)
    steps = int(round(seconds / scene.sim.control_dt))
    weight = scene.robot.total_mass * 9.81
    coords = scene.model.joint_coord_count // num_worlds
    max_tilt = np.zeros(num_worlds)
    impact: list[tuple | None] = [None] * num_worlds
    impact_t: list[float | None] = [None] * num_worlds
    t1 = time.perf_counter()
    for k in range(steps):
        ctrl.apply()
        scene.step()
        q = scene.state_0.joint_q.numpy().reshape(num_worlds, coords)
        max_tilt = np.maximum(max_tilt, np.abs(base_pitch(q[:, 3:7])))
        forces = scene.contact_forces.numpy()
        f_xy = np.linalg.norm(forces[..., :2], axis=-1)
        for w in range(num_worlds):
            # a riser impact: a large horizontal wheel force once the wheels have reached the first riser (a
            # cylinder rim touching the flat ground can also push sideways at 45 deg, e.g. when landing at spawn)
            near_riser = q[w, 0] + WHEEL_REACH >= approach
            if impact[w] is None and near_riser and f_xy[w].max() > 0.5 * weight:
                impact[w] = tuple(float(v) for v in forces[w, int(np.argmax(f_xy[w]))])
                impact_t[w] = (k + 1) * scene.sim.control_dt
    rollout = time.perf_counter() - t1
    q = scene.state_0.joint_q.numpy().reshape(num_worlds, coords)
    results = [
        DemoResult(h, float(q[w, 0]), float(max_tilt[w]), bool(max_tilt[w] < UPRIGHT_TILT), impact[w], impact_t[w])
        for w, h in enumerate(heights)
    ]
    timing = {"build_s": build, "rollout_s": rollout, "env_steps_per_s": steps * num_worlds / rollout}
    return results, timing


def format_results(results: list[DemoResult], timing: dict[str, float], speed: float) -> str:
    lines = [
        f"wheeled biped, scripted balance controller at {speed:.2f} m/s (legs held; no policy yet)",
        "| world | riser [m] | distance [m] | max tilt [rad] | stayed upright | riser impact force [N] (x, y, z) "
        "| at [s] |",
        "|---|---|---|---|---|---|---|",
    ]
    for w, r in enumerate(results):
        force = "none" if r.impact_force is None else "(" + ", ".join(f"{v:.0f}" for v in r.impact_force) + ")"
        at = "-" if r.impact_time is None else f"{r.impact_time:.2f}"
        lines.append(
            f"| {w} | {r.riser_height:.2f} | {r.distance:.2f} | {r.max_tilt:.2f} | {'yes' if r.upright else 'no'} "
            f"| {force} | {at} |"
        )
    lines.append(
        f"build {timing['build_s']:.1f} s, rollout {timing['rollout_s']:.1f} s, "
        f"{timing['env_steps_per_s']:.0f} env-steps/s (scripted controller reads the state every step)"
    )
    return "\n".join(lines)


# =================================================================================================
# shipped policy: CPU evaluation and a USD animation
# =================================================================================================


def shipped_policies() -> list[str]:
    """Names of the folders under ``policies/`` that hold a shipped policy."""
    if not POLICIES.is_dir():
        return []
    return sorted(p.name for p in POLICIES.iterdir() if (p / "policy.pt").is_file() and (p / "config.json").is_file())


def policy_path(policy: str) -> Path:
    """``policies/<policy>/policy.pt`` for a shipped name, or a path to a policy.pt beside its config.json."""
    path = Path(policy)
    if path.suffix != ".pt":
        path = POLICIES / policy / "policy.pt"
    names = ", ".join(shipped_policies()) or "none"
    check(path.is_file(), "policy", f"no shipped policy {policy!r} ({path} missing); shipped: {names}")
    check((path.parent / "config.json").is_file(), "policy", f"{path.parent} has no config.json beside policy.pt")
    return path


def _showcase_height(result, riser_heights) -> float:
    """The riser height the policy succeeded at most often (the middle height on a tie, e.g. no success)."""
    middle = len(riser_heights) // 2
    rates = [h.success_rate for h in result.heights]
    return riser_heights[max(range(len(rates)), key=lambda i: (rates[i], i == middle))]


def record_usd(spec, riser_height: float, path: Path, seconds: float = 6.0, seed: int = 0, device: str = "cpu") -> dict:
    """One episode of one world on the task's staircase of ``riser_height``, written as a time-sampled USD
    stage by Newton's USD viewer (``newton.viewer.ViewerUSD``, one frame per control step); opens in any USD
    viewer (usdview, Omniverse, Blender). Returns the episode's summary (frames, climbed, fell)."""
    import newton

    from newton_stairs.evaluation import play_episode, single_episode_env

    env, policy = single_episode_env(spec, riser_height, seconds, seed, device)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fps = round(1.0 / env.dt)
    viewer = newton.viewer.ViewerUSD(str(path), fps=fps, num_frames=None)
    viewer.set_model(env.scene.model)  # after the reset, which placed the staircase
    frames = []

    def visit(t: float) -> None:
        viewer.begin_frame(t)
        viewer.log_state(env.scene.state_0)
        viewer.end_frame()
        frames.append(t)

    try:
        fell, climbed = play_episode(env, policy, visit)
    finally:
        viewer.close()
    return {"usd": str(path), "frames": len(frames), "fps": fps, "riser_height": riser_height, "climbed": climbed,
            "fell": fell}  # fmt: skip


def run_policy_demo(
    policy: str = DEFAULT_POLICY,
    riser_heights: tuple[float, ...] | None = None,
    episodes: int = 8,
    episode_length_s: float | None = 20.0,
    out: Path = REPO_ROOT / "runs" / "demo",
    usd: bool = True,
    usd_riser_height: float | None = None,
    device: str = "cpu",
    progress=print,
) -> list[Path]:
    """Evaluates a shipped policy on CPU at a few riser heights (eval.json / eval.md / eval.png in ``out``) and
    records one episode as ``out/episode.usda`` and, for the wheeled biped, the contact gates of one more
    (``out/gates.json``, ``gates.png``), both at ``usd_riser_height`` or else the evaluated height with the
    highest success rate (the middle one on a tie); returns the files written. ``riser_heights`` None takes
    the shipped policy's task default (5 / 10 / 15 cm for the wheeled biped, 10 / 16 / 20 cm for the biped)."""
    from newton_stairs.evaluation import EvalCfg, checkpoint_spec, evaluate_policies, write_gate_trace, write_report

    path = policy_path(policy)
    spec = checkpoint_spec(path, name=path.parent.name)
    if riser_heights is None:
        riser_heights = (0.05, 0.10, 0.15) if spec.task_cfg.robot.kind == "wheeled_biped" else (0.10, 0.16, 0.20)
    cfg = EvalCfg(
        riser_heights=tuple(riser_heights),
        episodes=episodes,
        episode_length_s=episode_length_s,
        max_envs=len(riser_heights) * episodes,
    )
    progress(f"evaluating shipped policy {path.parent.name} ({spec.task_cfg.task}) on {device}")
    results = evaluate_policies([spec], cfg, device, progress=progress)
    files = write_report(results, out)
    height = usd_riser_height if usd_riser_height is not None else _showcase_height(results[0], riser_heights)
    if usd:
        episode = record_usd(spec, height, Path(out) / "episode.usda", seconds=episode_length_s or 10.0, device=device)
        progress(
            f"USD animation: {episode['usd']} ({episode['frames']} frames at {episode['fps']} fps, riser "
            f"{100 * height:g} cm, {'climbed' if episode['climbed'] else 'did not climb'}"
            f"{', fell' if episode['fell'] else ''})"
        )
        files.append(Path(episode["usd"]))
    if spec.task_cfg.robot.kind == "wheeled_biped":
        files += write_gate_trace([spec], height, out, episode_length_s, device=device)
        progress(f"contact gates of one episode at {100 * height:g} cm: {files[-1]}")
    return files
