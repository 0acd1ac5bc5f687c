"""``--verify``: replay the PAA* paths behind verdicts in the simulator, as frozen records.

* :func:`verify_route` — ``paastar path --verify``: a :class:`PathVerification` of one path.
* :func:`verify_paths` — ``paastar check --verify``: a :class:`CheckVerification` of the
  paths behind every "reachable" verdict of a
  :class:`~paastar_cli.analysis.levelcheck.CheckReport` (spawn mode: the goal and each
  reachable platform, from the spawn; all-pairs mode: each reachable ordered ledge pair).
  The paths are the ones the engine found (:meth:`~paastar_cli.analysis.engines.Engine.path`):
  the pairwise engine keeps them, the graph engine holds edges only and searches once per
  question. Unreachable verdicts have no path to replay.

The replay runs under the problem it is given; with ``--margin`` the pipeline passes the
real profile there, so paths found under the shrunk one are flown at the game's own speeds.

Every path is judged the same way: the controller synthesizes its inputs (closed loop),
they become an input script (:mod:`paastar_cli.sim.inputs_script`, what ``path --inputs``
writes), and a path counts as executed only when that script, replayed alone tick by tick
(open loop), reaches the goal on the positions it promises — the very inputs a game would
get.

:func:`verify_path_json` and :func:`verify_check` are the JSON-ready forms (``to_json()``
of the records above), kept for callers that want plain dicts.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from .controller import Divergence, VerifyResult
from .inputs_script import Controls, InputScript, ScriptReplay, synthesize
from .margins import JumpMargin, jump_margins
from .simulator import DEFAULT_DT

Cell = tuple[int, int]


@dataclass(frozen=True)
class PathVerification:
    """The simulator's replay of one PAA* path (``paastar path --verify``).

    ``replay`` is None when there was no path to replay (``reason`` says why); ``margins``
    holds one :class:`~paastar_cli.sim.margins.JumpMargin` per air time of the path."""

    replay: VerifyResult | None
    margins: tuple[JumpMargin, ...] = ()
    reason: str | None = None
    with_trajectory: bool = False
    script: InputScript | None = None  # the controller's inputs (what --inputs writes)
    script_replay: ScriptReplay | None = None  # that script replayed alone, open loop

    @property
    def script_ok(self) -> bool:
        """The script alone reaches the goal on the positions it promises."""
        r = self.script_replay
        return r is not None and r.reached and r.first_deviation is None

    @property
    def executed(self) -> bool:
        """The simulator flew the whole path, and so did the input script on its own."""
        return self.replay is not None and self.replay.executed and self.script_ok

    @property
    def divergence(self) -> Divergence | None:
        """Where and why the replay left the path, when it did."""
        return None if self.replay is None else self.replay.divergence

    @property
    def trajectory(self) -> list[tuple[float, float, float]]:
        """The simulated ``(t, x, y)`` samples (file cells), when asked for."""
        return list(self.replay.trajectory) if self.replay is not None and self.with_trajectory else []

    def to_json(self) -> dict[str, Any]:
        """The ``verify`` object of ``path --format json``."""
        if self.replay is None:
            return {"executed": False, "divergence": None, "reason": self.reason}
        out = self.replay.to_json(trajectory=self.with_trajectory)
        for j, m in zip(out["jumps"], self.margins, strict=False):
            mj = m.to_json()
            j["margin"] = {"height": mj["height"], "distance": mj["distance"], "message": m.describe()}
        out["executed"] = self.executed
        out["aligned"] = bool(out["aligned"] and self.script_ok)
        r = self.script_replay
        if r is not None and self.script is not None:
            out["inputs"] = {"tick_rate": self.script.tick_rate, **r.to_json()}
            if self.replay.executed and not self.script_ok:
                why = "died" if r.died else "did not reach the goal" if not r.reached else "drifted"
                out["divergence"] = {
                    "cell": [int(r.end[0]), int(r.end[1])],
                    "time": round(r.ticks / self.script.tick_rate, 4),
                    "reason": f"the input script's replay {why} (ended at {r.end[0]:.3f},{r.end[1]:.3f})",
                }
        return out

    def get(self, key: str, default: Any = None) -> Any:
        """Mapping-style access to :meth:`to_json` (the route picture reads ``trajectory``)."""
        return self.to_json().get(key, default)


@dataclass(frozen=True)
class Replay:
    """One path behind a verdict, replayed: from ``start`` to ``goal`` (file cells)."""

    start: Cell
    goal: Cell
    executed: bool
    aligned: bool
    divergence: Divergence | None = None
    reason: str | None = None  # when there was no path to replay

    def to_json(self) -> dict[str, Any]:
        """One entry of ``verify.failed`` in ``check --format json``."""
        out: dict[str, Any] = {
            "from": list(self.start),
            "to": list(self.goal),
            "divergence": None if self.divergence is None else self.divergence.to_json(),
        }
        if self.reason is not None:
            out["reason"] = self.reason
        return out


@dataclass(frozen=True)
class CheckVerification:
    """The replays of the paths behind one level's "reachable" verdicts."""

    replays: tuple[Replay, ...]
    skipped: int = 0  # paths not replayed because of ``limit``
    # Paths not replayed because they use a move the simulator does not model yet (air
    # jumps, wall kicks and slides), by move.
    unsimulated: tuple[tuple[str, int], ...] = ()

    @property
    def paths(self) -> int:
        """Paths replayed."""
        return len(self.replays)

    @property
    def executed(self) -> int:
        """Paths the simulator flew to the end."""
        return sum(r.executed for r in self.replays)

    @property
    def aligned(self) -> int:
        """Executed paths whose every landing is over the landing platform."""
        return sum(r.aligned for r in self.replays)

    @property
    def failed(self) -> tuple[Replay, ...]:
        """The replays that did not execute."""
        return tuple(r for r in self.replays if not r.executed)

    def to_json(self) -> dict[str, Any]:
        """The ``verify`` object of ``check --format json``."""
        return {
            "paths": self.paths,
            "executed": self.executed,
            "aligned": self.aligned,
            "failed": [r.to_json() for r in self.failed],
            "skipped": self.skipped,
            "unsimulated": dict(self.unsimulated),
        }


