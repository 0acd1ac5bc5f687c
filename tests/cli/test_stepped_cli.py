"""``--profile mario-ai-small`` end to end: the stepped profile through ``check``, ``path``,
``diff`` and the configuration, on small ASCII levels.

The gap levels are the framework's engine check (../shared/specs/mario-ai-framework-physics.md,
"Maximum gap with a full running start") drawn as text: a long run-up, a pit of N empty
columns to the bottom, the landing ground ``rise`` tiles higher. The table's width is
crossed; one tile wider is not reached by any program the stepped search tries, which
paastar reports as *unknown* (PAA005), never as proved unreachable.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from paastar_cli.analysis.engines import SteppedEngine
from paastar_cli.config import CommandLine
from paastar_cli.exitcodes import EXIT_ERROR, EXIT_FAIL, EXIT_OK
from paastar_cli.pipeline import prepare, resolver
from paastar_cli.stepped import MARIO_AI_SMALL, ground_graph

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
RUN_UP = 30


def gap_text(gap: int, rise: int = 0) -> str:
    """Spawn S on the run-up (standing on row 10), goal G on the landing ground."""
    land = 10 - rise
    w = RUN_UP + gap + 8
    rows = [["."] * w for _ in range(13)]
    for y in range(11, 13):
        for x in range(RUN_UP):
            rows[y][x] = "#"
    for y in range(land + 1, 13):
        for x in range(RUN_UP + gap, w):
            rows[y][x] = "#"
    rows[10][0] = "S"
    rows[land][RUN_UP + gap + 4] = "G"
    return "\n".join("".join(r) for r in rows) + "\n"


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def check_json(cli, *args):
    r = cli("check", *args, "--profile", "mario-ai-small", "--format", "json", "--no-timings")
    return r, json.loads(r.stdout)["files"][0]


@pytest.mark.parametrize("gap, rise", [(11, 0), (8, 3)])
def test_the_tables_gap_is_crossed_and_one_wider_is_not_reached(tmp_path: Path, cli, gap, rise):
    r, f = check_json(cli, write(tmp_path, "ok.txt", gap_text(gap, rise)))
    assert r.exit_code == EXIT_OK, r.output
    assert f["engine"] == "stepped" and f["goal_status"] == "reachable"
    r, f = check_json(cli, write(tmp_path, "wide.txt", gap_text(gap + 1, rise)))
    assert r.exit_code == EXIT_FAIL, r.output
    assert f["goal_status"] == "unknown"  # not proved unreachable: the family is not exhaustive
    goal = [x for x in f["findings"] if x["rule"] == "PAA005" and "goal" in x["message"]]
    assert goal and "not proved unreachable" in goal[0]["message"]
    assert not any(x["rule"] in ("PAA001", "PAA003") for x in f["findings"])


def test_engine_answers_equal_a_direct_ground_graph_query(tmp_path: Path):
    """Every platform verdict of ``check`` is the stepped graph's own ``reaches``."""
    levels = [*sorted(EXAMPLES.glob("*.txt")), write(tmp_path, "gap.txt", gap_text(11)),
              write(tmp_path, "wide.txt", gap_text(12))]
    compared = reached = 0
    for path in levels:
        settings = resolver(None, True).resolve(path, CommandLine.from_flags(profile="mario-ai-small"))
        loaded = prepare(path, settings)
        engine = SteppedEngine(loaded.problem, settings.stepped, [])
        graph = ground_graph(loaded.level, MARIO_AI_SMALL)
        spawn = loaded.level.spawn
        start = graph.platform_of(spawn)
        assert start is not None
        verdict = engine.reached_from(spawn)
        for p in graph.platforms:
            if p.y < 0:
                continue
            direct = graph.reaches(spawn, (p.x0, p.y))
            assert verdict((p.x0, p.y)) == (True if direct else None), (path.name, p)
            compared += 1
            reached += direct
    assert compared >= 20 and 0 < reached < compared


