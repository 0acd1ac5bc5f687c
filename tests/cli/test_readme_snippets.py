"""README snippets work as written (issue 12, item 8): the pre-commit ``repo: local`` hook
runs the installed paastar on a level repository; no snippet names a tag that does not exist."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()
EXAMPLES = ROOT / "examples"


def _yaml_blocks() -> list[str]:
    return re.findall(r"```yaml\n(.*?)```", README, re.S)


def test_the_local_hook_snippet_is_in_the_readme() -> None:
    local = [b for b in _yaml_blocks() if "repo: local" in b]
    assert len(local) == 1 and "language: system" in local[0] and "entry: paastar check" in local[0]


def test_no_snippet_pins_a_tag_the_repository_does_not_have() -> None:
    tags = subprocess.run(["git", "tag"], cwd=ROOT, capture_output=True, text=True).stdout.split()
    for block in _yaml_blocks():
        for rev in re.findall(r"^\s*rev:\s*(\S+)", block, re.M):
            assert rev in tags or re.fullmatch(r"[0-9a-f]{7,40}", rev), rev
    assert "pip install paastar\n" not in README  # not on PyPI


@pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")
def test_the_local_hook_runs_as_written(tmp_path: Path) -> None:
    pytest.importorskip("pre_commit")
    (block,) = [b for b in _yaml_blocks() if "repo: local" in b]
    repo = tmp_path / "levels-repo"
    (repo / "levels").mkdir(parents=True)
    (repo / ".pre-commit-config.yaml").write_text(block)
    shutil.copy(EXAMPLES / "too_high.txt", repo / "levels" / "broken.txt")
    shutil.copy(EXAMPLES / "clean.txt", repo / "levels" / "clean.txt")
    (repo / "README.txt").write_text("not a level\n")  # outside levels/: the snippet's files: skips it
    # "the paastar on PATH": this checkout's, as `pip install .` would put it there.
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    shim = bin_dir / "paastar"
    shim.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m paastar_cli "$@"\n')
    shim.chmod(0o755)
    env = {**os.environ, "PATH": f"{bin_dir}{os.pathsep}{os.environ['PATH']}", "PYTHONPATH": str(ROOT),
           "PRE_COMMIT_HOME": str(tmp_path / "pc-home"), "GIT_AUTHOR_NAME": "t", "GIT_AUTHOR_EMAIL": "t@t",
           "GIT_COMMITTER_NAME": "t", "GIT_COMMITTER_EMAIL": "t@t", "COLUMNS": "200"}

    def git(*args: str) -> None:
        subprocess.run(["git", "-c", "init.defaultBranch=main", "-c", "commit.gpgsign=false", *args],
                       cwd=repo, env=env, check=True, capture_output=True)

    def run() -> subprocess.CompletedProcess:
        return subprocess.run([sys.executable, "-m", "pre_commit", "run", "--all-files", "--color", "never"],
                              cwd=repo, env=env, capture_output=True, text=True, timeout=300)

    git("init", "-q")
    git("add", "-A")
    git("commit", "-qm", "levels")
    r = run()
    assert r.returncode == 1, r.stdout + r.stderr
    assert "PAA001 goal-unreachable" in r.stdout and "levels/broken.txt" in r.stdout
    assert "README.txt" not in r.stdout
    shutil.copy(EXAMPLES / "clean.txt", repo / "levels" / "broken.txt")
    git("add", "-A")
    git("commit", "-qm", "fixed")
    r = run()
    assert r.returncode == 0, r.stdout + r.stderr


def test_the_readme_pictures_can_be_regenerated_as_it_says() -> None:
    # "regenerate with `paastar check examples/NAME.txt --image docs/images/NAME.check.png`":
    # paastar replaces only pictures it wrote (their Software text chunk), so every shipped
    # picture must carry it, or the command the README gives refuses to run.
    from paastar_cli.pipeline import written_by_paastar

    assert "--image\ndocs/images/NAME.check.png" in README or "--image docs/images/NAME.check.png" in README
    images = ROOT / "docs" / "images"  # the check and path pictures (a benchmark's plot is not one)
    pictures = sorted([*images.glob("*.check.png"), *images.glob("*.path.png")])
    assert pictures
    assert [p.name for p in pictures if not written_by_paastar(p)] == []
