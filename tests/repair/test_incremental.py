"""The incremental re-check (paastar_cli/repair/incremental.py) gives the answer of a full
re-check: on random tile edits the merged ground graph has exactly the edges, nodes and
watched cells of a graph built from scratch, and the check on it has the same verdicts and
findings."""

from __future__ import annotations

import random
from pathlib import Path

import numpy as np
import pytest

from paastar_cli.analysis.levelcheck import check_level
from paastar_cli.levels import Level, Tile, parse_text
from paastar_cli.levels.generate import generate
from paastar_cli.physics import PhysicsProfile, resolve_profile
from paastar_cli.presets import PROFILES
from paastar_cli.repair import Budget, Repairer, repairable
from paastar_cli.repair.incremental import BaseGraph, affected, changed_cells
from paastar_cli.search import jumpgraph
from paastar_cli.search.filters import chains_for
from paastar_cli.search.moves import Moves, with_moves
from paastar_cli.search.problem import Problem

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
ROOT = Path(__file__).resolve().parents[2]

SMB = PROFILES["smb-small-mario"].values


def _smb_problem(level: Level) -> Problem:
    physics = resolve_profile(SMB["jump_height"], SMB["jump_distance"], SMB["gravity"])
    return Problem(level, physics, factor=SMB["factor"], bottom=SMB["bottom"], chains=chains_for("exact"))


def _paper_problem(level: Level, trajectory: str = "exact", factor: int = 1) -> Problem:
    return Problem(level, PhysicsProfile.from_jump(4.0, 4.0), factor=factor,
                   chains=with_moves(chains_for(trajectory), Moves()))


def _summary(report) -> tuple:
    return (
        report.goal_status,
        [(ps.platform.y, ps.platform.x0, ps.platform.x1, ps.reachable, ps.softlock) for ps in report.platforms],
        [(f.rule.id, f.category, f.cell, f.message) for f in report.findings],
    )


def _random_edits(level: Level, rng: random.Random, classes: list[Tile]) -> Level:
    tiles = level.tiles.copy()
    keep = {c for c in (level.spawn, level.goal) if c is not None}
    for _ in range(rng.randint(1, 3)):
        x, y = rng.randrange(level.width), rng.randrange(level.height)
        # Keep the spawn and goal standable: no tile on them or on the cell above the spawn.
        if (x, y) in keep or (x, y + 1) in keep:
            continue
        tiles[y, x] = int(rng.choice(classes))
    return Level(tiles=tiles, source=level.source, spawn=level.spawn, goal=level.goal)


def _compare(make, level: Level, seed: int, edits: int, classes: list[Tile]) -> tuple[int, int]:
    """Random edits of ``level``: the merged graph and the check on it equal a fresh one.
    Returns (edits checked incrementally, of those whose edges changed)."""
    base_problem = make(level)
    base = BaseGraph(base_problem, [level.goal] if level.goal else [])
    rng = random.Random(seed)
    incremental = changed = 0
    for _ in range(edits):
        edited = _random_edits(level, rng, classes)
        fresh = make(edited)
        try:
            fresh.check_cell(level.spawn, "spawn")
        except Exception:
            continue
        full = jumpgraph.build(fresh, sorted(base.graph.watched))
        inc_problem = make(edited)
        merged = base.merged(inc_problem)
        if merged is None:
            continue
        incremental += 1
        assert merged.edge_set() == full.edge_set(), f"edges differ after edits on {level.source}"
        assert merged.nodes.tolist() == full.nodes.tolist()
        assert merged.watched == full.watched
        if merged.edge_set() != base.graph.edge_set():
            changed += 1
        want = check_level(fresh, level.spawn, level.goal, engine="fast")
        got = check_level(inc_problem, level.spawn, level.goal, engine=base.engine(make(edited)))
        assert _summary(got) == _summary(want)
    return incremental, changed


def test_affected_box() -> None:
    changed = np.zeros((6, 10), dtype=bool)
    changed[3, 5] = True
    # Boxes reaching 2 left, 1 right, 1 up, 0 down of the take-off, margin 0: the take-offs
    # whose box holds (5, 3) are x in 4..7, y in 3..4.
    hit = affected(changed, (-2, 1, -1, 0), margin=0)
    assert sorted(zip(*np.nonzero(hit), strict=True)) == [(y, x) for y in (3, 4) for x in range(4, 8)]


def test_changed_cells_of_one_tile() -> None:
    a = _paper_problem(parse_text("......\n......\n######\n"))
    b = _paper_problem(parse_text("......\n..#...\n######\n"))
    ch = changed_cells(a.body, b.body)
    assert ch[1, 2] and ch[0, 2]  # the tile, and the cell above it (now ground)
    assert not ch[:, 5].any()


@pytest.mark.parametrize("seed", [2, 7])
def test_generated_smb_random_edits(seed: int) -> None:
    level = generate(60, 14, seed)
    inc, changed = _compare(_smb_problem, level, seed, 10, [Tile.EMPTY, Tile.SOLID])
    assert inc >= 7 and changed >= 3, (inc, changed)


@pytest.mark.parametrize("name", ["too_high.txt", "softlock_pit.txt", "unreachable_platform.txt", "detour.txt"])
def test_examples_random_edits(name: str) -> None:
    level = parse_text((EXAMPLES / name).read_text(), name)
    inc, changed = _compare(_paper_problem, level, 11, 12, [Tile.EMPTY, Tile.SOLID])
    assert inc >= 8 and changed >= 3, (inc, changed)


@pytest.mark.parametrize("trajectory,factor", [("exact", 1), ("exact", 2), ("paper", 1)])
def test_one_way_hazard_ladder_random_edits(trajectory: str, factor: int) -> None:
    text = (ROOT / "docs" / "images" / "one_way_and_hazards.txt").read_text()
    lines = text.splitlines()
    lines[3] = lines[3][:22] + "|" + lines[3][23:]  # a ladder, so the ladder filter applies
    lines[4] = lines[4][:22] + "|" + lines[4][23:]
    level = parse_text("\n".join(lines) + "\n", "one_way_and_hazards")
    inc, changed = _compare(lambda lv: _paper_problem(lv, trajectory, factor), level, 5, 12,
                            [Tile.EMPTY, Tile.SOLID, Tile.ONE_WAY, Tile.HAZARD, Tile.LADDER])
    assert inc >= 8 and changed >= 3, (inc, changed)


def test_first_one_way_tile_falls_back_to_a_full_check() -> None:
    level = parse_text((EXAMPLES / "too_high.txt").read_text(), "too_high")
    base = BaseGraph(_paper_problem(level), [level.goal])
    tiles = level.tiles.copy()
    tiles[3, 3] = int(Tile.ONE_WAY)
    edited = Level(tiles=tiles, source="x", spawn=level.spawn, goal=level.goal)
    assert base.merged(_paper_problem(edited)) is None  # the one-way filter now applies


def test_repairs_equal_with_and_without_incremental() -> None:
    """The repair search answers the same with incremental and whole re-checks."""
    level = generate(70, 14, 2)
    problem = _smb_problem(level)
    report = check_level(problem, level.spawn, level.goal)
    findings = repairable(report, ("goal", "softlock", "unreachable"))
    assert findings
    budget = Budget(max_screens=60)
    a = Repairer(problem, report, budget=budget)
    b = Repairer(problem, report, budget=budget, incremental=False)
    got = [a.suggest(f) for f in findings]
    want = [b.suggest(f) for f in findings]
    assert [r.suggestions for r in got] == [r.suggestions for r in want]
    assert a.incremental_checks >= 1 and b.incremental_checks == 0
