"""Every level of the Video Game Level Corpus in ``../shared/corpus`` (skipped when that
folder is absent; nothing from it is copied here), checked in the default mode (``--trajectory
exact``) with its built-in legend and the built-in Mario physics: the levels load, their goals
(regions: the right edge for Super Mario Bros., the top screen for Kid Icarus) are reached,
goal-less levels report reachability only, and paastar agrees with VGLC's reference routes.

A reference route (``paths/*_Annotated_Path.txt``, ``x`` along it) is evidence that the
level can be crossed. We compare paastar with it on the cells of the route where paastar's
agent stands (its ground positions): each must be on a platform reachable from the spawn.
Where paastar disagrees the test is a strict ``xfail`` whose reason names the mechanic that
is missing, as far as we could find out.

Physics: ``smb-small-mario`` for every game (the only game preset shipped; Pit's and Mega
Man's jumps are not modelled), at its factor 2 for Super Mario Bros. and at factor 1 for the
taller Kid Icarus and Mega Man levels, in the command line's default mode: ``--trajectory
exact`` and the default mechanics (a variable jump, open sky above the map). The legends
bring their games' moves: Mega Man's ladders, Kid Icarus's horizontal wrap.
"""

from __future__ import annotations

import functools
from pathlib import Path

import pytest

from paastar_cli.analysis.levelcheck import CheckReport, check_level
from paastar_cli.config import CommandLine, Settings, resolve
from paastar_cli.pipeline import Loaded, prepare

CORPUS = Path(__file__).resolve().parents[2].parent / "shared" / "corpus"
VGLC = CORPUS / "vglc"
pytestmark = pytest.mark.skipif(not VGLC.is_dir(), reason=f"no VGLC corpus at {VGLC}")

LEGENDS = {"smb": "vglc-smb", "kid_icarus": "vglc-kid-icarus", "megaman": "vglc-megaman"}
FACTOR = {"smb": None, "kid_icarus": 1, "megaman": 1}  # None: the preset's own (2)

# Disagreements with the reference routes in the default mode, and the missing mechanic.
KNOWN = {
    "megaman_1_3": (
        "missing mechanics: moving platforms (out of scope: vglc-megaman takes 'M' where it is "
        "drawn, and the route passes through the one at (9, 218)); the variable jump (now the "
        "default) is not enough for the route's hops between the moving blocks."
    ),
    "megaman_1_5": (
        "legend data: the route climbs the 2-wide shaft at x 148-149 from row 59 to row 47 "
        "(12 rows, no ledge in it), which in the game is a climb but which the VGLC file marks "
        "with no ladder (h5 found the same). paastar reaches every other route cell another "
        "way; the one left, the pillar top (150, 48), it could only reach from above by "
        "drifting one cell left out of the fast fall down the shaft at x = 152, which the exact "
        "sweep refuses (paper mode's approximated arc lines allow it)."
    ),
}


def _levels(game: str | None = None) -> list[tuple[str, str]]:
    if not VGLC.is_dir():
        return []
    return [
        (g, p.stem)
        for g in LEGENDS
        if game in (None, g)
        for p in sorted((VGLC / g / "levels").glob("*.txt"))
    ]


def _id(case: tuple[str, str]) -> str:
    return f"{case[0]}/{case[1]}"


def checked(game: str, name: str, factor: int | None = None) -> tuple[Loaded, Settings, CheckReport]:
    """Load and check one level in the default mode (once per session: the tests share it)."""
    return _checked(game, name, FACTOR[game] if factor is None else factor)


@functools.cache
def _checked(game: str, name: str, factor: int | None) -> tuple[Loaded, Settings, CheckReport]:
    path = VGLC / game / "levels" / f"{name}.txt"
    cli = CommandLine.from_flags(legend=LEGENDS[game], profile="smb-small-mario", factor=factor)
    settings = resolve(path, None, cli)
    loaded = prepare(path, settings)
    report = check_level(loaded.problem, loaded.spawn, loaded.goal, explain=game == "smb")
    return loaded, settings, report


def reference_cells(game: str, name: str) -> set[tuple[int, int]]:
    rows = (VGLC / game / "paths" / f"{name}_Annotated_Path.txt").read_text().splitlines()
    return {(x, y) for y, row in enumerate(rows) for x, ch in enumerate(row) if ch == "x"}


