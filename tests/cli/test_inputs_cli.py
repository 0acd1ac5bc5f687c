"""``paastar path --inputs FILE``: the input script through the CLI. The file replays to the
goal by itself, --verify judges the same script, and bad targets are refused."""

from __future__ import annotations

import csv
import json
from pathlib import Path

from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK
from paastar_cli.levels import load_level
from paastar_cli.physics import resolve_profile
from paastar_cli.search.filters.jump_trajectory_exact import exact_chain_set
from paastar_cli.search.problem import Problem
from paastar_cli.sim.inputs_script import InputScript, replay_script

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
def test_json_script_replays_to_the_goal_and_is_what_verify_judged(tmp_path: Path, cli) -> None:
    out = tmp_path / "route.json"
    r = cli("path", EXAMPLES / "clean.txt", "--inputs", out, "--verify", "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    verify = json.loads(r.stdout)["verify"]
    script = InputScript.from_json(json.loads(out.read_text()))
    assert verify["executed"] and verify["inputs"]["reached"]
    assert verify["inputs"]["ticks"] == len(script.ticks)
    assert verify["inputs"]["tick_rate"] == script.tick_rate == 240.0
    level = load_level(EXAMPLES / "clean.txt")
    problem = Problem(level, resolve_profile(), chains=exact_chain_set())
    replay = replay_script(problem, script)
    assert replay.reached and replay.first_deviation is None
    assert list(replay.end) == verify["inputs"]["end"]
    assert script.to_cell == tuple(level.goal)
    assert any("jump" in t.buttons for t in script.ticks)


def test_csv_script_has_a_row_per_tick(tmp_path: Path, cli) -> None:
    out = tmp_path / "route.csv"
    r = cli("path", EXAMPLES / "softlock_pit.txt", "--inputs", out)
    assert r.exit_code == EXIT_OK, r.output
    rows = list(csv.DictReader(out.open()))
    assert [int(row["tick"]) for row in rows] == list(range(len(rows)))
    assert len(rows) > 100 and {row["jump"] for row in rows} == {"0", "1"}
    assert oct(out.stat().st_mode & 0o777) != oct(0o600)  # a plain file's mode, not mkstemp's


def test_no_path_writes_no_script(tmp_path: Path, cli) -> None:
    out = tmp_path / "route.json"
    r = cli("path", EXAMPLES / "too_high.txt", "--inputs", out)
    assert r.exit_code == EXIT_FAIL
    assert not out.exists()
    assert "no input script written" in r.stderr


def test_bad_targets_are_refused_before_any_work(tmp_path: Path, cli) -> None:
    level = tmp_path / "level.txt"
    level.write_text((EXAMPLES / "clean.txt").read_text())
    for target, message in (
        (tmp_path / "route.txt", "writes a .json or .csv file"),
        (tmp_path / "nowhere" / "route.json", "folder does not exist"),
    ):
        r = cli("path", level, "--inputs", target)
        assert r.exit_code == EXIT_ERROR, r.output
        assert message in r.stderr and r.stderr.startswith("error: ")
    (tmp_path / "dir.json").mkdir()
    r = cli("path", level, "--inputs", tmp_path / "dir.json")
    assert r.exit_code == EXIT_ERROR and "is a directory" in r.stderr
    assert level.read_text() == (EXAMPLES / "clean.txt").read_text()


def test_mario_ai_profile_scripts_in_the_frameworks_buttons_and_ticks(tmp_path: Path, cli) -> None:
    import pytest

    from paastar_cli import presets
    from paastar_cli.sim.inputs_script import MARIO_AI

    if "mario-ai-small" not in presets.PROFILES:
        pytest.skip("no mario-ai-small profile in this build")
    out = tmp_path / "route.json"
    r = cli("path", EXAMPLES / "clean.txt", "--profile", "mario-ai-small", "--inputs", out, "--verify", "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    doc = json.loads(out.read_text())
    assert doc["controls"] == "mario-ai" and doc["buttons"] == list(MARIO_AI.buttons)
    assert doc["tick_rate"] == pytest.approx(1000 / 30)  # the framework's 30 ms tick
    used = {b for t in doc["ticks"] for b in t["buttons"]}
    assert {"RIGHT", "JUMP"} <= used <= set(MARIO_AI.buttons)
    assert all("move" not in t for t in doc["ticks"])  # the framework is digital
    assert json.loads(r.stdout)["verify"]["executed"]
