"""Frozen configuration dataclasses. Importing this module loads no Warp, Newton or USD.

Presets are instances built by functions and varied with :func:`dataclasses.replace`; ``__post_init__``
validates and raises ``ValueError`` naming the field, never rewrites a value.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

REPO_ROOT = Path(__file__).resolve().parent.parent
USD_ASSETS = REPO_ROOT / "usd_assets"

RobotKind = Literal["wheeled_biped", "biped"]


class ConfigError(Exception):
    """An invalid configuration value; ``field`` is its dotted path (``sim.physics_dt``).

    Not a ValueError on purpose: tyro turns a ValueError raised while it builds a dataclass into a
    multi-line box, while a ConfigError reaches the CLI, which prints the one-line
    ``error: --sim.physics-dt must be > 0, got 0`` and exits 2.
    """

    def __init__(self, field: str, message: str):
        self.field = field
        self.message = message
        super().__init__(f"{field} {message}")


def tool_main(main, args_type) -> None:
    """The ``__main__`` of a ``tools/`` script: ``main(tyro.cli(args_type))``; a ConfigError becomes the one line
    ``error: --<field>: <message>`` on stderr and exit code 2."""
    import sys

    import tyro

    try:
        main(tyro.cli(args_type))
    except ConfigError as err:
        print(f"error: --{err.field.replace('_', '-')}: {err.message}", file=sys.stderr)
        raise SystemExit(2) from None


def check(condition: bool, field: str, message: str) -> None:
    """Raises :class:`ConfigError` for ``field`` unless ``condition`` holds."""
    if not condition:
        raise ConfigError(field, message)


RISER_HEIGHT_RANGE = (0.02, 0.50)
"""Riser heights [m] the stairs generator, the training terrain and evaluation accept. Below the seeds' 5 cm so a
terrain curriculum can start under a blind robot's foot clearance (``TerrainCfg.riser_range``)."""
STEP_SEARCH_RANGE = (0.05, 0.50)
"""Heights [m] the max-single-step search probes (the prior-knowledge seed's stairs: from 5 cm)."""
TREAD_DEPTH_RANGE = (0.25, 0.50)
"""Tread depths [m] the stairs generator, the training terrain and evaluation accept."""


def check_length(value: float, bounds: tuple[float, float], field: str, *, each: bool = False) -> None:
    """Raises :class:`ConfigError` for ``field`` unless ``bounds[0] <= value <= bounds[1]`` (a length in m)."""
    lo, hi = bounds
    check(lo <= value <= hi, field, f"{'each ' if each else ''}must be in [{lo:.2f}, {hi:.2f}] m, got {value}")


@dataclass(frozen=True)
class RobotCfg:
    """Which robot, from which USD file, and what the loader expects to find in it."""

    kind: RobotKind = "wheeled_biped"
    usd_path: Path | None = None
    """Robot USD; None takes the committed asset of ``kind`` under usd_assets/."""
    spawn_height_margin: float = 0.02
    """Extra height over the standing base height at reset [m], so the robot drops onto the ground."""
    fixed_base: bool = False
    """Weld the base to the world at its authored height (legs in the air), for leg PD checks."""

    @property
    def resolved_usd_path(self) -> Path:
        return self.usd_path if self.usd_path is not None else USD_ASSETS / self.kind / f"{self.kind}.usda"


