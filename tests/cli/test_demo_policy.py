"""The README's main job on a shipped-policy folder: tools/ship_policy.py packs a run, ``newton-stairs demo``
evaluates it on CPU and writes the table, the report files and a USD animation."""

import json

import pytest

from newton_stairs.cli import main
from newton_stairs.config import REPO_ROOT

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def shipped(tmp_path_factory, load_tool):
    from newton_stairs.config import AlgoCfg
    from newton_stairs.runner import TrainCfg, train

    tmp = tmp_path_factory.mktemp("ship")
    run = tmp / "run"
    algo = AlgoCfg(hidden_dims=(16,), num_steps_per_env=4, num_mini_batches=1, num_learning_epochs=1)
    train(TrainCfg(num_envs=2, max_iterations=2, device="cpu", run_dir=run, algo_cfg=algo), progress=lambda _: None)
    # an eval report of the run, as the campaign writes it
    report = tmp / "eval"
    argv = ["eval", "--checkpoint", str(run / "model_1.pt"), "--riser-heights", "0.05", "--episodes", "1"]
    assert main([*argv, "--episode-length-s", "0.2", "--device", "cpu", "--out", str(report)]) == 0
    ship = load_tool("ship_policy")
    args = ship.Args(run=run, name="tiny", eval=report / "eval.json", card="cpu", commit="abc1234", root=tmp / "p")
    ship.main(args)
    return tmp / "p" / "tiny"


def test_ship_policy_writes_policy_config_and_card(shipped):
    assert {p.name for p in shipped.iterdir()} == {"policy.pt", "config.json", "card.md"}
    card = (shipped / "card.md").read_text()
    assert "iterations: 2 x 2 envs x 4 steps = 16 env-steps" in card
    assert "commit: `abc1234`; card: cpu" in card
    assert "| 0.05 | 1 |" in card  # the eval row of this run


def test_ship_policy_card_tells_a_continued_runs_history(shipped, load_tool):
    """--history and --env-steps: a run continued on other machines or world counts gets its spans and the
    env-steps of all of them, instead of iterations x the last segment's envs x steps."""
    ship = load_tool("ship_policy")
    history = "0 on a GPU at 2 worlds; 1 on a CPU at 1 world"
    root = shipped.parent
    args = ship.Args(run=root.parent / "run", name="continued", history=history, env_steps=12, root=root)
    ship.main(args)
    card = (root / "continued" / "card.md").read_text()
    assert "- iterations: 2, 12 env-steps over the history below" in card
    assert f"- history: {history}" in card and "x 2 envs" not in card


