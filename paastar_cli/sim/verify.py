"""``--verify``: replay the PAA* paths behind verdicts in the simulator (JSON-ready dicts).

* :func:`verify_path_json` — ``paastar path --verify``: the ``verify`` object of one path.

Every path is verified the same way: the controller synthesizes its inputs (closed loop),
they become an input script (:mod:`paastar_cli.sim.inputs_script`, what ``--inputs``
writes), and the verdict is that script's open-loop replay, tick by tick — so a path counts
as executed only when the very inputs a game would get reach the goal.
* :func:`verify_check` — ``paastar check --verify``: every path behind a "reachable"
  verdict of a :class:`~paastar_cli.analysis.levelcheck.CheckReport` (spawn mode: the goal
  and each reachable platform, from the spawn; all-pairs mode: each reachable ordered ledge
  pair), each searched with PAA* and replayed. Unreachable verdicts have no path to replay.
"""

from __future__ import annotations

from .inputs_script import RouteVerification, verify_route
from .margins import jump_margins
from .simulator import DEFAULT_DT


def verify_path_json(
    problem,
    result,
    dt: float = DEFAULT_DT,
    trajectory: bool = False,
    margins: bool = True,
    verification: RouteVerification | None = None,
) -> dict:
    """The ``verify`` object for one PAA* result: ``executed``, ``aligned``, ``jumps``
    (with their margins), ``divergence`` when not executed, ``inputs`` (the open-loop replay
    of the input script) and optionally the simulated ``trajectory`` (``[t, x, y]`` in file
    cells, the box's bottom-left corner) for images. ``verification``: judge this one (the
    script ``--inputs`` writes) instead of synthesizing it here."""
    if not result.found:
        return {
            "executed": False,
            "divergence": None,
            "reason": f"no path to replay ({result.status})",
        }
    rv = verification if verification is not None else verify_route(problem, result, dt)
    v = rv.controller
    out = v.to_json(trajectory=trajectory)
    out["executed"] = bool(v.executed and rv.executed)
    out["aligned"] = bool(out["aligned"] and rv.executed)
    out["inputs"] = {"tick_rate": rv.script.tick_rate, **rv.replay.to_json()}
    if v.executed and not rv.executed:
        r = rv.replay
        why = "died" if r.died else "did not reach the goal" if not r.reached else "drifted"
        out["divergence"] = {
            "cell": [int(r.end[0]), int(r.end[1])],
            "time": round(r.ticks / rv.script.tick_rate, 4),
            "reason": f"the input script's replay {why} (ended at {r.end[0]:.3f},{r.end[1]:.3f})",
        }
    if margins:
        for j, m in zip(out["jumps"], jump_margins(problem, result)):
            j["margin"] = {
                "height": m.to_json()["height"],
                "distance": m.to_json()["distance"],
                "message": m.describe(),
            }
    return out


def verify_check(problem, report, dt: float = DEFAULT_DT, limit: int | None = None) -> dict:
    """Replay every path behind a reachable verdict of ``report``. Returns ``{"paths",
    "executed", "aligned", "failed": [{"from", "to", "divergence"}], "skipped"}``;
    ``limit`` caps the number of paths (the rest are counted in ``skipped``)."""
    questions: list[tuple[tuple[int, int], tuple[int, int]]] = []
    if report.mode == "spawn" and report.spawn is not None:
        if report.goal is not None and report.goal_reachable:
            questions.append((report.spawn, report.goal))
        for ps in report.platforms:
            if ps.reachable:
                questions.append((report.spawn, (ps.platform.x0, ps.platform.y)))
    elif report.reachable_pairs is not None:
        questions.extend((tuple(a), tuple(b)) for a, b in report.reachable_pairs)
    seen = set()
    qs = [q for q in questions if not (q in seen or seen.add(q)) and q[0] != q[1]]
    skipped = 0
    if limit is not None and len(qs) > limit:
        skipped = len(qs) - limit
        qs = qs[:limit]
    out = {"paths": 0, "executed": 0, "aligned": 0, "failed": [], "skipped": skipped}
    for a, b in qs:
        res = problem.paastar(a, b)
        if not res.found:
            out["failed"].append(
                {
                    "from": list(a),
                    "to": list(b),
                    "divergence": None,
                    "reason": f"search {res.status}",
                }
            )
            out["paths"] += 1
            continue
        rv = verify_route(problem, res, dt)
        v = rv.controller
        out["paths"] += 1
        out["executed"] += v.executed and rv.executed
        out["aligned"] += v.aligned and rv.executed
        if not v.executed:
            out["failed"].append(
                {"from": list(a), "to": list(b), "divergence": v.divergence.to_json()}
            )
        elif not rv.executed:
            out["failed"].append(
                {"from": list(a), "to": list(b), "divergence": None,
                 "reason": "the input script's replay did not reach the goal"}
            )
    return out