@dataclass(frozen=True)
class SimCfg:
    """Physics stepping: SolverMuJoCo (mujoco_warp) with MuJoCo's own contacts, see NEWTON_NOTES.md."""

    physics_dt: float = 0.005
    """Physics substep [s] (200 Hz)."""
    control_dt: float = 0.02
    """Policy step [s] (50 Hz); must be a whole multiple of physics_dt."""
    iterations: int = 10
    """MuJoCo constraint solver iterations per substep."""
    ls_iterations: int = 10
    """MuJoCo line-search iterations per solver iteration."""
    enable_multiccd: bool = True
    """Two contact points for a cylinder wheel on a box (steady force); one point rocks the wheel."""
    nconmax: int | None = None
    """MuJoCo contact capacity per world; None lets Newton size it from the model."""
    njmax: int | None = None
    """MuJoCo constraint-row capacity per world; None: ``scene.DEFAULT_NJMAX`` for its robot, else Newton sizes it."""
    use_graph: bool = True
    """Capture the substep loop as a graph (CUDA graph on GPU, Warp CPU graph on CPU)."""

    def __post_init__(self):
        check(self.physics_dt > 0, "sim.physics_dt", f"must be > 0, got {self.physics_dt}")
        check(self.control_dt > 0, "sim.control_dt", f"must be > 0, got {self.control_dt}")
        ratio = self.control_dt / self.physics_dt if self.physics_dt > 0 else 0.0
        check(
            ratio >= 1 and math.isclose(ratio, round(ratio), rel_tol=0, abs_tol=1e-9),
            "sim.control_dt",
            f"must be a whole multiple of sim.physics_dt ({self.physics_dt}), got {self.control_dt}",
        )
        check(self.iterations > 0, "sim.iterations", f"must be > 0, got {self.iterations}")
        check(self.ls_iterations > 0, "sim.ls_iterations", f"must be > 0, got {self.ls_iterations}")

    @property
    def decimation(self) -> int:
        """Physics substeps per control step."""
        return round(self.control_dt / self.physics_dt)


@dataclass(frozen=True)
class TerrainCfg:
    """Stair difficulty levels and the terrain curriculum (one staircase per world, resized at reset)."""

    riser_range: tuple[float, float] = (0.05, 0.20)
    """Riser height [m] of the easiest and the hardest level; levels are linear in between."""
    tread_range: tuple[float, float] = (0.30, 0.50)
    """Tread depth [m]: the easiest level gets the longest tread; snapped to the height-grid cell."""
    num_levels: int = 10
    riser_heights: tuple[float, ...] = ()
    """Explicit riser height per level [m] (evaluation: (0.05, 0.10, 0.15)); overrides riser_range."""
    num_steps: int = 5
    """Risers per staircase; 1 gives the single-step terrain."""
    num_steps_choices: tuple[int, ...] = ()
    """Riser counts a world draws from, uniformly, at each reset (e.g. (1, 2, 5): single steps and staircases
    mixed at every level); overrides num_steps. The curriculum moves the level; the count is drawn anew."""
    num_steps_per_world: bool = False
    """With num_steps_choices: each world keeps one riser count for the whole run (world index mod the number of
    counts, as legged_gym's terrain types keep a column of worlds each), so the curriculum moves each count's
    worlds on their own; False draws the count anew at every reset, under the level of whichever count the
    world drew before."""
    approach_length: float = 1.5
    """Flat ground from the spawn point to the first riser [m] (a multiple of cell_size)."""
    top_length: float = 2.0
    """Top landing depth [m]. Past it the ground drops back to 0, a cliff a robot that keeps walking falls off:
    the presets and the evaluation make it long enough for a whole episode (``landing_for_episode``)."""
    descent: bool = False
    """Steps down after the landing."""
    width: float = 1.5
    """Stair width [m]."""
    wall_height: float = 0.5
    """Side walls along the whole ground, this much above each level's top landing [m], so a robot cannot
    walk around the stairs (the reward pays forward speed either way); 0: open sides."""
    init_level_max: int = 0
    """Initial levels are drawn uniformly from [0, init_level_max]."""
    curriculum: bool = True
    """Move a world up a level when it climbs, down when it covers less than half the commanded distance."""
    cell_size: float = 0.05
    """Height-grid cell [m]; the scan's 0.05 m spacing (prior-knowledge seed)."""

    def __post_init__(self):
        lo, hi = self.riser_range
        rlo, rhi = RISER_HEIGHT_RANGE
        check(
            rlo <= lo <= hi <= rhi,
            "terrain.riser_range",
            f"must satisfy {rlo:.2f} <= lo <= hi <= {rhi:.2f} m, got {self.riser_range}",
        )
        tlo, thi = self.tread_range
        dlo, dhi = TREAD_DEPTH_RANGE
        check(
            dlo <= tlo <= thi <= dhi,
            "terrain.tread_range",
            f"must satisfy {dlo:.2f} <= lo <= hi <= {dhi:.2f} m, got {self.tread_range}",
        )
        check(self.num_levels >= 1, "terrain.num_levels", f"must be >= 1, got {self.num_levels}")
        for h in self.riser_heights:
            check_length(h, RISER_HEIGHT_RANGE, "terrain.riser_heights", each=True)
        check(self.num_steps >= 1, "terrain.num_steps", f"must be >= 1, got {self.num_steps}")
        for count in self.num_steps_choices:
            check(
                isinstance(count, int) and count >= 1,
                "terrain.num_steps_choices",
                f"each must be an int >= 1, got {self.num_steps_choices}",
            )
        check(
            len(set(self.num_steps_choices)) == len(self.num_steps_choices),
            "terrain.num_steps_choices",
            f"must not repeat a count, got {self.num_steps_choices}",
        )
        check(
            not self.num_steps_per_world or len(self.num_steps_choices) > 1,
            "terrain.num_steps_per_world",
            f"needs two or more terrain.num_steps_choices, e.g. (1, 2, 5), got {self.num_steps_choices}",
        )
        check(
            0 <= self.init_level_max < self.level_count,
            "terrain.init_level_max",
            f"must be in [0, {self.level_count - 1}], got {self.init_level_max}",
        )
        check(self.cell_size > 0, "terrain.cell_size", f"must be > 0, got {self.cell_size}")
        check(self.top_length > 0, "terrain.top_length", f"must be > 0 m, got {self.top_length}")
        check(self.wall_height >= 0, "terrain.wall_height", f"must be >= 0 (0: no walls), got {self.wall_height}")
        steps = self.approach_length / self.cell_size
        check(
            math.isclose(steps, round(steps), abs_tol=1e-6),
            "terrain.approach_length",
            f"must be a multiple of terrain.cell_size ({self.cell_size}) so the first riser is on a cell edge, "
            f"got {self.approach_length}",
        )

    @property
    def level_count(self) -> int:
        return len(self.riser_heights) if self.riser_heights else self.num_levels

    @property
    def step_counts(self) -> tuple[int, ...]:
        """Riser counts of the staircases: ``num_steps_choices``, or ``(num_steps,)``."""
        return self.num_steps_choices or (self.num_steps,)


