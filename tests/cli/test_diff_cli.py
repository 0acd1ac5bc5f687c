"""`paastar diff OLD NEW` and `paastar diff --rev REV LEVEL`."""

from __future__ import annotations

import json
import shutil
import subprocess
from pathlib import Path

import pytest

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def filled(text: str) -> str:
    """softlock_pit with its pit filled level with the plateaus: no soft-lock."""
    return "\n".join((line[:7] + "####" + line[11:]) if line.startswith("#######....") else line for line in text.splitlines()) + "\n"


@pytest.fixture
def versions(tmp_path: Path) -> tuple[Path, Path]:
    broken = tmp_path / "old.txt"
    fixed = tmp_path / "new.txt"
    broken.write_text((EXAMPLES / "softlock_pit.txt").read_text())
    fixed.write_text(filled(broken.read_text()))
    return broken, fixed


def test_a_new_softlock_is_a_failing_regression(cli, versions) -> None:
    fixed, broken = versions[1], versions[0]
    r = cli("diff", fixed, broken, "--format", "json")
    assert r.exit_code == EXIT_FAIL, r.output
    doc = json.loads(r.stdout)
    assert [c["rule"] for c in doc["regressions"]] == ["PAA002"]
    assert doc["failing"] is True


def test_fixing_it_is_an_improvement_and_passes(cli, versions) -> None:
    r = cli("diff", *versions)
    assert r.exit_code == EXIT_OK, r.output
    assert "improvement" in r.stdout and "PAA002" in r.stdout


def test_identical_versions(cli, versions) -> None:
    r = cli("diff", versions[0], versions[0])
    assert r.exit_code == EXIT_OK and "no change in reachability" in r.stdout


def test_fail_on_narrows_what_fails(cli, versions) -> None:
    cli.expect(EXIT_OK, "diff", versions[1], versions[0], "--fail-on", "goal")
def git(*args: str, cwd: Path) -> None:
    subprocess.run(["git", *args], cwd=cwd, check=True, capture_output=True)


@pytest.mark.skipif(shutil.which("git") is None, reason="needs git")
def test_rev_compares_with_the_committed_version(cli, tmp_path: Path) -> None:
    repo = tmp_path / "levels"
    repo.mkdir()
    git("init", "-q", cwd=repo)
    git("config", "user.email", "t@example.com", cwd=repo)
    git("config", "user.name", "t", cwd=repo)
    level = repo / "pit.txt"
    level.write_text(filled((EXAMPLES / "softlock_pit.txt").read_text()))
    git("add", "pit.txt", cwd=repo)
    git("commit", "-qm", "fixed level", cwd=repo)
    level.write_text((EXAMPLES / "softlock_pit.txt").read_text())  # the edit digs the pit
    r = cli("diff", "--rev", "HEAD", level, "--format", "json")
    assert r.exit_code == EXIT_FAIL, r.output
    doc = json.loads(r.stdout)
    assert doc["old"] == f"{level}@HEAD"
    assert [c["rule"] for c in doc["regressions"]] == ["PAA002"]
    # A level that did not exist at the revision: everything wrong with it is new.
    new = repo / "new.txt"
    new.write_text((EXAMPLES / "too_high.txt").read_text())
    r = cli("diff", "--rev", "HEAD", new, "--format", "json")
    assert r.exit_code == EXIT_FAIL, r.output
    assert "PAA001" in [c["rule"] for c in json.loads(r.stdout)["regressions"]]
    r = cli("diff", "--rev", "no-such-rev", level)
    assert r.exit_code == EXIT_ERROR and "not a commit" in r.stderr


def test_rev_outside_a_repository_is_a_usage_error(cli, tmp_path: Path) -> None:
    level = tmp_path / "x.txt"
    level.write_text("S..G\n####\n")
    r = cli("diff", "--rev", "HEAD", level)
    assert r.exit_code == EXIT_ERROR, r.output
    assert "git" in r.stderr and r.stderr.count("\n") == 1


def test_usage_errors(cli, versions) -> None:
    r = cli("diff", versions[0])
    assert r.exit_code == EXIT_ERROR and "OLD and NEW" in r.stderr
    r = cli("diff", versions[0], versions[1], "--format", "xml")
    assert r.exit_code == EXIT_ERROR and "unknown format" in r.stderr


def test_sarif_and_github_report_diff_through_the_same_reporter(cli, versions) -> None:
    """Every format supports diff: a new soft-lock is a PAA002 result in SARIF (with the
    run's exit code) and an annotation in GitHub's format; the fix is a note."""
    fixed, broken = versions[1], versions[0]
    r = cli("diff", fixed, broken, "--format", "sarif")
    assert r.exit_code == EXIT_FAIL, r.output
    run = json.loads(r.stdout)["runs"][0]
    assert [(x["ruleId"], x["properties"]["kind"]) for x in run["results"]] == [("PAA002", "regression")]
    assert run["invocations"][0]["exitCode"] == EXIT_FAIL
    assert run["results"][0]["locations"][0]["physicalLocation"]["artifactLocation"]["uri"].endswith("old.txt")
    r = cli("diff", fixed, broken, "--format", "github")
    assert r.exit_code == EXIT_FAIL
    assert r.stdout.startswith("::error ") and "title=PAA002 softlock" in r.stdout
    r = cli("diff", broken, fixed, "--format", "github")
    assert r.exit_code == EXIT_OK
    assert r.stdout.startswith("::notice ") and "improvement" in r.stdout