def unreached_route_cells(game: str, name: str) -> tuple[list[tuple[int, int]], int]:
    """The reference route's cells where the agent stands but that paastar says cannot be
    reached from the spawn, and how many route cells were compared."""
    _, _, report = checked(game, name)
    reachable = {c: ps.reachable for ps in report.platforms for c in ps.platform.cells}
    on_ground = [c for c in sorted(reference_cells(game, name)) if c in reachable]
    return [c for c in on_ground if not reachable[c]], len(on_ground)


@pytest.mark.parametrize("case", _levels(), ids=_id)
def test_every_level_loads_with_its_legend_and_checks(case: tuple[str, str]) -> None:
    game, name = case
    loaded, settings, report = checked(game, name)
    level = loaded.level
    assert level.spawn is not None and report.mode == "spawn"
    if game == "smb":
        assert report.goal_label == "edge:right" and level.spawn[0] < 3
        assert report.goal_region is not None and report.goal_region.contains((level.width - 1, 0))
    elif game == "kid_icarus":
        assert report.goal_label == "rect:0,0,-1,11" and settings.moves.wrap == "horizontal"
    else:
        # VGLC marks no Mega Man exit: reachability only, and so no soft-lock can be claimed
        # (before goal-less levels were judged against "back to the spawn", and 1_5, 1_6, 1_8
        # and 1_9 failed on what is one-way progress).
        assert report.goal_status == "no-goal" and report.count("PAA002") == 0
    assert report.platforms and any(ps.reachable for ps in report.platforms)


@pytest.mark.parametrize("case", _levels("smb") + _levels("kid_icarus"), ids=_id)
def test_goal_is_reachable_and_nothing_is_a_soft_lock(case: tuple[str, str], request) -> None:
    game, name = case
    if game == "kid_icarus" and name in KNOWN:
        request.applymarker(pytest.mark.xfail(reason=KNOWN[name], strict=True))
    _, settings, report = checked(game, name)
    assert report.goal_status == "reachable", [f.message for f in report.findings][:5]
    failing = [f.message for f in report.findings if f.category in settings.fail_on]
    assert not failing, failing[:3]


@pytest.mark.parametrize("case", _levels(), ids=_id)
def test_reference_route_is_reachable(case: tuple[str, str], request: pytest.FixtureRequest) -> None:
    game, name = case
    if name in KNOWN:
        request.applymarker(pytest.mark.xfail(reason=KNOWN[name], strict=True))
    unreached, compared = unreached_route_cells(game, name)
    assert compared >= 20
    assert not unreached, f"{len(unreached)} of {compared} route cells unreached, first {unreached[:5]}"


@pytest.mark.skipif(not (VGLC / "smb").is_dir(), reason="no SMB levels")
@pytest.mark.xfail(
    strict=True,
    reason=(
        "engine, at factor 1: positions are whole cells, so the body cannot overhang a "
        "ledge, and the route's take-offs from the staircase after (70, 9) need the half-tile "
        "overhang that Mario's 0.5-tile box has (the variable jump gives the 4-row hop under "
        "the brick at (75, 5), but not the overhang). The preset's factor 2 lets the body "
        "overhang half a tile and finds the route. Not the legend; the preset's numbers are "
        "the game's."
    ),
)
def test_smb_3_1_goal_at_factor_1() -> None:
    _, _, report = checked("smb", "mario-3-1", 1)
    assert report.goal_status == "reachable"
@pytest.mark.parametrize("name", ["megaman_1_1", "kidicarus_1"])
def test_the_games_moves_are_what_reaches_the_route(name: str) -> None:
    # Without Mega Man's ladders or Kid Icarus's wrap the same routes are not reached: the
    # moves, not a looser model, are what makes the corpus pass.
    game = "megaman" if name.startswith("megaman") else "kid_icarus"
    path = VGLC / game / "levels" / f"{name}.txt"
    flags = dict(legend=LEGENDS[game], profile="smb-small-mario", factor=1)
    if game == "megaman":
        from paastar_cli.levels.model import Tile

        settings = resolve(path, None, CommandLine.from_flags(**flags))
        loaded = prepare(path, settings)
        level = loaded.level
        tiles = level.tiles.copy()
        tiles[tiles == Tile.LADDER] = Tile.EMPTY
        from paastar_cli.levels.model import Level
        from paastar_cli.search.chains import EXACT
        from paastar_cli.search.moves import make_problem

        flat = Level(tiles=tiles, source=level.source, spawn=level.spawn)
        problem = make_problem(flat, settings.physics, settings.agent, 1, settings.bottom, EXACT, moves=settings.moves)
        report = check_level(problem, level.spawn, None, explain=False)
    else:
        settings = resolve(path, None, CommandLine.from_flags(**flags, wrap="none"))
        loaded = prepare(path, settings)
        report = check_level(loaded.problem, loaded.spawn, loaded.goal, explain=False)
    reachable = {c: ps.reachable for ps in report.platforms for c in ps.platform.cells}
    route = [c for c in reference_cells(game, name) if c in reachable]
    assert sum(1 for c in route if not reachable[c]) > 10


