"""tools/bench.py on the CPU: one tiny run gives the rows, positive rates and a non-negative split."""

import importlib.util
import sys

import pytest

from newton_stairs.config import REPO_ROOT

pytestmark = pytest.mark.slow


def _bench():
    spec = importlib.util.spec_from_file_location("bench", REPO_ROOT / "tools" / "bench.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules["bench"] = module  # dataclasses resolve the module's annotations through sys.modules
    spec.loader.exec_module(module)
    return module


def test_cpu_smoke_writes_rows_rates_and_split(tmp_path, capsys):
    import json

    bench = _bench()
    out = tmp_path / "bench.json"
    args = bench.Args(worlds=(4,), steps=5, warmup=2, iterations=1, tiny=True, device="cpu", json=out)
    bench.main(args)
    result = json.loads(out.read_text())
    assert result["meta"]["worlds"] == [4] and result["meta"]["steps"] == 5 and result["meta"]["commit"]
    assert result["meta"]["num_steps_per_env"] == 4 and result["meta"]["hidden_dims"] == [32, 32]
    (row,) = result["rows"]
    assert row["task"] == "wheeled-stairs" and row["algo"] == "ppo" and row["worlds"] == 4
    for key in ("raw_env_steps_per_s", "env_env_steps_per_s", "train_env_steps_per_s", "env_over_raw"):
        assert row[key] > 0, key
    split = row["split"]
    assert set(split) == {"simulation_s", "env_kernels_s", "policy_s", "learner_s", "other_s", "iteration_s"}
    assert all(v >= 0 for v in split.values()), split
    assert split["iteration_s"] > 0
    assert row["torch_peak_gib"] is None and result["start"] is None  # CPU: no GPU memory; no --cold
    table = capsys.readouterr().out
    assert "| wheeled-stairs | 4 | ppo |" in table and "n/a" in table
