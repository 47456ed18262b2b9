"""tools/solver_capacity.py: the constraint rows a policy's worlds need, and the overflows of a capacity below."""

import json
import subprocess
import sys

import pytest

from newton_stairs.config import REPO_ROOT

BLIND = REPO_ROOT / "results" / "cpu_pilot_2026-12-17h_blind_rung" / "checkpoints" / "px0-rung0.02" / "model_3650.pt"


@pytest.mark.slow
def test_rows_of_a_standing_biped_and_the_overflows_below_them(load_tool, tmp_path, capsys):
    """A walking biped's feet take 16 to 32 rows (1 or 2 feet x 4 contacts x 4 pyramid rows; tests/sim/test_biped.py:
    32 standing); with 256 nothing overflows, with 16 both feet down overflow."""
    tool = load_tool("solver_capacity")
    out = tmp_path / "rows.json"
    tool.main(tool.Args(checkpoint=BLIND, worlds=2, steps=20, json=out))
    report = json.loads(out.read_text())
    assert report["task"] == "biped-stairs" and report["njmax"] == 256
    assert report["riser_range"] == [0.02, 0.30]  # the run's training curriculum
    assert 16 < report["peak_rows"]["max"] <= 32 and report["overflowing_world_substeps"] == 0
    assert report["steps_above"] == {"64": 0, "96": 0, "128": 0}
    assert "peak constraint rows per world max" in capsys.readouterr().out

    tight = tool.probe(tool.Args(checkpoint=BLIND, worlds=2, steps=20, njmax=16, riser_range=(0.05, 0.30)))
    assert tight["njmax"] == 16 and tight["riser_range"] == [0.05, 0.30]
    assert 0 < tight["overflowing_world_substeps"] <= 2 * 20 * 4  # worlds x steps x substeps


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--worlds", "0"], "error: --worlds: must be >= 1, got 0"),
        (["--riser-range", "0.3", "0.1"], "error: --riser-range: must satisfy 0.02 <= lo <= hi <= 0.50 m"),
        (["--init-level-max", "10"], "error: --init-level-max: must be in [0, 9], got 10"),
    ],
)
def test_bad_input_exits_2_naming_the_flag(argv, message):
    tool = REPO_ROOT / "tools" / "solver_capacity.py"
    proc = subprocess.run(
        [sys.executable, str(tool), "--checkpoint", str(BLIND), *argv], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines()[-1].startswith(message)
