"""tools/merge_eval.py: eval.json rows of several reports (the seeds of one method from different device
calls) re-rendered as one report with the per-method mean +- std over seeds; mismatched reports refused."""

import json
import subprocess
import sys

import numpy as np
import pytest

from newton_stairs.config import REPO_ROOT, ConfigError
from newton_stairs.evaluation import EvalResult, HeightResult, write_report

HEIGHTS = (0.05, 0.10, 0.15)
SETTINGS = {"episode_length_s": 20.0, "lin_vel_x_range": [0.3, 1.0], "num_steps": 5, "tread_depth": 0.5}


@pytest.fixture(scope="module")
def merge_eval(load_tool):
    return load_tool("merge_eval")


def result(name, method, successes, trials=10, settings=SETTINGS, heights=HEIGHTS):
    rows = []
    for h, s in zip(heights, successes, strict=True):
        episodes = {
            "success": np.arange(trials) < s,
            "climbed": np.arange(trials) < s + 1,
            "fell": np.arange(trials) >= trials - 2,
            "nonfinite": np.zeros(trials, bool),
            "time_to_climb": np.linspace(5.0, 9.0, trials),
            "cot": np.linspace(1.0, 2.0, trials),
        }
        rows.append(HeightResult.from_episodes(h, episodes))
    return EvalResult(name, method, "wheeled-stairs", tuple(rows), f"runs/{name}/model_9.pt", dict(settings))


def report(tmp_path, folder, results):
    write_report(results, tmp_path / folder)
    return tmp_path / folder / "eval.json"


def test_from_json_inverts_to_json():
    r = result("ppo/seed0", "ppo", (3, 1, 0))
    assert EvalResult.from_json(json.loads(json.dumps(r.to_json()))) == r


def test_merge_gives_the_seed_statistics_of_one_report(tmp_path, merge_eval):
    seed0 = [result("ppo/seed0", "ppo", (2, 1, 0)), result("gated/seed0", "gated", (9, 7, 5))]
    seed12 = [
        result("ppo/seed1", "ppo", (4, 1, 0)),
        result("gated/seed1", "gated", (10, 6, 4)),
        result("ppo/seed2", "ppo", (6, 1, 0)),
        result("gated/seed2", "gated", (8, 8, 6)),
    ]
    a, b = report(tmp_path, "a", seed0), report(tmp_path, "b", seed12)
    files = merge_eval.main(merge_eval.Args(reports=(a, b), out=tmp_path / "merged"))
    merged = json.loads(files[0].read_text())
    assert [r["name"] for r in merged["results"]] == [r.name for r in seed0 + seed12]
    # ppo at 5 cm: 20, 40, 60 % over its three seeds -> mean 40 %, sample std 20 %
    ppo = merged["methods"]["ppo"][0]
    assert ppo["policies"] == 3 and ppo["mean"] == pytest.approx(0.4) and ppo["std"] == pytest.approx(0.2)
    assert ppo["interval"] == pytest.approx([0.0, 0.4 + 4.3027 * 0.2 / 3**0.5], abs=1e-4)  # Student t, 2 dof
    gated = merged["methods"]["gated"][2]
    assert gated["mean"] == pytest.approx(0.5) and gated["std"] == pytest.approx(0.1)
    # the same as one report of all six rows written at once
    assert files[1].read_text() == (write_report(seed0 + seed12, tmp_path / "direct")[1]).read_text()
    assert files[2].stat().st_size > 0


def test_merge_refuses_reports_that_do_not_compare(tmp_path, merge_eval):
    a = report(tmp_path, "a", [result("ppo/seed0", "ppo", (2, 1, 0))])
    with pytest.raises(ConfigError, match="repeat across the files: ppo/seed0"):
        merge_eval.merge([a, a])
    longer = report(
        tmp_path, "b", [result("ppo/seed1", "ppo", (2, 1, 0), settings=SETTINGS | {"episode_length_s": 10.0})]
    )
    with pytest.raises(ConfigError, match="episode_length_s differs"):
        merge_eval.merge([a, longer])
    other = report(tmp_path, "c", [result("ppo/seed2", "ppo", (2, 1), heights=(0.05, 0.2))])
    with pytest.raises(ConfigError, match="different riser heights"):
        merge_eval.merge([a, other])
    with pytest.raises(ConfigError, match="no such file"):
        merge_eval.merge([tmp_path / "missing.json"])


def test_cli_error_is_one_line_and_exit_2(tmp_path):
    proc = subprocess.run(
        [sys.executable, str(REPO_ROOT / "tools" / "merge_eval.py"), str(tmp_path / "x.json"), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [f"error: reports: no such file: {tmp_path / 'x.json'}"]


def test_merged_header_names_every_device_and_episode_count(tmp_path, merge_eval):
    gpu = SETTINGS | {"device": "cuda:0", "episodes_per_height": 1000, "seed": 0}
    cpu = SETTINGS | {"device": "cpu", "episodes_per_height": 200, "seed": 0}
    a = report(tmp_path, "a", [result("ppo/seed0", "ppo", (2, 1, 0), settings=gpu)])
    b = report(tmp_path, "b", [result("ppo/seed1", "ppo", (2, 1, 0), settings=cpu)])
    header = merge_eval.main(merge_eval.Args(reports=(a, b), out=tmp_path / "m"))[1].read_text().splitlines()[2]
    assert header.startswith("1000 / 200 episodes per height and policy, 20.0 s each")
    assert "seed 0," in header and "worlds on cuda:0 / cpu; actions: each policy's mean." in header
