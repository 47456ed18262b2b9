"""Configuration dataclasses validate their fields and name them in the error."""

import dataclasses
import subprocess
import sys

import pytest

from newton_stairs.config import (
    RISER_HEIGHT_RANGE,
    TREAD_DEPTH_RANGE,
    CommandCfg,
    ConfigError,
    ObsCfg,
    RobotCfg,
    SimCfg,
    TerrainCfg,
    biped_stairs,
    check_length,
    landing_for_episode,
    wheeled_stairs,
    wheeled_stairs_teacher,
)


def test_sim_defaults_are_200hz_physics_50hz_control():
    sim = SimCfg()
    assert sim.physics_dt == pytest.approx(0.005) and sim.control_dt == pytest.approx(0.02)
    assert sim.decimation == 4


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"physics_dt": 0.0}, "sim.physics_dt"),
        ({"control_dt": -1.0}, "sim.control_dt"),
        ({"control_dt": 0.012}, "sim.control_dt"),
        ({"control_dt": 0.001}, "sim.control_dt"),
        ({"iterations": 0}, "sim.iterations"),
    ],
)
def test_invalid_sim_values_name_the_field(kwargs, field):
    with pytest.raises(ConfigError) as err:
        SimCfg(**kwargs)
    assert err.value.field == field
    assert str(err.value).startswith(field)


def test_command_frame_names_the_field():
    assert CommandCfg().frame == "world"
    with pytest.raises(ConfigError) as err:
        CommandCfg(frame="heading")
    assert err.value.field == "commands.frame" and "'base' or 'world'" in str(err.value)


@pytest.mark.parametrize("offset", [float("nan"), float("inf")])
def test_height_scan_offset_names_the_field(offset):
    assert ObsCfg().height_scan_offset is None and ObsCfg(height_scan_offset=-0.2).height_scan_offset == -0.2
    with pytest.raises(ConfigError) as err:
        ObsCfg(height_scan_offset=offset)
    assert err.value.field == "obs.height_scan_offset" and "standing base height" in str(err.value)


@pytest.mark.parametrize(
    "kwargs, field, message",
    [
        ({"heading_stiffness": -0.5}, "commands.heading_stiffness", "must be >= 0 (0: off), got -0.5"),
        ({"heading_stiffness": float("nan")}, "commands.heading_stiffness", "must be >= 0 (0: off), got nan"),
        ({"heading_max_yaw_rate": 0.0}, "commands.heading_max_yaw_rate", "must be > 0, got 0.0"),
        (
            {"heading_stiffness": 0.5, "yaw_rate_range": (-0.5, 0.5)},
            "commands.yaw_rate_range",
            "must be (0, 0) with commands.heading_stiffness > 0",
        ),
        ({"heading_stiffness": 0.5, "lane_lookahead": -1.0}, "commands.lane_lookahead", "must be >= 0 m (0: off)"),
        ({"lane_lookahead": 2.0}, "commands.lane_lookahead", "needs commands.heading_stiffness > 0"),
    ],
)
def test_heading_hold_names_the_field(kwargs, field, message):
    assert CommandCfg().heading_stiffness == 0.0  # off unless asked for: runs saved before it load unchanged
    CommandCfg(heading_stiffness=0.5)
    assert CommandCfg().lane_lookahead == 0.0  # lane keeping too
    CommandCfg(heading_stiffness=0.5, lane_lookahead=2.0)
    with pytest.raises(ConfigError) as err:
        CommandCfg(**kwargs)
    assert err.value.field == field and message in str(err.value)


@pytest.mark.parametrize("value", [0.02, 0.05, 0.2, 0.5])
def test_check_length_accepts_the_closed_range(value):
    check_length(value, RISER_HEIGHT_RANGE, "riser_height")


@pytest.mark.parametrize(
    "value, each, message",
    [
        (0.019, False, "must be in [0.02, 0.50] m, got 0.019"),
        (0.51, True, "each must be in [0.02, 0.50] m, got 0.51"),
    ],
)
def test_check_length_names_the_field_and_the_bounds(value, each, message):
    with pytest.raises(ConfigError) as err:
        check_length(value, RISER_HEIGHT_RANGE, "riser_height", each=each)
    assert err.value.field == "riser_height" and str(err.value).endswith(message)


