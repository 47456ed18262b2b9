"""tools/gpu_slim_tree.sh: results/ and policies/ out of the tree for a GPU session, the kept files back, and back."""

import shutil
import subprocess

from newton_stairs.config import REPO_ROOT


def _tree(root):
    return sorted(str(p.relative_to(root)) for p in root.rglob("*") if p.is_file() and ".git" not in p.parts)


def _run(repo, stash, *args, force=False):
    env = {"PATH": "/usr/bin:/bin", "STASH": str(stash), **({"FORCE": "1"} if force else {})}
    return subprocess.run(
        ["bash", "tools/gpu_slim_tree.sh", *args], cwd=repo, env=env, capture_output=True, text=True, check=False
    )


def test_out_keeps_the_named_files_and_back_restores_the_tree(tmp_path):
    repo, stash = tmp_path / "repo", tmp_path / "stash"
    (repo / "tools").mkdir(parents=True)
    shutil.copy(REPO_ROOT / "tools" / "gpu_slim_tree.sh", repo / "tools")
    for path in ("results/a/checkpoints/model.pt", "results/a/curves.json", "results/b.json", "policies/p/policy.pt"):
        (repo / path).parent.mkdir(parents=True, exist_ok=True)
        (repo / path).write_text(path)
    subprocess.run(["git", "init", "-q"], cwd=repo, check=True)
    subprocess.run(["git", "add", "."], cwd=repo, check=True)
    before = _tree(repo)

    out = _run(repo, stash, "out", "results/a/checkpoints")
    assert out.returncode == 0, out.stderr
    assert _tree(repo) == ["results/a/checkpoints/model.pt", "tools/gpu_slim_tree.sh"]
    assert (stash / "results" / "b.json").is_file() and (stash / "policies" / "p" / "policy.pt").is_file()
    # slimmed already; KEEP outside results/ and policies/
    assert _run(repo, stash, "out").returncode == 2
    assert _run(tmp_path / "repo", tmp_path / "other", "out", "tools").returncode == 2

    # a new file the stash lacks: refused (it would be lost), then dropped with FORCE=1
    (repo / "results" / "new.json").write_text("{}")
    refused = _run(repo, stash, "back")
    assert refused.returncode == 2 and "results/new.json" in refused.stderr
    assert _run(repo, stash, "back", force=True).returncode == 0
    assert _tree(repo) == before and not stash.exists()
    assert _run(repo, stash, "back").returncode == 2  # nothing stashed
