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

RUN_LIMIT = 160  # ticks of run-up a leg's family tries (4.8 s; 97 % of top speed after 30)
FAMILY_SPOTS = 8  # spots (nearest first) the whole family is played from when a leg's programs fail
TURN_TICKS = 12  # ticks of running before a turn-around, at most (route legs)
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

    def snapshot(self):
        return (len(self.route.ticks), len(self.route.legs), self.s.copy(), self.jump, self.route.goal_tick)

    def restore(self, snap) -> None:
        n, legs, s, jump, goal_tick = snap
        del self.route.ticks[n:]
        del self.route.positions[n:]
        del self.route.legs[legs:]
        self.s, self.jump, self.route.goal_tick = s.copy(), jump, goal_tick

    def commit(self, ticks) -> None:
        for move, j in ticks:
            self.play(move, j)
            if not self.s.alive:
                return

    def settle(self) -> None:
        """No input until Mario stands at rest (or falls off: the caller sees it)."""
        self.commit(_settle_ticks(self.sim, self.s.copy(), self.jump))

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

    # one leg: the programs tried from states Mario can really be in --------------------

    def rest_spots(self) -> list[tuple[TickState, list[tuple[int, bool]]]]:
        """Where a leg may start: the current state (just landed, maybe still moving: a
        jump straight off a landing), and the rest states reachable on this platform: brake
        to rest, then ``k`` ticks of running one way and no input until at rest again (any
        order of pulses ends at the same place, ``k`` run pulses away), for every ``k``
        that stays on the ground."""
        now = self.s.copy()
        out: list[tuple[TickState, list[tuple[int, bool]]]] = [(now, [])]
        if not now.on_ground:
            return out
        brake = _settle_ticks(self.sim, now.copy(), self.jump)
        base = now.copy()
        if not _play(self.sim, base, brake, self.jump) or not base.on_ground:
            return out
        out.append((base, brake))
        for d in (1, -1):
            for k in range(1, 200):
                st = base.copy()
                ticks = brake + [(d, False)] * k
                ok = _play(self.sim, st, [(d, False)] * k, False)
                if ok:
                    rest = _settle_ticks(self.sim, st.copy(), False)
                    ok = _play(self.sim, st, rest, False)
                    ticks = ticks + rest
                if not ok or not st.on_ground:
                    break
                if abs(st.x - out[-1][0].x) < 1e-6:
                    break  # against a wall
                out.append((st, ticks))
        # and on the move: a few ticks of running either way from rest, where a run the
        # other way starts (a turn-around gives phases against the grid that rest cannot)
        for d in (1, -1):
            st = base.copy()
            for j in range(1, TURN_TICKS + 1):
                if not _play(self.sim, st, [(d, False)], False) or not st.on_ground:
                    break
                out.append((st.copy(), brake + [(d, False)] * j))
        return out

    def leg(self, programs: list[Program], good) -> bool:
        """Play a leg: a flight from a real rest state that ``good(trace)`` accepts (its
        states after each tick). The graph's programs first, from the rest spots nearest
        their starts; then the family itself from every rest spot. False: none found."""
        spots = self.rest_spots()
        resting = spots[1:]
        for prog in programs:
            near = sorted(resting, key=lambda sp: abs(sp[0].x - prog.start_x))[:3]
            for st, pre in near:
                if _accepts(self.sim, st, list(prog.ticks), good, self.jump if not pre else False):
                    self.commit(pre + list(prog.ticks))
                    return True
        for st, pre in sorted(spots, key=lambda sp: len(sp[1]))[:FAMILY_SPOTS]:
            was = self.jump if not pre else False
            for ticks in _family_from(self.sim, st, was):
                if _accepts(self.sim, st, ticks, good, was):
                    self.commit(pre + ticks)
                    return True
        return False


def _play(sim: TickSim, s: TickState, ticks, jump: bool) -> bool:
    for move, j in ticks:
        sim.step(s, move, j, was_jump=jump)
        jump = j
        if not s.alive:
            return False
    return True


def _settle_ticks(sim: TickSim, s: TickState, jump: bool) -> list[tuple[int, bool]]:
    """The ticks that bring Mario at ``s`` to rest: against his motion while that slows him
    (a player brakes so as not to slide off a narrow landing), then no input, until he
    stands still (or dies / falls too long)."""
    out: list[tuple[int, bool]] = []
    acc = sim.r.accel_ground
    while len(out) < WALK_LIMIT and s.alive and not (s.on_ground and abs(s.xa) < 0.05):
        m = 0
        if s.on_ground and abs(s.xa) > acc / 2:
            m = -1 if s.xa > 0 else 1
        sim.step(s, m, False, was_jump=jump)
        jump = False
        out.append((m, False))
    return out


def _accepts(sim: TickSim, s0: TickState, ticks, good, jump: bool = False) -> bool:
    s = s0.copy()
    trace = []
    for move, j in ticks:
        sim.step(s, move, j, was_jump=jump)
        jump = j
        trace.append(s.copy())
        if not s.alive:
            return False
    return good(trace)


