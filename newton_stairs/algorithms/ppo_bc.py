"""PPO with behaviour cloning from a frozen teacher (contact-guided seed, eqs. 1-7).

The student (rsl-rl's actor over all 8 actions) minimises, per minibatch of stored samples i,

    L_total = lambda_ppo * L_ppo + lambda_bc * mean_i(w_i * L_bc,i)             (eq. 7)
    L_ppo   = L_surrogate + c_v * L_value - c_e * entropy                       (eq. 2: rsl-rl's own loss)
    L_bc,i  = ||mu_s,i[:k] - mu_t,i[:k]||^2,  k = bc_action_dims = 6 leg joints  (eq. 1)

mu_s is the student's mean action, mu_t the frozen teacher's, both for the same stored sample: the teacher reads
that sample's ``teacher`` observation group. ``bc_mode="uniform"`` takes w = 1 (eq. 3, the seed's "PPO-BC");
``"gated"`` takes w of eq. 6, which the env writes per world and step into column 0 of the ``bc_weight`` group
[w, gate_up, gate_down]; the rollout storage keeps it with the sample, as it keeps every observation group.

How this attaches to rsl-rl without copying ``PPO.update``: rsl-rl's minibatch loop builds L_ppo, calls
``loss.backward()``, all-reduces the gradients (multi-GPU), clips them and steps. For each minibatch, just before
that loop receives it (the storage's generator is wrapped for the length of one ``update``), PPOBC computes the
gradient of lambda_bc * mean(w * L_bc) with ``torch.autograd.grad``; a hook on each student parameter then turns
the gradient ``loss.backward()`` delivers into lambda_ppo * dL_ppo + that BC gradient. rsl-rl's all-reduce,
clipping and optimizer step therefore act on the gradient of L_total. Everything rsl-rl puts into its loss (a
symmetry mirror loss too) counts as L_ppo. The teacher is no parameter of the actor or critic, so it is never
all-reduced, clipped, stepped, nor switched by ``train_mode()``.

Fused path (the default whenever lambda_ppo > 0, the actor's output distribution is rsl-rl's Gaussian, whose mean
is the MLP output itself, and the actor is not torch.compile'd): no second actor forward and backward per
minibatch. The teacher's mean actions are computed once per update for every stored sample (one forward pass
instead of one per epoch) and travel with the samples as a temporary observation group; rsl-rl's own actor
forward then gets a hook on its MLP output mu_s that adds the analytic gradient of the BC term,
(lambda_bc / lambda_ppo) * 2 w_i (mu_s,i[:k] - mu_t,i) / B, before the parameter hooks scale the sum by lambda_ppo.
Both paths give the same L_total gradient (tested); lambda_ppo = 0 (pure BC) takes the separate one.
"""

from __future__ import annotations

import copy
import pickle
import re
from collections.abc import Generator
from functools import partial
from pathlib import Path
from typing import Literal

import torch
import torch.nn as nn
from rsl_rl.algorithms import PPO
from rsl_rl.env import VecEnv
from rsl_rl.models import MLPModel
from rsl_rl.modules.distribution import GaussianDistribution
from rsl_rl.storage import RolloutStorage
from rsl_rl.utils import resolve_class
from tensordict import TensorDict

TEACHER_GROUP = "teacher"
"""Observation group the teacher reads: the teacher task's ``policy`` layout, written by the student env."""

BC_WEIGHT_GROUP = "bc_weight"
"""Observation group [w, gate_up, gate_down] (eqs. 6, 4, 5), one row per world and step."""

TEACHER_MEAN_KEY = "_teacher_mean"
"""Temporary observation group of the stored samples' teacher mean actions, present during a fused update only."""

BCMode = Literal["uniform", "gated"]


class TeacherCheckpointError(ValueError):
    """A teacher checkpoint that is missing or does not fit the env (one line, naming the file)."""


def bc_loss_per_sample(student_mean: torch.Tensor, teacher_mean: torch.Tensor) -> torch.Tensor:
    """L_bc of eq. 1 for each sample: the squared L2 norm of the difference. Shapes (batch, k) -> (batch,)."""
    return (student_mean - teacher_mean).square().sum(dim=-1)


