"""tools/bench.py on the CPU: one tiny run gives the rows, positive rates and a non-negative split."""

import pytest

pytestmark = pytest.mark.slow


def test_cpu_smoke_writes_rows_rates_and_split(tmp_path, capsys, load_tool):
    import json

    bench = load_tool("bench")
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
    assert "| wheeled-stairs | 4 | baseline | ppo |" in table and "n/a" in table


def test_levers_add_rows_against_the_baseline_of_the_same_run(tmp_path, load_tool):
    """A learner lever trains again on the baseline env; a solver lever builds its own env with its override."""
    import json

    bench = load_tool("bench")
    out = tmp_path / "levers.json"
    levers = ("bf16", "ls20")
    args = bench.Args(worlds=(4,), steps=5, warmup=2, iterations=1, tiny=True, device="cpu", json=out, levers=levers)
    bench.main(args)
    result = json.loads(out.read_text())
    assert [(r["lever"], r["algo"]) for r in result["rows"]] == [("baseline", "ppo"), ("bf16", "ppo"), ("ls20", "ppo")]
    baseline, bf16, ls20 = result["rows"]
    assert bf16["raw_env_steps_per_s"] == baseline["raw_env_steps_per_s"]  # same env, measured once
    assert all(r["train_env_steps_per_s"] > 0 for r in result["rows"])
    assert result["meta"]["levers"] == {"bf16": {"use_mixed_precision": True}, "ls20": {"ls_iterations": 20}}


def test_an_unknown_lever_is_a_one_line_error(load_tool):
    bench = load_tool("bench")
    with pytest.raises(SystemExit, match="--levers: unknown warp9; choose from tf32, "):
        bench.main(bench.Args(worlds=(4,), device="cpu", levers=("warp9",)))
