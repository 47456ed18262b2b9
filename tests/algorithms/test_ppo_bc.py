"""PPOBC (contact-guided seed, eqs. 1-7): BC loss and gradients by hand, gating per sample, frozen teacher, checkpoints.

The hand-checked batch (``hand_obs``) has 2 samples. The student and teacher are identity MLPs (identity activation,
identity weights, zero biases), so mu_s = the policy observation and mu_t = the teacher observation:

    mu_s,1 = [1, 2, 0, 0, 0, 0, 9, 9]   mu_t,1 = [0, 0, 0, 0, 0, 0]   [w, gate_up, gate_down]_1 = [2.0, 1.0, 0.0]
    mu_s,2 = [0, 0, 0, 0, 0, 0,-7, 7]   mu_t,2 = [1, 1, 1, 0, 0, 0]   [w, gate_up, gate_down]_2 = [0.5, 0.0, 0.5]

(w follows eq. 6: (1 + 1) * clamp(1 - 0, 0.2, 1) = 2 and (1 + 0) * clamp(1 - 0.5, 0.2, 1) = 0.5.) Over the first
6 dims only (the wheel dims 7-8 hold 9s and 7s that must not count):

    L_bc,1 = 1^2 + 2^2 = 5,  L_bc,2 = 1 + 1 + 1 = 3,  bc = (5 + 3) / 2 = 4
    gated:   bc_weighted = (2 * 5 + 0.5 * 3) / 2 = 5.75,   bc_weight_mean = 1.25
    w swapped between the samples: (0.5 * 5 + 2 * 3) / 2 = 4.25
    uniform: bc_weighted = bc = 4,   bc_weight_mean = 1

Gradient of lambda_bc * mean_i(w_i * ||mu_s,i[:6] - mu_t,i[:6]||^2) with respect to the student's output bias, for
lambda_bc = 1: sum_i w_i * (mu_s,i - mu_t,i) / 1 (the 2 of the square cancels the 1/2 of the mean):

    2 * [1, 2, 0, 0, 0, 0] + 0.5 * [-1, -1, -1, 0, 0, 0] = [1.5, 3.5, -0.5, 0, 0, 0] (and 0 for the wheel dims)
"""

from __future__ import annotations

import copy
import dataclasses
import re

import pytest
import torch
from rsl_rl.algorithms import PPO
from rsl_rl.models import MLPModel
from rsl_rl.runners import OnPolicyRunner
from rsl_rl.storage import RolloutStorage
from tensordict import TensorDict

from newton_stairs.algorithms import ppo_bc
from newton_stairs.algorithms.ppo_bc import PPOBC

PPOBC_NAME = "newton_stairs.algorithms.ppo_bc:PPOBC"
GAUSSIAN = {"class_name": "GaussianDistribution", "init_std": 1.0}
BC_KEYS = {"bc", "bc_weighted", "bc_weight_mean", "gate_up_mean", "gate_down_mean"}


# ---------------------------------------------------------------- hand-checked batch, PPOBC built directly


def hand_obs(bc_weight=((2.0, 1.0, 0.0), (0.5, 0.0, 0.5))) -> TensorDict:
    policy = torch.tensor([[1.0, 2, 0, 0, 0, 0, 9, 9], [0.0, 0, 0, 0, 0, 0, -7, 7]])
    teacher = torch.tensor([[0.0, 0, 0, 0, 0, 0], [1.0, 1, 1, 0, 0, 0]])
    groups = {
        "policy": policy,
        "critic": torch.tensor([[0.5, -1.0, 2.0], [1.5, 0.0, -0.5]]),
        "contact": torch.zeros(2, 7),
        "teacher": teacher,
        "bc_weight": torch.tensor(bc_weight),
    }
    return TensorDict(groups, batch_size=[2])


def identity_mlp(obs: TensorDict, group: str, dim: int, distribution_cfg: dict | None) -> MLPModel:
    model = MLPModel(obs, {group: [group]}, group, dim, [dim], "identity", distribution_cfg=distribution_cfg)
    with torch.no_grad():
        for index in (0, 2):
            model.mlp[index].weight.copy_(torch.eye(dim))
            model.mlp[index].bias.zero_()
    return model