def landing_for_episode(terrain: TerrainCfg, top_speed: float, seconds: float, margin: float = 1.0) -> float:
    """Top landing depth [m] on which a robot that walks at ``top_speed`` [m/s] from the spawn for a whole
    episode of ``seconds`` is still on the landing at its end: the distance covered less the last riser's x
    (with the shortest tread and the fewest risers), plus ``margin`` [m]; a whole number of height-grid cells, at least
    ``terrain.top_length``. The success rule asks for no fall for the rest of the episode after the climb
    (contact-guided seed), which a landing that ends in a drop would make a speed limit."""
    last_riser = terrain.approach_length + (min(terrain.step_counts) - 1) * min(terrain.tread_range)
    cells = math.ceil((max(top_speed, 0.0) * seconds - last_riser + margin) / terrain.cell_size - 1e-9)
    return max(terrain.top_length, round(cells * terrain.cell_size, 6))


@dataclass(frozen=True)
class CommandCfg:
    """Base velocity commands, one per episode, and the prior-knowledge seed's command curriculum."""

    frame: Literal["base", "world"] = "world"
    """Frame of the linear velocity command that the tracking reward compares: "world" (the stairs run
    along world +x; the policy sees the command rotated into its heading frame, ``commands_b``) or "base"
    (the base frame, which a wheeled robot meets by driving in a circle beside the stairs; runs saved
    before this field existed load as "base")."""
    lin_vel_x_range: tuple[float, float] = (0.3, 1.0)
    """Initial forward speed range [m/s]."""
    lin_vel_y_range: tuple[float, float] = (0.0, 0.0)
    yaw_rate_range: tuple[float, float] = (0.0, 0.0)
    """[rad/s]"""
    heading_stiffness: float = 0.0
    """[1/s] > 0 holds the heading of world +x (the stairs' direction): every control step the yaw-rate
    command becomes clip(heading_stiffness * wrap(0 - yaw), +-heading_max_yaw_rate) (legged_gym's
    heading_command, which uses 0.5), so a gait that turns away is told to turn back; 0 keeps the
    per-episode yaw_rate_range draw."""
    heading_max_yaw_rate: float = 1.0
    """[rad/s] Bound of the heading-hold yaw-rate command."""
    lane_lookahead: float = 0.0
    """[m] > 0 (with heading_stiffness > 0) turns the held heading toward the stairs' centreline (y = 0 of
    each world's frame): the target becomes -atan2(y, lane_lookahead), the heading that points at the
    centreline this far ahead, so a robot that drifted sideways is steered back, as an operator would; 0 holds
    world +x only (runs saved before this field existed)."""
    curriculum: bool = False
    """Widen lin_vel_x_range by curriculum_step on both sides when tracking reaches the threshold."""
    curriculum_threshold: float = 0.8
    """Fraction of the linear tracking reward's maximum (prior-knowledge seed: 80 %)."""
    curriculum_step: float = 0.5
    """[m/s]"""
    lin_vel_x_limit: tuple[float, float] = (-1.0, 1.5)
    """Bounds the curriculum never widens past [m/s]."""

    def __post_init__(self):
        check(self.frame in ("base", "world"), "commands.frame", f"must be 'base' or 'world', got {self.frame!r}")
        for name in ("lin_vel_x_range", "lin_vel_y_range", "yaw_rate_range", "lin_vel_x_limit"):
            lo, hi = getattr(self, name)
            check(lo <= hi, f"commands.{name}", f"must have lo <= hi, got {(lo, hi)}")
        check(
            0 < self.curriculum_threshold <= 1,
            "commands.curriculum_threshold",
            f"must be in (0, 1], got {self.curriculum_threshold}",
        )
        check(self.curriculum_step >= 0, "commands.curriculum_step", f"must be >= 0, got {self.curriculum_step}")
        check(
            math.isfinite(self.heading_stiffness) and self.heading_stiffness >= 0,
            "commands.heading_stiffness",
            f"must be >= 0 (0: off), got {self.heading_stiffness}",
        )
        check(
            math.isfinite(self.heading_max_yaw_rate) and self.heading_max_yaw_rate > 0,
            "commands.heading_max_yaw_rate",
            f"must be > 0, got {self.heading_max_yaw_rate}",
        )
        check(
            math.isfinite(self.lane_lookahead) and self.lane_lookahead >= 0,
            "commands.lane_lookahead",
            f"must be >= 0 m (0: off), got {self.lane_lookahead}",
        )
        check(
            self.lane_lookahead == 0 or self.heading_stiffness > 0,
            "commands.lane_lookahead",
            f"needs commands.heading_stiffness > 0 (lane keeping steers the held heading), got lane_lookahead "
            f"{self.lane_lookahead} with heading_stiffness 0",
        )
        check(
            self.heading_stiffness == 0 or tuple(self.yaw_rate_range) == (0.0, 0.0),
            "commands.yaw_rate_range",
            f"must be (0, 0) with commands.heading_stiffness > 0 (the heading hold sets the yaw-rate command), "
            f"got {self.yaw_rate_range}",
        )


