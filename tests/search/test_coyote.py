"""Coyote time (issue 10, item 1): a jump may still start ``coyote_time`` seconds after walking
off a ledge. Held on ASCII levels end to end (search, ``--verify``'s replay, the simulator),
by the engines' agreement on random levels, and by monotonicity in the window."""

from __future__ import annotations

import json
import random

import pytest
from helpers import level_of

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.errors import UsageError
from paastar_cli.exitcodes import EXIT_ERROR, EXIT_OK
from paastar_cli.levels.generate import generate
from paastar_cli.physics import PhysicsProfile
from paastar_cli.search import jumpgraph
from paastar_cli.search.chains import EXACT, PAPER
from paastar_cli.search.problem import Problem
from paastar_cli.sim.simulator import Simulator
from paastar_cli.sim.world import World

# A 6-cell pit between two ledges with a pit bottom. The default jump (4 high, 6 long) takes
# off aligned over the ledge and covers 6 cells, one short; walking off first puts the take-off
# a cell further out, so a jump pressed within a frame or so of leaving the ledge crosses it.
PIT6 = """\
..........
S.......G.
##......##
"""
# Two cells wider: no coyote window of a 4x6 jump crosses 8 cells (the walk-off falls out of
# the level first).
PIT8 = """\
............
S.........G.
##........##
"""


def _goal(cli, text: str, tmp_path, *args) -> tuple[str, dict]:
    level = tmp_path / "level.txt"
    level.write_text(text)
    r = cli("check", level, "--no-config", "--bottom", "pit", "--format", "json", *args)
    assert r.exit_code in (0, 1), r.output
    doc = json.loads(r.stdout)
    return doc["files"][0]["goal_status"], doc


def test_a_late_jump_off_the_ledge_crosses_what_a_jump_from_it_cannot(cli, tmp_path) -> None:
    assert _goal(cli, PIT6, tmp_path)[0] == "unreachable"  # the default: no coyote time
    assert _goal(cli, PIT6, tmp_path, "--coyote-time", "0")[0] == "unreachable"
    status, doc = _goal(cli, PIT6, tmp_path, "--coyote-time", "0.05", "--verify")
    assert status == "reachable"
    # --verify flies it in the frame-stepped simulator, with a late press
    verify = doc["files"][0]["verify"]
    assert verify["paths"] >= 1 and verify["executed"] == verify["paths"], verify
    assert _goal(cli, PIT8, tmp_path, "--coyote-time", "1")[0] == "unreachable"


def test_the_path_starts_the_jump_off_the_ledge_and_the_replay_presses_late(cli, tmp_path) -> None:
    level = tmp_path / "level.txt"
    level.write_text(PIT6)
    r = cli("path", level, "--no-config", "--bottom", "pit", "--coyote-time", "0.05", "--verify", "--format", "json")
    assert r.exit_code == EXIT_OK, r.output
    doc = json.loads(r.stdout)
    steps = [(p["x"], p["y"], p["state"]) for p in doc["path"]]
    # the ledge is 1,1; the first air cell is level with it (walked off), then it rises
    i = steps.index((1, 1, "grounded"))
    assert steps[i + 1] == (2, 1, "jumping"), steps
    (jump,) = doc["verify"]["jumps"]
    assert jump["executed"] and jump["strategy"].startswith("coyote "), jump


def test_coyote_time_needs_the_exact_arcs(cli, tmp_path) -> None:
    level = tmp_path / "level.txt"
    level.write_text(PIT6)
    r = cli("check", level, "--no-config", "--coyote-time", "0.1", "--trajectory", "paper")
    assert r.exit_code == EXIT_ERROR
    assert "--coyote-time needs --trajectory exact" in r.stderr
    with pytest.raises(UsageError):
        Problem(level_of(PIT6), PhysicsProfile.from_jump().with_mechanics(coyote_time=0.1), chains=PAPER)
    for bad in ("-0.1", "2"):
        r = cli("check", level, "--no-config", "--coyote-time", bad)
        assert r.exit_code == EXIT_ERROR and "--coyote-time" in r.stderr, r.output


def _walk_off_then_press(coyote: float, press_after: int) -> tuple[float, bool]:
    """Walk right off the ledge of PIT6 and press jump ``press_after`` steps after leaving;
    the lowest bottom edge reached before landing or dying, and whether a jump started."""
    physics = PhysicsProfile.from_jump().with_mechanics(coyote_time=coyote)
    sim = Simulator(World.of(level_of(PIT6), "pit"), physics)
    s = sim.spawn((1, 1))
    left = None
    jumped = False
    for _ in range(2000):
        press = left is not None and s.steps - left == press_after
        ev = sim.step(s, 1.0, press)
        jumped |= any(e.kind == "jump" for e in ev)
        if left is None and any(e.kind == "leave" for e in ev):
            left = s.steps
        if not s.alive or (left is not None and s.grounded):
            break
    return s.y, jumped


def test_the_simulator_jumps_only_inside_the_window() -> None:
    dt_steps = 240  # steps per second (DEFAULT_DT)
    assert _walk_off_then_press(0.1, 12)[1]  # 0.05 s after leaving: inside 0.1 s
    assert _walk_off_then_press(0.1, int(0.1 * dt_steps))[1]  # at the window's end
    assert not _walk_off_then_press(0.1, int(0.1 * dt_steps) + 2)[1]  # after it
    assert not _walk_off_then_press(0.0, 0)[1]  # no coyote time: a walk-off never jumps


def _pairs(level, physics, agent=(1, 1), bottom="pit") -> set:
    problem = Problem(level, physics, agent=agent, bottom=bottom, chains=EXACT, top="open")
    rep = check_level(problem, None, None, all_pairs=True, engine="fast", explain=False)
    return {tuple(map(tuple, p)) for p in rep.reachable_pairs}


def test_engines_agree_and_a_longer_window_never_loses_a_target() -> None:
    rng = random.Random(4)
    gained = compared = 0
    for i in range(10):
        level = generate(rng.randint(12, 18), rng.randint(8, 10), 5200 + i)
        agent = rng.choice([(1, 1), (1, 2), (2, 1)])
        bottom = rng.choice(["floor", "pit"])
        base = PhysicsProfile.from_jump(rng.choice([3.0, 4.0]), rng.choice([5.0, 6.5]))
        runs = [_pairs(level, base.with_mechanics(coyote_time=c), agent, bottom) for c in (0.0, 0.05, 0.15)]
        assert runs[0] <= runs[1] <= runs[2], i
        gained += len(runs[2] - runs[0])
        compared += len(runs[0])
        problem = Problem(level, base.with_mechanics(coyote_time=0.15), agent=agent, bottom=bottom, chains=EXACT)
        assert jumpgraph.build_scalar(problem).edge_set() == jumpgraph.build_batch(problem).edge_set()
        fast = check_level(problem, None, None, all_pairs=True, engine="fast", explain=False)
        pair = check_level(problem, None, None, all_pairs=True, engine="pairwise", explain=False)
        assert sorted(fast.reachable_pairs) == sorted(pair.reachable_pairs), i
    # coyote time must matter somewhere, or the comparisons above have no teeth
    assert compared >= 50 and gained >= 3, (compared, gained)


def test_the_default_is_no_coyote_time_and_changes_nothing() -> None:
    assert PhysicsProfile.from_jump().coyote_time == 0.0
    assert PhysicsProfile.from_jump().coyote_delays == ()
