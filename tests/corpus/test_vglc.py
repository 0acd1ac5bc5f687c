"""Every level of the Video Game Level Corpus in ``../shared/corpus`` (skipped when that
folder is absent; nothing from it is copied here): it loads with its built-in legend and
``check`` runs with the built-in Mario physics; Super Mario Bros. levels must reach their goal
and agree with VGLC's reference routes.

A reference route (``paths/*_Annotated_Path.txt``, ``x`` along it) is evidence that the
level can be crossed with SMB-like jump arcs. We compare paastar with it on the cells of the
route where paastar's agent stands (its ground positions): each must be on a platform
reachable from the spawn. Where paastar disagrees the test is an ``xfail`` whose reason says
which part is at fault — the preset, the legend or the engine — as far as we could find out.

Physics: ``smb-small-mario`` for every game (the only game preset shipped; Pit's and Mega
Man's jumps are not modelled), at its factor 2 for Super Mario Bros. and at factor 1 for the
taller Kid Icarus and Mega Man levels, in the command line's default mode: ``--trajectory
exact`` and the default mechanics (a variable jump, open sky above the map).
"""

from __future__ import annotations

import functools
from pathlib import Path

import pytest

from paastar_cli.analysis.levelcheck import CheckReport, check_level
from paastar_cli.commands.common import load_configured, problem_for
from paastar_cli.config import CommandLine, Settings, resolve
from paastar_cli.levels import Level
from paastar_cli.search.chains import DEFAULT_TRAJECTORY

CORPUS = Path(__file__).resolve().parents[2].parent / "shared" / "corpus"
VGLC = CORPUS / "vglc"
pytestmark = pytest.mark.skipif(not VGLC.is_dir(), reason=f"no VGLC corpus at {VGLC}")

LEGENDS = {"smb": "vglc-smb", "kid_icarus": "vglc-kid-icarus", "megaman": "vglc-megaman"}
FACTOR = {"smb": None, "kid_icarus": 1, "megaman": 1}  # None: the preset's own (2)

# Disagreements with the reference routes, and whose fault they are.
WRAP = (
    "engine: Kid Icarus screens wrap around horizontally and the reference route leaves by "
    "one side and comes back by the other (its x cells run into column 0 and on from column "
    "15); paastar's levels have walls at their edges. Not the legend or the preset."
)
LADDER = (
    "legend/engine: the reference route climbs a ladder '|' (every first unreached route cell "
    "is beside one); paastar has no ladder mechanic, so vglc-megaman reads ladders as air, as "
    "documented. Not the preset."
)
SHAFT = (
    "legend/engine: the reference route climbs the 2-wide shaft at x 148-149 from row 59 to "
    "row 47 (12 rows, no ledge in it), which no jump of the preset can rise; in the game "
    "that is a climb, and the VGLC file marks no ladder there. The only route cell left "
    "unreached is (150, 48), the top of the pillar beside the shaft's top. (Paper mode "
    "reported it reached through its approximated arc lines; the exact sweep does not.)"
)
KNOWN = {
    "kidicarus_1": WRAP,
    "kidicarus_3": WRAP,
    "kidicarus_4": WRAP,  # the route at row 57 runs from column 0 into columns 11-15
    "megaman_1_5": SHAFT,
    "megaman_1_1": LADDER,
    "megaman_1_10": LADDER,
    "megaman_1_2": LADDER,
    "megaman_1_3": LADDER,
    "megaman_1_4": LADDER,
    "megaman_1_7": LADDER,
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


def checked(game: str, name: str, factor: int | None = None) -> tuple[Level, Settings, CheckReport]:
    """Load and check one level (once per session: the tests share the result)."""
    return _checked(game, name, FACTOR[game] if factor is None else factor)


@functools.cache
def _checked(game: str, name: str, factor: int | None) -> tuple[Level, Settings, CheckReport]:
    path = VGLC / game / "levels" / f"{name}.txt"
    cli = CommandLine.from_flags(legend=LEGENDS[game], profile="smb-small-mario", factor=factor)
    settings = resolve(path, None, cli)
    level = load_configured(path, settings)
    report = check_level(
        problem_for(level, settings, DEFAULT_TRAJECTORY),
        level.spawn,
        level.goal,
        engine="fast",
        explain=game == "smb",
    )
    return level, settings, report


def reference_cells(game: str, name: str) -> set[tuple[int, int]]:
    rows = (VGLC / game / "paths" / f"{name}_Annotated_Path.txt").read_text().splitlines()
    return {(x, y) for y, row in enumerate(rows) for x, ch in enumerate(row) if ch == "x"}


def unreached_route_cells(
    game: str, name: str, factor: int | None = None
) -> tuple[list[tuple[int, int]], int]:
    """The reference route's cells where the agent stands but that paastar says cannot be
    reached from the spawn, and how many route cells were compared."""
    _, _, report = checked(game, name, factor)
    reachable = {c: ps.reachable for ps in report.platforms for c in ps.platform.cells}
    on_ground = [c for c in sorted(reference_cells(game, name)) if c in reachable]
    return [c for c in on_ground if not reachable[c]], len(on_ground)


@pytest.mark.parametrize("case", _levels(), ids=_id)
def test_every_level_loads_with_its_legend_and_checks(case: tuple[str, str]) -> None:
    game, name = case
    level, settings, report = checked(game, name)
    assert level.spawn is not None
    assert report.mode == "spawn"
    if game == "smb":
        assert level.goal is not None and settings["legend.goal"] == "rightmost"
        assert level.spawn[0] < 3 and level.goal[0] > level.width - 3
    else:
        assert level.goal is None and report.goal_status == "no-goal"
    assert report.platforms and any(ps.reachable for ps in report.platforms)


@pytest.mark.parametrize("case", _levels("smb"), ids=_id)
def test_smb_goal_is_reachable_with_the_mario_preset(case: tuple[str, str]) -> None:
    game, name = case
    _, _, report = checked(game, name)
    assert report.goal_status == "reachable", [f.message for f in report.findings][:5]
    assert not report.failing and not any(ps.softlock for ps in report.platforms)


@pytest.mark.parametrize("case", _levels(), ids=_id)
def test_reference_route_is_reachable(
    case: tuple[str, str], request: pytest.FixtureRequest
) -> None:
    game, name = case
    if name in KNOWN:
        request.applymarker(pytest.mark.xfail(reason=KNOWN[name], strict=True))
    unreached, compared = unreached_route_cells(game, name)
    assert compared >= 20
    assert not unreached, (
        f"{len(unreached)} of {compared} route cells unreached, first {unreached[:5]}"
    )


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