def load_teacher(
    path: str | Path, obs: TensorDict, model_cfg: dict, num_actions: int, device: str = "cpu"
) -> nn.Module:
    """The actor of an rsl-rl checkpoint, frozen, as a teacher reading ``obs["teacher"]``.

    ``OnPolicyRunner.save`` writes the actor's weights under ``"actor_state_dict"`` (keys ``mlp.<i>.weight``,
    ``mlp.<i>.bias``, ``obs_normalizer._mean``/``_var``/``_std``/``count``, ``distribution.std_param``) but not its
    architecture (the activation leaves no weights), so the model is built from ``model_cfg`` and the checkpoint must
    fit it exactly. Each misfit raises a one-line ``TeacherCheckpointError`` naming the file.

    Args:
        path: Checkpoint of the teacher run.
        obs: Observations with the ``teacher`` group, shape (num_envs, teacher_obs_dim); only the shapes are read.
        model_cfg: rsl-rl model config of the teacher's actor (``class_name``, ``hidden_dims``, ``activation``,
            ``obs_normalization``, ``distribution_cfg``), as its own run trained it.
        num_actions: Actions the teacher outputs: the student's first ``bc_action_dims``.
        device: Device of the returned model.

    Returns:
        The teacher in eval mode with ``requires_grad`` off.
    """
    path = Path(path)
    where = f"teacher checkpoint {path}"
    if not path.is_file():
        raise TeacherCheckpointError(f"{where}: no such file")
    if TEACHER_GROUP not in obs.keys():
        raise TeacherCheckpointError(
            f"{where}: the env has no '{TEACHER_GROUP}' observation group (it has {list(obs.keys())})"
        )
    try:
        # rsl-rl's OnPolicyRunner.load reads its checkpoints with weights_only=False; the same trust applies here
        checkpoint = torch.load(path, map_location=device, weights_only=False)
    except (RuntimeError, OSError, EOFError, pickle.UnpicklingError) as error:
        raise TeacherCheckpointError(f"{where}: not a torch checkpoint ({type(error).__name__})") from error
    saved = checkpoint.get("actor_state_dict") if isinstance(checkpoint, dict) else None
    if saved is None:
        raise TeacherCheckpointError(f"{where}: no 'actor_state_dict' (not written by rsl-rl's OnPolicyRunner.save)")
    model_class, model_kwargs = resolve_class(model_cfg)
    teacher = model_class(obs, {TEACHER_GROUP: [TEACHER_GROUP]}, TEACHER_GROUP, num_actions, **model_kwargs)
    _check_teacher_state(where, saved, teacher.state_dict(), obs[TEACHER_GROUP].shape[-1], num_actions)
    teacher.load_state_dict(saved)
    return teacher.to(device).eval().requires_grad_(False)


def _check_teacher_state(where: str, saved: dict, built: dict, teacher_obs_dim: int, num_actions: int) -> None:
    """Raise the one-line error for the first way the checkpoint's actor does not fit the model built for it."""

    def linear_weights(state: dict) -> list[str]:
        keys = [key for key in state if re.fullmatch(r"mlp\.\d+\.weight", key)]
        return sorted(keys, key=lambda key: int(key.split(".")[1]))

    saved_linear, built_linear = linear_weights(saved), linear_weights(built)
    if not saved_linear:
        raise TeacherCheckpointError(f"{where}: its actor_state_dict has no MLP layers (mlp.<i>.weight)")
    inputs = saved[saved_linear[0]].shape[-1]
    if inputs != teacher_obs_dim:
        raise TeacherCheckpointError(
            f"{where}: actor expects {inputs} inputs, the env's teacher group has {teacher_obs_dim}"
        )
    outputs, expected = saved[saved_linear[-1]].shape[0], built[built_linear[-1]].shape[0]
    if outputs != expected:
        raise TeacherCheckpointError(
            f"{where}: actor has {outputs} outputs, a teacher of bc_action_dims={num_actions} actions has {expected}"
        )
    missing, unexpected = sorted(built.keys() - saved.keys()), sorted(saved.keys() - built.keys())
    if missing or unexpected:
        raise TeacherCheckpointError(
            f"{where}: actor does not fit teacher_cfg (missing {missing}, unexpected {unexpected}); "
            "set algorithm.teacher_cfg to the teacher run's actor config"
        )
    for key, value in built.items():
        if saved[key].shape != value.shape:
            raise TeacherCheckpointError(
                f"{where}: {key} has shape {tuple(saved[key].shape)}, teacher_cfg builds {tuple(value.shape)}; "
                "set algorithm.teacher_cfg to the teacher run's actor config"
            )


