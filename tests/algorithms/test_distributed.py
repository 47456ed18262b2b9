"""The multi-GPU training path on CPU: ``newton-stairs train --distributed`` under torchrun with 2 processes
and the gloo backend (rsl-rl's runner: rank 0's weights broadcast, gradients all-reduced, rank 0 saves)."""

import json
import os
import re
import subprocess
import sys

import pytest

from newton_stairs.config import REPO_ROOT
from newton_stairs.runner import distributed_context

pytestmark = pytest.mark.slow


def test_two_cpu_processes_train_in_lockstep(tmp_path):
    run = tmp_path / "run"
    argv = [sys.executable, "-m", "newton_stairs", "train", "--distributed", "--nproc-per-node", "2"]
    argv += ["--device", "cpu", "--num-envs", "2", "--max-iterations", "3", "--run-dir", str(run)]
    argv += ["--algo-cfg.hidden-dims", "16", "--algo-cfg.num-steps-per-env", "4", "--algo-cfg.num-mini-batches", "1"]
    # unbuffered: each rank's line reaches the shared pipe in whole writes, not cut where a full block buffer
    # happens to end (the other rank's output once landed between a sum and its newline)
    env = dict(os.environ, OMP_NUM_THREADS="1", PYTHONUNBUFFERED="1")
    result = subprocess.run(argv, capture_output=True, text=True, timeout=900, env=env)
    assert result.returncode == 0, result.stderr[-3000:]
    sums = dict(re.findall(r"rank (\d)/2: actor parameter sum ([-+]?\d\.\d{10}e[-+]\d{2,3})", result.stdout))
    # the ranks simulate different worlds (seed + 1000 * rank), yet end with the same weights: the gradients
    # were averaged over both
    assert set(sums) == {"0", "1"} and sums["0"] == sums["1"]
    # only rank 0 writes the run folder: one TensorBoard file, its checkpoints, its config
    assert len(list(run.glob("events.out.tfevents.*"))) == 1
    assert sorted(p.name for p in run.glob("model_*.pt")) == ["model_0.pt", "model_2.pt"]
    assert (run / "config.json").is_file()

    # tools/scaling_report.py on this run and a one-process run of the same command
    one = tmp_path / "gpus1"
    start = argv.index("--distributed")
    single = argv[:start] + argv[start + 3 :]  # without --distributed --nproc-per-node 2
    single[single.index("--run-dir") + 1] = str(one)
    assert subprocess.run(single, capture_output=True, text=True, timeout=900, env=env).returncode == 0
    two = tmp_path / "gpus2"
    run.rename(two)
    report = tmp_path / "scaling"
    tool = [sys.executable, str(REPO_ROOT / "tools" / "scaling_report.py"), str(one), str(two), "--out", str(report)]
    assert subprocess.run(tool, capture_output=True, text=True, timeout=300).returncode == 0
    rows = json.loads(report.with_suffix(".json").read_text())["rows"]
    assert [r["gpus"] for r in rows] == [1, 2] and rows[0]["efficiency"] == 1.0
    assert all(r["env_steps_per_s"] > 0 for r in rows) and report.with_suffix(".png").is_file()


def test_context_reads_torchrun_variables(monkeypatch):
    monkeypatch.delenv("WORLD_SIZE", raising=False)
    assert distributed_context() is None
    monkeypatch.setenv("WORLD_SIZE", "4")
    monkeypatch.setenv("RANK", "3")
    monkeypatch.setenv("LOCAL_RANK", "1")
    ctx = distributed_context()
    assert (ctx.rank, ctx.local_rank, ctx.world_size) == (3, 1, 4)


def test_distributed_without_gpus_needs_a_process_count(capsys):
    import torch

    if torch.cuda.is_available():
        pytest.skip("GPUs are visible: the default process count is their number")
    from newton_stairs.cli import main

    assert main(["train", "--distributed", "--device", "cpu"]) == 2
    assert capsys.readouterr().err.startswith("error: --nproc-per-node is needed: no GPU is visible")