def _family_from(sim: TickSim, s0: TickState, was_jump: bool = False):
    """The graph's program family (:mod:`paastar_cli.stepped`) from the rest state ``s0``:
    each way, a run of ``t`` ticks (0 up to leaving the ground), then a jump held 1 to 8
    ticks with each air input (the first ticks of the run), the full jump and a hop (every
    tick of the run), or running off the edge with each air input; each program ends when
    Mario lands."""
    from ..stepped import FLIGHT, HOLDS, _air_inputs

    full = sim.r.jump_ticks + 1
    for d in (1, -1):
        s = s0.copy()
        for t in range(WALK_LIMIT):
            pre = [(d, False)] * t
            holds = [(h, m) for h in HOLDS for m in _air_inputs(d)] if t < 4 else [(full, [d] * FLIGHT), (1, [d] * FLIGHT)]
            if not (t == 0 and was_jump):  # a take-off needs the button released the tick before
                for hold, moves in holds:
                    yield pre + _flight(sim, s, moves, hold)
            prev_x = s.x
            sim.step(s, d, False)
            if not s.alive or t >= RUN_LIMIT or (t > 2 and abs(s.x - prev_x) < 1e-9):
                break  # dead, run long enough (top speed is reached in ~30 ticks), or at a wall
            if not s.on_ground:
                for moves in _air_inputs(d):
                    yield pre + [(d, False)] + _flight(sim, s, moves, 0, walked=True)
                break


def _flight(sim: TickSim, s0: TickState, moves: list[int], hold: int, walked: bool = False) -> list[tuple[int, bool]]:
    """The ticks of one air time from ``s0`` up to its landing (or death / the flight's end)."""
    s = s0.copy()
    out = []
    airborne = walked
    for t, move in enumerate(moves):
        j = t < hold
        sim.step(s, move, j, was_jump=0 < t < hold + 1)
        out.append((move, j))
        if not s.alive:
            break
        if not s.on_ground:
            airborne = True
        elif airborne or t > 1:
            break
    return out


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
    rt = player.route
    goal_like = isinstance(b, Region) or b in engine.watched

    def is_goal_node(i: int) -> bool:
        if goal_like and (i in g.hits or g.platform_in_goal(g.platforms[i])):
            return True
        return not isinstance(b, Region) and engine.index(b) == i

    # the start: a platform, or a fall onto one (or straight through the goal)
    first = engine.index(a)
    starts: list[tuple[int, list[tuple[int, bool]]]] = []
    if first is not None:
        starts = [(first, [])]
    else:
        landed, hit, got = engine.fall(a)
        if hit is not None and goal_like:
            player.commit(hit.ticks)
            return _finish(rt, px, a)
        starts = [(q, list(got[q].ticks)) for q in sorted(landed) if q in got]
    reach: set[int] = set()
    for i, _ in starts:
        reach |= engine._reach((g.platforms[i].x0, g.platforms[i].y))[0]
    dist = _distances(engine, reach, is_goal_node)
    starts = [st for st in starts if st[0] in dist]
    if not starts:
        rt.reason = "no chain of the graph's flights leads there"
        return _finish(rt, px, a)
    sim = player.sim

    def lands(q: int):
        return lambda trace: trace[-1].on_ground and landing(g, sim, trace[-1]) == q

    budget = [LEG_BUDGET]
    failed: list[str] = []

    def finish_on(i: int) -> bool:
        plat = g.platforms[i]
        if goal_like and g.platform_in_goal(plat):
            row = g._goal_rows[max(plat.y, 0)]
            xs = [x for x in range(plat.x0, plat.x1 + 1) if row[x]]
            player.walk_to(xs[0] * px + px / 2.0)
            player.settle()
        elif goal_like:
            hit = g.hits.get(i)
            player.leg([hit] if hit is not None else [], lambda trace: any(test(st) for st in trace))
        elif not isinstance(b, Region):
            player.walk_to(b[0] * px + px / 2.0)
            player.settle()
        return rt.goal_tick is not None

    on_path: set[int] = set()

    def dfs(i: int) -> bool:
        if is_goal_node(i):
            snap = player.snapshot()
            if finish_on(i):
                return True
            player.restore(snap)
        # nearer the goal first; a detour (no nearer, off the current chain) when those fail
        on_path.add(i)
        try:
            return _onward(i)
        finally:
            on_path.discard(i)

    def _onward(i: int) -> bool:
        onward = [q for q in engine.out_edges(i) if q in dist and q not in on_path]
        for q in sorted(onward, key=lambda q: (dist[q] >= dist[i], dist[q], q)):
            if budget[0] <= 0:
                return False
            budget[0] -= 1
            snap = player.snapshot()
            if player.leg(g.programs.get((i, q), []), lands(q)):
                rt.legs.append((len(rt.ticks) - 1, q))
                if rt.goal_tick is not None or dfs(q):
                    return True
            else:
                p_, q_ = g.platforms[i], g.platforms[q]
                failed.append(f"{p_.x0}..{p_.x1},{p_.y} to {q_.x0}..{q_.x1},{q_.y}")
            player.restore(snap)
        return False

    for i, ticks in sorted(starts, key=lambda st: dist[st[0]]):
        snap = player.snapshot()
        player.commit(ticks)
        if ticks:
            rt.legs.append((len(rt.ticks) - 1, i))
        if not player.s.on_ground:  # placed at the start: the first ticks find the ground
            player.settle()
        if rt.goal_tick is not None or dfs(i):
            return _finish(rt, px, a)
        player.restore(snap)
    rt.reason = (
        "the graph's chain needs a flight that Mario cannot start from where he really stands"
        + (f" (from {failed[0]})" if failed else "")
    )
    return _finish(rt, px, a)


LEG_BUDGET = 64  # legs tried (with backtracking) before a route gives up


def _distances(engine, reach: set[int], is_goal) -> dict[int, int]:
    """Platforms of ``reach`` that lead to the goal, with their number of flights to it."""
    radj: dict[int, list[int]] = {}
    for i in reach:
        for q in engine.out_edges(i):
            radj.setdefault(q, []).append(i)
    dist = {i: 0 for i in reach if is_goal(i)}
    todo = deque(dist)
    while todo:
        q = todo.popleft()
        for i in radj.get(q, ()):
            if i not in dist:
                dist[i] = dist[q] + 1
                todo.append(i)
    return dist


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
