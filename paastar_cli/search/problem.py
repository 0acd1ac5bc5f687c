"""A search problem: one level, agent size, physics profile, granularity and bottom-edge rule.

It owns the precomputed grids and the filter context, and runs PAA*, plain A* and indirect
validation between cells given in the file's coordinates. ``--factor N`` subdivides every
cell N x N (paper, Section 3.2); callers never see the fine cells: a file cell (x, y) maps to
the fine cell at its bottom-left, ``(x N, y N + N - 1)``, where an agent standing in it has
its feet, and a fine cell maps back to the file cell that contains it. Reaching a cell means
reaching that fine cell.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..body import BodyGrid, explain_invalid
from ..defaults import DEFAULT_MAX_EXPANSIONS  # noqa: E402,F401 (2,000,000 states; re-exported)
from ..errors import UsageError
from ..levels.model import BottomEdge, Cell, Level, TopEdge
from ..physics import PhysicsProfile
from . import astar as core
from .chains import MOVES, PAPER, ChainSet
from .context import FilterContext, SearchCaches
from .filters import Reject
from .filters.base import scale_values
from .filters.jump_reachability import reach
from .filters.jump_trajectory import bonk, plan, trajectory
from .filters.jump_trajectory_exact import exact_verdict
from .state import FALLING, GROUNDED, JUMPING, MODE_NAMES, State


@dataclass(frozen=True)
class PathStep:
    """One step of a path, in file cells."""

    x: int
    y: int
    state: str  # grounded | jumping | falling
    origin: Cell  # last ground cell (take-off while in the air)


@dataclass(frozen=True)
class ImpossibleJump:
    """A segment of a path that physics forbids (the paper's "impossible jump")."""

    take_off: Cell
    landing: Cell
    filter: str
    reason: str
    at: Cell  # the cell the rejected move led to
    # How far a full jump from take-off to landing misses, whatever route it takes
    # ("needs 5.0 cells of height, a jump reaches 4.0"); None when such a jump is possible
    # and only this route's shape was rejected.
    miss: str | None = None
    miss_filter: str | None = None


@dataclass(frozen=True)
class PathResult:
    """The answer of one search, in file cells. ``status`` is ``found``, ``unreachable``
    (the search space was exhausted: proved unreachable under the model) or ``unknown``
    (a search limit was hit)."""

    status: str
    steps: list[PathStep] = field(default_factory=list)
    cost: float = 0.0
    expanded: int = 0
    time_ms: float = 0.0
    fine_path: list = field(default_factory=list, repr=False)

    @property
    def found(self) -> bool:
        """Whether the search found a path."""
        return self.status == "found"


def open_rows(physics: PhysicsProfile, agent: tuple[int, int]) -> int:
    """File rows of sky added above the map for ``top = open``: more than the highest rise
    plus the body, so no arc reaches the edge above them."""
    return int(math.ceil(physics.jump_height + EPS_ROWS)) + agent[1] + 1


EPS_ROWS = 1e-9


def expanded_moves(chains: ChainSet, ctx: FilterContext) -> tuple:
    """The moves worth building per movement state and side of take-off (``ChainSet``'s
    ``allows_move`` pruning, by the filters that apply in ``ctx``), each with the take-off
    speed of the candidate it builds: ``(dx, dy, cost, v0y)``, ``v0y`` None to keep the
    state's. From the ground an upward move is one entry per take-off speed of the profile
    (``physics.jump_speeds``), and with coyote time so is a sideways one (a late jump off
    the ledge)."""
    physics = ctx.physics
    out = []
    for mode, chain in enumerate(chains.chains):
        live = [f for f in chain if f.applies(ctx)]
        sides = []
        for side in (-1, 0, 1):
            entries: list[tuple[int, int, float, float | None]] = []
            moves = [m for m in MOVES if all(f.allows_move(m[0], m[1], side) for f in live)]
            for dx, dy, cost in moves:
                if mode == GROUNDED and dy < 0:
                    entries.extend((dx, dy, cost, -v) for v in physics.jump_speeds)
                else:
                    entries.append((dx, dy, cost, None))
                    if mode == GROUNDED and dy == 0 and dx and physics.coyote_time > 0:
                        # coyote time: stepping off a ledge may start a late jump (one
                        # candidate per take-off speed; grounded-movement decides)
                        entries.extend((dx, dy, cost, -v) for v in physics.jump_speeds)
            sides.append(tuple(entries))
        out.append(tuple(sides))
    return tuple(out)


def _status(outcome: core.SearchOutcome) -> str:
    return {core.FOUND: "found", core.EXHAUSTED: "unreachable", core.LIMIT: "unknown"}[outcome.status]


class Problem:
    """One level, agent, physics profile and scale factor, ready to search: PAA*, plain A* and
    indirect validation over one collision grid."""

    # cells/s up and down a ladder: only the simulator's clock reads it (make_problem sets it)
    climb_speed: float = 4.0

    def __init__(
        self,
        level: Level,
        physics: PhysicsProfile,
        agent: tuple[int, int] = (1, 1),
        factor: int = 1,
        bottom: str = BottomEdge.FLOOR,
        chains: ChainSet = PAPER,
        top: str = TopEdge.SOLID,
    ) -> None:
        if top not in TopEdge.ALL:
            raise UsageError(f"--top must be one of {', '.join(TopEdge.ALL)}, got {top!r}")
        if factor < 1:
            raise UsageError(f"--factor must be a whole number >= 1, got {factor}")
        if bottom not in BottomEdge.ALL:
            raise UsageError(f"--bottom must be one of {', '.join(BottomEdge.ALL)}, got {bottom!r}")
        exact = any(f.id == "jump-trajectory-exact" for chain in chains.chains for f in chain)
        # the paper's grid-line arcs have no late jump and no run-up: refused, never ignored
        if physics.coyote_time > 0 and not exact:
            raise UsageError("--coyote-time needs --trajectory exact (the paper's arcs have no coyote jump)")
        if physics.run_acceleration is not None and not exact:
            raise UsageError("--run-acceleration needs --trajectory exact (the paper's arcs have no run-up)")
        self.level = level
        self.physics = physics
        self.agent = agent
        self.factor = factor
        self.bottom = bottom
        self.chains = chains
        self.top = top
        # ``top = open``: the rows above the map are sky. The search runs on the level with
        # enough empty rows on top that no arc reaches the (solid) edge above them; cells
        # above the map have negative y in file cells. ``coarse_body`` is the map's own part
        # (file cells; a tall body may reach into the sky there).
        self.top_rows = open_rows(physics, agent) if top == TopEdge.OPEN else 0
        self.grid_level = level.padded_top(self.top_rows) if self.top_rows else level
        coarse = BodyGrid.build(self.grid_level, agent, bottom)
        self.coarse_body = coarse.below_row(self.top_rows)
        if factor == 1:
            self.body = coarse
        else:
            self.body = BodyGrid.build(
                self.grid_level.subdivided(factor), (agent[0] * factor, agent[1] * factor), bottom
            )
        # Every memo of the filters, owned here and cleared in one place (clear_caches).
        self.caches = SearchCaches()
        self.ctx = FilterContext(self.body, physics.scaled(factor), factor, caches=self.caches)
        self.moves = expanded_moves(self.chains, self.ctx)
        # per movement state, the chain and post-filters that apply here (the jump graph's
        # batch builder runs these, as ChainSet.step does)
        self.live_filters = tuple(
            tuple(f for f in (*chain, *self.chains.post) if f.applies(self.ctx))
            for chain in self.chains.chains
        )
        self.prepare_launches()

    def prepare_launches(self) -> None:
        """The moves that start a new air time in the air (air jumps, wall kicks, slides:
        the ``launch`` chain's ``launches`` hooks), for this problem's context, and the
        kick's profile on the context. Called again by a subclass that rebuilds the context."""
        live = [f for f in self.chains.launch if f.applies(self.ctx)]
        self.launches = tuple(m for f in live for m in f.launches(self.ctx))
        for f in live:
            kick = f.launch_physics(self.ctx)  # WallJump's: the kick's horizontal speed
            if kick is not None:
                self.ctx.kick_physics = kick

    def clear_caches(self) -> None:
        """Forget every memo of the filters (a cold start: benchmarks): the problem's own, and
        the per-process memos of the paper arc's pure geometry (``plan``, ``bonk``)."""
        self.caches.clear()
        plan.cache_clear()
        bonk.cache_clear()

    @property
    def precompute_ms(self) -> float:
        """Time to build the agent-body collision grid that the search uses."""
        return self.body.build_ms

    # Coordinates --------------------------------------------------------------------------

    def to_fine(self, cell: Cell) -> Cell:
        """A file cell -> the search cell of its bottom-left corner (scaled by ``factor``, below
        the open top's rows)."""
        n = self.factor
        return (cell[0] * n, (cell[1] + self.top_rows) * n + n - 1)

    def to_coarse(self, fine: tuple[int, int]) -> Cell:
        """A search cell -> the file cell holding it."""
        n = self.factor
        return (fine[0] // n, fine[1] // n - self.top_rows)

    def render_reject(self, rej: Reject) -> str:
        """``rej``'s message in the file's cells: its cells mapped by :meth:`to_coarse` (so a
        map that wraps names the level's own cells, not the repeated grid's), its lengths
        scaled by the factor."""
        values = scale_values(rej.values, self.factor, self.top_rows)
        for key, value in rej.values.items():
            if isinstance(value, tuple) and len(value) == 2:
                values[key] = self.to_coarse(value)
        return rej.template.format(**values)

    def check_cell(self, cell: Cell, what: str) -> None:
        """Raise a one-line UsageError if the agent cannot stand at ``cell``."""
        if not self.level.in_bounds(cell):
            raise UsageError(
                f"{self.level.source}: {what} {cell[0]},{cell[1]} is outside the "
                f"{self.level.width} x {self.level.height} level"
            )
        if not self.coarse_body.valid[cell[1], cell[0]]:
            raise UsageError(
                f"{self.level.source}: {what} {cell[0]},{cell[1]}: "
                f"{explain_invalid(self.level, self.coarse_body, *cell)}"
            )
        # Starting on spikes is a broken level; a goal on spikes is just unreachable (a finding).
        if what in ("start", "spawn") and self.coarse_body.hazard[cell[1], cell[0]]:
            raise UsageError(
                f"{self.level.source}: {what} {cell[0]},{cell[1]}: the agent's body there touches a hazard"
            )

    # States -------------------------------------------------------------------------------

    def start_state(self, fine: tuple[int, int]) -> State:
        """The state at search cell ``fine``: Grounded on ground, else Falling from there."""
        x, y = fine
        if self.ctx.is_ground(x, y):
            return State(x, y, GROUNDED, x, y, 0.0)
        return State(x, y, FALLING, x, y, 0.0)  # placed in mid-air: drops from rest

    def step(self, state: State, dx: int, dy: int, v0y: float | None = None) -> State | Reject:
        """One move through the chains. ``v0y`` is the take-off speed a jump from the ground
        starts with (a variable jump has several); by default the full jump."""
        if v0y is None:
            v0y = self.ctx.jump_v0y if state.mode == GROUNDED and dy < 0 else state.v0y
        cand = State(state.x + dx, state.y + dy, state.mode, state.gx, state.gy, v0y, state.air_used, state.kick)
        return self.chains.step(state, cand, self.ctx)

    def launch(self, state: State, entry: tuple[int, int, float, float, int, int]) -> State | Reject:
        """One move that starts a new air time where the airborne ``state`` is (an entry of
        :attr:`launches`), through the launch chain."""
        dx, dy, _, v, spent, kick = entry
        x, y = state.x, state.y
        cand = State(x + dx, y + dy, JUMPING if dy < 0 else FALLING, x, y, v, state.air_used + spent, kick)
        return self.chains.launch_step(state, cand, self.ctx)

    def successors(self, state: State) -> list[tuple[State, float]]:
        """Physics-aware neighbours (paper, Section 3.1): each of the 8 directions becomes a
        candidate that the chain of the current movement state accepts, transforms or drops.
        From the ground an upward move is one candidate per take-off speed of a variable
        jump (the candidate carries its ``v0y``)."""
        step = self.chains.step
        ctx = self.ctx
        x, y, mode, gx, gy, v0y, air, kick = state
        new = tuple.__new__  # State(...) without NamedTuple's Python-level __new__
        out = []
        side = (x > gx) - (x < gx)
        for dx, dy, cost, v in self.moves[mode][side + 1]:
            nxt = step(state, new(State, (x + dx, y + dy, mode, gx, gy, v0y if v is None else v, air, kick)), ctx)
            if not isinstance(nxt, Reject):  # Reject has no subclasses: an exact type check
                out.append((nxt, cost))
        if mode and self.launches:  # airborne: air jumps, wall kicks, slides
            launch = self.chains.launch_step
            for dx, dy, cost, v, spent, k in self.launches:
                cand = new(State, (x + dx, y + dy, JUMPING if dy < 0 else FALLING, x, y, v, air + spent, k))
                nxt = launch(state, cand, ctx)
                if not isinstance(nxt, Reject):
                    out.append((nxt, cost))
        return out

    def geometric_successors(self, cell: tuple[int, int]) -> list[tuple[tuple[int, int], float]]:
        """Plain A*'s neighbours: the same universal rules (body fits, no squeezing between
        two blocked cardinals), and nothing else. Read off :meth:`_geometric_table`: per cell
        a bit mask of the moves allowed, per mask the moves in :data:`MOVES` order."""
        masks, by_mask = self._geometric_table()
        x, y = cell
        w, h = self.ctx.width, self.ctx.height
        if not (0 <= x < w and 0 <= y < h):
            return self._geometric_slow(cell)
        return [((x + dx, y + dy), cost) for dx, dy, cost in by_mask[masks[y][x]]]

    def _geometric_table(self) -> tuple[list[list[int]], list[tuple[tuple[int, int, float], ...]]]:
        """Per cell, the bit mask of the :data:`MOVES` plain A* allows from it (numpy, once per
        problem, in the problem's caches), and per mask value the moves it stands for."""
        got = self.caches.geometric
        if got is not None:
            return got
        valid = np.asarray(self.ctx.body.valid, dtype=bool)
        h, w = valid.shape
        pad = np.zeros((h + 2, w + 2), dtype=bool)
        pad[1:-1, 1:-1] = valid

        def at(dx: int, dy: int) -> np.ndarray:
            return pad[1 + dy : 1 + dy + h, 1 + dx : 1 + dx + w]

        mask = np.zeros((h, w), dtype=np.int64)
        for k, (dx, dy, _) in enumerate(MOVES):
            ok = at(dx, dy)
            if dx and dy:
                ok = ok & (at(dx, 0) | at(0, dy))
            mask |= ok.astype(np.int64) << k
        by_mask = [tuple(m for k, m in enumerate(MOVES) if v >> k & 1) for v in range(1 << len(MOVES))]
        got = self.caches.geometric = (mask.tolist(), by_mask)
        return got

    def _geometric_slow(self, cell: tuple[int, int]) -> list[tuple[tuple[int, int], float]]:
        """:meth:`geometric_successors` of a cell outside the grid, cell by cell."""
        valid, w, h = self.ctx.valid, self.ctx.width, self.ctx.height
        x, y = cell
        out = []
        for dx, dy, cost in MOVES:
            nx, ny = x + dx, y + dy
            if not (0 <= nx < w and 0 <= ny < h and valid[ny][nx]):
                continue
            if dx and dy:
                side_x = 0 <= nx < w and 0 <= y < h and valid[y][nx]
                side_y = 0 <= ny < h and 0 <= x < w and valid[ny][x]
                if not (side_x or side_y):
                    continue
            out.append(((nx, ny), cost))
        return out

    def _goal_test_and_heuristic(self, goal: Cell):
        """Reaching a file cell means reaching its bottom-left fine cell (the position an
        agent standing in that cell has), so every engine agrees on what "reached" means."""
        tx, ty = self.to_fine(goal)
        hypot = math.hypot

        def is_goal(node) -> bool:
            return node[0] == tx and node[1] == ty

        def heuristic(node) -> float:
            return hypot(node[0] - tx, node[1] - ty)

        return is_goal, heuristic

    # Searches -----------------------------------------------------------------------------

    def paastar(self, start: Cell, goal: Cell, max_expansions: int | None = DEFAULT_MAX_EXPANSIONS) -> PathResult:
        """Physics-Aware A* from ``start`` to ``goal`` (file cells)."""
        self.check_cell(start, "start")
        self.check_cell(goal, "goal")
        is_goal, heuristic = self._goal_test_and_heuristic(goal)
        outcome = core.astar(
            self.start_state(self.to_fine(start)), is_goal, self.successors, heuristic, max_expansions
        )
        return self.path_result(outcome)

    def path_result(self, outcome) -> PathResult:
        """One A* ``outcome`` of this problem as a :class:`PathResult` (cells, cost in cells)."""
        return PathResult(
            status=_status(outcome),
            steps=self._steps(outcome.path),
            cost=outcome.cost / self.factor,
            expanded=outcome.expanded,
            time_ms=outcome.time_ms,
            fine_path=outcome.path,
        )

    def plain_astar(self, start: Cell, goal: Cell, max_expansions: int | None = DEFAULT_MAX_EXPANSIONS) -> PathResult:
        """The baseline: 8-connected geometric A* over the same valid positions."""
        self.check_cell(start, "start")
        self.check_cell(goal, "goal")
        fine_start, fine_goal = self.to_fine(start), self.to_fine(goal)
        w, h = self.ctx.width, self.ctx.height
        if type(self).geometric_successors is Problem.geometric_successors and 0 <= fine_start[0] < w and 0 <= fine_start[1] < h:
            # The grid form of the same search (same heap entries, same path): the moves
            # of each cell read off the move masks.
            masks, by_mask = self._geometric_table()
            outcome = core.grid_astar(
                fine_start, fine_goal, w, lambda x, y: by_mask[masks[y][x]], max_expansions
            )
        else:
            is_goal, heuristic = self._goal_test_and_heuristic(goal)
            outcome = core.astar(fine_start, is_goal, self.geometric_successors, heuristic, max_expansions)
        cells = outcome.path
        steps: list[PathStep] = []
        for c in cells:
            cc = self.to_coarse(c)
            if not steps or (steps[-1].x, steps[-1].y) != cc:
                steps.append(PathStep(cc[0], cc[1], "", cc))
        return PathResult(
            status=_status(outcome),
            steps=steps,
            cost=outcome.cost / self.factor,
            expanded=outcome.expanded,
            time_ms=outcome.time_ms,
            fine_path=cells,
        )

    def _steps(self, states: Sequence[State]) -> list[PathStep]:
        steps: list[PathStep] = []
        for s in states:
            cell = self.to_coarse((s.x, s.y))
            step = PathStep(cell[0], cell[1], MODE_NAMES[s.mode], self.to_coarse((s.gx, s.gy)))
            if not steps or steps[-1] != step:
                steps.append(step)
        return steps

    # Indirect validation ------------------------------------------------------------------

    def replay(self, fine_cells: Sequence[tuple[int, int]]) -> tuple[list[State | None], list[ImpossibleJump]]:
        """Replay the filter chains along a path of fine cells (paper, Section 3.2: "indirect
        validation"). Returns the state at each cell (None inside a rejected jump) and the
        impossible jumps: take-off, landing (the next ground cell on the path, or its end),
        the rejecting filter and its reason. After a rejection the replay resumes at that
        landing, grounded."""
        if not fine_cells:
            return [], []
        fine_cells = [(c[0], c[1]) for c in fine_cells]  # cells, or the states of a PAA* path
        states: list[State | None] = [self.start_state(fine_cells[0])]
        jumps: list[ImpossibleJump] = []
        i = 0
        state = states[0]
        while i + 1 < len(fine_cells):
            (x0, y0), (x1, y1) = fine_cells[i], fine_cells[i + 1]
            dx, dy = x1 - x0, y1 - y0
            if max(abs(dx), abs(dy)) != 1:
                raise ValueError(f"path cells {fine_cells[i]} and {fine_cells[i + 1]} are not neighbours")
            assert state is not None
            if state.mode == GROUNDED and dy < 0 and len(self.ctx.physics.jump_speeds) > 1:
                out = self._take_off(state, fine_cells, i)
            else:
                out = self.step(state, dx, dy)
            if isinstance(out, Reject) and state.mode != GROUNDED:
                out = self._relaunch(state, dx, dy, out)
            if not isinstance(out, Reject):
                state = out
                states.append(state)
                i += 1
                continue
            rej: Reject = out
            land = next(
                (j for j in range(i + 1, len(fine_cells)) if self.ctx.is_ground(*fine_cells[j])),
                len(fine_cells) - 1,
            )
            # A single jump's miss says nothing where air jumps or wall kicks could add to it:
            # then only this route's own refusal is reported.
            miss = None if self.launches else self.jump_verdict((state.gx, state.gy), fine_cells[land])
            jumps.append(
                ImpossibleJump(
                    take_off=self.to_coarse((state.gx, state.gy)),
                    landing=self.to_coarse(fine_cells[land]),
                    filter=rej.filter,
                    reason=self.render_reject(rej),
                    at=self.to_coarse((x1, y1)),
                    miss=None if miss is None else self.render_reject(miss),
                    miss_filter=None if miss is None else miss.filter,
                )
            )
            states.extend([None] * (land - i))
            i = land
            state = self.start_state(fine_cells[land])
            states[-1] = state
        return states, jumps

    def _relaunch(self, state: State, dx: int, dy: int, rejected: Reject) -> State | Reject:
        """A replayed air move the chains refuse: the first launch (air jump, wall kick,
        slide) that makes it, else the refusal."""
        for entry in self.launches:
            if entry[0] == dx and entry[1] == dy:
                out = self.launch(state, entry)
                if not isinstance(out, Reject):
                    return out
        return rejected

    def _take_off(self, state: State, cells: Sequence[tuple[int, int]], i: int) -> State | Reject:
        """A variable jump's first move on a replayed path: the highest take-off speed whose
        air time follows the path to its next ground cell (the full jump's verdict when
        none does)."""
        (x0, y0), (x1, y1) = cells[i], cells[i + 1]
        first: State | Reject | None = None
        for speed in self.ctx.physics.jump_speeds:
            out = self.step(state, x1 - x0, y1 - y0, -speed)
            if first is None:
                first = out
            cur, j = out, i + 1
            while cur.__class__ is not Reject and cur.mode != GROUNDED and j + 1 < len(cells):  # type: ignore[union-attr]
                (ax, ay), (bx, by) = cells[j], cells[j + 1]
                cur = self.step(cur, bx - ax, by - ay)  # type: ignore[arg-type]
                j += 1
            if cur.__class__ is not Reject:
                return out
        assert first is not None
        return first

    def jump_verdict(self, take_off: tuple[int, int], landing: tuple[int, int]) -> Reject | None:
        """Can a full jump from ``take_off`` land on ``landing`` (fine cells), by the
        kinematics and the approximated arc alone? None when it can."""
        (gx, gy), (x, y) = take_off, landing
        first: Reject | None = None
        for speed in self.ctx.physics.jump_speeds:  # the full jump first
            verdict = self._jump_verdict(gx, gy, x, y, -speed)
            if verdict is None:
                return None
            first = first or verdict
        return first

    def _jump_verdict(self, gx: int, gy: int, x: int, y: int, v0y: float) -> Reject | None:
        verdict = reach(self.ctx.physics, x - gx, y - gy, v0y)
        if verdict is not None:
            verdict.filter = "jump-reachability"
            return verdict
        # The arc check of this problem's own chains: the exact sweep when --trajectory exact.
        exact = any(f.id == "jump-trajectory-exact" for chain in self.chains.chains for f in chain)
        if exact:
            verdict = exact_verdict(self.ctx, gx, gy, x, y, v0y)
        else:
            verdict = trajectory(self.ctx, gx, gy, x, y, v0y, rising=False)
        if verdict is not None:
            verdict.filter = "jump-trajectory-exact" if exact else "jump-trajectory"
        return verdict

    def validate(self, fine_cells: Sequence[tuple[int, int]]) -> list[ImpossibleJump]:
        """The impossible jumps of a path of search cells (paper, Section 3.2: indirect
        validation)."""
        return self.replay(fine_cells)[1]


def path_cells(result: PathResult) -> Iterable[tuple[int, int]]:
    """The search cells of a PAA* path, without their movement states."""
    return [(s[0], s[1]) for s in result.fine_path]
