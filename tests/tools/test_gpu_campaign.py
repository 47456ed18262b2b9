"""tools/gpu_campaign.sh: the commands a training phase runs (a stand-in python records them)."""

import shlex
import subprocess

from newton_stairs.config import REPO_ROOT


def test_both_passes_each_pipeline_its_own_extra_flags(tmp_path):
    bin_dir, out, calls = tmp_path / "bin", tmp_path / "out", tmp_path / "calls.txt"
    bin_dir.mkdir()
    (bin_dir / "python").write_text(f'#!/bin/sh\necho "$@" >> {shlex.quote(str(calls))}\n')
    (bin_dir / "python").chmod(0o755)
    env = {
        "PATH": f"{bin_dir}:/usr/bin:/bin",
        "OUT": str(out),
        "NEWTON_STAIRS_COMMIT": "abc1234",
        "CAMPAIGN_EXTRA": "--algo-cfg.matmul-precision high",
        "CG_EXTRA": "--algo-cfg.learning-rate 0.0005",
        "PK_EXTRA": "--algo-cfg.entropy-coef 0.01",
        "JOBS": "3",
    }
    done = subprocess.run(
        ["bash", str(REPO_ROOT / "tools" / "gpu_campaign.sh"), "both", "700", "3000", "4000", "1000", "200"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
    lines = calls.read_text().splitlines()
    cg = [line for line in lines if "reproduce contact-guided" in line]
    pk = [line for line in lines if "reproduce prior-knowledge" in line]
    assert len(cg) == 1 and len(pk) == 1, lines
    assert "--teacher-iterations 700 --iterations 3000 --episodes 1000" in cg[0]
    assert "--iterations 4000 --episodes 200" in pk[0] and "--jobs 3" in pk[0]
    assert cg[0].endswith("--algo-cfg.matmul-precision high --algo-cfg.learning-rate 0.0005")
    assert pk[0].endswith("--algo-cfg.matmul-precision high --algo-cfg.entropy-coef 0.01")
    assert (out / "gpu.txt").read_text().strip().endswith("abc1234")
    assert (out / "both.log").is_file() and (out / "both.tgz").is_file()
