"""`paastar config`, and `check` / `path` reading the configuration: the nearest file's
settings apply, flags override them, and a bad file is one line ``error: FILE: key: ...``."""

from __future__ import annotations

import json
import shutil
import textwrap
import tomllib
from pathlib import Path

import pytest

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"))
    return path


@pytest.fixture
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A project whose default jump reaches too_high.txt's goal and whose water levels swim."""
    write(
        tmp_path / "paastar.toml",
        """
        fail-on = ["goal", "softlock"]
        [physics]
        jump_height = 6.0
        jump-distance = 6.0
        agent = "1x1"
        [profiles.swim]
        jump_height = 3.0
        [legend]
        solid = ["#", "X"]
        empty = [".", "-", " "]
        one_way = ["="]
        hazard = ["^"]
        spawn = "S"
        goal = "G"
        [legend.png]
        solid = ["#000000"]
        [[overrides]]
        files = "levels/water/*.txt"
        profile = "swim"
    """,
    )
    (tmp_path / "levels" / "water").mkdir(parents=True)
    shutil.copy(EXAMPLES / "too_high.txt", tmp_path / "levels" / "high.txt")
    shutil.copy(EXAMPLES / "too_high.txt", tmp_path / "levels" / "water" / "high.txt")
    monkeypatch.chdir(tmp_path)
    return tmp_path


# paastar config ----------------------------------------------------------------------------


def test_config_text_shows_every_value_and_its_source(cli, project: Path) -> None:
    r = cli("config", "levels/water/high.txt")
    assert r.exit_code == EXIT_OK, r.output
    out = r.stdout
    assert "# configuration: paastar.toml" in out
    lines = {
        line.split("  # ")[0].strip(): line.split("  # ")[-1]
        for line in out.splitlines()
        if "  # " in line
    }
    assert lines['profile = "swim"'] == 'override paastar.toml files="levels/water/*.txt"'
    assert lines["jump_height = 3.0"] == "paastar.toml:[profiles.swim].jump_height"
    assert lines["jump_distance = 6.0"] == "paastar.toml:[physics].jump-distance"
    assert lines["gravity = 50.0"] == "default"
    assert lines['fail-on = ["goal", "softlock"]'] == "paastar.toml:fail-on"
    assert lines['one_way = ["="]'] == "paastar.toml:[legend].one_way"
    assert lines['solid = ["#000000"]'] == "paastar.toml:[legend.png].solid"
    # The output is itself TOML a configuration can start from.
    doc = tomllib.loads(out)
    assert doc["physics"]["jump_height"] == 3.0 and doc["legend"]["png"]["spawn"] == "#00ff00"


def test_config_json_and_command_line_provenance(cli, project: Path) -> None:
    r = cli(
        "config",
        "levels/high.txt",
        "--format",
        "json",
        "--jump-speed",
        "20",
        "--profile",
        "smb-small-mario",
    )
    assert r.exit_code == EXIT_OK, r.output
    doc = json.loads(r.stdout)
    assert doc["level"] == "levels/high.txt" and doc["config"] == "paastar.toml"
    s = doc["settings"]
    assert s["profile"] == {"value": "smb-small-mario", "source": "command line (--profile)"}
    assert s["physics.jump_speed"] == {"value": 20.0, "source": "command line (--jump-speed)"}
    assert s["physics.jump_height"]["value"] is None
    assert s["physics.jump_distance"] == {
        "value": 8.5,
        "source": "preset:smb-small-mario via command line (--profile)",
    }
    assert s["physics.factor"]["value"] == 2
    assert s["legend.png.solid"] == {
        "value": ["#000000"],
        "source": "paastar.toml:[legend.png].solid",
    }
    assert doc["physics"]["jump_speed"] == pytest.approx(20.0)
    assert doc["physics"]["jump_height"] == pytest.approx(20.0**2 / (2 * 49.4))


def test_config_without_a_file_and_with_no_config(cli, project: Path) -> None:
    doc = json.loads(cli("config", "levels/high.txt", "-f", "json", "--no-config").stdout)
    assert doc["config"] is None
    assert {v["source"] for v in doc["settings"].values()} == {"default"}
    elsewhere = write(project / "other" / "mine.toml", "[physics]\njump_height = 2.5\n")
    doc = json.loads(
        cli("config", "levels/high.txt", "-f", "json", "--config", elsewhere).stdout
    )
    assert (
        doc["config"] == "other/mine.toml"
        and doc["settings"]["physics.jump_height"]["value"] == 2.5
    )


