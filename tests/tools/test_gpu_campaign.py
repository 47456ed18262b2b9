"""tools/gpu_campaign.sh: the commands a training phase runs (a stand-in python records them)."""

import shlex
import subprocess

from newton_stairs.config import REPO_ROOT


def _stand_in(tmp_path):
    """A python that records its arguments in calls.txt; the env of a campaign call with it on PATH."""
    bin_dir, calls = tmp_path / "bin", tmp_path / "calls.txt"
    bin_dir.mkdir()
    (bin_dir / "python").write_text(f'#!/bin/sh\necho "$@" >> {shlex.quote(str(calls))}\n')
    (bin_dir / "python").chmod(0o755)
    return calls, {"PATH": f"{bin_dir}:/usr/bin:/bin", "OUT": str(tmp_path / "out"), "NEWTON_STAIRS_COMMIT": "abc1234"}


def test_both_passes_each_pipeline_its_own_extra_flags(tmp_path):
    calls, env = _stand_in(tmp_path)
    out = tmp_path / "out"
    env |= {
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


def test_seed_bipeds_lays_out_each_run_folder_once(tmp_path):
    """SEED_BIPEDS="px0=A px0.75=B": each P_x folder of the prior-knowledge pipeline without a checkpoint gets a
    copy of its own; a folder that already holds one (a later call resuming the campaign) keeps it."""
    calls, env = _stand_in(tmp_path)
    seeds = tmp_path / "committed"
    seeds.mkdir()
    (seeds / "model_2525.pt").write_text("blind")
    (seeds / "model_6525.pt").write_text("scan")
    env["SEED_BIPEDS"] = f"px0={seeds / 'model_2525.pt'} px0.75={seeds / 'model_6525.pt'}"
    runs = tmp_path / "runs" / "gpu" / "prior-knowledge"
    (runs / "px0.75").mkdir(parents=True)
    (runs / "px0.75" / "model_7000.pt").write_text("trained further")

    def call():
        script = str(REPO_ROOT / "tools" / "gpu_campaign.sh")
        return subprocess.run(["bash", script, "prior-knowledge", "7000"], cwd=tmp_path, env=env, check=False)

    assert call().returncode == 0
    assert (runs / "px0" / "model_2525.pt").read_text() == "blind"
    assert sorted(p.name for p in (runs / "px0.75").iterdir()) == ["model_7000.pt"]
    (runs / "px0" / "model_2525.pt").write_text("resumed")
    assert call().returncode == 0
    assert (runs / "px0" / "model_2525.pt").read_text() == "resumed"  # not copied over again
    assert len([line for line in calls.read_text().splitlines() if "reproduce prior-knowledge" in line]) == 2
    assert "seeded runs/gpu/prior-knowledge/px0 with" in (tmp_path / "out" / "prior-knowledge.log").read_text()


def test_seed_students_lays_out_each_student_folder_once(tmp_path):
    """SEED_STUDENTS="ppo/seed0=A gated-ppo-bc/seed0=B" (with SEED_TEACHER and ROOT): each student folder of the
    contact-guided pipeline without a checkpoint gets a copy of its own, the teacher folder the teacher's; a
    folder that already holds one (a later call resuming the campaign) keeps it."""
    calls, env = _stand_in(tmp_path)
    seeds = tmp_path / "committed"
    seeds.mkdir()
    # a committed teacher named as the early campaigns did: its copy is model_<it>.pt, as the resume looks for it
    for name, text in (("teacher_model_2750.pt", "teacher"), ("model_999.pt", "ppo"), ("model_998.pt", "gated")):
        (seeds / name).write_text(text)
    env |= {
        "ROOT": "runs/gpu/cg",
        "SEED_TEACHER": str(seeds / "teacher_model_2750.pt"),
        "SEED_STUDENTS": f"ppo/seed0={seeds / 'model_999.pt'} gated-ppo-bc/seed0={seeds / 'model_998.pt'}",
    }
    root = tmp_path / "runs" / "gpu" / "cg"

    def call():
        script = str(REPO_ROOT / "tools" / "gpu_campaign.sh")
        return subprocess.run(["bash", script, "contact-guided", "2750", "1500"], cwd=tmp_path, env=env, check=False)

    assert call().returncode == 0
    assert (root / "teacher" / "model_2750.pt").read_text() == "teacher"
    assert (root / "ppo" / "seed0" / "model_999.pt").read_text() == "ppo"
    assert (root / "gated-ppo-bc" / "seed0" / "model_998.pt").read_text() == "gated"
    assert not (root / "ppo-bc").exists()  # not seeded: the pipeline trains it from scratch
    (root / "ppo" / "seed0" / "model_999.pt").unlink()
    (root / "ppo" / "seed0" / "model_1200.pt").write_text("resumed")
    assert call().returncode == 0
    assert sorted(p.name for p in (root / "ppo" / "seed0").iterdir()) == ["model_1200.pt"]  # not copied over again
    line = [line for line in calls.read_text().splitlines() if "reproduce contact-guided" in line][-1]
    assert "--root runs/gpu/cg" in line and "--teacher-iterations 2750 --iterations 1500" in line
    log = (tmp_path / "out" / "contact-guided.log").read_text()
    assert "seeded runs/gpu/cg/ppo/seed0 with" in log and "seeded runs/gpu/cg/gated-ppo-bc/seed0 with" in log
    assert "seeded runs/gpu/cg/teacher with" in log