def test_demo_evaluates_a_shipped_policy_and_writes_usd(shipped, tmp_path, capsys):
    out = tmp_path / "demo"
    argv = ["demo", "--policy", str(shipped / "policy.pt"), "--riser-heights", "0.05", "0.10", "--episodes", "1"]
    assert main([*argv, "--episode-length-s", "0.3", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "| policy | 5 cm | 10 cm |" in printed and "| tiny |" in printed
    written = {"eval.json", "eval.md", "eval.png", "episode.usda", "gates.json", "gates.png"}
    assert {p.name for p in out.iterdir()} == written
    result = json.loads((out / "eval.json").read_text())["results"][0]
    assert result["method"] == "ppo" and [h["trials"] for h in result["heights"]] == [1, 1]
    # the wheeled biped's contact gates through one episode at the middle height (10 cm), every step after t = 0
    gates = json.loads((out / "gates.json").read_text())["tiny"]
    assert gates["riser_height"] == 0.10 and 1 <= len(gates["time"]) <= 14 and gates["time"][0] == 0.02
    from pxr import Usd

    stage = Usd.Stage.Open(str(out / "episode.usda"))
    assert stage.GetEndTimeCode() >= 1 and stage.GetTimeCodesPerSecond() == 50  # one frame per control step
    assert "USD animation:" in printed


def test_the_usd_episode_goes_to_the_most_successful_height():
    from newton_stairs.demo import _showcase_height
    from newton_stairs.evaluation import EvalResult, HeightResult

    def result(rates):
        heights = tuple(
            HeightResult(h, 10, round(10 * r), r, (0.0, 1.0), 0, 0, 0, None, None, None)
            for h, r in zip((0.05, 0.10, 0.15), rates, strict=True)
        )
        return EvalResult(name="p", method="p", task="t", heights=heights)

    assert _showcase_height(result((0.4, 0.1, 0.0)), (0.05, 0.10, 0.15)) == 0.05
    assert _showcase_height(result((0.0, 0.0, 0.3)), (0.05, 0.10, 0.15)) == 0.15
    assert _showcase_height(result((0.0, 0.0, 0.0)), (0.05, 0.10, 0.15)) == 0.10  # no success: the middle one
    assert _showcase_height(result((0.2, 0.1, 0.2)), (0.05, 0.10, 0.15)) == 0.05  # a tie off the middle: the first


def test_every_shipped_policy_has_its_files():
    from newton_stairs.demo import shipped_policies

    names = shipped_policies()
    assert "wheeled-ppo" in names and "wheeled-gated-ppo-bc" in names  # the demo's default, the method
    for name in names:
        folder = REPO_ROOT / "policies" / name
        assert (folder / "card.md").is_file() and (folder / "policy.pt").stat().st_size < 5_000_000


def test_demo_default_policy_on_two_worlds(tmp_path, capsys):
    # the README's main job, on the shipped default policy, sized down to 2 worlds
    out = tmp_path / "demo"
    argv = ["demo", "--riser-heights", "0.05", "0.10", "--episodes", "1", "--episode-length-s", "0.5"]
    assert main([*argv, "--out", str(out), "--no-usd"]) == 0
    printed = capsys.readouterr().out
    assert "| wheeled-ppo |" in printed
    result = json.loads((out / "eval.json").read_text())["results"][0]
    assert result["method"] == "ppo" and result["settings"]["num_envs"] == 2
    assert not (out / "episode.usda").exists() and (out / "gates.png").is_file()


@pytest.mark.parametrize("name", ["biped-px0.75", "biped-px0"])
def test_shipped_bipeds_read_the_height_scan_they_were_trained_with(name):
    """The shipped bipeds trained from scratch with the default offset, the biped's standing base height (their
    config.json holds it as resolved on a resume): loading one rebuilds its env with that offset."""
    from newton_stairs.authoring.robots import BipedParams
    from newton_stairs.evaluation import checkpoint_spec

    offset = checkpoint_spec(REPO_ROOT / "policies" / name / "policy.pt").task_cfg.obs.height_scan_offset
    assert offset == pytest.approx(BipedParams().standing_base_height, abs=1e-5)


def test_play_records_a_shipped_policy_as_usd(tmp_path, capsys):
    out = tmp_path / "ep.usda"
    policy = REPO_ROOT / "policies" / "biped-px0.75" / "policy.pt"
    argv = ["play", "--checkpoint", str(policy), "--riser-height", "0.16", "--seconds", "0.3", "--out", str(out)]
    assert main(argv) == 0
    assert capsys.readouterr().out.startswith(f"wrote {out}: 15 frames at 50 fps")
    from pxr import Usd

    assert Usd.Stage.Open(str(out)).GetEndTimeCode() == 14


@pytest.mark.parametrize(
    ("flag", "value", "message"),
    [
        ("--riser-height", "0.6", "error: --riser-height must be in [0.02, 0.50] m, got 0.6"),
        ("--out", "ep.txt", "error: --out must end in .usda or .usd, got ep.txt"),
    ],
)
def test_play_bad_values_exit_2(flag, value, message, capsys):
    policy = REPO_ROOT / "policies" / "wheeled-ppo" / "policy.pt"
    assert main(["play", "--checkpoint", str(policy), flag, value]) == 2
    assert capsys.readouterr().err.strip() == message
