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