RewardPreset = Literal["contact_guided", "prior_knowledge"]

CONTACT_GUIDED_WEIGHTS: tuple[tuple[str, float], ...] = (
    ("track_lin_vel_xy_exp", 1.0),
    ("track_ang_vel_z_exp", 0.5),
    ("flat_orientation_l2", -5.0),
    ("base_height_l2", -10.0),
    ("ang_vel_xy_l2", -0.05),
)
"""The contact-guided seed's minimal reward: velocity tracking + posture stability (weights per second)."""

PRIOR_KNOWLEDGE_WEIGHTS: tuple[tuple[str, float], ...] = (
    ("track_lin_vel_xy_exp", 1.0),
    ("track_ang_vel_z_exp", 0.5),
    ("joint_torque_l2", -1.0e-5),
    ("joint_acc_l2", -2.5e-7),
    ("joint_pos_limits", -10.0),
    ("feet_air_time", -1.0),
    ("no_fly", 0.25),
    ("action_rate_l2", -0.01),
)
"""The prior-knowledge seed's eqs. 1-8 (weights per second; eq. 6's sign lives in the weight)."""


@dataclass(frozen=True)
class RewardCfg:
    """Named, weighted reward terms (kernels/rewards.py). Weights are per second (IsaacLab convention):
    the env multiplies them by the control dt, so returns do not depend on the control rate."""

    preset: RewardPreset = "contact_guided"
    weights: tuple[tuple[str, float], ...] = CONTACT_GUIDED_WEIGHTS
    """(term, weight) in the preset's term order; the sign lives in the weight."""
    sigma: float = 0.25
    """Tracking kernel width [(m/s)^2] (prior-knowledge seed, eq. 2)."""
    base_height_target: float | None = None
    """Base height over the terrain [m] for base_height_l2; None takes the robot's standing height."""
    air_time_target: float = 0.5
    """[s], eq. 6."""
    no_fly: Literal["at_least_one", "exactly_one"] = "at_least_one"
    termination_penalty: float = -5.0
    """One-shot reward added when a world falls (not on a time-out), in reward units (not per second).
    Without it a falling robot's per-step reward is negative and PPO learns to end episodes early
    (kernels/rewards.py, finish_rewards). 0 turns it off."""
    only_positive: bool = False
    """Clip each step's total at 0 before the termination penalty (legged_gym's only_positive_rewards)."""

    def __post_init__(self):
        check(
            math.isfinite(self.termination_penalty),
            "rewards.termination_penalty",
            f"must be finite, got {self.termination_penalty}",
        )
        check(self.sigma > 0, "rewards.sigma", f"must be > 0, got {self.sigma}")
        for name, weight in self.weights:
            check(math.isfinite(weight), f"rewards.weights.{name}", f"must be finite, got {weight}")

    @property
    def torque_term(self) -> str:
        names = [n for n, _ in self.weights]
        return "joint_torque_sum_sq" if "joint_torque_sum_sq" in names else "joint_torque_l2"


