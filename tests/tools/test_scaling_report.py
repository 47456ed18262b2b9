"""tools/scaling_report.py's arithmetic on synthetic logs: efficiency against one process and the return at
the common wall-clock horizon."""

from pathlib import Path

import pytest


@pytest.fixture(scope="module")
def report(load_tool):
    return load_tool("scaling_report")


def fps(*values):
    """A Perf/total_fps series: (iteration, value)."""
    return list(enumerate(values))


def test_efficiency_and_return_at_the_common_horizon(report):
    runs = {
        1: {"Perf/total_fps": fps(5, 50, 100, 100), "Train/mean_reward/time": [(10, 1.0), (20, 2.0), (40, 3.0)]},
        2: {"Perf/total_fps": fps(5, 90, 180, 180), "Train/mean_reward/time": [(10, 2.0), (25, 4.0)]},
    }
    out = report.summarise(runs)
    assert out["horizon_s"] == 25  # the shorter run's last logged time
    one, two = out["rows"]
    assert (one["env_steps_per_s"], two["env_steps_per_s"]) == (100, 180)  # from the third iteration on
    assert one["efficiency"] == 1.0 and two["efficiency"] == pytest.approx(0.9)
    assert (one["return_at_horizon"], two["return_at_horizon"]) == (2.0, 4.0)


def test_no_finished_episode_gives_no_returns(report):
    runs = {1: {"Perf/total_fps": [(0, 10.0)]}, 2: {"Perf/total_fps": [(0, 15.0)]}}
    out = report.summarise(runs)
    assert out["horizon_s"] is None and all(r["return_at_horizon"] is None for r in out["rows"])
    assert out["rows"][1]["efficiency"] == pytest.approx(0.75)


def test_run_folder_must_name_its_process_count(report):
    assert report.gpu_count(Path("x/gpus4")) == 4
    with pytest.raises(SystemExit, match="must be named gpus<G>"):
        report.gpu_count(Path("x/run"))