def build(obs: TensorDict, cls=PPOBC, **kwargs) -> PPO:
    """Actor = identity on policy (8 actions), teacher = identity on teacher (6), a seeded critic; 1 minibatch."""
    actor = identity_mlp(obs, "policy", 8, GAUSSIAN)
    torch.manual_seed(0)
    critic = MLPModel(obs, {"critic": ["critic"]}, "critic", 1, [4])
    storage = RolloutStorage("rl", obs.batch_size[0], 1, obs, [8])
    if cls is PPOBC:
        kwargs.setdefault("teacher", identity_mlp(obs, "teacher", 6, None))
    # no clipping (max_grad_norm huge) and a fixed learning rate, so the captured gradients are the raw ones
    ppo = {"num_learning_epochs": 1, "num_mini_batches": 1, "max_grad_norm": 1e9, "schedule": "fixed"}
    return cls(actor, critic, storage, **ppo, **kwargs)


def collect(alg: PPO, obs: TensorDict) -> None:
    """One stored step, as OnPolicyRunner.learn records it."""
    torch.manual_seed(1)
    with torch.inference_mode():
        alg.act(obs)
        alg.process_env_step(obs, torch.tensor([1.0, -1.0]), torch.zeros(2, dtype=torch.long), {})
        alg.compute_returns(obs)


def update_with_gradients(alg: PPO) -> tuple[dict[str, float], dict[str, torch.Tensor]]:
    """alg.update() and the gradients its (only) optimizer step received, by parameter name."""
    named = {f"actor.{n}": p for n, p in alg.actor.named_parameters()}
    named |= {f"critic.{n}": p for n, p in alg.critic.named_parameters()}
    grads = {}
    hook = alg.optimizer.register_step_pre_hook(lambda *_: grads.update({n: p.grad.clone() for n, p in named.items()}))
    torch.manual_seed(2)
    losses = alg.update()
    hook.remove()
    return losses, grads


def test_bc_loss_per_sample_is_the_squared_norm_of_eq_1():
    """Rows of the docstring's batch: 5 and 3."""
    obs = hand_obs()
    loss = ppo_bc.bc_loss_per_sample(obs["policy"][:, :6], obs["teacher"])
    assert loss.tolist() == [5.0, 3.0]


def test_gated_bc_statistics_and_gradient_match_the_hand_computed_numbers():
    """lambda_ppo = 0: the step is that of lambda_bc * mean(w * L_bc) alone (docstring: 5.75, [1.5, 3.5, -0.5])."""
    alg = build(hand_obs(), lambda_ppo=0.0, lambda_bc=1.0, bc_mode="gated")
    collect(alg, hand_obs())
    losses, grads = update_with_gradients(alg)
    assert losses["bc"] == 4.0 and losses["bc_weighted"] == 5.75 and losses["bc_weight_mean"] == 1.25
    assert losses["gate_up_mean"] == 0.5 and losses["gate_down_mean"] == 0.25
    assert {"value", "surrogate", "entropy"} <= losses.keys()
    expected = torch.tensor([1.5, 3.5, -0.5, 0.0, 0.0, 0.0, 0.0, 0.0])
    torch.testing.assert_close(grads["actor.mlp.2.bias"], expected)
    torch.testing.assert_close(grads["actor.mlp.0.bias"], expected)  # W_2 = I passes it back unchanged
    assert not grads["actor.distribution.std_param"].any()  # the mean does not depend on the std
    assert all(not g.any() for n, g in grads.items() if n.startswith("critic."))


def test_total_gradient_is_lambda_ppo_times_rsl_rl_ppo_plus_lambda_bc_times_bc():
    """Eq. 7 on the gradient: PPOBC(0.5, 2) = 0.5 * stock rsl-rl PPO + 2 * the BC gradient, on the same data."""
    runs = {}
    for name, cls, kwargs in (
        ("ppo", PPO, {}),
        ("bc", PPOBC, {"lambda_ppo": 0.0, "lambda_bc": 1.0}),
        ("total", PPOBC, {"lambda_ppo": 0.5, "lambda_bc": 2.0}),
    ):
        alg = build(hand_obs(), cls, **kwargs)
        collect(alg, hand_obs())
        runs[name] = update_with_gradients(alg)
    (ppo_losses, ppo), (_, bc), (total_losses, total) = runs["ppo"], runs["bc"], runs["total"]
    assert ppo["actor.mlp.2.bias"].abs().sum() > 0  # the PPO part is not trivially zero
    for name in ppo:
        torch.testing.assert_close(total[name], 0.5 * ppo[name] + 2.0 * bc[name])
    for key in ppo_losses:  # rsl-rl's own losses are reported unweighted
        assert total_losses[key] == pytest.approx(ppo_losses[key])


