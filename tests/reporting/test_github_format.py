"""``--format github``: workflow-command annotations, one line per finding, nothing else."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK
from paastar_cli.reporting import github_format

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def findings_json(cli, *files) -> list[tuple[str, dict]]:
    doc = json.loads(cli("check", *files, "--format", "json").stdout)
    return [(f["path"], x) for f in doc["files"] for x in f.get("findings", [])]


def unescape_data(text: str) -> str:
    return text.replace("%0A", "\n").replace("%0D", "\r").replace("%25", "%")


def unescape_property(text: str) -> str:
    return unescape_data(text.replace("%3A", ":").replace("%2C", ","))


def parse(line: str) -> tuple[str, dict[str, str], str]:
    """Split one workflow command the way the runner does: ``::cmd k=v,k=v::message``."""
    assert line.startswith("::"), line
    head, message = line[2:].split("::", 1)
    cmd, _, props = head.partition(" ")
    fields = dict(p.split("=", 1) for p in props.split(",")) if props else {}
    return cmd, {k: unescape_property(v) for k, v in fields.items()}, unescape_data(message)


@pytest.fixture
def in_examples(monkeypatch):
    monkeypatch.chdir(EXAMPLES)


def test_unreachable_platform_annotation_is_exact(cli, in_examples) -> None:
    r = cli("check", "unreachable_platform.txt", "--format", "github")
    assert r.exit_code == EXIT_OK, r.output  # PAA003 does not fail the run by default
    lines = r.stdout.splitlines()
    (paa003,) = [x for _, x in findings_json(cli, "unreachable_platform.txt") if x["rule"] == "PAA003"]
    assert paa003["cell"] == [3, 2]
    assert lines[0] == (
        "::warning file=unreachable_platform.txt,line=3,col=4,title=PAA003 unreachable-platform::"
        + paa003["message"]
    )
    assert paa003["message"].startswith("platform 3..6,2 cannot be reached from the spawn")
    # the impossible jump that explains it is a notice at its take-off cell 3,8
    assert lines[1].startswith("::notice file=unreachable_platform.txt,line=9,col=4,title=PAA004 impossible-jump::")


def test_one_line_per_finding_in_file_order_and_levels_map(cli, in_examples) -> None:
    files = ["softlock_pit.txt", "unreachable_platform.txt", "too_high.png", "clean.txt"]
    r = cli("check", *files, "--format", "github")
    assert r.exit_code == EXIT_FAIL, r.output  # PAA001 and PAA002 fail the run by default
    expected = findings_json(cli, *files)
    lines = r.stdout.splitlines()
    assert len(lines) == len(expected) and lines
    level_cmd = {"error": "error", "warning": "warning", "note": "notice"}
    for line, (path, f) in zip(lines, expected):
        cmd, props, message = parse(line)
        assert cmd == level_cmd[f["level"]]
        assert props == {
            "file": path,
            "line": str(f["cell"][1] + 1),
            "col": str(f["cell"][0] + 1),
            "title": f"{f['rule']} {f['name']}",
        }
        assert message == f["message"]
    assert lines[0].startswith("::error file=softlock_pit.txt,line=12,col=8,title=PAA002 softlock::")
    assert any(x.startswith("::error file=too_high.png,line=3,col=15,title=PAA001 goal-unreachable::") for x in lines)


@pytest.mark.parametrize("level", ["clean.txt", "clean.png", "detour.txt"])
def test_clean_level_prints_nothing(cli, in_examples, level) -> None:
    r = cli("check", level, "--format", "github")
    assert r.exit_code == EXIT_OK, r.output
    assert r.stdout == ""


def test_findings_that_do_not_fail_still_annotate_but_exit_zero(cli, in_examples) -> None:
    r = cli("check", "softlock_pit.txt", "--format", "github", "--fail-on", "none")
    assert r.exit_code == EXIT_OK, r.output
    assert r.stdout.startswith("::error file=softlock_pit.txt,line=12,col=8,")


def test_load_errors_are_annotations_with_their_position(cli, tmp_path, monkeypatch) -> None:
    shutil.copy(EXAMPLES / "clean.txt", tmp_path / "good.txt")
    shutil.copy(EXAMPLES / "softlock_pit.txt", tmp_path / "pit.txt")
    (tmp_path / "bad.txt").write_text("..S..\n##Z##\n")
    (tmp_path / "fake.png").write_text("not an image\n")
    monkeypatch.chdir(tmp_path)
    r = cli("check", "pit.txt", "bad.txt", "missing.txt", "fake.png", "good.txt", "--format", "github")
    assert r.exit_code == EXIT_ERROR, r.output
    lines = r.stdout.splitlines()
    assert lines[0].startswith("::error file=pit.txt,line=12,col=8,title=PAA002 softlock::")
    from paastar_cli.levels.text import DEFAULT_LEGEND

    assert lines[1] == (
        f"::error file=bad.txt,line=2,col=3::unknown character 'Z' (legend has {DEFAULT_LEGEND.describe()})"
    )
    assert lines[2] == "::error file=missing.txt::no such file"
    assert lines[3] == "::error file=fake.png::not a PNG image"
    assert len(lines) == 4  # good.txt is clean: nothing for it
    assert "error: bad.txt:2:3: unknown character" in r.stderr  # stderr keeps its one line per error


def test_properties_and_messages_are_escaped() -> None:
    line = github_format.annotation(
        "note", "dir,1/a:b%c.txt", "50% done\r\nnext: x, y", line=3, col=7, title="T: a, b"
    )
    assert line == "::notice file=dir%2C1/a%3Ab%25c.txt,line=3,col=7,title=T%3A a%2C b::50%25 done%0D%0Anext: x, y"
    assert parse(line) == ("notice", {"file": "dir,1/a:b%c.txt", "line": "3", "col": "7", "title": "T: a, b"},
                           "50% done\r\nnext: x, y")


def test_odd_file_names_round_trip(cli, tmp_path, monkeypatch) -> None:
    name = "world 1,a:b%c.txt"
    shutil.copy(EXAMPLES / "unreachable_platform.txt", tmp_path / name)
    monkeypatch.chdir(tmp_path)
    r = cli("check", name, "--format", "github")
    assert r.exit_code == EXIT_OK, r.output
    first = r.stdout.splitlines()[0]
    assert first.startswith("::warning file=world 1%2Ca%3Ab%25c.txt,line=3,col=4,")
    assert parse(first)[1]["file"] == name


def test_absolute_paths_under_the_working_directory_become_relative(cli, monkeypatch) -> None:
    monkeypatch.chdir(EXAMPLES.parent)
    r = cli("check", EXAMPLES / "softlock_pit.txt", "--format", "github")
    assert r.stdout.startswith("::error file=examples/softlock_pit.txt,line=12,col=8,")


def test_path_annotates_only_when_no_path_is_found(cli, in_examples) -> None:
    r = cli("path", "too_high.txt", "--format", "github")
    assert r.exit_code == EXIT_FAIL, r.output
    (line,) = r.stdout.splitlines()
    cmd, props, message = parse(line)
    assert cmd == "error"
    assert props == {"file": "too_high.txt", "line": "3", "col": "15", "title": "PAA001 goal-unreachable"}
    assert message.startswith("not traversable: 14,2 cannot be reached from 1,7")
    r = cli("path", "detour.txt", "--format", "github")
    assert (r.exit_code, r.stdout) == (EXIT_OK, "")


def test_path_search_limit_is_an_error_with_the_search_limit_rule(cli, in_examples) -> None:
    r = cli("path", "detour.txt", "--format", "github", "--max-states", "3")
    assert r.exit_code == EXIT_FAIL, r.output
    (line,) = r.stdout.splitlines()
    cmd, props, message = parse(line)
    assert cmd == "error" and props["title"] == "PAA005 search-limit"
    assert message.startswith("unknown:")


def test_formats_are_listed_in_help(cli) -> None:
    r = cli("check", "--help")
    assert "github" in r.stdout and "sarif" in r.stdout
