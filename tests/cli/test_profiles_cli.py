"""Several characters in one run (issue 10, item 5): ``--profile`` repeated and ``profile = [...]``
/ ``profiles = [...]`` in the configuration. Each level is checked under every profile; every
format names the profile of each result and finding; failing under any profile fails the run;
a run under one profile writes what it always wrote."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"

# A one-tile-high gap under a block: a 1x1 body walks through, a 1x2 one (big Mario, two
# tiles tall in Super Mario Bros.) cannot, and cannot climb over the block either (the
# row above it is one tile under the ceiling).
GAP = """\
#############
#...........#
#....###....#
#S.........G#
#############
"""
# The goal on a ledge five rows above the spawn: the default jump (4 cells) falls short, a
# 6-cell jump reaches it.
HIGH = """\
......G...
......#...
..........
..........
..........
S.........
##########
"""
PROFILES = """\
[profiles.big]
agent = "1x2"

[profiles.high]
jump_height = 6.0
"""


def _level(tmp_path: Path, text: str, config: str = PROFILES, name: str = "level.txt") -> Path:
    (tmp_path / "paastar.toml").write_text(config)
    p = tmp_path / name
    p.write_text(text)
    return p


def _json(cli, *args) -> tuple[dict, int]:
    r = cli("check", *args, "--format", "json", "--no-timings")
    return json.loads(r.stdout), r.exit_code


def test_big_body_cannot_pass_the_one_tile_gap_that_the_small_one_walks(cli, tmp_path) -> None:
    level = _level(tmp_path, GAP)
    doc, code = _json(cli, level, "--profile", "default", "--profile", "big")
    assert code == EXIT_FAIL  # failing under any profile fails the run
    small, big = doc["files"]
    assert (small["profile"], small["goal_status"], small["ok"]) == ("default", "reachable", True)
    assert (big["profile"], big["goal_status"], big["ok"]) == ("big", "unreachable", False)
    assert doc["summary"]["profiles"] == ["default", "big"]
    assert doc["summary"]["files"] == 2 and doc["summary"]["failed"] == 1
    # every finding names the profile it was found under
    assert {f["profile"] for f in small["findings"]} == {"default"}
    assert "PAA001" in [f["rule"] for f in big["findings"] if f["profile"] == "big"]
    # under the small body alone the run passes
    assert cli("check", level, "--profile", "default").exit_code == EXIT_OK


def test_a_higher_jump_reaches_what_the_base_profile_cannot(cli, tmp_path) -> None:
    level = _level(tmp_path, HIGH)
    doc, code = _json(cli, level, "--profile", "high", "--profile", "default")
    assert code == EXIT_FAIL
    assert [(f["profile"], f["goal_status"]) for f in doc["files"]] == [
        ("high", "reachable"), ("default", "unreachable"),
    ]
    r = cli("check", level, "--profile", "high", "--profile", "default")
    assert r.exit_code == EXIT_FAIL, r.output
    # the table says which profile reaches the goal and which does not
    row = next(line for line in r.stdout.splitlines() if "goal 6,0" in line)
    assert row.index("high") < row.index("default"), r.stdout
    assert "findings in" in r.stdout and "under profile default" in r.stdout
    assert "under profile high" not in r.stdout.split("findings in", 1)[1].split("\n", 1)[0]
    assert cli("check", level, "--profile", "high").exit_code == EXIT_OK


def test_the_configuration_lists_the_profiles(cli, tmp_path) -> None:
    # ``profile = [...]`` beside [profiles.NAME] tables (TOML: top-level keys come first)
    level = _level(tmp_path, HIGH, 'profile = ["high", "default"]\n' + PROFILES)
    doc, code = _json(cli, level)
    assert code == EXIT_FAIL
    assert [f["profile"] for f in doc["files"]] == ["high", "default"]
    # ``profiles = [...]`` names built-in ones when the file defines none
    (tmp_path / "paastar.toml").write_text('profiles = ["default", "smb-small-mario"]\n')
    doc, _ = _json(cli, level)
    assert [f["profile"] for f in doc["files"]] == ["default", "smb-small-mario"]
    # --profile on the command line replaces the configuration's list
    doc, _ = _json(cli, level, "--profile", "smb-small-mario")
    assert "profile" not in doc["files"][0] and len(doc["files"]) == 1


def test_each_profile_result_is_the_run_under_that_profile_alone(cli, tmp_path) -> None:
    level = _level(tmp_path, GAP)
    both, _ = _json(cli, level, "--profile", "default", "--profile", "big")
    for result in both["files"]:
        alone, _ = _json(cli, level, "--profile", result["profile"])
        (single,) = alone["files"]
        stripped = {k: v for k, v in result.items() if k != "profile"}
        stripped["findings"] = [{k: v for k, v in f.items() if k != "profile"} for f in stripped["findings"]]
        assert stripped == single


def test_one_profile_writes_what_it_always_wrote(cli, tmp_path) -> None:
    """No profile column, key or label when one profile is checked, however it is chosen."""
    level = _level(tmp_path, GAP)
    outputs = {}
    for how, args, config in (
        ("flag", ("--profile", "big"), PROFILES),
        ("config", (), 'profile = "big"\n' + PROFILES),
        ("one-item list", (), 'profile = ["big"]\n' + PROFILES),
    ):
        (tmp_path / "paastar.toml").write_text(config)
        for fmt in ("table", "json", "sarif", "github"):
            r = cli("check", level, *args, "--format", fmt, "--no-timings")
            assert r.exit_code == EXIT_FAIL, r.output
            assert "profile big" not in r.stdout and '"profile"' not in r.stdout, (how, fmt, r.stdout)
            outputs.setdefault(fmt, set()).add(r.stdout)
    assert all(len(v) == 1 for v in outputs.values())  # byte-identical however chosen
    table = cli("check", level, "--profile", "big", "--no-timings").stdout
    assert "┃ profile" not in table and "1 of 1 file(s) fail" in table


def test_every_format_names_the_profile_of_each_finding(cli, tmp_path) -> None:
    level = _level(tmp_path, GAP)
    args = (level, "--profile", "default", "--profile", "big", "--no-timings")
    gh = cli("check", *args, "--format", "github").stdout.splitlines()
    assert gh and all("[profile default]" in line or "[profile big]" in line for line in gh), gh
    assert any("title=PAA001 goal-unreachable (big)" in line for line in gh), gh
    sarif = json.loads(cli("check", *args, "--format", "sarif").stdout)
    results = sarif["runs"][0]["results"]
    assert results and all(r["properties"]["profile"] in ("default", "big") for r in results)
    assert all(r["message"]["text"].startswith(f"[profile {r['properties']['profile']}] ") for r in results)
    table = cli("check", *args).stdout
    assert "under profile default" in table and "under profile big" in table
    assert "┃ profile" in table and "1 of 2 check(s) of a file under a profile fail" in table
    site = tmp_path / "site"
    r = cli("check", *args, "--html", site)
    assert r.exit_code == EXIT_FAIL, r.output
    pages = sorted((site / "levels").glob("*.html"))
    assert [p.name for p in pages] == ["001-level.txt-default.html", "002-level.txt-big.html"]
    big = pages[1].read_text()
    assert "profile big</h1>" in big and "[profile big]</b> goal 11,3 cannot be reached" in big
    index = (site / "index.html").read_text()
    assert "level.txt — profile default" in index and "level.txt — profile big" in index


def test_pictures_get_one_file_per_profile(cli, tmp_path) -> None:
    level = _level(tmp_path, GAP)
    out = tmp_path / "pics"
    cli.expect(EXIT_FAIL, "check", level, "--profile", "default", "--profile", "big", "--image-dir", out)
    assert sorted(p.name for p in out.glob("*.png")) == ["level.big.png", "level.default.png"]


def test_a_bad_profile_is_that_profiles_error_and_the_others_are_checked(cli, tmp_path) -> None:
    level = _level(tmp_path, HIGH)
    r = cli("check", level, "--profile", "high", "--profile", "nosuch", "--format", "json")
    assert r.exit_code == EXIT_ERROR
    doc = json.loads(r.stdout)
    assert [(f["profile"], f["ok"]) for f in doc["files"]] == [("high", True), ("nosuch", False)]
    assert "no profile 'nosuch'" in doc["files"][1]["error"]
    assert "(under profile nosuch)" in r.stderr


def test_commands_of_one_profile_ask_for_one(cli, tmp_path) -> None:
    level = _level(tmp_path, HIGH, 'profile = ["high", "default"]\n' + PROFILES)
    r = cli("path", level)
    assert r.exit_code == EXIT_ERROR
    assert "lists 2 profiles (high, default); only check runs several: give --profile NAME" in r.stderr
    cli.expect(EXIT_OK, "path", level, "--profile", "high")


def test_bad_profile_lists_in_the_configuration_and_on_the_command_line(cli, tmp_path) -> None:
    level = _level(tmp_path, HIGH, 'profile = []\n' + PROFILES)
    assert "must name at least one profile" in cli("check", level).stderr
    (tmp_path / "paastar.toml").write_text('profile = ["high", "high"]\n' + PROFILES)
    assert "names a profile twice" in cli("check", level).stderr
    (tmp_path / "paastar.toml").write_text(PROFILES)
    r = cli("check", level, "--profile", "big", "--profile", "big")
    assert r.exit_code == EXIT_ERROR and "named twice" in r.stderr


# The examples' verdicts under the default profile, as they were before profiles could be
# repeated and coyote time was modelled (issue 10): neither may change a default result.
EXAMPLE_VERDICTS = {
    "clean.txt": ("reachable", 0, 0, []),
    "detour.txt": ("reachable", 0, 0, []),
    "softlock_pit.txt": ("reachable", 0, 1, ["PAA002"]),
    "too_high.txt": ("unreachable", 2, 0, ["PAA001", "PAA003", "PAA003", "PAA004"]),
    "unreachable_platform.txt": ("reachable", 2, 0, ["PAA003", "PAA004"]),
}


def test_the_examples_default_verdicts_are_unchanged(cli) -> None:
    files = sorted(EXAMPLES.glob("*.txt"))
    assert [f.name for f in files] == sorted(EXAMPLE_VERDICTS)
    for args in ((), ("--coyote-time", "0")):
        doc, _ = _json(cli, *files, *args)
        got = {
            Path(f["path"]).name: (
                f["goal_status"], len(f["unreachable_ledges"]), len(f["softlocks"]),
                sorted(x["rule"] for x in f["findings"]),
            )
            for f in doc["files"]
        }
        assert got == EXAMPLE_VERDICTS, args


def test_a_stepped_profile_composes_with_a_closed_form_one(cli) -> None:
    """The profiles are resolved one by one, so a stepped built-in (``mario-ai-small``, its own
    engine) runs beside a closed-form one. Runs once that profile is selectable with
    ``--profile`` and its example level is in the tree (the stepped engine's branch)."""
    from paastar_cli import presets

    level = EXAMPLES / "mario-ai" / "gaps.txt"
    if "mario-ai-small" not in presets.PROFILES or not level.exists():
        pytest.skip("mario-ai-small is not selectable with --profile in this tree yet")
    doc, code = _json(cli, level, "--profile", "smb-small-mario", "--profile", "mario-ai-small")
    assert code == EXIT_OK
    assert [(f["profile"], f["engine"]) for f in doc["files"]] == [
        ("smb-small-mario", "fast"), ("mario-ai-small", "stepped"),
    ]
    assert all(f["goal_status"] == "reachable" for f in doc["files"])


def test_a_profile_in_error_keeps_its_place_and_is_not_called_the_same(cli, tmp_path) -> None:
    # Review finding: the errored profile trailed the table, and the run still said "every
    # profile reaches the same targets" though one was never checked.
    level = _level(tmp_path, HIGH)
    r = cli("check", level, "--profile", "nosuch", "--profile", "high", "--profile", "default", "--no-timings")
    assert r.exit_code == EXIT_ERROR, r.output
    summary = r.stdout.split("└", 1)[0]  # the summary table (the first one)
    rows = [ln for ln in summary.splitlines() if "level.txt" in ln and "│" in ln]
    assert [next(p for p in ("nosuch", "high", "default") if f" {p} " in ln) for ln in rows] == ["nosuch", "high", "default"]
    assert "every profile reaches the same targets" not in r.stdout
    assert "not compared (could not be checked): nosuch on" in r.stdout
    # All checked and alike: the old line.
    same = cli.expect(EXIT_OK, "check", EXAMPLES / "clean.txt", "--profile", "smb-small-mario", "--profile", "default")
    assert "every profile reaches the same targets" in same.stdout


def test_the_html_index_counts_levels_not_checks_and_names_the_profiles(cli, tmp_path) -> None:
    level = _level(tmp_path, GAP)
    site = tmp_path / "site"
    cli.expect(EXIT_FAIL, "check", level, "--profile", "default", "--profile", "big", "--html", site)
    index = (site / "index.html").read_text()
    assert "1 level under 2 profiles (default, big): 2 checks:" in index
    assert "2 levels" not in index
