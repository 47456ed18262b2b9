"""The newton-stairs command line: exit codes, one-line errors, the demo's report."""

import subprocess
import sys
from pathlib import Path

import pytest

from newton_stairs.cli import main
from newton_stairs.config import USD_ASSETS


def test_assets_check_clean_files_exit_0_with_summary(capsys):
    files = [str(USD_ASSETS / "wheeled_biped/wheeled_biped.usda"), str(USD_ASSETS / "stairs/up_10cm.usda")]
    assert main(["assets", "check", *files]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 2
    assert "8 actuated DoF" in out[0] and out[1].startswith("ok ")


def test_assets_check_bad_file_exit_2_listing_every_problem(tmp_path, capsys):
    text = (USD_ASSETS / "wheeled_biped/wheeled_biped.usda").read_text()
    text = text.replace("metersPerUnit = 1", "metersPerUnit = 0.01")
    text = text.replace("float physics:mass = 8", "float physics:mass = -8")
    bad = tmp_path / "bad.usda"
    bad.write_text(text)
    assert main(["assets", "check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}: 2 problem(s)" in err
    assert "metersPerUnit is 0.01" in err and "has mass -8.0" in err


def test_author_stairs_writes_a_checked_file(tmp_path, capsys):
    out = tmp_path / "s.usda"
    assert main(["assets", "author", "stairs", "--riser-height", "0.18", "--descent", "--out", str(out)]) == 0
    assert out.is_file()
    assert main(["assets", "check", str(out)]) == 0


def test_author_all_reproduces_committed_assets(tmp_path):
    assert main(["assets", "author", "all", "--root", str(tmp_path)]) == 0
    for path in USD_ASSETS.rglob("*.usda"):
        assert (tmp_path / path.relative_to(USD_ASSETS)).read_bytes() == path.read_bytes()


@pytest.mark.parametrize(
    "argv, message",
    [
        (["demo", "--scripted", "--num-worlds", "0"], "error: --num-worlds must be > 0, got 0"),
        (["demo", "--scripted", "--seconds", "-1"], "error: --seconds must be > 0, got -1.0"),
        (["demo", "--episodes", "0"], "error: --episodes must be > 0, got 0"),
        (["demo", "--policy", "no-such-policy"], "error: --policy no shipped policy 'no-such-policy'"),
        (["assets", "author", "stairs", "--riser-height", "0.01"], "error: --riser-height must be in [0.02, 0.50] m"),
    ],
)
def test_bad_values_give_one_line_error_and_exit_2(argv, message, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(message)


@pytest.mark.slow
def test_demo_reports_each_world(capsys):
    argv = ["demo", "--scripted", "--num-worlds", "2", "--seconds", "3.5", "--riser-heights", "0.1", "--device", "cpu"]
    assert main(argv) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line.startswith("| 0 ") or line.startswith("| 1 ")]
    assert len(rows) == 2
    for row in rows:
        cells = [c.strip() for c in row.strip("|").split("|")]
        assert cells[1] == "0.10"
        fx, fy, fz = (float(v) for v in cells[5].strip("()").split(","))
        assert fx < 0 and abs(fx) > abs(fy)  # the riser pushes the wheel back
        # 0.6 m/s from rest (the balance controller first rolls back to lean in) to the riser 1 m ahead
        assert 1.5 < float(cells[6]) < 3.5
    assert "env-steps/s" in out


def test_console_script_is_installed():
    # beside the interpreter: the README runs .venv/bin/python without activating the venv
    exe = Path(sys.executable).parent / "newton-stairs"
    assert exe.is_file(), exe
    result = subprocess.run([exe, "assets", "--help"], capture_output=True, text=True)
    assert result.returncode == 0 and "check" in result.stdout
