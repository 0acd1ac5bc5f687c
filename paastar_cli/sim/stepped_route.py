"""Routes of a profile stepped like the game (``mario-ai-small``): the stepped graph's flights
strung into one input program, its cells, its input script, and the open-loop replay that
``--verify`` judges.

:func:`route` searches the stepped ground graph (:class:`~paastar_cli.analysis.engines.
SteppedEngine`) for a chain of platforms from the start to the goal, then plays it in
:class:`~paastar_cli.stepped.TickSim` from where the framework places Mario (feet centred on
the bottom of the start cell): on each platform it *walks* to the start of the next flight's
program (a digital controller: press toward the spot while the coast would stop short, then
let Mario come to rest; at rest he is within half a run pulse, 5.5 px, of it), then plays the
program; of the programs the graph kept for that pair of platforms, the first that lands on
the next platform from where Mario really is. Every tick is the game's: the route is closed
loop over *real* states, so a walk that cannot reach a program's start exactly can still
make the flight miss; the route then ends where it left the chain, and ``--verify`` says so.

:func:`replay` is ``--verify``: the route's input script, replayed alone from the start (no
graph, no controller), tick by tick in a fresh simulator; executed when every flight lands
on the platform the route chained, every position is the promised one, and the goal is
reached; else the cell where it left the path.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Any

from ..goals import Region
from ..levels.model import Cell
from ..search.problem import PathResult, PathStep
from ..stepped import Program, TickSim, TickState, TickWorld
from .controller import Divergence
from .inputs_script import MARIO_AI, POSITION_TOLERANCE, InputScript, Tick

WALK_LIMIT = 600  # ticks a walk to a take-off spot may take (18 s of game time)


@dataclass
class SteppedRoute:
    """A stepped route: the input ticks ``(move, jump)`` from the start state, the feet's
    position (px) after each tick, the legs (the tick each flight lands at and the platform
    it must land on), and the route's cells as a :class:`PathResult`."""

    start: tuple[float, float]  # px, feet centre, before tick 0
    ticks: list[tuple[int, bool]] = field(default_factory=list)
    positions: list[tuple[float, float, str]] = field(default_factory=list)  # x, y px, state
    legs: list[tuple[int, int]] = field(default_factory=list)  # (tick index, platform index)
    goal_tick: int | None = None  # the tick the goal is reached at
    path: PathResult = field(default_factory=lambda: PathResult("unknown"))
    reason: str = ""  # why the route is incomplete

    @property
    def complete(self) -> bool:
        """The route reaches the goal (as played)."""
        return self.goal_tick is not None


def _start_state(cell: Cell, px: int) -> TickState:
    """Where the framework places Mario for a start marker in ``cell`` (MarioWorld: x = 16c +
    8, y = 16r + 15), falling until the first tick finds the ground."""
    return TickState(cell[0] * px + px / 2.0, cell[1] * px + px - 1.0)


def _state(s: TickState) -> str:
    return "grounded" if s.on_ground else "jumping" if s.ya < 0 else "falling"


def _chain(engine, a: Cell, b: Cell | Region) -> tuple[list[int] | None, dict | None]:
    """A shortest chain of stepped platforms from ``a`` to one that reaches ``b``: the
    platform indices (the first is ``a``'s own, or where its fall lands), and for a start
    in mid-air the fall's programs. None when the graph holds none."""
    g = engine.graph
    first = engine.index(a)
    falls = None
    if first is not None:
        srcs = [first]
    else:
        landed, hit, got = engine.fall(a)
        if hit is not None and (isinstance(b, Region) or b in engine.watched):
            return [], {"hit": hit}
        srcs = sorted(landed)
        falls = got

    def done(i: int) -> bool:
        if isinstance(b, Region) or b in engine.watched:
            if i in g.hits or g.platform_in_goal(g.platforms[i]):
                return True
        return not isinstance(b, Region) and engine.index(b) == i

    parent: dict[int, int | None] = {i: None for i in srcs}
    todo = deque(srcs)
    while todo:
        i = todo.popleft()
        if done(i):
            chain = [i]
            while parent[chain[-1]] is not None:
                chain.append(parent[chain[-1]])
            return chain[::-1], falls
        for q in sorted(engine.out_edges(i)):
            if q not in parent:
                parent[q] = i
                todo.append(q)
    return None, falls