@dataclass(frozen=True)
class ObsCfg:
    """Observation groups. The policy sees proprioception (+ the height scan when height_scan_px > 0)."""

    height_scan_px: float = 0.0
    """Forward extent P_x of the policy's height scan [m] (0-1.25; 0 = no terrain knowledge)."""
    height_scan_py: float = 0.5
    """Lateral extent P_y [m]."""
    critic_scan_px: float = 1.0
    """Forward extent of the critic's privileged height scan [m]."""
    height_scan_offset: float | None = None
    """[m] Subtracted from every scan reading (base z - terrain z, policy and critic) before its scale (5 per m)
    and clip (+-5, i.e. +-1 m); None: the robot's standing base height, so flat ground reads about 0 and the clip
    leaves 1 m up and down (legged_gym subtracts its robot's 0.5 m). Runs saved before this field existed used 0:
    their flat readings sat at the clip, and the biped's (standing base 1.13 m) risers under about 0.13 m read as
    flat ground (results/cpu_pilot_2026-12-18c_perceived/). A resumed checkpoint keeps the offset it trained with."""
    base_lin_vel_in_policy: bool = True
    noise: bool = False
    """Uniform observation noise on the policy group (scales in ObsCfg.noise_scales)."""
    noise_scales: tuple[tuple[str, float], ...] = (
        ("base_lin_vel_b", 0.1),
        ("base_ang_vel_b", 0.2),
        ("projected_gravity_b", 0.05),
        ("joint_pos_rel", 0.01),
        ("joint_vel", 1.5),
        ("height_scan", 0.05),
    )
    """Half-width of the uniform noise per term, in the term's raw unit."""

    def __post_init__(self):
        check(
            0 <= self.height_scan_px <= 1.25, "obs.height_scan_px", f"must be in [0, 1.25] m, got {self.height_scan_px}"
        )
        check(self.height_scan_py > 0, "obs.height_scan_py", f"must be > 0, got {self.height_scan_py}")
        check(
            0 < self.critic_scan_px <= 1.25, "obs.critic_scan_px", f"must be in (0, 1.25] m, got {self.critic_scan_px}"
        )
        check(
            self.height_scan_offset is None or math.isfinite(self.height_scan_offset),
            "obs.height_scan_offset",
            f"must be finite [m] or None (the robot's standing base height), got {self.height_scan_offset}",
        )


