"""StairsEnv: rsl-rl-lib 5.5.1's ``VecEnv`` over a Newton scene. Orchestration only; all math is in kernels/.

One control step (all on the env's device, no host synchronisation; captured as one graph when
``cfg.sim.use_graph``, so a step is one ``wp.capture_launch`` plus the torch views' bookkeeping):

    actions -> joint targets (legs: default + scale * a, wheels: scale * a)          kernels/joints
    physics substeps + contact sensors                                               scene
    joint state in action order, terrain height, contact features, gates             kernels/*
    rewards (named weighted terms), metrics, falls, NaN check, dones, bookkeeping    kernels/rewards, metrics, resets
    snapshot finished episodes, curricula (terrain level, command range)             kernels/episode, curriculum
    reset finished worlds: stair boxes of the new level, joint state, commands       kernels/stairs_layout, resets
    heading-hold yaw-rate command, lane keeping (``commands.heading_stiffness > 0``) kernels/commands
    observation groups (policy, critic, contact, teacher, bc_weight)                 kernels/observations

The torch tensors returned (observations, rewards, dones, time-outs) are ``wp.to_torch`` views of the
Warp buffers, so nothing is copied; they are overwritten by the next step.

Observation groups (dimensions follow from the config):

- ``policy``: base linear velocity (optional), angular velocity, projected gravity, commands (a world-frame
  command rotated into the heading frame with ``commands.frame="world"``, the default), leg joint
  positions relative to default, joint velocities (legs only for the teacher task), last actions, and
  the height scan when ``obs.height_scan_px > 0``. Joints are in action order (legs first).
- ``critic``: privileged: true base linear velocity and a height scan of ``obs.critic_scan_px``.
- ``contact``: privileged: wheel/foot contact forces in robot weights and the friction coefficient.
  The runner's critic reads ``policy`` + ``critic`` + ``contact``.
- ``teacher`` (wheeled student task only): exactly the teacher task's ``policy`` layout, built from the
  same function, with the student's leg actions as the teacher's last actions and the command in the frame
  the teacher trained with (``cfg.teacher_command_frame``).
- ``bc_weight`` (wheeled biped): ``[w, gate_up, gate_down]`` per world from the wheel contact forces.
"""

from __future__ import annotations

import dataclasses
import fnmatch

import numpy as np
from rsl_rl.env import VecEnv

from newton_stairs.config import EnvCfg, check
from newton_stairs.terrain import StairTerrain

WHEELS = ("left_wheel", "right_wheel")

LOG_EPISODE_KEYS = ("success", "climbed")


def policy_terms(
    cfg: EnvCfg, leg_count: int, joint_count: int, action_count: int, ray_count: int, scan_offset: float = 0.0
) -> list:
    """The ``policy`` group's terms for a task; the teacher group of the student task reuses it. scan_offset: [m]
    subtracted from the height scan's readings (``obs.height_scan_offset`` resolved: ``StairsEnv.scan_offset``)."""
    from newton_stairs.kernels.observations import ObsTerm

    noise = dict(cfg.obs.noise_scales) if cfg.obs.noise else {}
    joint_vel_count = leg_count if cfg.hold_wheels else joint_count
    terms = []
    if cfg.obs.base_lin_vel_in_policy:
        terms.append(ObsTerm("base_lin_vel_b", 3, 2.0, noise.get("base_lin_vel_b", 0.0)))
    terms += [
        ObsTerm("base_ang_vel_b", 3, 0.25, noise.get("base_ang_vel_b", 0.0)),
        ObsTerm("projected_gravity_b", 3, 1.0, noise.get("projected_gravity_b", 0.0)),
        ObsTerm("commands_b" if cfg.commands.frame == "world" else "commands", 3, 1.0),
        ObsTerm("joint_pos_rel", leg_count, 1.0, noise.get("joint_pos_rel", 0.0)),
        ObsTerm("joint_vel", joint_vel_count, 0.05, noise.get("joint_vel", 0.0)),
        ObsTerm("last_actions", action_count, 1.0),
    ]
    if ray_count:
        terms.append(ObsTerm("height_scan", ray_count, 5.0, noise.get("height_scan", 0.0), 5.0, scan_offset))
    return terms


