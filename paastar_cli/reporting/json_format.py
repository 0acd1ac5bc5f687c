"""``--format json``: one JSON object per command run, stable keys for scripts.

``check``: ``{"files": [...], "summary": {...}}``; ``path``: the route object;
``diff``: the change list with both versions' check objects.
"""

from __future__ import annotations

import json
from typing import Any, TextIO

from ..analysis.messages import xy_text
from ..analysis.route import RouteReport
from ..search.problem import ImpossibleJump, PathResult


def _region(region) -> dict | None:
    if region is None:
        return None
    return {"label": region.label, "rects": [list(p.rect) for p in region.parts]}


def _cell(c) -> list[int]:
    return [int(c[0]), int(c[1])]


def impossible_jump(j: ImpossibleJump) -> dict[str, Any]:
    """A forbidden jump: ``reason`` is why the whole jump from ``from`` to ``to`` fails (the
    numbers every message quotes); ``move_reason`` why the route's own move to ``at`` was
    rejected (its shape, which can differ: a steeper move needs more height)."""
    return {
        "from": _cell(j.take_off),
        "to": _cell(j.landing),
        "at": _cell(j.at),
        "filter": j.miss_filter or j.filter,
        "reason": xy_text(j.miss or j.reason),
        "miss": xy_text(j.miss),
        "miss_filter": j.miss_filter,
        "move_reason": xy_text(j.reason),
        "move_filter": j.filter,
    }


def explanation(e) -> dict[str, Any]:
    """A finding's explanation: the plain-A* route and its forbidden jumps (each with
    ``kind``, ``jump`` or ``fall``)."""
    return {
        "from": _cell(e.start),
        "to": _cell(e.target),
        "route": [_cell(c) for c in e.route],
        "impossible_jumps": [{**impossible_jump(j), "kind": e.kind(i)} for i, j in enumerate(e.impossible_jumps)],
    }


def finding(f, repair=None) -> dict[str, Any]:
    """One finding, with its explanation, (PAA006) the replay that failed and (``--suggest``)
    its repair search."""
    out: dict[str, Any] = {
        "rule": f.rule.id,
        "name": f.rule.name,
        "level": f.rule.level,
        "message": f.message,
        "cell": _cell(f.cell),
    }
    if getattr(f, "profile", None) is not None:  # a run under several profiles
        out["profile"] = f.profile
    if f.platform is not None:
        out["platform"] = {"y": f.platform.y, "x0": f.platform.x0, "x1": f.platform.x1}
    if f.explanation is not None:
        out["explanation"] = explanation(f.explanation)
    if f.jump is not None:
        out["jump"] = impossible_jump(f.jump)
    if f.replay is not None:
        out["replay"] = f.replay.to_json()
    if repair is not None:
        out["suggestions"] = [s.to_json() for s in repair.suggestions]
        out["repair"] = repair_dict(repair)
    return out


def _path(result: PathResult, with_state: bool) -> list[dict[str, Any]]:
    out = []
    for s in result.steps:
        item: dict[str, Any] = {"x": s.x, "y": s.y}
        if with_state:
            item["state"] = s.state
            item["origin"] = _cell(s.origin)
        out.append(item)
    return out


def route_dict(r: RouteReport) -> dict[str, Any]:
    return {
        "file": r.source,
        "verdict": r.verdict,
        "status": r.paastar.status,
        "found": r.paastar.found,
        "from": _cell(r.start),
        "to": _cell(r.goal),
        "path": _path(r.paastar, True),
        "cost": round(r.paastar.cost, 6) if r.paastar.found else None,
        "astar": {
            "found": r.astar.found,
            "status": r.astar.status,
            "path": _path(r.astar, False),
            "cost": round(r.astar.cost, 6) if r.astar.found else None,
            "impossible_jumps": [impossible_jump(j) for j in r.impossible_jumps],
        },
        "stats": {
            "expanded": r.paastar.expanded,
            "time_ms": round(r.paastar.time_ms, 3),
            "precompute_ms": round(r.precompute_ms, 3),
            "astar_expanded": r.astar.expanded,
            "astar_time_ms": round(r.astar.time_ms, 3),
        },
        "agent": f"{r.agent[0]}x{r.agent[1]}",
        "factor": r.factor,
        "physics": {k: round(v, 6) for k, v in r.physics.items()},
        **({"verify": r.verify.to_json()} if r.verify is not None else {}),
        "findings": [finding(f) for f in r.findings],
    }