@dataclass(frozen=True)
class GateCfg:
    """Contact-gate thresholds (contact-guided seed, eqs. 4-5), as fractions of the robot's weight m g,
    per wheel (the gate kernel's "max" reduction)."""

    tau_up: tuple[float, float] = (0.3, 1.0)
    """f_xy ramp: flat rolling sees ~0.05 m g per wheel, a riser impact ~1 m g (tests/sim)."""
    tau_down: tuple[float, float] = (0.6, 1.5)
    """f_z ramp: a wheel on a tread carries ~0.5 m g; a hard landing exceeds the robot's weight."""

    def __post_init__(self):
        for name in ("tau_up", "tau_down"):
            lo, hi = getattr(self, name)
            check(0 <= lo < hi, f"gates.{name}", f"must satisfy 0 <= low < high, got {(lo, hi)}")


@dataclass(frozen=True)
class TerminationCfg:
    max_tilt: float = 1.0
    """Base tilt from upright beyond which a world has fallen [rad]."""
    min_height_fraction: float = 0.5
    """Fallen when the base is lower than this fraction of its standing height above the terrain."""
    forbidden_contacts: bool = True
    """Fallen when the base or a thigh touches anything (> 1 N)."""
    max_joint_speed: float = 500.0
    """[rad/s] A world with a joint faster than this has diverged (a solver blow-up whose state stays finite):
    it is reset, counted (``/health/diverged_resets``) and its reward of that step is 0, as for a NaN. Far above
    any joint's real speed (the wheels' velocity targets reach action_clip x wheel_action_scale = 100 rad/s)."""
    max_base_speed: float = 50.0
    """[m/s] The same for the base's linear speed."""

    def __post_init__(self):
        check(0 < self.max_tilt <= math.pi, "terminations.max_tilt", f"must be in (0, pi], got {self.max_tilt}")
        for name in ("max_joint_speed", "max_base_speed"):
            value = getattr(self, name)
            check(value > 0, f"terminations.{name}", f"must be > 0 (inf: no bound), got {value}")
        check(
            0 <= self.min_height_fraction < 1,
            "terminations.min_height_fraction",
            f"must be in [0, 1), got {self.min_height_fraction}",
        )


@dataclass(frozen=True)
class DomainRandCfg:
    """Domain randomization (all off by default, as for reproduction runs). Friction, mass and gains are
    drawn once per world when the env is built; pushes happen during episodes."""

    friction_range: tuple[float, float] = (1.0, 1.0)
    added_base_mass: tuple[float, float] = (0.0, 0.0)
    """[kg]"""
    motor_gain_scale: tuple[float, float] = (1.0, 1.0)
    """Scale of every drive's stiffness and damping."""
    push_interval_s: float = 0.0
    """Seconds between pushes of a world's base (0 = no pushes)."""
    push_velocity: float = 0.0
    """Push: U(-v, v) added to base vx and vy [m/s]."""

    def __post_init__(self):
        for name in ("friction_range", "added_base_mass", "motor_gain_scale"):
            lo, hi = getattr(self, name)
            check(lo <= hi, f"domain_rand.{name}", f"must have lo <= hi, got {(lo, hi)}")
        check(self.friction_range[0] >= 0, "domain_rand.friction_range", "must be >= 0")
        check(self.motor_gain_scale[0] > 0, "domain_rand.motor_gain_scale", "must be > 0")
        check(self.push_interval_s >= 0, "domain_rand.push_interval_s", f"must be >= 0, got {self.push_interval_s}")


TaskName = Literal["wheeled-stairs", "wheeled-stairs-teacher", "biped-stairs"]