def test_gated_weight_is_that_of_each_stored_sample():
    """Swapping both samples keeps 5.75; swapping only their bc_weight rows gives 4.25 (docstring)."""
    swapped_samples = hand_obs()[torch.tensor([1, 0])]
    swapped_weights = hand_obs(bc_weight=((0.5, 0.0, 0.5), (2.0, 1.0, 0.0)))
    results = []
    for obs in (swapped_samples, swapped_weights):
        alg = build(obs, lambda_ppo=0.0)
        collect(alg, obs)
        results.append(alg.update())
    assert results[0]["bc_weighted"] == 5.75 and results[1]["bc_weighted"] == 4.25
    assert results[0]["bc"] == results[1]["bc"] == 4.0


def test_uniform_and_gated_differ_only_in_w():
    """With every stored w = 1, gated mode takes exactly uniform mode's step and reports the same numbers."""
    obs = hand_obs(bc_weight=((1.0, 0.3, 0.0), (1.0, 0.0, 0.2)))
    runs = []
    for mode in ("uniform", "gated"):
        alg = build(obs, bc_mode=mode, learning_rate=1e-2)
        collect(alg, obs)
        losses, grads = update_with_gradients(alg)
        runs.append((losses, grads, copy.deepcopy(alg.actor.state_dict())))
    (uniform, uniform_grads, uniform_actor), (gated, gated_grads, gated_actor) = runs
    assert uniform == gated and uniform["bc_weighted"] == uniform["bc"] == 4.0 and uniform["bc_weight_mean"] == 1.0
    assert all(torch.equal(uniform_grads[n], gated_grads[n]) for n in uniform_grads)
    assert all(torch.equal(uniform_actor[n], gated_actor[n]) for n in uniform_actor)


def test_uniform_mode_on_the_hand_batch():
    alg = build(hand_obs(), bc_mode="uniform")
    collect(alg, hand_obs())
    losses = alg.update()
    assert losses["bc_weighted"] == 4.0 and losses["bc_weight_mean"] == 1.0
    assert losses["gate_up_mean"] == 0.5  # the env's gates are still logged


def test_teacher_stays_frozen_through_updates():
    obs = hand_obs()
    alg = build(obs, learning_rate=1e-2)
    before = copy.deepcopy(alg.teacher.state_dict())
    actor_before = copy.deepcopy(alg.actor.state_dict())
    alg.train_mode()
    for _ in range(3):
        collect(alg, obs)
        alg.update()
    assert all(torch.equal(before[n], t) for n, t in alg.teacher.state_dict().items())
    assert not torch.equal(actor_before["mlp.2.bias"], alg.actor.state_dict()["mlp.2.bias"])
    optimized = {id(p) for group in alg.optimizer.param_groups for p in group["params"]}
    assert not optimized & {id(p) for p in alg.teacher.parameters()}
    assert not alg.teacher.training and not any(p.requires_grad for p in alg.teacher.parameters())


def test_multi_gpu_gradient_reduction_covers_the_student_only(monkeypatch):
    """rsl-rl's reduce_parameters all-reduces the actor and critic gradients; the teacher is in neither."""
    alg = build(hand_obs())
    reduced = []
    monkeypatch.setattr("rsl_rl.algorithms.ppo.reduce_gradients_in_buckets", lambda p, *_: reduced.extend(p))
    alg.reduce_parameters()
    student = {id(p) for p in [*alg.actor.parameters(), *alg.critic.parameters()]}
    assert {id(p) for p in reduced} == student
    assert not student & {id(p) for p in alg.teacher.parameters()}