@pytest.mark.parametrize("case", _levels("megaman") + _levels("kid_icarus"), ids=_id)
def test_paths_to_the_reference_route_fly_in_the_simulator(case: tuple[str, str]) -> None:
    # Mega Man climbs ladders and Kid Icarus wraps: the paths to the route cells farthest from
    # the spawn (and one more, seeded) are flown by --verify's controller and input script.
    import random

    from paastar_cli.sim.verify import verify_route

    game, name = case
    loaded, _, report = checked(game, name)
    reachable = {c: ps.reachable for ps in report.platforms for c in ps.platform.cells}
    route = sorted(c for c in reference_cells(game, name) if reachable.get(c))
    sx, sy = loaded.spawn
    far = max(route, key=lambda c: abs(c[0] - sx) + abs(c[1] - sy))
    for cell in dict.fromkeys([far, random.Random(name).choice(route)]):
        result = loaded.problem.paastar(loaded.spawn, cell)
        assert result.found, (cell, result.status)
        v = verify_route(loaded.problem, result, margins=False)
        assert v.executed, (cell, v.divergence, v.script_replay)


# The Mario AI Framework's small Mario, stepped tick by tick (issue 10's built-in stepped
# profile): each SMB level is checked as that engine plays it. Its search proves reachability
# by input programs, so a route cell it does not reach would be "unknown"; none is.


@functools.cache
def _checked_stepped(name: str) -> CheckReport:
    from paastar_cli.analysis.engines import SteppedEngine

    path = VGLC / "smb" / "levels" / f"{name}.txt"
    settings = resolve(path, None, CommandLine.from_flags(legend="vglc-smb", profile="mario-ai-small"))
    loaded = prepare(path, settings)
    goal = loaded.goal
    engine = SteppedEngine(loaded.problem, settings.stepped, [goal] if goal is not None else [])
    return check_level(loaded.problem, loaded.spawn, goal, engine=engine, explain=False)


@pytest.mark.parametrize("case", _levels("smb"), ids=_id)
def test_smb_under_mario_ai_small_reaches_goal_and_reference_route(case: tuple[str, str]) -> None:
    _, name = case
    report = _checked_stepped(name)
    assert report.engine == "stepped" and report.goal_label == "edge:right"
    assert report.goal_status == "reachable", [f.message for f in report.findings][:3]
    reachable = {c: ps.reachable for ps in report.platforms for c in ps.platform.cells}
    on_ground = [c for c in sorted(reference_cells("smb", name)) if c in reachable]
    unreached = [c for c in on_ground if not reachable[c]]
    assert len(on_ground) >= 20
    assert not unreached, f"{len(unreached)} of {len(on_ground)} route cells not reached, first {unreached[:5]}"


@pytest.mark.parametrize("case", _levels("smb"), ids=_id)
def test_smb_under_mario_ai_small_route_plays_to_the_goal(case: tuple[str, str]) -> None:
    """``path --verify`` under mario-ai-small: the stepped route from the spawn to the right
    edge, strung from states Mario can really be in, and its input script replayed alone."""
    from paastar_cli.analysis.engines import SteppedEngine
    from paastar_cli.sim.stepped_route import replay, route, script

    _, name = case
    path = VGLC / "smb" / "levels" / f"{name}.txt"
    settings = resolve(path, None, CommandLine.from_flags(legend="vglc-smb", profile="mario-ai-small"))
    loaded = prepare(path, settings)
    engine = SteppedEngine(loaded.problem, settings.stepped, [loaded.goal])
    rt = route(engine, loaded.spawn, loaded.goal)
    assert rt.complete, rt.reason
    end = (rt.path.steps[-1].x, rt.path.steps[-1].y)
    assert end[0] == loaded.level.width - 1
    v = replay(engine, rt, loaded.spawn, loaded.goal, script(rt, settings.stepped, loaded.spawn, end))
    assert v.executed and v.legs >= 3, v.divergence