@dataclass(frozen=True)
class EnvCfg:
    """One stair-locomotion task: robot, terrain, commands, rewards, observations, terminations."""

    task: TaskName = "wheeled-stairs"
    robot: RobotCfg = RobotCfg()
    num_envs: int = 8
    episode_length_s: float = 20.0
    leg_action_scale: float = 0.5
    """Leg position target = default + scale * action [rad]."""
    wheel_action_scale: float = 10.0
    """Wheel velocity target = scale * action [rad/s]."""
    action_clip: float = 10.0
    hold_wheels: bool = False
    """Teacher task: wheels become stiff position holds and the policy commands only the 6 leg joints."""
    teacher_command_frame: Literal["base", "world"] | None = None
    """Student task: the command frame of the ``teacher`` observation group, i.e. the one the frozen teacher
    trained with (``train`` reads it from the teacher's run); None: the task's own ``commands.frame``."""
    spawn_xy_noise: float = 0.05
    spawn_yaw_noise: float = 0.1
    joint_pos_noise: float = 0.05
    seed: int = 0
    terrain: TerrainCfg = TerrainCfg()
    commands: CommandCfg = CommandCfg()
    rewards: RewardCfg = RewardCfg()
    obs: ObsCfg = ObsCfg()
    gates: GateCfg = GateCfg()
    terminations: TerminationCfg = TerminationCfg()
    domain_rand: DomainRandCfg = DomainRandCfg()
    sim: SimCfg = SimCfg()

    def __post_init__(self):
        check(self.num_envs > 0, "env.num_envs", f"must be > 0, got {self.num_envs}")
        check(self.episode_length_s > 0, "env.episode_length_s", f"must be > 0, got {self.episode_length_s}")
        check(self.action_clip > 0, "env.action_clip", f"must be > 0, got {self.action_clip}")
        check(
            not self.hold_wheels or self.robot.kind == "wheeled_biped",
            "env.hold_wheels",
            "needs the wheeled biped",
        )
        check(
            self.teacher_command_frame in (None, "base", "world"),
            "env.teacher_command_frame",
            f"must be None, 'base' or 'world', got {self.teacher_command_frame!r}",
        )
        check(
            self.rewards.preset == "contact_guided" or self.robot.kind == "biped",
            "env.rewards.preset",
            "prior_knowledge needs feet (the biped)",
        )

    @property
    def max_episode_length(self) -> int:
        """Control steps per episode."""
        return math.ceil(self.episode_length_s / self.sim.control_dt)


def with_long_landing(cfg: EnvCfg) -> EnvCfg:
    """``cfg`` with a top landing long enough for an episode at its fastest forward command (the command
    curriculum's limit when it widens), so no training episode ends off the landing's far edge."""
    c = cfg.commands
    top_speed = c.lin_vel_x_limit[1] if c.curriculum else c.lin_vel_x_range[1]
    top = landing_for_episode(cfg.terrain, top_speed, cfg.episode_length_s)
    return dataclasses.replace(cfg, terrain=dataclasses.replace(cfg.terrain, top_length=top))


def wheeled_stairs() -> EnvCfg:
    """The contact-guided seed's student task: 8 actions (6 legs + 2 wheels), minimal reward, no terrain sensor."""
    return with_long_landing(EnvCfg(task="wheeled-stairs", robot=RobotCfg("wheeled_biped")))


def wheeled_stairs_teacher() -> EnvCfg:
    """The contact-guided seed's teacher task: wheels held, 6 leg actions."""
    return with_long_landing(EnvCfg(task="wheeled-stairs-teacher", robot=RobotCfg("wheeled_biped"), hold_wheels=True))


def biped_stairs(height_scan_px: float = 0.75) -> EnvCfg:
    """The prior-knowledge seed's task: 10 leg actions, eqs. 1-8, height scan P_x x P_y, command curriculum."""
    return with_long_landing(
        EnvCfg(
            task="biped-stairs",
            robot=RobotCfg("biped"),
            terrain=TerrainCfg(riser_range=(0.05, 0.30)),
            commands=CommandCfg(lin_vel_x_range=(-0.5, 0.5), curriculum=True),
            rewards=RewardCfg(preset="prior_knowledge", weights=PRIOR_KNOWLEDGE_WEIGHTS),
            obs=ObsCfg(height_scan_px=height_scan_px),
            spawn_yaw_noise=0.0,
        )
    )


TASKS = {
    "wheeled-stairs": wheeled_stairs,
    "wheeled-stairs-teacher": wheeled_stairs_teacher,
    "biped-stairs": biped_stairs,
}
"""Task name -> preset function."""