def test_path_draws_the_flights_and_verify_replays_the_script(tmp_path: Path, cli):
    level = write(tmp_path, "gap.txt", gap_text(11))
    image, inputs = tmp_path / "route.png", tmp_path / "route.json"
    r = cli("path", level, "--profile", "mario-ai-small", "--verify", "--image", image, "--inputs", inputs,
            "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    doc = json.loads(r.stdout)
    assert doc["found"] and doc["verify"]["executed"] and doc["verify"]["flights_landed"] == 1
    cells = [(c["x"], c["y"]) for c in doc["path"]]
    assert min(y for _, y in cells) <= 7  # the jump rises over the pit
    assert all(y <= 10 for _, y in cells)  # never down in the pit (a landing may overhang it)
    assert cells[-1] == (RUN_UP + 15, 10)
    script = json.loads(inputs.read_text())
    assert script["controls"] == "mario-ai" and script["tick_rate"] == pytest.approx(1000 / 30)
    assert doc["verify"]["inputs"]["ticks"] == len(script["ticks"])
    assert image.stat().st_size > 0


def test_verify_replays_exactly_the_written_script(tmp_path: Path, cli):
    """The script read back from the file replays to the goal; the same script without its
    jump falls into the pit, at the cell where it leaves the route."""
    from paastar_cli.sim.inputs_script import InputScript
    from paastar_cli.sim.stepped_route import replay, route

    level = write(tmp_path, "gap.txt", gap_text(11))
    out = tmp_path / "route.json"
    assert cli("path", level, "--profile", "mario-ai-small", "--inputs", out).exit_code == EXIT_OK
    sc = InputScript.from_json(json.loads(out.read_text()))
    settings = resolver(None, True).resolve(level, CommandLine.from_flags(profile="mario-ai-small"))
    loaded = prepare(level, settings)
    engine = SteppedEngine(loaded.problem, settings.stepped, [loaded.goal])
    a = loaded.level.spawn
    rt = route(engine, a, loaded.goal)
    ok = replay(engine, rt, a, loaded.goal, sc)
    assert ok.executed and ok.divergence is None
    from dataclasses import replace

    no_jump = replace(sc, ticks=tuple(replace(t, buttons=tuple(b for b in t.buttons if b != "JUMP")) for t in sc.ticks))
    bad = replay(engine, rt, a, loaded.goal, no_jump)
    assert not bad.executed and bad.divergence is not None
    assert RUN_UP - 1 <= bad.divergence.cell[0] <= RUN_UP + 11


def test_csv_script_in_the_frameworks_buttons(tmp_path: Path, cli):
    import csv

    out = tmp_path / "route.csv"
    r = cli("path", write(tmp_path, "gap.txt", gap_text(11)), "--profile", "mario-ai-small", "--inputs", out)
    assert r.exit_code == EXIT_OK, r.output
    rows = list(csv.DictReader(out.open()))
    assert list(rows[0]) == ["tick", "t", "LEFT", "RIGHT", "DOWN", "SPEED", "JUMP", "x", "y"]
    assert float(rows[29]["t"]) == pytest.approx(30 * 0.03)  # 30 ms ticks
    assert any(r["JUMP"] == "1" and r["RIGHT"] == "1" and r["SPEED"] == "1" for r in rows)
    assert all(r["DOWN"] == "0" for r in rows)


def test_a_goal_column_is_the_frameworks_win(tmp_path: Path, cli):
    """``column:X``: passing the column at any height, here in mid-air over a pit whose far
    side is out of reach (the goal column is the gap's middle)."""
    text = gap_text(14)
    level = write(tmp_path, "col.txt", text.replace("G", "."))
    r, f = check_json(cli, level, "--goal", f"column:{RUN_UP + 5}")
    assert r.exit_code == EXIT_OK, r.output
    assert f["goal_status"] == "reachable"
    r, f = check_json(cli, level, "--goal", f"column:{RUN_UP + 13}")
    assert f["goal_status"] == "unknown"


def test_the_mario_ai_example_checks_with_its_configuration(cli):
    """examples/mario-ai/: the framework's text format, with ``legend = "mario-ai"`` and
    ``profile = "mario-ai-small"`` in its paastar.toml; --verify plays every route."""
    r = cli("check", EXAMPLES / "mario-ai" / "gaps.txt", "--verify", "--format", "json", "--no-timings")
    assert r.exit_code == EXIT_OK, r.output
    f = json.loads(r.stdout)["files"][0]
    assert f["engine"] == "stepped" and f["goal_status"] == "reachable"
    assert f["goal_region"] and "column:" in json.dumps(f["goal_region"])
    assert f["verify"]["paths"] >= 10 and f["verify"]["executed"] == f["verify"]["paths"]


def test_settings_the_stepped_rules_fix_are_refused(tmp_path: Path, cli):
    level = write(tmp_path, "gap.txt", gap_text(11))
    for extra in (["--jump-height", "6"], ["--factor", "2"], ["--engine", "pairwise"]):
        r = cli("check", level, "--profile", "mario-ai-small", *extra)
        assert r.exit_code == EXIT_ERROR, (extra, r.output)
        assert "stepped" in r.output and "Traceback" not in r.output
    r = cli("fix", level, "--profile", "mario-ai-small", "--write", tmp_path / "fixed.txt")
    assert r.exit_code == EXIT_ERROR and "stepped" in r.stderr


def test_diff_under_the_stepped_profile(tmp_path: Path, cli):
    old = write(tmp_path, "old.txt", gap_text(11))
    new = write(tmp_path, "new.txt", gap_text(13))
    r = cli("diff", old, new, "--profile", "mario-ai-small", "--format", "json")
    assert r.exit_code == EXIT_FAIL, r.output
    assert "unknown" in r.stdout


def test_all_pairs_under_the_stepped_profile(tmp_path: Path, cli):
    """--all-pairs asks the stepped engine every ledge pair: across the 11-column gap from
    the long run-up, yes; back from the 8-tile landing (too short a run-up), not found."""
    level = write(tmp_path, "gap.txt", gap_text(11))
    r, f = check_json(cli, level, "--all-pairs", "--pairs", "full")
    assert r.exit_code in (EXIT_OK, EXIT_FAIL), r.output
    assert f["engine"] == "stepped" and f["mode"] == "all-pairs"
    pairs = {(tuple(a), tuple(b)) for a, b in f["reachable_pairs"]}
    assert ((RUN_UP - 1, 10), (RUN_UP + 11, 10)) in pairs
    assert ((RUN_UP + 11, 10), (RUN_UP - 1, 10)) not in pairs
