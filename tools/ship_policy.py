"""Ship a trained run's actor under ``policies/<name>/``: TorchScript policy, the run's config and a card.

    python tools/ship_policy.py runs/gpu/contact-guided/gated-ppo-bc/seed0 --name wheeled-gated-ppo-bc \
        --eval results/campaign/contact-guided/eval.json --card "NVIDIA H100" --commit ba9b423 \
        --command "bash tools/gpu_campaign.sh contact-guided 300 150" --wall-time-s 95

Writes ``policy.pt`` (TorchScript, the deterministic actor with its observation normalizer, exported by
rsl-rl), ``config.json`` (the run's, so ``newton-stairs eval`` / ``demo`` rebuild the env it trained on) and
``card.md``: what it is, how it was trained (command, commit, card, iterations, env-steps, wall time), the
evaluation rows of this run from the given eval.json, and how to run it. Nothing in the card is typed by
hand except the provenance flags; the rest is read from the run and the report.
"""

from __future__ import annotations

import json
import shutil
from dataclasses import dataclass
from pathlib import Path

import tyro

from newton_stairs.config import REPO_ROOT


@dataclass
class Args:
    run: tyro.conf.Positional[Path]
    """Training run folder (config.json + model_<it>.pt)."""
    name: str
    """Folder name under policies/."""
    checkpoint: Path | None = None
    """Checkpoint to ship; default the run's newest."""
    eval: Path | None = None
    """eval.json whose results include this run (matched by checkpoint path suffix)."""
    card: str = "unknown"
    """GPU (or CPU) the run trained on."""
    commit: str = "unknown"
    command: str = "unknown"
    wall_time_s: float | None = None
    """Training wall time of the run [s]."""
    wall_time_source: str = "its pipeline stage: env build + training"
    """What --wall-time-s measured (printed beside it)."""
    history: str | None = None
    """Where each span of iterations ran, for a run continued on other machines or world counts (printed as is),
    e.g. "0-699 on an H100 at 4096 worlds; 700-1499 on a 2-core CPU at 256 worlds"."""
    env_steps: int | None = None
    """Env-steps of that whole history; default iterations x the run's envs x steps, which is wrong for a run
    continued at another world count."""
    root: Path = REPO_ROOT / "policies"


def eval_rows(report: Path, checkpoint: Path) -> list[str]:
    """Markdown rows of the report's results whose checkpoint is this run's (same run folder and file)."""
    results = json.loads(Path(report).read_text())["results"]
    mine = [r for r in results if r.get("checkpoint") and Path(r["checkpoint"]).parts[-3:] == checkpoint.parts[-3:]]
    if not mine:
        raise SystemExit(f"error: --eval {report} has no result for {checkpoint}")
    r = mine[0]
    s = r["settings"]
    lines = [
        f"Evaluated with `newton-stairs eval` ({s['episodes_per_height']} episodes per height, {s['episode_length_s']}"
        f" s episodes, forward command {s['lin_vel_x_range']} m/s, {s['num_steps']} risers, {s['tread_depth']} m"
        f" treads, {s['num_envs']} worlds on {s['device']}); success = climbed and no fall until the time-out.",
        "",
        "| riser [m] | trials | success [%] | 95 % Wilson interval [%] | climbed | falls | COT |",
        "|---|---|---|---|---|---|---|",
    ]
    for h in r["heights"]:
        cot = "-" if h.get("cost_of_transport") is None else f"{h['cost_of_transport']:.3f}"
        lo, hi = h["interval"]
        lines.append(
            f"| {h['riser_height']:.2f} | {h['trials']} | {100 * h['success_rate']:.1f} | {100 * lo:.1f}-{100 * hi:.1f}"
            f" | {h['climbed']} | {h['falls']} | {cot} |"
        )
    return lines


def main(args: Args) -> None:
    import torch

    from newton_stairs.runner import export_policy, latest_checkpoint, load_run_config

    checkpoint = args.checkpoint or latest_checkpoint(args.run)
    if checkpoint is None:
        raise SystemExit(f"error: {args.run} has no checkpoint")
    train_cfg, env_cfg = load_run_config(args.run)
    raw = json.loads((args.run / "config.json").read_text())
    iteration = int(torch.load(checkpoint, map_location="cpu", weights_only=False)["iter"])
    out = args.root / args.name
    out.mkdir(parents=True, exist_ok=True)
    exported = export_policy(args.run, checkpoint, out=out / "_export")
    shutil.move(exported[0], out / "policy.pt")
    shutil.rmtree(out / "_export")
    shutil.copy(args.run / "config.json", out / "config.json")
    steps = train_cfg.algo_cfg.num_steps_per_env * train_cfg.num_envs * (iteration + 1)
    size = (out / "policy.pt").stat().st_size
    lines = [
        f"# {args.name}",
        "",
        f"Task `{env_cfg.task}`, algo `{raw['train']['algo']}`, seed {train_cfg.seed}; actor MLP "
        f"{list(train_cfg.algo_cfg.hidden_dims)} ({train_cfg.algo_cfg.activation}), policy height scan P_x = "
        f"{env_cfg.obs.height_scan_px:g} m. `policy.pt`: TorchScript ({size / 1e6:.2f} MB), obs['policy'] -> "
        "actions, observation normalizer included.",
        "",
        "## Training",
        "",
        f"- command: `{args.command}`",
        f"- commit: `{args.commit}`; card: {args.card}",
        (
            f"- iterations: {iteration + 1} x {train_cfg.num_envs} envs x {train_cfg.algo_cfg.num_steps_per_env} steps "
            f"= {steps:,} env-steps"
            if args.env_steps is None
            else f"- iterations: {iteration + 1}, {args.env_steps:,} env-steps over the history below"
        )
        + (f"; wall time {args.wall_time_s:.0f} s ({args.wall_time_source})" if args.wall_time_s is not None else ""),
        *([f"- history: {args.history}"] if args.history else []),
        f"- source checkpoint: `{Path(*Path(checkpoint).parts[-3:])}`",
        "",
        "## Evaluation",
        "",
    ]
    lines += eval_rows(args.eval, Path(checkpoint)) if args.eval is not None else ["(not evaluated)"]
    lines += [
        "",
        "## Run it",
        "",
        f"    newton-stairs demo --policy {args.name}",
        f"    newton-stairs eval --checkpoint policies/{args.name}/policy.pt --device cpu --episodes 8",
    ]
    (out / "card.md").write_text("\n".join(lines) + "\n")
    print(f"wrote {out}/policy.pt, config.json, card.md")


if __name__ == "__main__":
    main(tyro.cli(Args))