@pytest.mark.parametrize(
    ("kwargs", "argument"),
    [
        ({"lambda_ppo": -1.0}, "lambda_ppo"),
        ({"lambda_bc": -0.5}, "lambda_bc"),
        ({"bc_mode": "soft"}, "bc_mode"),
        ({"bc_action_dims": 0}, "bc_action_dims"),
        ({"bc_action_dims": 9}, "bc_action_dims"),
        ({"teacher": None}, "teacher_checkpoint"),
    ],
)
def test_bad_arguments_raise_a_value_error_naming_them(kwargs, argument):
    with pytest.raises(ValueError, match=argument):
        build(hand_obs(), **kwargs)


def test_gated_mode_needs_the_bc_weight_group():
    obs = hand_obs().exclude("bc_weight")
    with pytest.raises(ValueError, match="bc_weight"):
        build(obs, bc_mode="gated")
    build(obs, bc_mode="uniform")


# ---------------------------------------------------------------- through rsl-rl's OnPolicyRunner


class FakeEnv:
    """rsl-rl VecEnv stand-in: random observation groups; bc_weight follows eq. 6 from random gates."""

    def __init__(self, groups: dict[str, int], num_actions: int, num_envs: int = 4) -> None:
        self.groups = groups
        self.num_envs, self.num_actions, self.max_episode_length = num_envs, num_actions, 5
        self.device, self.cfg = "cpu", {}
        self.episode_length_buf = torch.zeros(num_envs, dtype=torch.long)
        self.generator = torch.Generator().manual_seed(0)

    def get_observations(self) -> TensorDict:
        groups = {name: torch.randn(self.num_envs, dim, generator=self.generator) for name, dim in self.groups.items()}
        if "bc_weight" in groups:
            gates = torch.rand(self.num_envs, 2, generator=self.generator)
            w = (1 + gates[:, 0]) * (1 - gates[:, 1]).clamp(0.2, 1.0)  # eq. 6
            groups["bc_weight"] = torch.cat([w[:, None], gates], dim=1)
        return TensorDict(groups, batch_size=[self.num_envs])

    def step(self, actions: torch.Tensor):
        self.episode_length_buf += 1
        dones = self.episode_length_buf >= self.max_episode_length
        self.episode_length_buf[dones] = 0
        return self.get_observations(), -actions.square().sum(-1), dones.long(), {"time_outs": dones}


TEACHER_GROUPS = {"policy": 4, "critic": 3}
STUDENT_GROUPS = {"policy": 5, "critic": 3, "contact": 7, "teacher": 4, "bc_weight": 3}


def runner_cfg(algorithm: dict | None = None, obs_groups: dict | None = None, hidden_dims=(16, 16)) -> dict:
    """A runner dict shaped like newton_stairs.runner.to_rsl_rl_cfg's."""
    model = {"hidden_dims": list(hidden_dims), "activation": "elu", "obs_normalization": True}
    return {
        "algorithm": {"class_name": "PPO", "num_learning_epochs": 2, "num_mini_batches": 2} | (algorithm or {}),
        "actor": model | {"class_name": "MLPModel", "distribution_cfg": dict(GAUSSIAN)},
        "critic": model | {"class_name": "MLPModel"},
        "obs_groups": {"actor": ["policy"], "critic": ["policy", "critic"]} if obs_groups is None else obs_groups,
        "num_steps_per_env": 4,
        "save_interval": 100,
    }


def save_teacher(path, groups=TEACHER_GROUPS, num_actions=6, hidden_dims=(16, 16)):
    """A teacher checkpoint exactly as stock rsl-rl PPO writes it (OnPolicyRunner.save) after one iteration."""
    torch.manual_seed(0)
    runner = OnPolicyRunner(FakeEnv(groups, num_actions), runner_cfg(hidden_dims=hidden_dims))
    runner.learn(1)
    runner.save(str(path))
    return path


@pytest.fixture(scope="module")
def teacher_checkpoint(tmp_path_factory):
    return save_teacher(tmp_path_factory.mktemp("teacher") / "model_0.pt")


def record_losses(alg: PPO) -> list[dict[str, float]]:
    """The loss dict of every later alg.update() call (the runner only prints them)."""
    losses = []
    update = alg.update
    alg.update = lambda: losses.append(update()) or losses[-1]
    return losses


def ppobc_cfg(checkpoint, obs_groups=None, **algorithm) -> dict:
    algorithm = {"class_name": PPOBC_NAME, "teacher_checkpoint": str(checkpoint)} | algorithm
    return runner_cfg(algorithm, {"actor": ["policy"], "critic": ["policy", "critic", "contact"]} | (obs_groups or {}))