class _Player:
    """Plays ticks on one simulator and records them (closed loop: the real state)."""

    def __init__(self, engine, start: TickState, goal_test) -> None:
        self.g = engine.graph
        self.r = self.g.rules
        self.sim = TickSim(TickWorld(engine.problem.level, self.r.tile_px), self.r)
        self.s = start
        self.goal_test = goal_test
        self.route = SteppedRoute(start=(start.x, start.y))
        self.jump = False

    def play(self, move: int, jump: bool) -> None:
        s = self.s
        self.sim.step(s, move, jump, was_jump=self.jump)
        self.jump = jump
        self.route.ticks.append((move, jump))
        self.route.positions.append((s.x, s.y, _state(s)))
        if self.route.goal_tick is None and self.goal_test(s):
            self.route.goal_tick = len(self.route.ticks) - 1

    def settle(self) -> None:
        """No input until Mario stands at rest (or falls off: the caller sees it)."""
        for _ in range(WALK_LIMIT):
            if self.s.on_ground and abs(self.s.xa) < 0.05:
                return
            if not self.s.alive:
                return
            self.play(0, False)

    def walk_to(self, x: float) -> None:
        """Walk to rest near ``x`` px: each tick, the input whose coast ends nearest ``x``."""
        r = self.r
        coast = 1.0 / (1.0 - r.drag_ground)
        for _ in range(WALK_LIMIT):
            s = self.s
            if not s.alive or not s.on_ground:
                return
            best = min((0, 1, -1), key=lambda m: abs(s.x + (s.xa + r.accel_ground * m) * coast - x))
            if best == 0 and abs(s.xa) < 0.05:
                return
            self.play(best, False)

    def lands_on(self, prog: Program, q: int) -> bool:
        """Whether ``prog`` played from the current state lands on platform ``q``."""
        s = self.s.copy()
        jump = self.jump
        sim = self.sim
        for move, j in prog.ticks:
            sim.step(s, move, j, was_jump=jump)
            jump = j
            if not s.alive:
                return False
        return s.on_ground and self.g_landing(s) == q

    def g_landing(self, s: TickState) -> int | None:
        return landing(self.g, self.sim, s)

    def program(self, prog: Program, until_goal: bool = False) -> None:
        for move, j in prog.ticks:
            self.play(move, j)
            if not self.s.alive or (until_goal and self.route.goal_tick is not None):
                return


def landing(graph, sim: TickSim, s: TickState) -> int | None:
    """The stepped platform Mario stands on at ``s`` (either foot corner over it), or None."""
    from ..stepped import _row

    row, w = _row(s.y, graph.rules.tile_px), graph.rules.half_width
    for x in (s.x, s.x - w, s.x + w):
        q = graph.by_cell.get((sim.world.cell(x), row))
        if q is not None:
            return q
    return None


def goal_test(engine, b: Cell | Region):
    """The test "Mario has reached ``b``" on a state: the goal region (the engine's), or
    standing in cell ``b``."""
    g = engine.graph
    px = g.rules.tile_px
    if isinstance(b, Region) or b in engine.watched:
        return lambda s: s.alive and g.in_goal(s.x, s.y)
    return lambda s: s.alive and s.on_ground and (int(s.x / px), int(s.y / px)) == (b[0], b[1])


