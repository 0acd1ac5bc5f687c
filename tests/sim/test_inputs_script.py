"""Replayable inputs: the controller's script for every example's PAA* path, replayed tick by
tick in the simulator with no controller, reaches the goal on the positions it promises; read
back from its JSON and CSV files it does the same; a script with its jumps taken out does not,
and ``--verify`` judges the very script it is given."""

from __future__ import annotations

import csv
import io
import json
from dataclasses import replace
from pathlib import Path

import pytest

from paastar_cli.levels import load_level
from paastar_cli.physics import resolve_profile
from paastar_cli.search.filters.jump_trajectory_exact import exact_chain_set
from paastar_cli.search.problem import Problem
from paastar_cli.sim.inputs_script import (
    KEYBOARD,
    MARIO_AI,
    POSITION_TOLERANCE,
    InputScript,
    Tick,
    controls_for,
    replay_script,
    synthesize,
)
from paastar_cli.sim.verify import PathVerification, verify_route

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.txt"))


def _route(path: Path, factor: int = 1, dt: float | None = None):
    level = load_level(path)
    problem = Problem(level, resolve_profile(), factor=factor, chains=exact_chain_set())
    result = problem.paastar(level.spawn, level.goal)
    return level, problem, result


def _found_examples():
    out = []
    for p in EXAMPLES:
        result = _route(p)[2]
        if result.found:
            out.append(p)
    return out


FOUND = _found_examples()


def test_most_examples_have_a_route_to_script():
    # Guard against a vacuous suite: the replay tests below need routes.
    assert len(FOUND) >= len(EXAMPLES) - 1 >= 3


@pytest.mark.parametrize("path", FOUND, ids=lambda p: p.name)
@pytest.mark.parametrize("factor", [1, 2])
def test_the_script_alone_replays_to_the_goal(path, factor):
    level, problem, result = _route(path, factor)
    rv = synthesize(problem, result)
    script = rv.script
    assert script.executed and rv.controller.executed
    assert script.tick_rate == pytest.approx(1.0 / rv.controller.dt)
    assert len(script.ticks) == rv.controller.steps > 0
    assert [t.tick for t in script.ticks] == list(range(len(script.ticks)))
    # The route's jumps are in the buttons: one take-off per jump of the controller's plan.
    take_offs = sum(
        1
        for prev, t in zip((None, *script.ticks), script.ticks, strict=False)
        if "jump" in t.buttons and (prev is None or "jump" not in prev.buttons)
    )
    assert take_offs == sum(1 for j in rv.controller.jumps if j.kind == "jump")
    r = replay_script(problem, script)
    assert r.reached and not r.died, r
    assert r.first_deviation is None and r.max_deviation <= POSITION_TOLERANCE
    assert script.to_cell == tuple(level.goal)
    assert (script.ticks[-1].x, script.ticks[-1].y) == pytest.approx(
        (level.goal[0], level.goal[1] + 1), abs=1e-6
    )


@pytest.mark.parametrize("path", FOUND[:2], ids=lambda p: p.name)
def test_json_and_csv_files_replay_the_same(path):
    _, problem, result = _route(path)
    script = synthesize(problem, result).script
    doc = json.loads(script.render(".json"))
    assert doc["tick_rate"] == script.tick_rate and doc["controls"] == "keyboard"
    assert set(doc["ticks"][0]) >= {"tick", "buttons", "x", "y"}
    back = InputScript.from_json(doc)
    assert back.inputs() == script.inputs()  # the very same simulator inputs
    assert replay_script(problem, back).reached

    rows = list(csv.DictReader(io.StringIO(script.render(".csv"))))
    assert len(rows) == len(script.ticks)
    assert list(rows[0]) == ["tick", "t", "left", "right", "up", "down", "jump", "move", "x", "y"]
    ticks = tuple(
        Tick(
            int(r["tick"]),
            tuple(b for b in KEYBOARD.buttons if r[b] == "1"),
            float(r["x"]),
            float(r["y"]),
            float(r["move"]) if r["move"] else None,
        )
        for r in rows
    )
    from_csv = replace(script, ticks=ticks)
    assert from_csv.inputs() == script.inputs()
    assert replay_script(problem, from_csv).reached
    assert float(rows[-1]["t"]) == pytest.approx(len(rows) / script.tick_rate)


