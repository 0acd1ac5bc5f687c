"""Help a person reads (issue 12, item 7): shell completion, metavars, every level format."""

from __future__ import annotations

import re

import pytest

COMMANDS = ["check", "path", "diff", "config", "bench", "fix"]


def test_shell_completion_is_offered_and_prints_a_script(cli, monkeypatch: pytest.MonkeyPatch) -> None:
    r = cli("--help")
    assert "--install-completion" in r.stdout and "--show-completion" in r.stdout
    # --show-completion is a flag: Typer detects the shell from the process tree, which a run
    # without a parent shell (a background job, some CI runners) does not have. Pin it.
    import typer.completion

    monkeypatch.setattr(typer.completion, "_get_shell_name", lambda: "bash")
    r = cli("--show-completion")
    assert r.exit_code == 0 and "complete" in r.stdout and "COMP_WORDS" in r.stdout, r.output


@pytest.mark.parametrize("command", COMMANDS)
def test_help_shows_readable_metavars(cli, command: str) -> None:
    r = cli(command, "--help")
    assert r.exit_code == 0, r.output
    usage = r.stdout.splitlines()[0]
    assert "{" not in usage, usage
    assert not re.search(r"<(str|int|float|list\[[^\]]*\]|path|Path)>", r.stdout), r.stdout


def test_check_help_names_the_coordinates_and_every_level_format(cli) -> None:
    text = " ".join(cli("check", "--help").stdout.split())
    assert "Usage: root check [OPTIONS] LEVEL..." in text or "check [OPTIONS] LEVEL..." in text
    for fmt in ("text (.txt)", "PNG (.png)", "Tiled (.tmx, .tmj)", "LDtk (.ldtk", "Godot 4", "Ogmo (.json)"):
        assert fmt in text, fmt
    assert "--spawn SPEC" in text and "--goal SPEC" in text and "a cell X,Y" in text and "--engine fast|pairwise" in text and "--image FILE.png" in text
    path = " ".join(cli("path", "--help").stdout.split())
    assert "Tiled (.tmx, .tmj)" in path and "--from X,Y" in path and "--jump-height CELLS" in path