def route(engine, a: Cell, b: Cell | Region) -> SteppedRoute:
    """The stepped route from ``a`` to ``b`` (see the module docstring); its ``path`` is
    ``found`` when the played route reaches ``b``, else ``unknown`` (never "unreachable":
    the stepped search proves no unreachability)."""
    g = engine.graph
    px = g.rules.tile_px
    test = goal_test(engine, b)
    player = _Player(engine, _start_state(a, px), test)
    chain, falls = _chain(engine, a, b)
    rt = player.route
    if chain is None:
        rt.reason = "no input program the stepped search tries gets there"
        return _finish(rt, px, a)
    if falls is not None:  # a start in mid-air: the fall first
        if "hit" in falls:
            player.program(falls["hit"], until_goal=True)
            return _finish(rt, px, a)
        player.program(falls[chain[0]])
        rt.legs.append((len(rt.ticks) - 1, chain[0]))
    player.settle()
    for p, q in zip(chain, chain[1:], strict=False):
        if rt.goal_tick is not None:
            break
        progs = g.programs.get((p, q), [])
        player.walk_to(progs[0].start_x)
        player.settle()
        chosen = next((pr for pr in progs if player.lands_on(pr, q)), progs[0])
        player.program(chosen)
        rt.legs.append((len(rt.ticks) - 1, q))
        if not player.s.alive or landing(g, player.sim, player.s) != q:
            rt.reason = f"the flight from platform {p} did not land on platform {q} from where the walk left Mario"
            return _finish(rt, px, a)
        player.settle()
    if rt.goal_tick is None:
        last = chain[-1]
        plat = g.platforms[last]
        if isinstance(b, Region) or b in engine.watched:
            hit = g.hits.get(last)
            if g.platform_in_goal(plat) or hit is None:
                row = g._goal_rows[max(plat.y, 0)]
                xs = [x for x in range(plat.x0, plat.x1 + 1) if row[x]]
                player.walk_to(xs[0] * px + px / 2.0 if xs else player.s.x)
            else:
                player.walk_to(hit.start_x)
                player.settle()
                player.program(hit, until_goal=True)
        else:
            player.walk_to(b[0] * px + px / 2.0)
        player.settle()
    return _finish(rt, px, a)


def _finish(rt: SteppedRoute, px: int, a: Cell) -> SteppedRoute:
    """The route's cells (the feet's cell after each tick, rows above the map drawn in row
    0) as a :class:`PathResult`: ``found`` when the goal was reached (cost: seconds of game
    time, the ticks / the tick rate), else ``unknown``."""
    steps: list[PathStep] = [PathStep(a[0], a[1], "grounded", a)]
    origin = a
    end = len(rt.ticks) if rt.goal_tick is None else rt.goal_tick + 1
    for x, y, state in rt.positions[:end]:
        cell = (max(int(x / px), 0), max(int(y / px) if y > 0 else 0, 0))
        if state == "grounded":
            origin = cell
        if (steps[-1].x, steps[-1].y) != cell or steps[-1].state != state:
            steps.append(PathStep(cell[0], cell[1], state, origin))
    if rt.goal_tick is not None:
        del rt.ticks[rt.goal_tick + 1 :]
        del rt.positions[rt.goal_tick + 1 :]
        rt.path = PathResult("found", steps, cost=len(rt.ticks) / (1000.0 / 30.0))
    else:
        rt.reason = rt.reason or "the route did not reach the goal"
        rt.path = PathResult("unknown", steps)
    return rt


# The input script and its replay -------------------------------------------------------------


def script(rt: SteppedRoute, rules, a: Cell, b: Cell, level: str = "") -> InputScript:
    """The route as an input script in the Mario AI Framework's buttons and ticks (positions
    in cells: the left and bottom edges of Mario's 0.5 x 0.75-tile box)."""
    px, w = rules.tile_px, rules.half_width
    ticks = tuple(
        Tick(k, MARIO_AI.press(float(m), j), _cells(x - w, px), _cells(y + 1, px))
        for k, ((m, j), (x, y, _)) in enumerate(zip(rt.ticks, rt.positions, strict=True))
    )
    return InputScript(
        tick_rate=rules.tick_rate,
        controls=MARIO_AI,
        start=(_cells(rt.start[0] - w, px), _cells(rt.start[1] + 1, px)),
        from_cell=(int(a[0]), int(a[1])),
        to_cell=(int(b[0]), int(b[1])),
        agent=(2 * w / px, rules.height / px),
        ticks=ticks,
        executed=rt.complete,
        level=level,
    )


def _cells(v: float, px: int) -> float:
    v = round(v / px, 6)
    return 0.0 if v == 0 else v