def test_config_for_a_level_in_pyproject(cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    write(
        tmp_path / "pyproject.toml",
        "[tool.paastar]\nlegend = 'vglc-smb'\n[tool.paastar.physics]\npreset = 'smb-small-mario'\n",
    )
    monkeypatch.chdir(tmp_path)
    doc = json.loads(cli("config", "world/1-1.txt", "-f", "json").stdout)
    assert doc["config"] == "pyproject.toml"
    assert doc["settings"]["legend"]["source"] == "pyproject.toml:[tool.paastar].legend"
    assert doc["settings"]["physics.bottom"] == {
        "value": "pit",
        "source": "preset:smb-small-mario via pyproject.toml:[tool.paastar.physics].preset",
    }


def test_bad_config_is_exit_2_with_one_line(cli, project: Path) -> None:
    write(project / "paastar.toml", "[physics]\njump_height = 'x'\n")
    r = cli("config", "levels/high.txt")
    assert r.exit_code == EXIT_ERROR, r.output
    assert (
        r.stderr
        == "error: paastar.toml: physics.jump_height: must be a positive number of cells, got 'x'\n"
    )
    write(project / "paastar.toml", "[physics]\njump_hieght = 3\n")
    r = cli("check", "levels/high.txt")
    assert r.exit_code == EXIT_ERROR, r.output
    assert r.stderr.startswith(
        "error: paastar.toml: physics.jump_hieght: unknown key (known: preset, jump_height,"
    )
    assert "Traceback" not in r.output


def test_config_rejects_bad_flags(cli, project: Path) -> None:
    for args, message in (
        (("--legend", "zelda"), "error: --legend: unknown built-in legend 'zelda'"),
        (
            ("--profile", "nope"),
            "error: --profile: no profile 'nope' in paastar.toml or built in (known: default, swim, smb-small-mario, mario-ai-small)",
        ),
        (
            ("--jump-height", "3", "--jump-speed", "3"),
            "error: give --jump-height or --jump-speed, not both",
        ),
        (("--format", "yaml"), "error: --format must be one of table, json"),
    ):
        r = cli("config", "levels/high.txt", *args)
        assert r.exit_code == EXIT_ERROR and r.stderr.startswith(message), (args, r.stderr)


# check and path read it ------------------------------------------------------------------


def check_json(cli, *args: object) -> dict:
    r = cli("check", *args, "--format", "json")
    doc = json.loads(r.stdout)
    doc["_exit"] = r.exit_code
    doc["_stderr"] = r.stderr
    return doc


def test_check_uses_the_nearest_config_and_flags_override_it(cli, project: Path) -> None:
    # The project's 6-cell jump reaches too_high.txt's goal; the water override's swim
    # profile (3 cells) does not.
    doc = check_json(cli, "levels/high.txt", "levels/water/high.txt")
    high, water = doc["files"]
    assert high["goal_status"] == "reachable" and water["goal_status"] == "unreachable"
    assert doc["_exit"] == EXIT_FAIL
    # The command line wins over the file and the override.
    doc = check_json(cli, "levels/high.txt", "levels/water/high.txt", "--jump-height", "6")
    assert [f["goal_status"] for f in doc["files"]] == ["reachable", "reachable"]
    doc = check_json(cli, "levels/high.txt", "--profile", "swim")
    assert doc["files"][0]["goal_status"] == "unreachable"
    doc = check_json(cli, "levels/high.txt", "--no-config")
    assert doc["files"][0]["goal_status"] == "unreachable"  # the built-in 4-cell jump


def test_check_fail_on_from_the_config(cli, project: Path) -> None:
    write(
        project / "levels" / "water" / "paastar.toml",
        "fail-on = 'none'\n[physics]\njump_height = 3.0\n",
    )
    doc = check_json(cli, "levels/water/high.txt")
    assert doc["files"][0]["goal_status"] == "unreachable" and doc["_exit"] == EXIT_OK
    assert check_json(cli, "levels/water/high.txt", "--fail-on", "goal")["_exit"] == EXIT_FAIL


def test_a_bad_config_for_one_level_does_not_stop_the_others(cli, project: Path) -> None:
    write(project / "broken" / "paastar.toml", "[physics]\nagent = 'big'\n")
    shutil.copy(EXAMPLES / "clean.txt", project / "broken" / "clean.txt")
    doc = check_json(cli, "broken/clean.txt", "levels/high.txt")
    assert doc["_exit"] == EXIT_ERROR
    assert (
        doc["_stderr"]
        == "error: broken/paastar.toml: physics.agent: must be WxH in whole cells (for example \"1x2\"), got 'big'\n"
    )
    by_path = {f["path"]: f for f in doc["files"]}
    assert by_path["levels/high.txt"]["goal_status"] == "reachable"
    assert by_path["broken/clean.txt"]["ok"] is False


def test_an_unknown_profile_is_that_files_error(cli, project: Path) -> None:
    write(project / "solo" / "paastar.toml", "[physics]\njump_height = 6.0\n")
    shutil.copy(EXAMPLES / "too_high.txt", project / "solo" / "high.txt")
    r = cli("check", "levels/water/high.txt", "solo/high.txt", "--profile", "swim")
    assert r.exit_code == EXIT_ERROR, r.output
    assert "error: --profile: no profile 'swim' in solo/paastar.toml or built in" in r.stderr


def test_path_uses_the_config_and_the_text_legend(cli, project: Path) -> None:
    write(
        project / "odd" / "paastar.toml",
        "[legend]\nsolid = ['O']\nempty = ['_']\nspawn = 'a'\ngoal = 'b'\n[physics]\njump_height = 2.0\n",
    )
    write(
        project / "odd" / "step.txt",
        """
        ______
        ___b__
        ___O__
        ___O__
        _a_O__
        OOOOOO
    """,
    )
    r = cli("path", "odd/step.txt", "--format", "json")
    assert r.exit_code == EXIT_FAIL, r.output  # a 2-cell jump cannot climb 3 cells
    assert json.loads(r.stdout)["found"] is False
    r = cli("path", "odd/step.txt", "--format", "json", "--jump-height", "3.5")
    assert r.exit_code == EXIT_OK, r.output
    r = cli("path", "odd/step.txt", "--legend", "default")
    assert r.exit_code == EXIT_ERROR and "unknown character '_'" in r.stderr


def test_vglc_legend_and_mario_profile_by_flag(cli, tmp_path: Path) -> None:
    level = write(
        tmp_path / "smb.txt",
        """
        ------------------------
        ------------------------
        ----------------SSS-----
        ------------------------
        ------?-----------------
        -------------<>---------
        ----E--------[]---------
        XXXXXXXXX-----XXXXX--XXX
    """,
    )
    r = cli(
        "check", level, "--legend", "vglc-smb", "--profile", "smb-small-mario", "--format", "json"
    )
    assert r.exit_code == EXIT_OK, r.output
    (f,) = json.loads(r.stdout)["files"]
    assert f["goal_reachable"] is True
    r = cli(
        "path",
        level,
        "--legend",
        "vglc-smb",
        "--profile",
        "smb-small-mario",
        "--jump-distance",
        "4",
    )
    assert r.exit_code == EXIT_FAIL, r.output  # the 5-tile gap needs the preset's distance


def test_png_colour_legend_through_check(cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import numpy as np
    from PIL import Image

    write(
        tmp_path / "paastar.toml",
        "[legend.png]\nsolid = ['#7f7fff']\nspawn = '#ffff00'\ngoal = '#ff00ff'\n",
    )
    W, L, Y, M = (255, 255, 255), (127, 127, 255), (255, 255, 0), (255, 0, 255)
    rows = [[W, W, W, W, W], [Y, W, W, W, M], [L, L, L, L, L]]
    Image.fromarray(np.asarray(rows, dtype=np.uint8)).save(tmp_path / "l.png")
    monkeypatch.chdir(tmp_path)
    r = cli("check", "l.png", "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    (f,) = json.loads(r.stdout)["files"]
    assert f["goal_reachable"] is True  # the light blue floor is solid only through the legend
    r = cli("check", "l.png", "--no-config", "--format", "json")
    (f,) = json.loads(r.stdout)["files"]
    assert (
        f["goal_reachable"] is None and f["goal_status"] == "no-goal"
    )  # by luma: no markers, no floor
