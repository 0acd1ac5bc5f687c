"""Test helpers: build problems and filter contexts from small ASCII levels, run one filter
directly, and assert reachability verdicts with the level in the failure message.

Levels are written with ``#`` solid, ``.`` empty, ``S`` spawn and ``G`` goal; coordinates are
``(x, y)`` with y growing downward. Physics defaults to H = 3.5 and D = 6.5 cells.
"""

from __future__ import annotations

import textwrap

from paastar_cli.levels import Level, parse_text
from paastar_cli.physics import PhysicsProfile
from paastar_cli.search.context import FilterContext
from paastar_cli.search.filters import PAPER, ChainSet, Reject, get
from paastar_cli.search.problem import PathResult, Problem, path_cells
from paastar_cli.search.state import FALLING, GROUNDED, JUMPING, State

H = 3.5
D = 6.5
# What every CLI test sees (the `cli` fixture of conftest.py, and the tests that run the
# console script as a subprocess): 200 columns, no colour, no terminal.
CLI_ENV = {"COLUMNS": "200", "LINES": "50", "NO_COLOR": "1", "TERM": "dumb"}

__all__ = [
    "CLI_ENV",
    "D",
    "FALLING",
    "GROUNDED",
    "H",
    "JUMPING",
    "Reject",
    "State",
    "assert_reaches",
    "candidate",
    "falling",
    "jumping",
    "marks",
    "check",
    "ctx_for",
    "level_of",
    "problem_for",
    "run_chain",
    "search",
]


def level_of(text: str | Level) -> Level:
    """A level from ASCII (indentation and a leading newline are stripped)."""
    if isinstance(text, Level):
        return text
    return parse_text(textwrap.dedent(text).strip("\n") + "\n")


def problem_for(
    text: str | Level,
    H: float = H,
    D: float = D,
    agent: tuple[int, int] = (1, 1),
    factor: int = 1,
    bottom: str = "floor",
    chains: ChainSet = PAPER,
) -> Problem:
    return Problem(
        level_of(text),
        PhysicsProfile.from_jump(H, D),
        agent=agent,
        factor=factor,
        bottom=bottom,
        chains=chains,
    )


def search(
    text: str | Level,
    start: tuple[int, int] | None = None,
    goal: tuple[int, int] | None = None,
    **physics,
) -> tuple[Problem, PathResult]:
    """Run PAA* from start to goal (the level's S and G when None)."""
    problem = problem_for(text, **physics)
    start = problem.level.spawn if start is None else start
    goal = problem.level.goal if goal is None else goal
    assert start is not None and goal is not None, "level needs S and G (or explicit cells)"
    return problem, problem.paastar(start, goal)


def assert_reaches(
    level_text: str | Level,
    start: tuple[int, int] | None,
    goal: tuple[int, int] | None,
    expected: bool,
    **physics,
) -> PathResult:
    """PAA* finds a path exactly when ``expected``; a found path must also pass indirect
    validation. The level, cells and physics are in the failure message."""
    problem, result = search(level_text, start, goal, **physics)
    start = problem.level.spawn if start is None else start
    goal = problem.level.goal if goal is None else goal
    text = level_text if isinstance(level_text, str) else repr(level_text)
    where = (
        f"{start} -> {goal} with {physics or 'default physics'} in level:\n"
        f"{textwrap.dedent(text).strip(chr(10))}\n"
    )
    assert result.status in ("found", "unreachable"), f"search gave {result.status}: {where}"
    assert result.found == expected, (
        f"expected {'a path' if expected else 'no path'}, got {result.status} "
        f"(steps {[(s.x, s.y, s.state) for s in result.steps]}): {where}"
    )
    if result.found:
        assert problem.validate(path_cells(result)) == [], f"found path fails validation: {where}"
    return result


def ctx_for(
    text: str | Level,
    H: float = H,
    D: float = D,
    agent: tuple[int, int] = (1, 1),
    factor: int = 1,
    bottom: str = "floor",
) -> FilterContext:
    """The FilterContext a search of this level would use."""
    return problem_for(text, H=H, D=D, agent=agent, factor=factor, bottom=bottom).ctx


def check(filter_id: str, state: State, cand: State, ctx: FilterContext) -> State | Reject:
    """Call one registered filter's ``check`` directly, as the chain would."""
    return get(filter_id).check(state, cand, ctx)


def run_chain(state: State, dx: int, dy: int, ctx: FilterContext, chains: ChainSet = PAPER):
    """One step through a whole chain: the candidate a search would build, then ``step``."""
    cand = State(state.x + dx, state.y + dy, state.mode, state.gx, state.gy, state.v0y)
    return chains.step(state, cand, ctx)


def marks(text: str | Level) -> tuple[tuple[int, int], tuple[int, int]]:
    """The S and G cells of a level: in filter tests, the current state's cell and the
    candidate's cell."""
    level = level_of(text)
    assert level.spawn is not None and level.goal is not None, "level needs S and G"
    return level.spawn, level.goal


def jumping(x: int, y: int, origin: tuple[int, int], ctx: FilterContext) -> State:
    """A Jumping state at (x, y) whose jump took off at ``origin``."""
    return State(x, y, JUMPING, origin[0], origin[1], ctx.jump_v0y)


def falling(x: int, y: int, origin: tuple[int, int], v0y: float = 0.0) -> State:
    """A Falling state at (x, y); ``v0y`` < 0 when the fall is the end of a jump."""
    return State(x, y, FALLING, origin[0], origin[1], v0y)


def candidate(state: State, x: int, y: int) -> State:
    """The candidate a search builds for a move to (x, y): the state's fields, moved."""
    return State(x, y, state.mode, state.gx, state.gy, state.v0y)
