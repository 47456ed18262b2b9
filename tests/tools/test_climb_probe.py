"""tools/climb_probe.py: the base and feet of each world at the step its ``climbed`` flag latches."""

import json

import pytest

from newton_stairs.config import REPO_ROOT, ConfigError

SHIPPED = REPO_ROOT / "policies" / "wheeled-ppo" / "policy.pt"


@pytest.mark.slow
def test_probe_runs_a_shipped_policy_and_writes_the_latches(load_tool, tmp_path, capsys):
    tool = load_tool("climb_probe")
    out = tmp_path / "probe.json"
    tool.main(tool.Args(checkpoint=SHIPPED, riser_height=0.05, worlds=2, max_steps=3, json=out))
    report = json.loads(out.read_text())
    assert report["worlds"] == 2 and report["control_steps"] == 3 and report["riser_height"] == 0.05
    assert report["top_height"] == pytest.approx(5 * 0.05) and report["stair_half_width"] == pytest.approx(0.75)
    # three steps from the spawn, 1.5 m before the first riser: nobody is on the landing yet
    assert report["latched"] == []
    # how far each base got in those three steps: near the spawn (x = 0), nobody ended early
    assert len(report["furthest_base_x"]) == 2 and all(abs(x) < 0.2 for x in report["furthest_base_x"])
    assert report["ended_early"] == [False, False] and report["first_riser_x"] == pytest.approx(1.5)
    # heading change summed over the two step-to-step differences: small, never negative
    assert len(report["heading_turned"]) == 2 and all(0 <= t < 0.3 for t in report["heading_turned"])
    printed = capsys.readouterr().out
    assert "climbed latched in 0 of 2 worlds" in printed and "0 of 2 episodes ended early" in printed
    assert "heading turned over the episode [rad]" in printed


def test_partly_sampled_adds_noise_only_on_the_chosen_actions(load_tool, tmp_path):
    import torch

    tool = load_tool("climb_probe")
    checkpoint = tmp_path / "model_0.pt"
    torch.save({"actor_state_dict": {"distribution.std_param": torch.tensor([0.5, 2.0, 1.0])}}, checkpoint)
    act = tool._partly_sampled(lambda obs: torch.full((4000, 3), 0.25), checkpoint, (1,), 3)
    torch.manual_seed(0)
    actions = act(None)
    assert torch.equal(actions[:, [0, 2]], torch.full((4000, 2), 0.25))  # the mean, untouched
    assert abs(actions[:, 1].mean().item() - 0.25) < 0.1 and abs(actions[:, 1].std().item() - 2.0) < 0.1
    with pytest.raises(ConfigError, match="action indices must be < 3"):
        tool._partly_sampled(lambda obs: obs, checkpoint, (3,), 3)


@pytest.mark.parametrize(
    ("flags", "field"),
    [
        (["--checkpoint", "missing.pt"], "--checkpoint"),
        (["--checkpoint", str(SHIPPED), "--riser-height", "0.6"], "--riser-height"),
        (["--checkpoint", str(SHIPPED), "--worlds", "0"], "--worlds"),
        (["--checkpoint", str(SHIPPED), "--sample-actions"], "--sample-actions"),
        (["--checkpoint", str(SHIPPED), "--sample-only", "6"], "--sample-only"),
    ],
)
def test_bad_input_exits_2_naming_the_flag(flags, field, tmp_path, run_tool):
    result = run_tool("climb_probe", flags, tmp_path)
    assert result.returncode == 2
    assert result.stderr.strip().splitlines()[-1].startswith(f"error: {field}:"), result.stderr