@dataclass(frozen=True)
class SteppedVerification:
    """``path --verify`` under a stepped profile: the route's input script replayed alone,
    tick by tick, from the start (see the module docstring)."""

    script: InputScript
    executed: bool
    ticks: int  # ticks replayed
    divergence: Divergence | None
    legs: int  # flights that landed where the route chained them
    centres: tuple[tuple[float, float], ...] = ()  # the box's centre after each tick, cells
    reason: str | None = None
    with_trajectory: bool = False
    margins: tuple = ()

    def to_json(self) -> dict[str, Any]:
        """The ``verify`` object of ``path --format json``."""
        out: dict[str, Any] = {
            "executed": self.executed,
            "engine": "stepped",
            "divergence": None if self.divergence is None else self.divergence.to_json(),
            "inputs": {"tick_rate": self.script.tick_rate, "ticks": self.ticks, "controls": self.script.controls.name},
            "flights_landed": self.legs,
            "jumps": [],
        }
        if self.reason:
            out["reason"] = self.reason
        if self.with_trajectory:
            # (t, x, y): the corner of a 1 x 1 box centred on Mario's, as the route picture
            # reads a path's trajectory (it draws the centre of the agent's box)
            rate = self.script.tick_rate
            out["trajectory"] = [(k / rate, x - 0.5, y + 0.5) for k, (x, y) in enumerate(self.centres)]
        return out

    def get(self, key: str, default: Any = None) -> Any:
        """Mapping-style access to :meth:`to_json` (the route picture reads ``trajectory``)."""
        return self.to_json().get(key, default)


def replay(engine, rt: SteppedRoute, a: Cell, b: Cell | Region, sc: InputScript, trajectory: bool = False) -> SteppedVerification:
    """Replay ``sc`` (only its buttons) in a fresh simulator of the level; judge it against
    the route's legs, its positions and the goal."""
    g = engine.graph
    r = g.rules
    px, w = r.tile_px, r.half_width
    sim = TickSim(TickWorld(engine.problem.level, px), r)
    s = _start_state(a, px)
    test = goal_test(engine, b)
    legs = dict(rt.legs)
    landed = 0
    jump = False
    reached = False
    div: Divergence | None = None
    h = r.height

    def centre(s: TickState) -> tuple[float, float]:
        return (s.x / px, (s.y - h / 2) / px)

    traj = [centre(s)]
    for tick, (move, j) in zip(sc.ticks, sc.inputs(), strict=False):
        sim.step(s, int(move), j, was_jump=jump)
        jump = j
        traj.append(centre(s))
        cell = (max(int(s.x / px), 0), max(int(s.y / px) if s.y > 0 else 0, 0))
        t = (tick.tick + 1) / r.tick_rate
        if not s.alive:
            div = Divergence(cell, t, "Mario died (fell into a pit or touched a hazard)")
            break
        d = max(abs((s.x - w) / px - tick.x), abs((s.y + 1) / px - tick.y))
        if d > POSITION_TOLERANCE:
            div = Divergence(cell, t, f"the replay drifted {d:.3g} cells from the script's position")
            break
        if tick.tick in legs:
            q = legs[tick.tick]
            if s.on_ground and landing(g, sim, s) == q:
                landed += 1
            else:
                p = g.platforms[q]
                div = Divergence(cell, t, f"the flight did not land on platform {p.x0}..{p.x1},{p.y}")
                break
        if test(s):
            reached = True
    if div is None and not reached:
        cell = (max(int(s.x / px), 0), max(int(s.y / px) if s.y > 0 else 0, 0))
        div = Divergence(cell, len(sc.ticks) / r.tick_rate, "the replay ended without reaching the goal")
    return SteppedVerification(
        sc, div is None, len(sc.ticks), div, landed, tuple(traj), rt.reason or None, trajectory,
    )




def verify_check(engine, report):
    """``check --verify`` under a stepped profile: the route behind each "reachable" verdict
    of ``report``, played and replayed as :func:`route` and :func:`replay` do, as a
    :class:`~paastar_cli.sim.verify.CheckVerification`."""
    from .verify import CheckVerification, Replay, questions

    replays = []
    for a, b in questions(report):
        rt = route(engine, a, b)
        end = b if isinstance(b, tuple) else (
            (rt.path.steps[-1].x, rt.path.steps[-1].y) if rt.path.found else b.anchor(a)
        )
        if not rt.complete:
            replays.append(Replay(a, end, False, False, None, rt.reason))
            continue
        v = replay(engine, rt, a, b, script(rt, engine.graph.rules, a, end))
        replays.append(Replay(a, end, v.executed, v.executed, v.divergence))
    return CheckVerification(tuple(replays))


__all__ = ["SteppedRoute", "SteppedVerification", "landing", "replay", "route", "script", "verify_check"]