@pytest.mark.parametrize("obs_groups", [None, {"actor": ["policy", "contact"]}])
def test_on_policy_runner_trains_ppobc_and_the_student_loads_without_teacher(teacher_checkpoint, tmp_path, obs_groups):
    torch.manual_seed(0)
    cfg = ppobc_cfg(teacher_checkpoint, obs_groups, bc_mode="gated", lambda_bc=0.5)
    runner = OnPolicyRunner(FakeEnv(STUDENT_GROUPS, 8), cfg)
    alg = runner.alg
    assert isinstance(alg, PPOBC) and cfg["algorithm"]["teacher_cfg"] == cfg["actor"]
    teacher = torch.load(teacher_checkpoint, weights_only=False)["actor_state_dict"]
    assert all(torch.equal(teacher[n], t) for n, t in alg.teacher.state_dict().items())
    losses = record_losses(alg)
    runner.learn(2)
    assert runner.current_learning_iteration == 1 and len(losses) == 2
    assert all(BC_KEYS | {"value", "surrogate", "entropy"} <= d.keys() for d in losses)
    assert all(torch.isfinite(torch.tensor(list(d.values()))).all() for d in losses)
    assert all(torch.equal(teacher[n], t) for n, t in alg.teacher.state_dict().items())

    student_path = tmp_path / "student.pt"
    runner.save(str(student_path))
    saved = torch.load(student_path, weights_only=False)
    assert saved.keys() == {"actor_state_dict", "critic_state_dict", "optimizer_state_dict", "iter", "infos"} | {
        "teacher_checkpoint"
    }
    assert saved["teacher_checkpoint"] == str(teacher_checkpoint.resolve())
    # evaluation rebuilds the student as stock PPO: no teacher needed
    eval_groups = {"actor": cfg["obs_groups"]["actor"], "critic": cfg["obs_groups"]["critic"]}
    evaluator = OnPolicyRunner(FakeEnv(STUDENT_GROUPS, 8), runner_cfg(obs_groups=eval_groups))
    evaluator.load(str(student_path))
    obs = FakeEnv(STUDENT_GROUPS, 8).get_observations()
    with torch.no_grad():
        torch.testing.assert_close(evaluator.get_inference_policy()(obs), runner.get_inference_policy()(obs))


def test_uniform_mode_trains_without_a_bc_weight_group(teacher_checkpoint):
    groups = {k: v for k, v in STUDENT_GROUPS.items() if k != "bc_weight"}
    runner = OnPolicyRunner(FakeEnv(groups, 8), ppobc_cfg(teacher_checkpoint, bc_mode="uniform"))
    losses = record_losses(runner.alg)
    runner.learn(1)
    assert losses[0]["bc_weight_mean"] == 1.0 and not {"gate_up_mean", "gate_down_mean"} & losses[0].keys()


@pytest.mark.parametrize("bc_mode", ["gated", "uniform"])
def test_fused_bc_gradient_takes_the_same_steps_as_the_separate_backward(teacher_checkpoint, bc_mode):
    """The fused path (teacher means once per update, BC gradient hooked on rsl-rl's own actor forward) and the
    separate one (a second actor forward + autograd.grad per minibatch) train the same weights over 2 iterations
    of 2 epochs x 2 minibatches, with the same losses; the temporary teacher-mean group never stays in storage."""
    groups = STUDENT_GROUPS if bc_mode == "gated" else {k: v for k, v in STUDENT_GROUPS.items() if k != "bc_weight"}
    runs = []
    for fuse in (True, False):
        torch.manual_seed(0)
        runner = OnPolicyRunner(
            FakeEnv(groups, 8), ppobc_cfg(teacher_checkpoint, bc_mode=bc_mode, lambda_ppo=0.6, lambda_bc=0.7)
        )
        assert runner.alg.fuse_bc  # a Gaussian actor, lambda_ppo > 0: fused by default
        runner.alg.fuse_bc = fuse
        losses = record_losses(runner.alg)
        runner.learn(2)
        assert ppo_bc.TEACHER_MEAN_KEY not in runner.alg.storage.observations.keys()
        runs.append(
            (losses, copy.deepcopy(runner.alg.actor.state_dict()), copy.deepcopy(runner.alg.critic.state_dict()))
        )
    (fused_losses, fused_actor, fused_critic), (losses, actor, critic) = runs
    for name in actor:
        torch.testing.assert_close(fused_actor[name], actor[name], rtol=1e-5, atol=1e-6)
    for name in critic:
        torch.testing.assert_close(fused_critic[name], critic[name], rtol=1e-5, atol=1e-6)
    for fused, separate in zip(fused_losses, losses, strict=True):
        assert fused.keys() == separate.keys()
        for key in fused:
            assert fused[key] == pytest.approx(separate[key], rel=1e-5, abs=1e-6), key


