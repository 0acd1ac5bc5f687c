"""Run acceleration (issue 10, item 1): on the ground the agent speeds up at ``run_acceleration``
cells/s², so a jump from a short run-up is shorter. Held on ASCII levels end to end (search,
``--verify``'s replay, the simulator), by the engines' agreement on random levels, and by
monotonicity in the acceleration."""

from __future__ import annotations

import json
import random

import pytest
from helpers import level_of

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.errors import UsageError
from paastar_cli.exitcodes import EXIT_ERROR
from paastar_cli.levels.generate import generate
from paastar_cli.physics import PhysicsProfile
from paastar_cli.search import jumpgraph
from paastar_cli.search.chains import EXACT, PAPER
from paastar_cli.search.problem import Problem
from paastar_cli.sim.simulator import Simulator
from paastar_cli.sim.world import World

# The same 5-cell pit (the default jump, 4 high and 6 long, clears 5) after a run-up of 5
# cells, and after one of 1 cell (a wall behind the take-off). At 8 cells/s² a 5-cell run-up
# reaches the run speed (7.5 cells/s: sqrt(2 * 8 * 5) = 8.9), a 1-cell one 4 cells/s, which
# covers 3.2 cells in the jump's 0.8 s.
LONG = """\
...............
S..........G...
######.....####
"""
SHORT = """\
...........
#S......G..
###.....###
"""


def _goal(cli, text: str, tmp_path, *args) -> tuple[str, dict]:
    level = tmp_path / "level.txt"
    level.write_text(text)
    r = cli("check", level, "--no-config", "--bottom", "pit", "--format", "json", *args)
    assert r.exit_code in (0, 1), r.output
    doc = json.loads(r.stdout)
    return doc["files"][0]["goal_status"], doc


def test_a_jump_from_a_short_run_up_is_shorter(cli, tmp_path) -> None:
    # instant top speed (the default): both cross
    for text in (LONG, SHORT):
        assert _goal(cli, text, tmp_path)[0] == "reachable", text
    status, doc = _goal(cli, LONG, tmp_path, "--run-acceleration", "8", "--verify")
    assert status == "reachable"
    verify = doc["files"][0]["verify"]
    assert verify["paths"] >= 1 and verify["executed"] == verify["paths"], verify  # flown, with the run-up
    status, doc = _goal(cli, SHORT, tmp_path, "--run-acceleration", "8")
    assert status == "unreachable"
    assert any(f["rule"] == "PAA001" for f in doc["files"][0]["findings"])
    # full air control changes the air speed at once: the run-up does not limit it
    assert _goal(cli, SHORT, tmp_path, "--run-acceleration", "8", "--air-control", "full")[0] == "reachable"


def test_run_acceleration_needs_the_exact_arcs(cli, tmp_path) -> None:
    level = tmp_path / "level.txt"
    level.write_text(SHORT)
    r = cli("check", level, "--no-config", "--run-acceleration", "8", "--trajectory", "paper")
    assert r.exit_code == EXIT_ERROR and "--run-acceleration needs --trajectory exact" in r.stderr
    with pytest.raises(UsageError):
        Problem(level_of(SHORT), PhysicsProfile.from_jump().with_mechanics(run_acceleration=8.0), chains=PAPER)
    r = cli("check", level, "--no-config", "--run-acceleration", "-1")
    assert r.exit_code == EXIT_ERROR and "--run-acceleration" in r.stderr, r.output
    (tmp_path / "paastar.toml").write_text('[physics]\nrun_acceleration = "none"\n')
    assert cli("check", level).exit_code == 0  # "none" in the configuration: instant


def test_the_simulator_speeds_up_on_the_ground_and_keeps_the_take_off_speed_in_the_air() -> None:
    physics = PhysicsProfile.from_jump().with_mechanics(run_acceleration=8.0)  # run speed 7.5
    sim = Simulator(World.of(level_of(LONG), "pit"), physics)
    s = sim.spawn((0, 1))
    sim.step(s, 1.0)
    assert s.vx == pytest.approx(8.0 * sim.dt)  # one step of acceleration, not the top speed
    for _ in range(40):  # 1/6 s: 1.33 cells/s
        sim.step(s, 1.0)
    v = s.vx
    assert v == pytest.approx(41 * 8.0 * sim.dt)
    sim.step(s, 1.0, True)  # jump: the air speed is capped at the take-off speed
    for _ in range(10):
        sim.step(s, 1.0)
    assert s.vx == pytest.approx(v + 8.0 * sim.dt) and not s.grounded
    sim.step(s, -1.0)  # steer may slow down and reverse, never faster than that
    assert s.vx == pytest.approx(-(v + 8.0 * sim.dt))


def _pairs(level, physics, agent, bottom) -> set:
    problem = Problem(level, physics, agent=agent, bottom=bottom, chains=EXACT, top="open")
    rep = check_level(problem, None, None, all_pairs=True, engine="fast", explain=False)
    return {tuple(map(tuple, p)) for p in rep.reachable_pairs}


def test_engines_agree_and_a_faster_acceleration_never_loses_a_target() -> None:
    rng = random.Random(7)
    lost = compared = 0
    for i in range(12):
        level = generate(rng.randint(12, 18), rng.randint(8, 10), 6300 + i)
        agent = rng.choice([(1, 1), (1, 2), (2, 1)])
        bottom = rng.choice(["floor", "pit"])
        control = rng.choice(["steer", "none"])
        base = PhysicsProfile.from_jump(rng.choice([3.0, 4.0]), rng.choice([5.0, 6.5])).with_mechanics(air_control=control)
        runs = [
            _pairs(level, base.with_mechanics(run_acceleration=a), agent, bottom) for a in (4.0, 12.0, None)
        ]
        if control == "steer":
            # any speed up to the take-off speed: a faster run-up only adds (None: instant).
            # Ballistic jumps keep one of eighths of the take-off speed, a set that moves
            # with it, so they are not monotonic in it (nor in the run speed).
            assert runs[0] <= runs[1] <= runs[2], i
            lost += len(runs[2] - runs[0])
            compared += len(runs[2])
        problem = Problem(level, base.with_mechanics(run_acceleration=6.0), agent=agent, bottom=bottom, chains=EXACT)
        assert jumpgraph.build_scalar(problem).edge_set() == jumpgraph.build_batch(problem).edge_set()
        fast = check_level(problem, None, None, all_pairs=True, engine="fast", explain=False)
        pair = check_level(problem, None, None, all_pairs=True, engine="pairwise", explain=False)
        assert sorted(fast.reachable_pairs) == sorted(pair.reachable_pairs), i
    # the run-up must matter somewhere, or the comparisons above have no teeth
    assert compared >= 50 and lost >= 3, (compared, lost)


def test_the_default_is_instant_top_speed() -> None:
    p = PhysicsProfile.from_jump()
    assert p.run_acceleration is None and p.run_up_speed(0.0) == p.run_speed