def _platform(ps) -> dict[str, Any]:
    p = ps.platform
    return {
        "y": p.y,
        "x0": p.x0,
        "x1": p.x1,
        "ledges": [_cell(c) for c in p.ledges],
        "reachable": ps.reachable,
        "softlock": ps.softlock,
        "assessed": ps.assessed,
    }


def repair_dict(res) -> dict[str, Any]:
    """A finding's repair search: the outcome line and how far it went."""
    return {
        "message": res.message,
        "screened": res.screened,
        "rechecked": res.rechecked,
        "max_edits": res.max_edits,
        "exhausted": res.exhausted,
        "time_ms": round(res.elapsed_ms, 3),
    }


def is_timing(key: str) -> bool:
    """A stats key that is a measured duration (``engine_ms``, ``graph_ms``, ...)."""
    return key.endswith("_ms") or key.endswith("_s")


def reachability(rel) -> dict[str, Any]:
    """All-pairs mode's answer, linear in its structure: ``groups`` of mutually reachable
    ledges in topological order (a group only reaches groups after it), ``edges`` ``[i, j]``
    between group indices (the transitive reduction: ``i`` reaches ``j`` directly, not
    through another group; a group reaches every group its edges lead to, transitively),
    and ``pairs``, how many ordered ledge pairs that makes."""
    return {
        "ledges": len(rel.ledges),
        "pairs": rel.pair_count,
        "groups": [[_cell(rel.ledges[i]) for i in members] for members in rel.groups],
        "edges": [[i, j] for i, j in rel.edges],
    }


def check_file_dict(r, timings: bool = True, pairs: str = "groups") -> dict[str, Any]:
    """One file's ``check`` result (see :class:`paastar_cli.analysis.levelcheck.CheckReport`);
    without the measured durations when ``timings`` is false (``--no-timings``). With
    ``pairs="full"`` ``reachable_pairs`` holds a placeholder :func:`write` streams the pairs
    into."""
    seen: set[tuple] = set()
    jumps = []
    for f in r.findings:
        if f.rule.id == "PAA004" and f.jump is not None:
            key = (f.jump.take_off, f.jump.landing, f.jump.reason)
            if key not in seen:
                seen.add(key)
                jumps.append(impossible_jump(f.jump))
    out: dict[str, Any] = {"path": r.source}
    if getattr(r, "profile", None) is not None:  # several profiles: one object per profile
        out["profile"] = r.profile
    out.update({
        "ok": not r.failing,
        "width": r.width,
        "height": r.height,
        "mode": r.mode,
        "engine": r.engine,
        "spawn": _cell(r.spawn) if r.spawn else None,
        "goal": _cell(r.goal) if r.goal else None,
        # The goal as written and its cell rectangles [x0, y0, x1, y1] (corners included);
        # a one-cell goal is one rectangle of one cell.
        "goal_region": _region(getattr(r, "goal_region", None)),
        "goal_reachable": r.goal_reachable,
        "goal_status": r.goal_status,
        "ledges": [_cell(c) for c in r.ledges],
        "unreachable_ledges": [
            _cell(c) for ps in r.platforms if ps.assessed and ps.reachable is False for c in ps.platform.ledges
        ],
        "softlocks": [_platform(ps) for ps in r.platforms if ps.softlock],
        "platforms": [_platform(ps) for ps in r.platforms],
        "impossible_jumps": jumps,
        "findings": [finding(f, r.repair_of(i)) for i, f in enumerate(r.findings)],
        "stats": {
            k: (round(v, 3) if isinstance(v, float) else v)
            for k, v in r.stats.items()
            if timings or not is_timing(k)
        },
    })
    if getattr(r, "repair_note", ""):  # --suggest and no finding searched: why
        out["suggestions_note"] = r.repair_note
    if r.verify is not None:
        out["verify"] = r.verify.to_json()
    if r.reachability is not None:
        out["reachability"] = reachability(r.reachability)
        if pairs == "full":
            out["reachable_pairs"] = _PAIRS_MARK
    return out


