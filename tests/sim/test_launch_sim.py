"""Air jumps, wall kicks and wall slides in the simulator and the controller
(``sim/launch.py``): the paths PAA* finds with them fly, and they fail in a simulator
without them (so the launches are really flown, not walked round)."""

from __future__ import annotations

import pytest
from move_helpers import problem

from paastar_cli.search.moves import Moves
from paastar_cli.sim.air_moves import launches_of
from paastar_cli.sim.controller import Replayer, verify_path
from paastar_cli.sim.launch import SimLaunches
from paastar_cli.sim.simulator import simulator_for

CASES = {
    "double jump": ("""
......
......
....G.
....#.
.S..#.
######
""", dict(H=1.5, D=3.0), Moves(air_jumps=1), {"air-jump"}),
    "two double jumps": ("""
.........
.........
.......G.
.......#.
.......#.
....#..#.
.S..#..#.
#########
""", dict(H=1.5, D=3.0), Moves(air_jumps=1), {"air-jump"}),
    "shaft": ("""
......
......
G.....
#..#..
#..#..
#..#..
#..#..
#..#..
#S.#..
######
""", dict(H=2.0, D=3.0), Moves(wall_jump=True), {"wall-jump"}),
    "fast kick": ("""
.........
.........
#........
#........
#........
#S.....G.
##.....##
""", dict(H=2.0, D=4.0, bottom="pit"), Moves(wall_jump=True, wall_jump_speed=14.0), {"wall-jump"}),
    "slide": ("""
S.#......
#.#......
#.#......
#.#......
#.#......
#........
#........
#........
#..G.....
#..######
""", dict(H=2.0, D=4.0, bottom="pit"), Moves(wall_jump=True, wall_slide_speed=1.0, wall_jump_height=0.5), {"wall-slide"}),
}


@pytest.mark.parametrize("factor", [1, 2])
@pytest.mark.parametrize("name", sorted(CASES))
def test_paths_with_launches_fly_and_need_them(name: str, factor: int) -> None:
    text, kw, moves, kinds = CASES[name]
    p = problem(text, moves=moves, factor=factor, **kw)
    r = p.paastar(p.level.spawn, p.level.goal)
    assert r.found
    states = list(r.fine_path)
    launches = dict(launches_of(p, states))
    assert set(launches.values()) == kinds, launches
    v = verify_path(p, r)
    assert v.executed, v.divergence
    bare = simulator_for(p)
    bare.launches = SimLaunches()
    assert not Replayer(bare, p.factor, p.top_rows).replay(states, launches).executed


def _ledge():
    text, kw, moves, _ = CASES["double jump"]
    return problem(text, moves=moves, **kw)


def test_an_air_jump_is_a_fresh_press_and_comes_back_on_landing() -> None:
    sim = simulator_for(_ledge())
    s = sim.spawn((1, 4))
    sim.step(s, 0, True)
    for _ in range(30):  # holding the button is no second press
        assert not any(e.kind == "air-jump" for e in sim.step(s, 0, True))
    sim.step(s, 0, False)
    assert [e.kind for e in sim.step(s, 0, True)] == ["air-jump"] and s.air_used == 1
    sim.step(s, 0, False)
    assert not any(e.kind == "air-jump" for e in sim.step(s, 0, True))  # none left
    while not s.grounded:
        sim.step(s, 0, False)
    assert s.air_used == 0


def test_a_kick_needs_a_wall_and_a_slide_brakes_the_fall() -> None:
    text, kw, _, _ = CASES["shaft"]
    p = problem(text, moves=Moves(wall_jump=True, wall_slide_speed=1.5), **kw)
    sim = simulator_for(p)
    s = sim.spawn((1, 8))  # the left wall at column 0
    sim.step(s, 0, True)
    sim.step(s, 0, False)
    assert [e.kind for e in sim.step(s, 0, True)] == ["kick"] and s.vx > 0 and s.kick
    # in the middle of the shaft, away from both walls: no kick
    s = sim.spawn((1, 8))
    s.x = 1.5
    sim.step(s, 0, True)
    sim.step(s, 0, False)
    assert not any(e.kind == "kick" for e in sim.step(s, 0, True))
    # falling along the wall: no faster than the slide speed
    s = sim.spawn((1, 8))
    s.y, s.grounded, s.vy = 6.0, False, 6.0
    sim.step(s, -1, False)
    assert s.vy == pytest.approx(1.5)


def test_paths_with_launches_on_random_levels_fly() -> None:
    """Every path PAA* finds from the spawn to a platform that uses a launch, on seeded
    levels, with air jumps, wall jumps and both: nearly all fly (a rate, not a count of
    one), and there are enough of them to say so."""
    from paastar_cli.analysis.platforms import find_platforms
    from paastar_cli.levels.generate import generate
    from paastar_cli.physics import resolve_profile
    from paastar_cli.search.chains import EXACT
    from paastar_cli.search.moves import make_problem

    physics = resolve_profile(jump_height=2.0, jump_distance=4.0)
    flown = total = 0
    kinds: set[str] = set()
    for seed in range(8):
        level = generate(18, 9, seed)
        for moves in (Moves(air_jumps=1), Moves(wall_jump=True), Moves(wall_jump=True, air_jumps=1, wall_slide_speed=2.0)):
            p = make_problem(level, physics, chains=EXACT, moves=moves)
            spawn = level.spawn
            if spawn is None or not p.coarse_body.valid[spawn[1], spawn[0]]:
                continue
            for pl in find_platforms(p.coarse_body):
                r = p.paastar(spawn, (pl.x0, pl.y))
                found = launches_of(p, list(r.fine_path)) if r.found else []
                if not found:
                    continue
                total += 1
                kinds |= {k for _, k in found}
                flown += verify_path(p, r).executed
    assert total >= 25 and kinds >= {"air-jump", "wall-jump"}, (total, kinds)
    assert flown >= 0.9 * total, (flown, total)