def unsimulated_move(problem, result) -> str | None:
    """The move of ``result``'s path the simulator does not model yet, or ``None``. Every
    move is flown now (ladders, springs, drop-through and wrap by :mod:`paastar_cli.sim.moves`,
    air jumps, wall kicks and slides by :mod:`paastar_cli.sim.launch`) except a mid-air
    launch under ``air_control = "none"``: the ballistic schedules the controller tries do
    not press a launch's button. Replaying such a path would report a failure the model does
    not have."""
    from .air_moves import air_move

    if problem.ctx.physics.air_control != "none":
        return None
    return air_move(problem, result.fine_path)


def verify_route(
    problem,
    result,
    dt: float = DEFAULT_DT,
    trajectory: bool = False,
    margins: bool = True,
    controls: Controls | None = None,
) -> PathVerification:
    """Replay one PAA* ``result`` under ``problem``: the controller, then its input script
    alone (in ``controls``' buttons, default the keyboard's); with the jump margins of its
    air times."""
    if not result.found:
        return PathVerification(None, reason=f"no path to replay ({result.status})")
    move = unsimulated_move(problem, result)
    if move is not None:
        return PathVerification(None, reason=f"not replayed: the path uses {move}, which the simulator does not model yet")
    synth = synthesize(problem, result, dt, **({"controls": controls} if controls else {}))
    ms = tuple(jump_margins(problem, result)) if margins else ()
    return PathVerification(
        synth.controller, ms, with_trajectory=trajectory, script=synth.script, script_replay=synth.replay
    )


def questions(report) -> list[tuple[Cell, Cell]]:
    """The ``(from, to)`` questions behind ``report``'s "reachable" verdicts, each once."""
    qs: list[tuple[Cell, Cell]] = []
    if report.mode == "spawn" and report.spawn is not None:
        if report.goal is not None and report.goal_reachable:
            # A goal region is asked as the region (the path ends at the first of its cells).
            region = getattr(report, "goal_region", None)
            target = region if region is not None and region.cell is None else report.goal
            qs.append((report.spawn, target))
        for ps in report.platforms:
            if ps.reachable:
                qs.append((report.spawn, (ps.platform.x0, ps.platform.y)))
    elif report.reachable_pairs is not None:
        qs.extend((tuple(a), tuple(b)) for a, b in report.reachable_pairs)
    return [q for q in dict.fromkeys(qs) if q[0] != q[1]]


def verify_paths(
    replay_problem,
    report,
    path_for: Callable[[Cell, Cell], Any],
    dt: float = DEFAULT_DT,
    limit: int | None = None,
) -> CheckVerification:
    """Replay, under ``replay_problem``, the path ``path_for(a, b)`` behind each reachable
    verdict of ``report``; ``limit`` caps the number of paths (the rest are ``skipped``)."""
    qs: Sequence[tuple[Cell, Cell]] = questions(report)
    skipped = 0
    if limit is not None and len(qs) > limit:
        skipped = len(qs) - limit
        qs = qs[:limit]
    replays = []
    unsimulated: dict[str, int] = {}
    for a, b in qs:
        res = path_for(a, b)
        if not isinstance(b, tuple):  # a goal region: the replay names the cell it ends at
            b = (res.steps[-1].x, res.steps[-1].y) if res.found else b.anchor(a)
        if not res.found:
            replays.append(Replay(a, b, False, False, None, f"search {res.status}"))
            continue
        move = unsimulated_move(replay_problem, res)
        if move is not None:
            unsimulated[move] = unsimulated.get(move, 0) + 1
            continue
        synth = synthesize(replay_problem, res, dt)
        v = synth.controller
        if v.executed and not synth.executed:
            replays.append(Replay(a, b, False, False, None, "the input script's replay did not reach the goal"))
            continue
        replays.append(Replay(a, b, v.executed, v.aligned, v.divergence))
    return CheckVerification(tuple(replays), skipped, tuple(sorted(unsimulated.items())))


def verify_path_json(problem, result, dt: float = DEFAULT_DT, trajectory: bool = False, margins: bool = True) -> dict:
    """:func:`verify_route` as the JSON ``verify`` object."""
    return verify_route(problem, result, dt, trajectory, margins).to_json()


def verify_check(problem, report, dt: float = DEFAULT_DT, limit: int | None = None) -> dict:
    """:func:`verify_paths` with one PAA* search per question, as the JSON ``verify`` object."""
    from ..search.regions import paastar_region

    def path_for(a, b):
        return problem.paastar(a, b) if isinstance(b, tuple) else paastar_region(problem, a, b)

    return verify_paths(problem, report, path_for, dt, limit).to_json()