class PPOBC(PPO):
    """PPO plus behaviour cloning of a frozen teacher's leg actions, uniform or contact-gated (eq. 7).

    Selected with ``cfg["algorithm"]["class_name"] = "newton_stairs.algorithms.ppo_bc:PPOBC"``; the keyword
    arguments below sit beside rsl-rl's PPO ones in ``cfg["algorithm"]``. Feedforward actor and critic only: the
    BC term reads single stored samples.
    """

    teacher: nn.Module
    """Frozen teacher: ``teacher(obs)`` on an observation TensorDict returns its mean actions (batch, k)."""

    def __init__(
        self,
        actor: MLPModel,
        critic: MLPModel,
        storage: RolloutStorage,
        lambda_ppo: float = 1.0,
        lambda_bc: float = 1.0,
        bc_mode: BCMode = "gated",
        bc_action_dims: int = 6,
        teacher_checkpoint: str | Path | None = None,
        teacher_cfg: dict | None = None,
        teacher: nn.Module | None = None,
        **kwargs,
    ) -> None:
        """Initialize rsl-rl's PPO and the frozen teacher.

        Args:
            actor: The student actor (rsl-rl model), all actions.
            critic: The critic (rsl-rl model).
            storage: rsl-rl's rollout storage; its observations must hold ``bc_weight`` in gated mode.
            lambda_ppo: Weight of L_ppo (eq. 7), >= 0.
            lambda_bc: Weight of the BC term (eq. 7), >= 0.
            bc_mode: ``"uniform"`` (w = 1) or ``"gated"`` (w = the sample's ``bc_weight[:, 0]``, eq. 6).
            bc_action_dims: Leading action dims cloned (eq. 1: the 6 leg joints); the teacher outputs exactly these.
            teacher_checkpoint: rsl-rl checkpoint of the teacher run, read by :func:`load_teacher`. Its path, not its
                weights, goes into the student's checkpoints.
            teacher_cfg: rsl-rl model config of the teacher's actor; :meth:`construct_algorithm` defaults it to the
                student's ``cfg["actor"]``. Needed with ``teacher_checkpoint`` only.
            teacher: An already-built teacher instead of ``teacher_checkpoint``; it is frozen in place.
            **kwargs: rsl-rl PPO's arguments (``device``, ``learning_rate``, ...).
        """
        if lambda_ppo < 0:
            raise ValueError(f"lambda_ppo must be >= 0, got {lambda_ppo}")
        if lambda_bc < 0:
            raise ValueError(f"lambda_bc must be >= 0, got {lambda_bc}")
        if bc_mode not in ("uniform", "gated"):
            raise ValueError(f"bc_mode must be 'uniform' or 'gated', got {bc_mode!r}")
        num_actions = storage.actions.shape[-1]
        if not 1 <= bc_action_dims <= num_actions:
            raise ValueError(
                f"bc_action_dims must be in [1, {num_actions}] (the student's actions), got {bc_action_dims}"
            )
        if actor.is_recurrent or critic.is_recurrent:
            raise ValueError("PPOBC needs a feedforward actor and critic: the BC term reads single stored samples")
        groups = list(storage.observations.keys())
        if bc_mode == "gated" and BC_WEIGHT_GROUP not in groups:
            raise ValueError(f"bc_mode='gated' reads the '{BC_WEIGHT_GROUP}' observation group, the env has {groups}")
        if (teacher is None) == (teacher_checkpoint is None):
            given = "both" if teacher is not None else "neither"
            raise ValueError(f"PPOBC needs one of teacher_checkpoint and teacher, got {given}")
        if teacher_checkpoint is not None and teacher_cfg is None:
            raise ValueError("teacher_cfg is required with teacher_checkpoint: the teacher actor's rsl-rl model config")
        super().__init__(actor, critic, storage, **kwargs)

        self.lambda_ppo = lambda_ppo
        self.lambda_bc = lambda_bc
        self.bc_mode = bc_mode
        self.bc_action_dims = bc_action_dims
        if teacher_checkpoint is not None:
            self.teacher_checkpoint: str | None = str(Path(teacher_checkpoint).resolve())
            obs = storage.observations[0]  # one step of every group, for the shapes
            self.teacher = load_teacher(teacher_checkpoint, obs, teacher_cfg, bc_action_dims, self.device)
        else:
            self.teacher_checkpoint = None
            self.teacher = teacher.to(self.device).eval().requires_grad_(False)

        # The parameters L_total trains, actor first so the BC gradients line up with the head of the list
        self._actor_params = [p for p in self._raw_actor.parameters() if p.requires_grad]
        actor_ids = {id(p) for p in self._actor_params}
        critic_params = [p for p in self._raw_critic.parameters() if p.requires_grad and id(p) not in actor_ids]
        self._student_params = self._actor_params + critic_params
        # Gradient of lambda_bc * mean(w * L_bc) per student parameter, armed for the current minibatch
        self._bc_grads: list[torch.Tensor | None] | None = None
        self._bc_sums: dict[str, torch.Tensor] = {}
        self._bc_updates = 0
        # Fused path (module docstring): the BC gradient enters at the MLP output of rsl-rl's own actor forward
        self.fuse_bc = self.lambda_ppo > 0 and isinstance(self._raw_actor.distribution, GaussianDistribution)
        self._pending_bc: tuple[torch.Tensor, torch.Tensor] | None = None

    def update(self) -> dict[str, float]:
        """Run rsl-rl's PPO update on L_total (eq. 7); return its losses plus the BC statistics.

        Added keys, means over the update's minibatches: ``bc`` (unweighted L_bc, eq. 1), ``bc_weighted``
        (mean w * L_bc, before lambda_bc), ``bc_weight_mean`` (mean w; 1 when uniform) and, where the env writes the
        gates, ``gate_up_mean`` and ``gate_down_mean`` (eqs. 4, 5). The rsl-rl keys keep their meaning (unweighted
        by lambda_ppo).
        """
        self._bc_sums, self._bc_updates = {}, 0
        storage_generator = self.storage.mini_batch_generator
        fused = self.fuse_bc and self.actor is self._raw_actor and self.lambda_bc > 0

        def mini_batches(num_mini_batches: int, num_epochs: int = 8) -> Generator[RolloutStorage.Batch, None, None]:
            for batch in storage_generator(num_mini_batches, num_epochs):
                if fused:
                    self._arm_fused_bc(batch)
                else:
                    self._arm_bc_gradients(batch)
                yield batch

        # Shadow the storage's generator on this instance for one update, so rsl-rl's loop gets each batch after us
        self.storage.mini_batch_generator = mini_batches
        hooks = [p.register_hook(partial(self._total_gradient, i)) for i, p in enumerate(self._student_params)]
        if fused:
            self._store_teacher_means()
            hooks.append(self._raw_actor.mlp.register_forward_hook(self._inject_bc_gradient))
        try:
            loss_dict = super().update()
        finally:
            del self.storage.mini_batch_generator
            for hook in hooks:
                hook.remove()
            self._bc_grads, self._pending_bc = None, None
            if TEACHER_MEAN_KEY in self.storage.observations.keys():
                del self.storage.observations[TEACHER_MEAN_KEY]
        return loss_dict | {key: (total / self._bc_updates).item() for key, total in self._bc_sums.items()}

    def save(self) -> dict:
        """rsl-rl's checkpoint plus the teacher checkpoint's path: evaluating the student never needs the teacher."""
        return super().save() | {"teacher_checkpoint": self.teacher_checkpoint}

    @staticmethod
    def construct_algorithm(obs: TensorDict, env: VecEnv, cfg: dict, device: str) -> PPOBC:
        """Build as rsl-rl's PPO does, the teacher's architecture defaulting to the student actor's.

        The teacher run is expected to share the student's model config (our runner builds both from one
        ``AlgoCfg``); a different one goes in ``cfg["algorithm"]["teacher_cfg"]``. The value used is written back
        into ``cfg``, as rsl-rl does with ``obs_groups``, so the run's logged config shows it.
        """
        if cfg["algorithm"].get("teacher_cfg") is None:
            cfg["algorithm"]["teacher_cfg"] = copy.deepcopy(cfg["actor"])
        return PPO.construct_algorithm(obs, env, cfg, device)  # type: ignore[return-value]

    def _autocast(self):
        return torch.amp.autocast(  # type: ignore
            device_type=torch.device(self.device).type, enabled=self.use_mixed_precision, dtype=torch.bfloat16
        )

    def _teacher_mean(self, obs: TensorDict) -> torch.Tensor:
        """mu_t of the frozen teacher for ``obs`` (no graph), checked to have ``bc_action_dims`` columns."""
        with torch.no_grad(), self._autocast():
            teacher_mean = self.teacher(obs)
        if teacher_mean.shape[-1] != self.bc_action_dims:
            raise ValueError(
                f"the teacher outputs {teacher_mean.shape[-1]} actions, bc_action_dims is {self.bc_action_dims}"
            )
        return teacher_mean

    def _store_teacher_means(self) -> None:
        """Fused path: mu_t of every stored sample, one teacher pass, as the temporary ``TEACHER_MEAN_KEY`` group."""
        observations = self.storage.observations
        teacher_mean = self._teacher_mean(observations.flatten(0, 1))
        observations[TEACHER_MEAN_KEY] = teacher_mean.reshape(*observations.batch_size, -1)

    def _arm_fused_bc(self, batch: RolloutStorage.Batch) -> None:
        """Fused path: take the batch's teacher means (and w) out of its observations for the next actor forward."""
        obs = batch.observations
        teacher_mean = obs[TEACHER_MEAN_KEY]
        del obs[TEACHER_MEAN_KEY]  # the batch's own TensorDict: rsl-rl's models and symmetry never see it
        weight = obs[BC_WEIGHT_GROUP][:, 0] if self.bc_mode == "gated" else None
        self._pending_bc = (teacher_mean, weight)
        self._bc_grads = [None] * len(self._student_params)  # armed: the parameter hooks scale by lambda_ppo
        self._log_gates(obs)

    def _inject_bc_gradient(self, module: nn.Module, inputs, mlp_output: torch.Tensor) -> None:
        """Forward hook on the actor's MLP: on rsl-rl's first actor forward of the minibatch, hook mu_s's gradient.

        The first rows of the forward are the minibatch's own samples (a symmetry augmentation appends its mirrored
        ones after them); the BC term reads those rows only, like the separate path.
        """
        if self._pending_bc is None or not mlp_output.requires_grad:
            return
        (teacher_mean, weight), self._pending_bc = self._pending_bc, None
        rows, k = teacher_mean.shape[0], self.bc_action_dims
        with torch.no_grad():
            diff = mlp_output[:rows, :k].float() - teacher_mean.float()
            bc = diff.square().sum(dim=-1)  # eq. 1, shape (batch,)
            w = torch.ones_like(bc) if weight is None else weight.float()
            bc_grad = torch.zeros_like(mlp_output)
            scale = 2.0 * self.lambda_bc / (self.lambda_ppo * rows)
            bc_grad[:rows, :k] = (scale * w[:, None] * diff).to(mlp_output.dtype)
        mlp_output.register_hook(lambda grad: grad + bc_grad)
        self._add_bc_stats({"bc": bc.mean(), "bc_weighted": (w * bc).mean(), "bc_weight_mean": w.mean()})

    def _log_gates(self, obs: TensorDict) -> None:
        if BC_WEIGHT_GROUP in obs.keys() and obs[BC_WEIGHT_GROUP].shape[-1] >= 3:
            self._add_bc_stats(
                {"gate_up_mean": obs[BC_WEIGHT_GROUP][:, 1].mean(), "gate_down_mean": obs[BC_WEIGHT_GROUP][:, 2].mean()}
            )

    def _add_bc_stats(self, stats: dict[str, torch.Tensor]) -> None:
        for key, value in stats.items():
            self._bc_sums[key] = self._bc_sums.get(key, 0.0) + value.detach()
        if "bc" in stats:
            self._bc_updates += 1

    def _arm_bc_gradients(self, batch: RolloutStorage.Batch) -> None:
        """Eqs. 1, 6, 7 on one minibatch: arm the parameter hooks with the gradient of lambda_bc * mean(w * L_bc)."""
        self._bc_grads = None  # disarmed: the hooks pass our own backward through unchanged
        obs = batch.observations
        with self._autocast():
            student_mean = self.actor(obs)[:, : self.bc_action_dims]  # the deterministic output is the mean action
        teacher_mean = self._teacher_mean(obs)
        bc = bc_loss_per_sample(student_mean, teacher_mean)  # eq. 1, shape (batch,)
        # w of eq. 6 as the env wrote it at this sample's step; uniform PPO-BC differs only here
        weight = obs[BC_WEIGHT_GROUP][:, 0] if self.bc_mode == "gated" else torch.ones_like(bc)
        bc_weighted = (weight * bc).mean()
        grads: list[torch.Tensor | None] = [None] * len(self._student_params)
        if self.lambda_bc > 0:
            actor_grads = torch.autograd.grad(self.lambda_bc * bc_weighted, self._actor_params, allow_unused=True)
            grads[: len(actor_grads)] = actor_grads
        self._bc_grads = grads

        self._add_bc_stats({"bc": bc.mean(), "bc_weighted": bc_weighted, "bc_weight_mean": weight.mean()})
        self._log_gates(obs)

    def _total_gradient(self, index: int, grad: torch.Tensor) -> torch.Tensor | None:
        """Parameter hook: rsl-rl's dL_ppo for student parameter ``index`` -> dL_total (eq. 7)."""
        if self._bc_grads is None:
            return None
        bc_grad, self._bc_grads[index] = self._bc_grads[index], None  # added once per minibatch
        total = self.lambda_ppo * grad
        return total if bc_grad is None else total + bc_grad