def test_the_tick_rate_follows_the_simulator_step():
    _, problem, result = _route(FOUND[0])
    fine = synthesize(problem, result, dt=1.0 / 480.0)
    assert fine.script.tick_rate == pytest.approx(480.0)
    assert fine.executed
    # A 240-tick script does not replay in a 480-tick simulator.
    coarse = synthesize(problem, result)
    from paastar_cli.sim.simulator import simulator_for

    with pytest.raises(ValueError, match="ticks/s"):
        replay_script(problem, coarse.script, simulator_for(problem, 1.0 / 480.0))


def _without_jumps(script: InputScript) -> InputScript:
    ticks = tuple(
        replace(t, buttons=tuple(b for b in t.buttons if b != "jump")) for t in script.ticks
    )
    return replace(script, ticks=ticks)


def test_verify_judges_the_script_it_is_given():
    path = next(p for p in FOUND if p.name == "clean.txt")
    _, problem, result = _route(path)
    v = verify_route(problem, result)
    assert v.executed and v.script is not None and any("jump" in t.buttons for t in v.script.ticks)
    assert v.to_json()["inputs"]["reached"]
    # The same controller replay with the jumps taken out of its script: the verdict follows
    # the script, not the controller.
    broken = _without_jumps(v.script)
    bad = PathVerification(v.replay, v.margins, script=broken, script_replay=replay_script(problem, broken))
    assert v.replay.executed and not bad.executed
    out = bad.to_json()
    assert not out["executed"] and not out["inputs"]["reached"]
    assert "input script" in out["divergence"]["reason"]


def test_path_inputs_is_the_script_verify_judged(tmp_path):
    from paastar_cli.pipeline import RouteOptions, route_file

    result = route_file(path_of("clean.txt"), RouteOptions(verify=True, inputs=True))
    assert result.script is result.report.verify.script  # one object: written and judged
    alone = route_file(path_of("clean.txt"), RouteOptions(inputs=True))
    assert alone.report.verify is None and alone.script.inputs() == result.script.inputs()


def path_of(name: str) -> Path:
    return next(p for p in EXAMPLES if p.name == name)


def test_jump_is_held_while_rising_and_released_before_landing():
    path = next(p for p in FOUND if p.name == "clean.txt")
    _, problem, result = _route(path)
    ticks = synthesize(problem, result).script.ticks
    held = [i for i, t in enumerate(ticks) if "jump" in t.buttons]
    assert len(held) > 1  # more than the take-off tick
    for i in held[1:]:
        prev_y = ticks[i - 1].y
        assert ticks[i].y < prev_y or "jump" not in ticks[i - 1].buttons


def test_button_schemes():
    assert controls_for(None) is KEYBOARD and controls_for("smb-small-mario") is KEYBOARD
    assert controls_for("mario-ai-small") is MARIO_AI
    # The Mario AI Framework's action array: LEFT, RIGHT, DOWN, SPEED, JUMP.
    assert MARIO_AI.flags(MARIO_AI.press(1.0, True)) == [False, True, False, True, True]
    assert MARIO_AI.flags(MARIO_AI.press(0.0, False)) == [False] * 5
    assert MARIO_AI.read(("LEFT", "SPEED")) == (-1.0, False)
    with pytest.raises(ValueError, match="unknown button 'jump'"):
        MARIO_AI.read(("jump",))
    with pytest.raises(ValueError, match="against"):
        KEYBOARD.read(("left",), 0.5)
