"""Plain A*'s neighbours read off the per-cell move masks are exactly the cell-by-cell
rules (body fits; a diagonal needs one of its two cardinals free)."""

from __future__ import annotations

from paastar_cli.levels.generate import generate
from paastar_cli.physics import resolve_profile
from paastar_cli.search.problem import Problem


def test_move_masks_give_the_cell_by_cell_neighbours() -> None:
    diagonals = 0
    for seed, factor in ((1, 1), (2, 1), (3, 2)):
        problem = Problem(generate(40, 16, seed=seed), resolve_profile(), factor=factor)
        w, h = problem.ctx.width, problem.ctx.height
        for y in range(-1, h + 1):
            for x in range(-1, w + 1):
                got = problem.geometric_successors((x, y))
                assert got == problem._geometric_slow((x, y)), (x, y)
                diagonals += sum(1 for (nx, ny), _ in got if nx != x and ny != y)
    assert diagonals > 1000  # the diagonal rule is exercised, not just the cardinals


def test_grid_astar_is_the_generic_search_step_for_step() -> None:
    """Same status, path, cost and counts as the generic A* core with the same neighbours,
    on every ordered pair of a sample of cells (found and unreachable both)."""
    import random

    from paastar_cli.search import astar as core

    found = 0
    for seed in (1, 4):
        problem = Problem(generate(40, 16, seed=seed), resolve_profile())
        w, h = problem.ctx.width, problem.ctx.height
        rng = random.Random(seed)
        cells = [(rng.randrange(w), rng.randrange(h)) for _ in range(20)]
        masks, by_mask = problem._geometric_table()
        for a in cells:
            for b in cells:
                grid = core.grid_astar(a, b, w, lambda x, y, m=masks, t=by_mask: t[m[y][x]], 5000)
                generic = core.astar(
                    a, lambda n, b=b: n == b, problem.geometric_successors,
                    lambda n, b=b: __import__("math").hypot(n[0] - b[0], n[1] - b[1]), 5000,
                )
                assert (grid.status, grid.path, grid.cost, grid.expanded, grid.generated) == (
                    generic.status, generic.path, generic.cost, generic.expanded, generic.generated
                ), (a, b)
                found += grid.status == core.FOUND
    assert found > 150  # most sampled pairs are connected: the comparison has teeth