def test_terrain_ranges_use_the_shared_bounds():
    # one bound for the generator, the training terrain and evaluation: its edges pass, beyond them fails
    TerrainCfg(riser_range=RISER_HEIGHT_RANGE, tread_range=TREAD_DEPTH_RANGE, riser_heights=RISER_HEIGHT_RANGE)
    for kwargs, field in [
        ({"riser_range": (0.01, 0.2)}, "terrain.riser_range"),
        ({"tread_range": (0.3, 0.55)}, "terrain.tread_range"),
        ({"riser_heights": (0.1, 0.6)}, "terrain.riser_heights"),
        ({"num_steps_choices": (1, 0)}, "terrain.num_steps_choices"),
        ({"num_steps_choices": (2, 2)}, "terrain.num_steps_choices"),
        ({"num_steps_choices": (1.5,)}, "terrain.num_steps_choices"),
        ({"num_steps_per_world": True}, "terrain.num_steps_per_world"),  # no counts to give the worlds
        ({"num_steps_per_world": True, "num_steps_choices": (2,)}, "terrain.num_steps_per_world"),
    ]:
        with pytest.raises(ConfigError) as err:
            TerrainCfg(**kwargs)
        assert err.value.field == field


def test_landing_for_episode_covers_the_rest_of_the_episode():
    """Spawn to the last riser at the shortest tread: 1.5 + 4 x 0.30 = 2.7 m. At 1 m/s for 20 s: 20 - 2.7 + 1 m
    margin = 18.3 m; at 0.333 m/s: 6.66 - 2.7 + 1 = 4.96 -> 5.0 (whole 0.05 m cells); standing still or
    backwards: the configured 2 m."""
    terrain = TerrainCfg()
    assert landing_for_episode(terrain, 1.0, 20.0) == pytest.approx(18.3)
    assert landing_for_episode(terrain, 0.333, 20.0) == pytest.approx(5.0)
    assert landing_for_episode(terrain, 0.0, 20.0) == landing_for_episode(terrain, -1.0, 20.0) == 2.0
    assert landing_for_episode(TerrainCfg(num_steps=1), 1.0, 20.0, margin=0.0) == pytest.approx(18.5)
    # mixed riser counts: the fewest risers put the landing's start nearest, so they size it
    mixed = TerrainCfg(num_steps_choices=(5, 1, 3))
    assert mixed.step_counts == (5, 1, 3) and TerrainCfg().step_counts == (5,)
    assert landing_for_episode(mixed, 1.0, 20.0) == landing_for_episode(TerrainCfg(num_steps=1), 1.0, 20.0)
    # the presets' training landings: their fastest command (the biped's curriculum limit, 1.5 m/s) stays on it
    for preset, speed in ((wheeled_stairs, 1.0), (wheeled_stairs_teacher, 1.0), (biped_stairs, 1.5)):
        cfg = preset()
        base = dataclasses.replace(cfg.terrain, top_length=2.0)
        assert cfg.terrain.top_length == pytest.approx(landing_for_episode(base, speed, cfg.episode_length_s))
        last_riser = cfg.terrain.approach_length + (cfg.terrain.num_steps - 1) * min(cfg.terrain.tread_range)
        assert last_riser + cfg.terrain.top_length >= speed * cfg.episode_length_s + 1.0 - 1e-6


def test_robot_cfg_resolves_committed_assets():
    assert RobotCfg("biped").resolved_usd_path.name == "biped.usda"
    assert RobotCfg("wheeled_biped").resolved_usd_path.is_file()


def test_import_is_cheap():
    """Importing the package and its config must not import warp, newton or pxr."""
    heavy = "{'warp', 'newton', 'pxr', 'torch'}"
    code = f"import sys, newton_stairs, newton_stairs.config; print(sorted({heavy} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


def test_learner_speed_options_reach_rsl_rl_and_torch():
    """AlgoCfg's rsl-rl options land where rsl-rl 5.5.1 reads them; matmul_precision is set by make_runner."""
    import dataclasses

    import torch

    from newton_stairs.config import AlgoCfg
    from newton_stairs.runner import TrainCfg, env_cfg_for, make_runner, to_rsl_rl_cfg

    cfg = TrainCfg(algo_cfg=AlgoCfg(use_mixed_precision=True, torch_compile_mode="default"))
    runner_cfg = to_rsl_rl_cfg(cfg, env_cfg_for(cfg))
    assert runner_cfg["algorithm"]["use_mixed_precision"] is True and runner_cfg["torch_compile_mode"] == "default"
    default = to_rsl_rl_cfg(TrainCfg(), env_cfg_for(TrainCfg()))
    assert default["algorithm"]["use_mixed_precision"] is False and default["torch_compile_mode"] is None

    class NoEnv:  # make_runner sets the precision before rsl-rl touches the env
        @property
        def cfg(self):
            raise RuntimeError("stop")

    before = torch.get_float32_matmul_precision()
    try:
        cfg = dataclasses.replace(cfg, algo_cfg=AlgoCfg(matmul_precision="high"))
        with pytest.raises(RuntimeError, match="stop"):
            make_runner(cfg, NoEnv(), None, "cpu")
        assert torch.get_float32_matmul_precision() == "high"
    finally:
        torch.set_float32_matmul_precision(before)