# Where a file's pair list goes in the document: :func:`write` streams the pairs there, so
# the (quadratic) list is never held as one string or one Python list.
_PAIRS_MARK = "\u0000reachable_pairs\u0000"


def _stream_pairs(rel, out: TextIO, indent: str) -> None:
    out.write("[")
    first = True
    chunk: list[str] = []
    for a, b in rel.pairs():
        chunk.append(f"{'' if first else ','}\n{indent}  [[{a[0]}, {a[1]}], [{b[0]}, {b[1]}]]")
        first = False
        if len(chunk) >= 4096:
            out.write("".join(chunk))
            chunk.clear()
    out.write("".join(chunk))
    out.write("]" if first else f"\n{indent}]")


def check_dict(results, summary) -> dict[str, Any]:
    """The ``check`` document: one object per file in the user's order, and the summary."""
    files = [
        check_file_dict(r.report, getattr(summary, "timings", True), getattr(summary, "pairs", "groups"))
        if r.report is not None
        else {
            "path": r.path,
            **({"profile": r.profile} if getattr(r, "profile", None) is not None else {}),
            "ok": False,
            "error": r.error,
        }
        for r in results
    ]
    reports = [r.report for r in results if r.report is not None]
    doc: dict[str, Any] = {
        "files": files,
        "summary": {
            "files": len(files),
            "failed": sum(1 for r in reports if r.failing),
            "errors": sum(1 for r in results if r.report is None),
            "findings": sum(len(r.findings) for r in reports),
            "fail_on": list(summary.fail_on),
        },
    }
    profiles = list(dict.fromkeys(r.profile for r in results if getattr(r, "profile", None) is not None))
    if profiles:  # several profiles: "files" has one object per file and profile
        doc["summary"]["profiles"] = profiles
    return doc


def _change(c) -> dict[str, Any]:
    return {"rule": c.rule.id, "name": c.rule.name, "message": c.message, "cell": _cell(c.cell)}


def diff_dict(result) -> dict[str, Any]:
    """``paastar diff``: the changes between two versions of a level."""
    d, fail_on = result.diff, result.fail_on
    return {
        "old": d.old.source if d.old is not None else None,
        "new": d.new.source,
        "failing": d.failing(fail_on),
        "fail_on": list(fail_on),
        "regressions": [_change(c) for c in d.regressions],
        "improvements": [_change(c) for c in d.improvements],
        "old_summary": check_file_dict(d.old) if d.old is not None else None,
        "new_summary": check_file_dict(d.new),
    }


def write(results, summary, out: TextIO) -> None:
    """The reporter protocol (see :mod:`paastar_cli.reporting`)."""
    if summary.command == "check":
        text = json.dumps(check_dict(results, summary), indent=2)
        mark = json.dumps(_PAIRS_MARK)
        if mark not in text:
            out.write(text + "\n")
            return
        # --pairs full: each file's pairs streamed in place of its placeholder, in file order.
        relations = [r.report.reachability for r in results if r.report is not None and r.report.reachability is not None]
        parts = text.split(mark)
        assert len(parts) == len(relations) + 1
        for part, rel in zip(parts, relations, strict=False):
            out.write(part)
            _stream_pairs(rel, out, " " * 6)  # a file object's keys are at depth 3
        out.write(parts[-1] + "\n")
        return
    elif summary.command == "path":
        doc = route_dict(results[0].report)
    else:
        doc = diff_dict(results[0])
    out.write(json.dumps(doc, indent=2) + "\n")