def test_pure_bc_takes_the_separate_path():
    assert not build(hand_obs(), lambda_ppo=0.0).fuse_bc
    assert build(hand_obs(), lambda_ppo=0.5).fuse_bc


def teacher_error(checkpoint, groups=STUDENT_GROUPS, **algorithm) -> str:
    with pytest.raises(ValueError) as error:
        OnPolicyRunner(FakeEnv(groups, 8), ppobc_cfg(checkpoint, **algorithm))
    message = str(error.value)
    assert "\n" not in message and message.startswith(f"teacher checkpoint {checkpoint}: ")
    return message.removeprefix(f"teacher checkpoint {checkpoint}: ")


def test_missing_or_unreadable_teacher_checkpoint_raises_one_line(tmp_path):
    assert teacher_error(tmp_path / "nope.pt") == "no such file"
    (tmp_path / "junk.pt").write_bytes(b"not a checkpoint")
    assert teacher_error(tmp_path / "junk.pt").startswith("not a torch checkpoint")
    torch.save({"model": 1}, tmp_path / "other.pt")
    assert teacher_error(tmp_path / "other.pt").startswith("no 'actor_state_dict'")


def test_teacher_checkpoint_of_the_wrong_sizes_raises_one_line(teacher_checkpoint, tmp_path):
    wide = STUDENT_GROUPS | {"teacher": 5}
    assert teacher_error(teacher_checkpoint, wide) == "actor expects 4 inputs, the env's teacher group has 5"
    student_like = save_teacher(tmp_path / "eight.pt", num_actions=8)
    assert teacher_error(student_like) == "actor has 8 outputs, a teacher of bc_action_dims=6 actions has 6"
    narrow = save_teacher(tmp_path / "narrow.pt", hidden_dims=(8, 16))
    assert re.match(r"mlp\.0\.weight has shape \(8, 4\), teacher_cfg builds \(16, 4\)", teacher_error(narrow))
    no_group = {k: v for k, v in STUDENT_GROUPS.items() if k != "teacher"}
    assert teacher_error(teacher_checkpoint, no_group).startswith("the env has no 'teacher' observation group")


# ---------------------------------------------------------------- the real env (slow: builds Newton scenes)


@pytest.mark.slow
def test_ppobc_trains_two_iterations_on_a_four_world_stairs_env(tmp_path):
    from newton_stairs.config import wheeled_stairs, wheeled_stairs_teacher
    from newton_stairs.env import StairsEnv

    cfg = runner_cfg(obs_groups={"actor": ["policy"], "critic": ["policy", "critic", "contact"]})
    teacher_env = StairsEnv(dataclasses.replace(wheeled_stairs_teacher(), num_envs=4), "cpu")
    assert teacher_env.num_actions == 6
    teacher_runner = OnPolicyRunner(teacher_env, copy.deepcopy(cfg))
    teacher_runner.save(str(tmp_path / "teacher.pt"))

    env = StairsEnv(dataclasses.replace(wheeled_stairs(), num_envs=4), "cpu")
    obs = env.get_observations()
    assert obs["teacher"].shape[-1] == teacher_env.get_observations()["policy"].shape[-1]
    cfg["algorithm"] |= {"class_name": PPOBC_NAME, "teacher_checkpoint": str(tmp_path / "teacher.pt")}
    runner = OnPolicyRunner(env, cfg)
    losses = record_losses(runner.alg)
    runner.learn(2)
    assert len(losses) == 2 and all(BC_KEYS <= d.keys() for d in losses)
    assert all(torch.isfinite(torch.tensor(list(d.values()))).all() for d in losses)
