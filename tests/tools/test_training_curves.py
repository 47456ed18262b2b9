"""tools/training_curves.py on synthetic TensorBoard logs: a resumed run's events files merge in the order
they were written, and env-steps/s come from the events' wall-clock times (one run, and runs at once)."""

import json

import pytest


@pytest.fixture(scope="module")
def curves(load_tool):
    return load_tool("training_curves")


def write_run(run, segments, num_envs=4, steps=3):
    """segments: (file time stamp, [(iteration, reward, wall time)]) -> one events file each, + config.json."""
    from torch.utils.tensorboard import SummaryWriter

    run.mkdir(parents=True)
    for stamp, rows in segments:
        part = run / f"part{stamp}"
        writer = SummaryWriter(str(part))
        for it, reward, wall in rows:
            writer.add_scalar("Train/mean_reward", reward, it, walltime=wall)
            writer.add_scalar("Perf/total_fps", 1.0, it, walltime=wall)
        writer.close()
        (file,) = part.glob("events.out.tfevents.*")
        file.rename(run / f"events.out.tfevents.{stamp}.host.{stamp}.0")
    train = {"num_envs": num_envs, "algo_cfg": {"num_steps_per_env": steps}}
    (run / "config.json").write_text(json.dumps({"train": train}))


def test_resumed_run_merges_its_files_in_written_order(curves, tmp_path):
    # the second process resumed at iteration 2 (the first one's iteration 2 never got its checkpoint)
    first = (1000, [(0, 1.0, 1000.0), (1, 2.0, 1001.0), (2, 9.0, 1002.0)])
    second = (1010, [(2, 3.0, 1010.0), (3, 4.0, 1011.0)])
    write_run(tmp_path / "run", [second, first])  # written out of order: the name's time stamp decides
    assert curves.read_run(tmp_path / "run")["Train/mean_reward"] == [(0, 1.0), (1, 2.0), (2, 3.0), (3, 4.0)]
    assert curves.run_segments(tmp_path / "run") == [(1000.0, 1002.0, 2), (1010.0, 1011.0, 1)]
    speed = curves.throughput({"run": tmp_path / "run"})
    # 3 timed iterations x 4 worlds x 3 steps over 2 + 1 s; the gap between the processes does not count
    assert speed["runs"]["run"] == {"iterations_timed": 3, "wall_s": 3.0, "env_steps_per_s": 12}
    assert speed["all"] == {"env_steps": 36, "wall_s": 3.0, "env_steps_per_s": 12}


def test_runs_at_once_add_their_steps_over_the_union_of_their_times(curves, tmp_path):
    write_run(tmp_path / "a", [(100, [(k, 0.0, 100.0 + k) for k in range(5)])])  # 4 iterations in [100, 104]
    write_run(tmp_path / "b", [(102, [(k, 0.0, 102.0 + 2 * k) for k in range(4)])], num_envs=8)  # 3 in [102, 108]
    speed = curves.throughput({"a": tmp_path / "a", "b": tmp_path / "b"})
    assert speed["runs"]["a"]["env_steps_per_s"] == 12 and speed["runs"]["b"]["env_steps_per_s"] == 12
    assert speed["all"] == {"env_steps": 4 * 12 + 3 * 24, "wall_s": 8.0, "env_steps_per_s": 15}


def test_union_of_intervals(curves):
    assert curves.union_seconds([(0, 2), (1, 3), (5, 6), (5.5, 5.7)]) == 4
    assert curves.union_seconds([]) == 0


def test_run_without_events_file_is_a_clear_error(curves, tmp_path):
    with pytest.raises(SystemExit, match="has no TensorBoard events file"):
        curves.read_run(tmp_path)