class StairsEnv(VecEnv):
    """Stair-locomotion tasks as an rsl-rl ``VecEnv``."""

    def __init__(self, cfg: EnvCfg, device: str | None = None):
        import torch
        import warp as wp
        from tensordict import TensorDict

        from newton_stairs.kernels.height_scan import HeightGrid, make_scan_pattern
        from newton_stairs.kernels.observations import ObsLayout, ObsTerm
        from newton_stairs.kernels.rewards import CONTACT_GUIDED_TERMS, prior_knowledge_term_names
        from newton_stairs.scene import Scene

        r = cfg.rewards
        preset_terms = (
            CONTACT_GUIDED_TERMS if r.preset == "contact_guided" else prior_knowledge_term_names(r.torque_term)
        )
        weights = dict(r.weights)
        unknown = sorted(set(weights) - set(preset_terms))
        check(
            not unknown,
            "rewards.weights",
            f"has unknown term(s) {', '.join(unknown)} for preset {r.preset} (terms: {', '.join(preset_terms)})",
        )
        self.cfg = cfg
        self.wp_device = wp.get_device(device)
        self.device = "cuda:" + str(self.wp_device.ordinal) if self.wp_device.is_cuda else "cpu"
        n = self.num_envs = cfg.num_envs
        self.max_episode_length = cfg.max_episode_length
        self.dt = cfg.sim.control_dt
        self.terrain = StairTerrain(cfg.terrain)
        self.scene = Scene(
            cfg.robot,
            self.terrain.template,
            n,
            str(self.wp_device),
            cfg.sim,
            held_joints=WHEELS if cfg.hold_wheels else (),
            forbidden_contacts=cfg.terminations.forbidden_contacts,
        )
        robot = self.robot = self.scene.robot
        model = self.scene.model
        self.coords = model.joint_coord_count // n
        self.dofs = model.joint_dof_count // n
        self.bodies = model.body_count // n
        self.robot_weight = robot.total_mass * 9.81
        d = str(self.wp_device)

        # --- action and joint maps --------------------------------------------------------------
        joints = robot.action_joints  # action order, legs first
        self.leg_count = sum(name not in WHEELS for name in joints)
        self.joint_count = len(joints)
        action_joints = joints[: self.leg_count] if cfg.hold_wheels else joints
        self.num_actions = len(action_joints)
        coord_of = [robot.coord_offset + robot.dof_joints.index(j) for j in joints]
        dof_of = [robot.dof_offset + robot.dof_joints.index(j) for j in joints]
        velocity = [j in WHEELS for j in joints]

        def i32(values):
            return wp.array(np.asarray(values, dtype=np.int32), dtype=wp.int32, device=d)

        def f32(values):
            return wp.array(np.asarray(values, dtype=np.float32), dtype=wp.float32, device=d)

        a = self.num_actions
        self.joint_coord, self.joint_dof = i32(coord_of), i32(dof_of)
        self.action_coord, self.action_dof = i32(coord_of[:a]), i32(dof_of[:a])
        self.action_default = f32(robot.default_joint_pos[:a])
        self.action_scale = f32([cfg.wheel_action_scale if v else cfg.leg_action_scale for v in velocity[:a]])
        self.action_velocity = i32(velocity[:a])

        # --- per-world buffers ------------------------------------------------------------------
        def zeros(shape, dtype=wp.float32):
            return wp.zeros(shape, dtype=dtype, device=d)

        self.actions = zeros((n, a))
        self.applied = zeros((n, a))
        self.joint_pos, self.joint_vel, self.joint_torque = (zeros((n, self.joint_count)) for _ in range(3))
        self.last_joint_vel = zeros((n, self.joint_count))
        self.last_actions = zeros((n, a))
        default_rows = np.tile(np.asarray(robot.default_joint_pos, np.float32), (n, 1))
        self.joint_default = wp.array(default_rows, dtype=wp.float32, device=d)
        lower = model.joint_limit_lower.numpy()[dof_of].astype(np.float32)
        upper = model.joint_limit_upper.numpy()[dof_of].astype(np.float32)
        mid, half = (upper + lower) / 2, (upper - lower) / 2
        soft = 0.9  # legged_gym's soft_dof_pos_limit: penalise the outer 10 % of each range
        self.soft_lower = wp.array(np.tile(mid - soft * half, (n, 1)), dtype=wp.float32, device=d)
        self.soft_upper = wp.array(np.tile(mid + soft * half, (n, 1)), dtype=wp.float32, device=d)
        self.commands = zeros((n, 3))
        self.command_range = f32(cfg.commands.lin_vel_x_range)
        self.command_accumulator = zeros(2)
        self.seed = i32([cfg.seed])
        self.episode_length = zeros(n, wp.int32)
        self.time_outs, self.terminated = zeros(n), zeros(n)  # 0/1 float, as rsl-rl multiplies with them
        self.reset_mask = zeros(n, wp.int32)
        self.solver_reset_mask = zeros(n + 1, wp.bool)  # reset_mask as SolverMuJoCo.reset's world mask
        self.nan_resets, self.diverged_resets = zeros(1, wp.int32), zeros(1, wp.int32)
        self.fallen, self.nonfinite = zeros(n, wp.int32), zeros(n, wp.int32)
        self.climbed, self.fell_after_climb, self.success = (zeros(n, wp.int32) for _ in range(3))
        self.x_start, self.energy_signed, self.energy_positive = zeros(n), zeros(n), zeros(n)
        self.distance, self.command_distance = zeros(n), zeros(n)
        self.terrain_z = zeros(n)
        self.feet_air_time = zeros((n, 2))
        self.contact_norm = zeros((n, 2))

        # --- terrain: levels, stair boxes of each world, shared height grid ----------------------
        rng = np.random.default_rng(cfg.seed)
        tables = self.terrain.tables
        self.level = i32(rng.integers(0, cfg.terrain.init_level_max + 1, n))
        self.num_counts = len(self.terrain.step_counts)
        # the table row of each world: its level, and with several riser counts the count drawn at its reset
        self.lane = self.level if self.num_counts == 1 else zeros(n, wp.int32)
        self.grid_offset = zeros(n, wp.vec3)
        self.last_riser_x = zeros(n)
        self.level_box_pose = wp.array(tables.box_pose, dtype=wp.transform, device=d)
        self.level_box_scale = wp.array(tables.box_scale, dtype=wp.vec3, device=d)
        self.level_grid_offset = wp.array(tables.grid_offset, dtype=wp.vec3, device=d)
        self.level_last_riser_x = f32(tables.last_riser_x)
        self.level_landing_z = f32(tables.landing_z)
        self.box_shape = i32(self._stair_box_shapes())
        self.contact_bodies = i32(self._contact_bodies())
        self.grid = HeightGrid(wp.array(self.terrain.heights, dtype=wp.float32, device=d), self.terrain.grid_origin,
                               cfg.terrain.cell_size)  # fmt: skip
        self.num_levels = self.terrain.num_levels

        # --- domain randomization (drawn once per world) -----------------------------------------
        self.friction = f32(self._randomize_model(rng))

        # --- state views (zero-copy) --------------------------------------------------------------
        state = self.scene.state_0
        self.q2d = state.joint_q.reshape((n, self.coords))
        self.qd2d = state.joint_qd.reshape((n, self.dofs))
        self.body_q2d = state.body_q.reshape((n, self.bodies))
        self.base_pose = self.body_q2d[:, 0]
        self.base_vel = state.body_qd.reshape((n, self.bodies))[:, 0]
        # the free joint's (linear, angular) velocity as spatial vectors: pushes write it in place
        self.base_joint_vel = wp.array(
            ptr=state.joint_qd.ptr, dtype=wp.spatial_vector, shape=(n,), strides=(self.dofs * 4,), device=d
        )
        self.target_q2d = self.scene.control.joint_target_q.reshape((n, self.coords))
        self.target_qd2d = self.scene.control.joint_target_qd.reshape((n, self.dofs))
        self.torque2d = self.scene.joint_torque
        self.spawn_q = wp.array(model.joint_q.numpy()[: self.coords], dtype=wp.float32, device=d)

        # --- rewards -------------------------------------------------------------------------------
        self.reward_terms = preset_terms
        self.reward_weights = f32([weights.get(t, 0.0) * self.dt for t in preset_terms])
        self.reward_values = zeros((n, len(preset_terms)))
        self.reward = zeros(n)
        self.episode_sums = zeros((n, len(preset_terms)))
        self.last_sums = zeros((n, len(preset_terms)))
        self.last_success, self.last_climbed, self.completed = zeros(n), zeros(n), zeros(n)
        self.base_height_target = (
            r.base_height_target if r.base_height_target is not None else robot.standing_base_height
        )

        # --- observation groups -------------------------------------------------------------------
        o = cfg.obs
        policy_pattern = (
            make_scan_pattern(o.height_scan_px, o.height_scan_py) if o.height_scan_px > 0 else np.zeros((0, 2))
        )
        critic_pattern = make_scan_pattern(o.critic_scan_px, o.height_scan_py)
        self.policy_pattern = wp.array(policy_pattern.astype(np.float32), dtype=wp.vec2, device=d)
        self.critic_pattern = wp.array(critic_pattern.astype(np.float32), dtype=wp.vec2, device=d)
        self.policy_scan = zeros((n, len(policy_pattern)))
        self.critic_scan = zeros((n, len(critic_pattern)))
        self.scan_offset = float(robot.standing_base_height if o.height_scan_offset is None else o.height_scan_offset)
        """[m] subtracted from every height-scan reading (``obs.height_scan_offset`` resolved)."""
        scan = ObsTerm("height_scan", len(critic_pattern), 5.0, 0.0, 5.0, self.scan_offset)
        self.layouts = {
            "policy": ObsLayout(
                policy_terms(cfg, self.leg_count, self.joint_count, a, len(policy_pattern), self.scan_offset)
            ),
            "critic": ObsLayout([ObsTerm("base_lin_vel_b", 3, 2.0), scan]),
        }
        self.has_teacher = robot.kind == "wheeled_biped" and not cfg.hold_wheels
        if self.has_teacher:
            # the teacher reads the command in the frame it trained with (a base-frame teacher under a
            # world-frame student sees the same numbers only while the robot faces the stairs)
            frame = cfg.teacher_command_frame or cfg.commands.frame
            teacher_cfg = dataclasses.replace(
                cfg,
                hold_wheels=True,
                task="wheeled-stairs-teacher",
                commands=dataclasses.replace(cfg.commands, frame=frame),
            )
            self.layouts["teacher"] = ObsLayout(
                policy_terms(teacher_cfg, self.leg_count, self.joint_count, self.leg_count, len(policy_pattern))
            )
        # Two sets of observation buffers, written alternately: rsl-rl keeps a reference to the
        # observations it acted on and copies them into its storage only after the next env.step.
        sizes = {name: layout.obs_dim for name, layout in self.layouts.items()} | {"contact": 7}
        if robot.kind == "wheeled_biped":
            sizes["bc_weight"] = 3
        self.obs_sets = [{name: zeros((n, size)) for name, size in sizes.items()} for _ in range(2)]
        self.parity = 0
        self._obs_step = 0

        # --- torch views ---------------------------------------------------------------------------
        self.torch_actions = wp.to_torch(self.actions)
        self.obs_dicts = [
            TensorDict({name: wp.to_torch(buf) for name, buf in bufs.items()}, batch_size=[n], device=self.device)
            for bufs in self.obs_sets
        ]
        self.rewards_t = wp.to_torch(self.reward)
        self.dones_t = wp.to_torch(self.reset_mask)
        self.time_outs_t = wp.to_torch(self.time_outs)
        self._episode_length_t = wp.to_torch(self.episode_length)
        views = (
            "completed", "last_sums", "last_success", "last_climbed", "level", "lane", "nan_resets",
            "diverged_resets", "command_range", "terminated",
        )  # fmt: skip
        self._log_views = {name: wp.to_torch(getattr(self, name)) for name in views}
        self._log_views["riser_heights"] = torch.as_tensor(self.terrain.riser_heights, device=self.device)
        self._log_views["lane_num_steps"] = torch.as_tensor(self.terrain.lane_num_steps, device=self.device)
        self._log_views["solver_overflows"] = wp.to_torch(self.scene.solver_overflows)
        self._bc_views = [wp.to_torch(bufs["bc_weight"]) for bufs in self.obs_sets if "bc_weight" in bufs]

        # --- first reset of every world, then capture the step -------------------------------------
        self.reset_mask.fill_(1)
        self._reset_and_observe()
        self.graphs = None
        if cfg.sim.use_graph and not o.noise:
            self._step_device()  # eager first: compiles every kernel and builds lazy tables before capture
            self.graphs = []
            for parity in (0, 1):  # one graph per observation buffer set
                self.parity = parity
                with wp.ScopedCapture(device=self.wp_device) as capture:
                    self._step_device()
                self.graphs.append(capture.graph)
            # start training from a clean reset of every world
            self.reset_mask.fill_(1)
            self._reset_and_observe()
            self.scene.solver_overflows.zero_()  # the capture's steps are not the run's

    # =============================================================================================
    # rsl-rl VecEnv interface
    # =============================================================================================
    @property
    def episode_length_buf(self):
        """Control steps since each world's reset (torch view of the device counter)."""
        return self._episode_length_t

    @episode_length_buf.setter
    def episode_length_buf(self, value) -> None:
        # rsl-rl's runner may assign a new tensor (random initial episode lengths); keep the shared buffer.
        self._episode_length_t.copy_(value.to(self._episode_length_t.dtype))

    @property
    def obs(self):
        """The latest observation groups (a TensorDict of views of the Warp buffers)."""
        return self.obs_dicts[self.parity]

    @property
    def out(self) -> dict:
        """The Warp observation buffers the current step writes."""
        return self.obs_sets[self.parity]

    def get_observations(self):
        return self.obs

    def reset(self, levels=None, seed: int | None = None):
        """Resets every world (optionally onto the given terrain levels, with the random stream restarted at
        ``seed``) and returns the observations. Training never needs it: worlds reset themselves when done."""
        if levels is not None:
            self.level.assign(np.asarray(levels, dtype=np.int32))
        if seed is not None:
            self.seed.assign(np.array([seed], dtype=np.int32))
        self.reset_mask.fill_(1)
        self._reset_and_observe()
        return self.obs

    def curriculum_state(self) -> dict:
        """What a resumed run needs to go on where this one stopped, as plain lists and numbers (the runner
        keeps it in each checkpoint's ``infos``): every world's terrain level, the command range, and how many
        times the device random stream has advanced since the seed."""
        return {
            "terrain_levels": self.level.numpy().tolist(),
            "command_range": [float(v) for v in self.command_range.numpy()],
            "random_draws": int(self.seed.numpy()[0]) - int(self.cfg.seed),
        }

    def restore_curricula(self, state: dict) -> str:
        """Continues the curricula of ``state`` (:meth:`curriculum_state` of the run being resumed) and resets
        every world onto them; returns a one-line account. Only the curricula this env's config turns on are
        restored. A saved run with another world count gives each world a level drawn from the saved ones
        (with ``terrain.num_steps_per_world``, from the saved worlds of its own riser count, the same index mod
        the number of counts); levels past this terrain's top are clamped to it; the command range is kept
        inside the config's initial range and its curriculum limit."""
        cfg, parts = self.cfg, []
        levels = None
        saved_levels = np.asarray(state.get("terrain_levels", []), dtype=np.int64)
        if cfg.terrain.curriculum and saved_levels.size:
            levels, note = saved_levels, ""
            if saved_levels.size != self.num_envs:
                rng, k = np.random.default_rng(cfg.seed), self.num_counts
                note = f", drawn from the saved run's {saved_levels.size} worlds"
                if cfg.terrain.num_steps_per_world and saved_levels.size >= k:
                    levels = np.empty(self.num_envs, np.int64)  # world w keeps count w mod k: its group's levels
                    for group in range(k):
                        pool = saved_levels[group::k]
                        levels[group::k] = pool[rng.integers(0, pool.size, levels[group::k].size)]
                    note += " per riser count"
                else:
                    levels = saved_levels[rng.integers(0, saved_levels.size, self.num_envs)]
            levels = np.clip(levels, 0, self.num_levels - 1).astype(np.int32)
            parts.append(f"terrain level mean {levels.mean():.2f} (top {self.num_levels - 1}){note}")
        c = cfg.commands
        if c.curriculum and "command_range" in state:
            lo, hi = state["command_range"]
            lo = min(max(lo, min(c.lin_vel_x_limit[0], c.lin_vel_x_range[0])), c.lin_vel_x_range[0])
            hi = max(min(hi, max(c.lin_vel_x_limit[1], c.lin_vel_x_range[1])), c.lin_vel_x_range[1])
            self.command_range.assign(np.array([lo, hi], dtype=np.float32))
            parts.append(f"command range [{lo:.2f}, {hi:.2f}] m/s")
        draws = int(state.get("random_draws", 0))
        seed = (int(cfg.seed) + draws) % (2**31)  # advance_seed wraps to 0 past int32 max
        self.reset(levels=levels, seed=seed)
        parts.append(f"random stream advanced {draws} times")
        return ", ".join(parts)

    def step(self, actions):
        import warp as wp

        self.torch_actions.copy_(actions)
        self.parity ^= 1  # the observations handed out last time stay intact
        if self.graphs is not None:
            wp.capture_launch(self.graphs[self.parity])
        else:
            self._step_device()
        return self.obs, self.rewards_t, self.dones_t, {"time_outs": self.time_outs_t, "log": self._log()}

    # =============================================================================================
    # one control step on the device
    # =============================================================================================
    def _step_device(self) -> None:
        from newton_stairs.kernels import contact_gate, episode, height_scan, joints, metrics, resets, rewards

        cfg = self.cfg
        joints.apply_actions(
            self.actions, self.action_coord, self.action_dof, self.action_default, self.action_scale,
            self.action_velocity, self.target_q2d, self.target_qd2d, self.applied, clip=cfg.action_clip,
        )  # fmt: skip
        if cfg.domain_rand.push_interval_s > 0:
            resets.apply_pushes(
                self.episode_length, self.seed, self.base_joint_vel,
                interval=max(1, round(cfg.domain_rand.push_interval_s / self.dt)),
                max_velocity=cfg.domain_rand.push_velocity,
            )  # fmt: skip
        self.scene._simulate()
        self._gather()
        height_scan.compute_terrain_height(self.base_pose, self.grid_offset, self.grid, self.terrain_z)
        episode.compute_contact_features(
            self.scene.contact_forces,
            self.friction,
            self.contact_norm,
            self.out["contact"],
            robot_weight=self.robot_weight,
        )
        if "bc_weight" in self.out:
            g, w, bc = cfg.gates, self.robot_weight, self.out["bc_weight"]
            contact_gate.compute_contact_gates(
                self.scene.contact_forces, bc[:, 1], bc[:, 2], bc[:, 0],
                tau_low_up=g.tau_up[0] * w, tau_high_up=g.tau_up[1] * w,
                tau_low_down=g.tau_down[0] * w, tau_high_down=g.tau_down[1] * w,
            )  # fmt: skip
        self._rewards()
        t = cfg.terminations
        min_height = t.min_height_fraction * self.robot.standing_base_height
        metrics.accumulate_joint_energy(
            self.joint_torque, self.joint_vel, self.energy_signed, self.energy_positive, dt=self.dt
        )
        metrics.update_stair_progress(
            self.base_pose, self.terrain_z, self.last_riser_x, self.body_q2d, self.contact_bodies, self.grid_offset,
            self.grid, self.lane, self.level_landing_z, self.climbed, self.fell_after_climb, self.success,
            max_tilt=t.max_tilt, min_base_height=min_height,
        )  # fmt: skip
        metrics.compute_fall(
            self.base_pose, self.terrain_z, self.fallen, max_tilt=t.max_tilt, min_base_height=min_height,
            forbidden_forces=self.scene.forbidden_forces,
        )  # fmt: skip
        metrics.detect_nonfinite(
            self.base_pose, self.base_vel, self.q2d, self.qd2d, self.nonfinite,
            max_joint_speed=t.max_joint_speed, max_base_speed=t.max_base_speed,
        )  # fmt: skip
        resets.compute_dones(
            self.episode_length, self.fallen, self.nonfinite, self.time_outs, self.terminated, self.reset_mask,
            self.nan_resets, self.diverged_resets, max_episode_length=self.max_episode_length,
        )  # fmt: skip
        rewards.update_reward_state(
            dt=self.dt, foot_force=self.contact_norm, feet_air_time=self.feet_air_time,
            actions=self.applied, last_actions=self.last_actions,
            joint_qd=self.joint_vel, last_joint_qd=self.last_joint_vel,
            terms=self.reward_values, weights=self.reward_weights, episode_sums=self.episode_sums,
            unsound=self.nonfinite,  # a NaN or diverged world's step stays out of its episode sums
        )  # fmt: skip
        rewards.finish_rewards(
            self.reward, self.terminated, unsound=self.nonfinite,
            termination_penalty=cfg.rewards.termination_penalty, only_positive=cfg.rewards.only_positive,
        )  # fmt: skip
        episode.snapshot_episodes(
            self.reset_mask, self.episode_sums, self.success, self.climbed,
            self.last_sums, self.last_success, self.last_climbed, self.completed,
        )  # fmt: skip
        self._curricula()
        self._reset_and_observe()

    def _gather(self) -> None:
        from newton_stairs.kernels import joints

        joints.gather_joint_state(
            self.q2d, self.qd2d, self.torque2d, self.joint_coord, self.joint_dof,
            self.joint_pos, self.joint_vel, self.joint_torque,
        )  # fmt: skip

    def _rewards(self) -> None:
        from newton_stairs.kernels import rewards

        r = self.cfg.rewards
        if r.preset == "contact_guided":
            rewards.compute_contact_guided_rewards(
                base_pose=self.base_pose, base_vel=self.base_vel, commands=self.commands, terrain_z=self.terrain_z,
                weights=self.reward_weights, terms=self.reward_values, total=self.reward,
                base_height_target=self.base_height_target, sigma=r.sigma, command_frame=self.cfg.commands.frame,
            )  # fmt: skip
        else:
            rewards.compute_prior_knowledge_rewards(
                base_pose=self.base_pose, base_vel=self.base_vel, commands=self.commands,
                joint_torque=self.joint_torque, joint_q=self.joint_pos, joint_qd=self.joint_vel,
                last_joint_qd=self.last_joint_vel, soft_lower=self.soft_lower, soft_upper=self.soft_upper,
                foot_force=self.contact_norm, feet_air_time=self.feet_air_time, actions=self.applied,
                last_actions=self.last_actions, weights=self.reward_weights, terms=self.reward_values,
                total=self.reward, dt=self.dt, sigma=r.sigma, air_time_target=r.air_time_target,
                torque_term=r.torque_term, no_fly=r.no_fly, command_frame=self.cfg.commands.frame,
            )  # fmt: skip

    def _curricula(self) -> None:
        from newton_stairs.kernels import curriculum, episode

        cfg = self.cfg
        if cfg.terrain.curriculum:
            episode.compute_progress(
                self.base_pose, self.x_start, self.commands, self.episode_length, self.distance,
                self.command_distance, dt=self.dt,
            )  # fmt: skip
            curriculum.update_terrain_levels(
                self.reset_mask, self.distance, self.command_distance, self.climbed, self.level, self.seed,
                num_levels=self.num_levels,
            )  # fmt: skip
        c = cfg.commands
        if c.curriculum:
            column = self.reward_terms.index("track_lin_vel_xy_exp")
            weight = dict(cfg.rewards.weights)["track_lin_vel_xy_exp"] * self.dt
            curriculum.update_command_range(
                self.reset_mask, self.episode_sums[:, column], self.command_range, self.command_accumulator,
                max_episode_length=self.max_episode_length, threshold=c.curriculum_threshold,
                max_reward=weight, step=c.curriculum_step, limit=c.lin_vel_x_limit,
            )  # fmt: skip

    def _reset_and_observe(self) -> None:
        """Resets the worlds in ``reset_mask`` (new stair level, state, command), then fills the observations."""
        import newton

        from newton_stairs.kernels import commands, metrics, resets, rewards, stairs_layout

        cfg = self.cfg
        model = self.scene.model
        if self.num_counts > 1:
            stairs_layout.choose_stair_lanes(
                self.level, self.seed, self.lane, num_levels=self.num_levels, num_counts=self.num_counts,
                per_world=cfg.terrain.num_steps_per_world, mask=self.reset_mask,
            )  # fmt: skip
        stairs_layout.apply_stair_levels(
            self.lane, self.level_box_pose, self.level_box_scale, self.box_shape, self.level_grid_offset,
            self.level_last_riser_x, model.shape_transform, model.shape_scale, self.grid_offset, self.last_riser_x,
            mask=self.reset_mask,
        )  # fmt: skip
        self.scene.solver.notify_model_changed(newton.ModelFlags.SHAPE_PROPERTIES)
        resets.reset_worlds(
            self.reset_mask, self.seed, self.spawn_q, self.q2d, self.qd2d, self.commands, self.command_range,
            self.episode_length, spawn_xy_noise=cfg.spawn_xy_noise, spawn_yaw_noise=cfg.spawn_yaw_noise,
            joint_pos_noise=cfg.joint_pos_noise, lin_vel_y_range=cfg.commands.lin_vel_y_range,
            yaw_rate_range=cfg.commands.yaw_rate_range,
        )  # fmt: skip
        state = self.scene.state_0
        newton.eval_fk(model, state.joint_q, state.joint_qd, state)
        # the reset worlds' MuJoCo warm start (and actuator buffers) go too: the iteration-limited solve would
        # start their next steps from the accelerations of the episode that ended (flags=0: the joint state
        # just written stays)
        resets.solver_world_mask(self.reset_mask, self.solver_reset_mask)
        self.scene.solver.reset(state, world_mask=self.solver_reset_mask, flags=0)
        c = cfg.commands
        if c.heading_stiffness > 0:  # every world, reset or not: the heading error of the pose just observed
            commands.compute_heading_commands(
                self.base_pose,
                self.commands,
                stiffness=c.heading_stiffness,
                max_yaw_rate=c.heading_max_yaw_rate,
                lane_lookahead=c.lane_lookahead,
            )
        rewards.reset_reward_state(
            mask=self.reset_mask, feet_air_time=self.feet_air_time, last_actions=self.last_actions,
            last_joint_qd=self.last_joint_vel, episode_sums=self.episode_sums,
        )  # fmt: skip
        metrics.reset_episode_metrics(
            self.base_pose, self.reset_mask, self.x_start, self.energy_signed, self.energy_positive,
            self.climbed, self.fell_after_climb, self.success,
        )  # fmt: skip
        resets.advance_seed(self.seed)
        self._observe()

    def _observe(self) -> None:
        from newton_stairs.kernels import height_scan, observations

        self._gather()
        height_scan.compute_height_scan(
            self.base_pose, self.grid_offset, self.policy_pattern, self.grid, self.policy_scan
        )
        height_scan.compute_height_scan(
            self.base_pose, self.grid_offset, self.critic_pattern, self.grid, self.critic_scan
        )
        self._obs_step += 1
        common = {"base_pose": self.base_pose, "base_vel": self.base_vel, "commands": self.commands}
        legs = self.leg_count
        for k, (name, layout) in enumerate(self.layouts.items()):
            if name == "critic":
                inputs = {"base_pose": self.base_pose, "base_vel": self.base_vel, "height_scan": self.critic_scan}
            else:
                teacher = name == "teacher" or self.cfg.hold_wheels
                inputs = dict(
                    common,
                    joint_pos=self.joint_pos[:, :legs],
                    joint_default_pos=self.joint_default[:, :legs],
                    joint_vel=self.joint_vel[:, :legs] if teacher else self.joint_vel,
                    # the step's applied action, copied by update_reward_state and zeroed in a reset world
                    last_actions=self.last_actions[:, :legs] if name == "teacher" else self.last_actions,
                    height_scan=self.policy_scan,
                )
            observations.compute_observations(
                layout,
                self.out[name],
                seed=(self.cfg.seed * 7919 + self._obs_step * 31 + k) % (2**31),
                **inputs,
            )

    # =============================================================================================
    # set-up helpers
    # =============================================================================================
    def _contact_bodies(self) -> list[int]:
        """Per-world indices of the bodies whose contacts the scene senses (wheels or feet, left first): the
        stair success test needs all of them over the top landing."""
        from newton_stairs.scene import CONTACT_SHAPES

        pattern = CONTACT_SHAPES[self.robot.kind].split("/")[0]
        found = [i for i, label in enumerate(self.robot.body_labels) if fnmatch.fnmatch(label.split("/")[-1], pattern)]
        check(len(found) == 2, "robot", f"needs two bodies named {pattern} (wheels or feet), found {len(found)}")
        return found

    def _stair_box_shapes(self) -> np.ndarray:
        """(world_count, boxes) global shape index of each world's stair boxes, in the terrain tables' order."""
        model = self.scene.model
        column = {name: b for b, name in enumerate(self.terrain.box_names)}
        world = model.shape_world.numpy()
        index = np.full((self.num_envs, self.terrain.box_count), -1, dtype=np.int32)
        for s, label in enumerate(model.shape_label):
            name = label.rsplit("/", 1)[-1]
            if label.startswith("/Stairs/") and name in column:
                index[world[s], column[name]] = s
        if (index < 0).any():
            missing = sorted({self.terrain.box_names[b] for b in np.nonzero(index < 0)[1]})
            raise RuntimeError(f"a world is missing stair boxes {missing} (/Stairs/<name>)")
        return index

    def _randomize_model(self, rng: np.random.Generator) -> np.ndarray:
        """Friction, added base mass and drive-gain scale per world (DomainRandCfg); returns the friction."""
        import newton

        dr, model, n = self.cfg.domain_rand, self.scene.model, self.num_envs
        friction = rng.uniform(*dr.friction_range, n).astype(np.float32)
        flags = 0
        if dr.friction_range != (1.0, 1.0):
            mu = model.shape_material_mu.numpy()
            world = model.shape_world.numpy()
            mu[world >= 0] = friction[world[world >= 0]]
            model.shape_material_mu.assign(mu)
            flags |= newton.ModelFlags.SHAPE_PROPERTIES
        if dr.added_base_mass != (0.0, 0.0):
            mass = model.body_mass.numpy()
            base = np.arange(n) * self.bodies
            mass[base] += rng.uniform(*dr.added_base_mass, n)
            model.body_mass.assign(mass)
            inv = model.body_inv_mass.numpy()
            inv[base] = 1.0 / mass[base]
            model.body_inv_mass.assign(inv)
            flags |= newton.ModelFlags.BODY_INERTIAL_PROPERTIES
        if dr.motor_gain_scale != (1.0, 1.0):
            scale = np.repeat(rng.uniform(*dr.motor_gain_scale, n), self.dofs).astype(np.float32)
            model.joint_target_ke.assign(model.joint_target_ke.numpy() * scale)
            model.joint_target_kd.assign(model.joint_target_kd.numpy() * scale)
            flags |= newton.ModelFlags.JOINT_DOF_PROPERTIES | newton.ModelFlags.ACTUATOR_PROPERTIES
        if flags:
            self.scene.solver.notify_model_changed(flags)
        return friction

    # =============================================================================================
    # logging (device tensors; rsl-rl averages them at the end of an iteration)
    # =============================================================================================
    def _log(self) -> dict:
        t = self._log_views
        completed = t["completed"]
        count = completed.sum().clamp(min=1.0)
        sums = (t["last_sums"] * completed[:, None]).sum(0) / count
        log = {f"/reward/{name}": sums[k] for k, name in enumerate(self.reward_terms)}
        log["/episode/success"] = (t["last_success"] * completed).sum() / count
        log["/episode/climbed"] = (t["last_climbed"] * completed).sum() / count
        level = t["level"].long()
        log["/terrain/level"] = level.float().mean()
        log["/terrain/riser_height"] = t["riser_heights"][level].mean()
        if self.num_counts > 1:
            log["/terrain/num_steps"] = t["lane_num_steps"][t["lane"].long()].float().mean()
        if self._bc_views:
            gates = self._bc_views[self.parity].mean(0)
            log["/gates/w"], log["/gates/up"], log["/gates/down"] = gates[0], gates[1], gates[2]
        log["/health/nan_resets"] = t["nan_resets"].float().sum()
        log["/health/diverged_resets"] = t["diverged_resets"].float().sum()
        log["/health/solver_overflows"] = t["solver_overflows"].float().sum()
        log["/episode/terminated_per_step"] = t["terminated"].mean()
        log["/commands/lin_vel_x_lo"], log["/commands/lin_vel_x_hi"] = t["command_range"][0], t["command_range"][1]
        return log