AlgoName = Literal["ppo", "teacher", "ppo-bc", "gated-ppo-bc"]


@dataclass(frozen=True)
class AlgoCfg:
    """PPO (rsl-rl) and the PPO-BC extension; defaults follow the seeds (MLP [512, 256, 128], ReLU)."""

    hidden_dims: tuple[int, ...] = (512, 256, 128)
    activation: str = "relu"
    init_noise_std: float = 1.0
    wheel_init_noise_std: float | None = None
    """Initial std of the wheel actions' Gaussian (wheeled student: actions 6-7) where it differs from
    ``init_noise_std``; None: the same. Set when a run starts, and once when it resumes a checkpoint that was
    trained without it (a continuation). Wheel noise of std 1 (10 rad/s) climbs 5 cm risers for the BC students
    by itself, so their mean action never learns to (results/cpu_pilot_2026-12-17f_teacher_legs/)."""
    wheel_max_noise_std: float | None = None
    """Upper bound of the wheel actions' std (wheeled student: actions 6-7): the std parameter is lowered to it when
    a run starts or resumes and after every optimiser step (``runner.cap_action_std``); None: unbounded. Started at
    0.2, the GPU students' wheel std grew back to 0.72-0.80 in 1500 iterations, and the BC students' mean action
    stood at the first riser again (results/campaign_2026-12-20_h200/); held at 0.25 for 201 CPU iterations, it
    stood there still (results/cpu_pilot_2026-12-20_wheel_cap/)."""
    num_steps_per_env: int = 24
    num_learning_epochs: int = 5
    num_mini_batches: int = 4
    learning_rate: float = 1.0e-3
    entropy_coef: float = 0.005
    gamma: float = 0.99
    lam: float = 0.95
    clip_param: float = 0.2
    desired_kl: float = 0.01
    max_grad_norm: float = 1.0
    obs_normalization: bool = True
    lambda_ppo: float = 1.0
    """Weight of the PPO loss (contact-guided seed, eq. 7)."""
    lambda_bc: float = 1.0
    """Weight of the behaviour-cloning loss (eq. 7)."""
    symmetry: bool = False
    """rsl-rl's symmetry extension with the mirror loss (prior-knowledge seed, eq. 9)."""
    symmetry_coef: float = 0.5
    """w of eq. 9."""
    matmul_precision: Literal["highest", "high", "medium"] = "highest"
    """torch.set_float32_matmul_precision for the run: "high" lets float32 matmuls use TF32 tensor cores (GPU)."""
    use_mixed_precision: bool = False
    """rsl-rl's bfloat16 autocast of the PPO (and BC) forward passes and losses in the update."""
    torch_compile_mode: Literal["default", "max-autotune-no-cudagraphs"] | None = None
    """rsl-rl's torch.compile of the actor and critic (its CUDA-graph modes do not fit its multi-model forwards)."""

    def __post_init__(self):
        check(len(self.hidden_dims) > 0 and min(self.hidden_dims) > 0, "algo_cfg.hidden_dims", "must be positive sizes")
        check(self.num_steps_per_env > 0, "algo_cfg.num_steps_per_env", f"must be > 0, got {self.num_steps_per_env}")
        check(self.num_mini_batches > 0, "algo_cfg.num_mini_batches", f"must be > 0, got {self.num_mini_batches}")
        check(self.learning_rate > 0, "algo_cfg.learning_rate", f"must be > 0, got {self.learning_rate}")
        wheel_std = self.wheel_init_noise_std
        check(wheel_std is None or wheel_std > 0, "algo_cfg.wheel_init_noise_std", f"must be > 0, got {wheel_std}")
        cap = self.wheel_max_noise_std
        check(cap is None or cap > 0, "algo_cfg.wheel_max_noise_std", f"must be > 0, got {cap}")
        check(self.lambda_ppo >= 0, "algo_cfg.lambda_ppo", f"must be >= 0, got {self.lambda_ppo}")
        check(self.lambda_bc >= 0, "algo_cfg.lambda_bc", f"must be >= 0, got {self.lambda_bc}")
        check(self.symmetry_coef >= 0, "algo_cfg.symmetry_coef", f"must be >= 0, got {self.symmetry_coef}")
