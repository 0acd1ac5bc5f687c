"""``--format sarif``: one SARIF 2.1.0 log with one run, for code-scanning tools.

* ``tool.driver``: ``paastar``, its version, and every rule of
  :data:`paastar_cli.analysis.rules.RULES` (id, name, short description, default level).
* ``results``: one per finding, with ``ruleId``, ``ruleIndex`` (into the rules array),
  ``level``, ``message.text`` and one physical location: the level file's path as given
  (relative, percent-encoded; ``/`` separators) and the finding's cell as a 1-based
  ``startLine`` (row) and ``startColumn`` (column).
* ``invocations[0]``: ``exitCode`` (the command's), ``executionSuccessful`` (false when a
  file could not be loaded) and one ``toolExecutionNotifications`` entry per such file.

``paastar diff`` writes one result per change on the new version's file: a regression at
its rule's level, an improvement as a ``note`` (``properties.kind`` says which).

The exit code is the run's, decided once by the pipeline (:class:`paastar_cli.pipeline.Summary`).

A finding's explanation (the plain-A* route and the jumps physics forbids on it) is in its
message and, cell by cell, in ``relatedLocations``.

``paastar path`` writes the same shape, with one result (PAA001, or PAA005 when the search
hit ``--max-states``) at the goal cell when no traversable path was found, or PAA006 where
the replay left the path under ``--verify``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, TextIO
from urllib.parse import quote

from .. import __version__
from ..analysis.messages import xy_text
from ..analysis.route import RouteReport
from ..analysis.rules import RULES
from .github_format import display_path, split_error

SCHEMA_URI = "https://docs.oasis-open.org/sarif/sarif/v2.1.0/errata01/os/schemas/sarif-schema-2.1.0.json"
_RULE_IDS = list(RULES)


def artifact_uri(source: str) -> str:
    """A URI reference for a level path: relative paths stay relative (percent-encoded),
    others become ``file:`` URIs.

    >>> artifact_uri("levels/world 1#2.txt")
    'levels/world%201%232.txt'
    """
    path = display_path(source)
    if Path(path).is_absolute():
        return Path(path).as_uri()
    return quote(path, safe="/")


def _location(
    source: str, line: int | None = None, col: int | None = None, message: str | None = None
) -> dict[str, Any]:
    physical: dict[str, Any] = {"artifactLocation": {"uri": artifact_uri(source)}}
    if line is not None:
        region: dict[str, Any] = {"startLine": line}
        if col is not None:
            region["startColumn"] = col
        physical["region"] = region
    loc: dict[str, Any] = {"physicalLocation": physical}
    if message:
        loc["message"] = {"text": message}
    return loc


def _cell_location(source: str, cell, message: str | None = None) -> dict[str, Any]:
    from .github_format import level_location

    file, ident, cells_are_lines = level_location(source)
    if cells_are_lines:
        return _location(source, int(cell[1]) + 1, int(cell[0]) + 1, message)
    # A level editor's file: the cell is no line of it; a world's level is named logically.
    loc = _location(file, None, None, message)
    name = f"{ident} cell {int(cell[0])},{int(cell[1])}" if ident else f"cell {int(cell[0])},{int(cell[1])}"
    loc["logicalLocations"] = [{"name": name, "fullyQualifiedName": f"{source}:{int(cell[0])},{int(cell[1])}"}]
    return loc


def _rules() -> list[dict[str, Any]]:
    return [
        {
            "id": r.id,
            "name": r.name,
            "shortDescription": {"text": r.summary},
            "defaultConfiguration": {"level": r.level},
            "properties": {"category": r.category},
        }
        for r in RULES.values()
    ]


def _result(
    rule_id: str, message: str, locations: list[dict[str, Any]], level: str | None = None, **extra
) -> dict[str, Any]:
    rule = RULES[rule_id]
    out: dict[str, Any] = {
        "ruleId": rule.id,
        "ruleIndex": _RULE_IDS.index(rule.id),
        "level": level or rule.level,
        "message": {"text": message},
        "locations": locations,
    }
    out.update(extra)
    return out


def _log(
    results: list[dict[str, Any]], exit_code: int, notifications: list[dict[str, Any]] | None = None
) -> dict[str, Any]:
    invocation: dict[str, Any] = {"executionSuccessful": not notifications, "exitCode": exit_code}
    if notifications:
        invocation["toolExecutionNotifications"] = notifications
    return {
        "$schema": SCHEMA_URI,
        "version": "2.1.0",
        "runs": [
            {
                "tool": {"driver": {"name": "paastar", "version": __version__, "rules": _rules()}},
                "invocations": [invocation],
                "columnKind": "unicodeCodePoints",
                "results": results,
            }
        ],
    }


def _write(doc: dict[str, Any], out: TextIO) -> None:
    out.write(json.dumps(doc, indent=2) + "\n")


def _related(source: str, f) -> list[dict[str, Any]]:
    """A finding's explanation as SARIF related locations: where the route starts, and the
    take-off and landing of each jump physics forbids on it."""
    e = f.explanation
    if e is None:
        return []
    out = [_cell_location(source, e.start, f"route starts at {e.start[0]},{e.start[1]}")]
    for i, j in enumerate(e.impossible_jumps):
        reason = xy_text(j.miss or j.reason)
        kind = e.kind(i)
        out.append(_cell_location(source, j.take_off, f"{kind} take-off {j.take_off[0]},{j.take_off[1]}: {reason}"))
        out.append(_cell_location(source, j.landing, f"{kind} landing {j.landing[0]},{j.landing[1]}"))
    return [{"id": i, **loc} for i, loc in enumerate(out)]


def _finding_result(source: str, f, level: str | None = None) -> dict[str, Any]:
    extra: dict[str, Any] = {}
    related = _related(source, f)
    if related:
        extra["relatedLocations"] = related
    return _result(f.rule.id, f.message, [_cell_location(source, f.cell)], level=level, **extra)


def route(report: RouteReport, exit_code: int) -> dict[str, Any]:
    """``paastar path``: one result at the goal when no traversable path was found (or,
    under ``--verify``, where the replay left the path), at level error."""
    results = [_finding_result(report.source, f, level="error") for f in report.findings]
    return _log(results, exit_code)


def fixes(source: str, repair) -> list[dict[str, Any]]:
    """``--suggest``: each suggestion as a SARIF ``fix``, so code-scanning tools can offer it.

    * A text level: ``artifactChanges`` replace the edited characters (1-based row and
      column, one character each).
    * A PNG level: SARIF has no pixel replacement, and a pixel edit re-encodes the whole
      compressed file, so the fix is one byte replacement of the whole artifact
      (``deletedRegion`` byte 0 to its length, ``insertedContent.binary`` the repaired PNG,
      base64), exactly the file ``paastar fix`` writes. Its description names the tile
      edits. PNG files over ``pipeline.PNG_FIX_MAX_BYTES`` (1 MiB) get no fix.
    * Other formats (Tiled, the editors'): no fix; the tile edits are in the result's
      ``properties.suggestions`` and ``paastar fix`` writes them back.
    """
    if repair is None:
        return []
    if not repair.in_characters:
        return [_binary_fix(source, sug) for sug in repair.suggestions if sug.file_change is not None]
    out = []
    for sug in repair.suggestions:
        if any(len(e.from_) != 1 for e in sug.edits):
            continue  # a cell past the end of a short row: no character to replace
        out.append({
            "description": _describe_fix(sug),
            "artifactChanges": [{
                "artifactLocation": {"uri": artifact_uri(source)},
                "replacements": [
                    {
                        "deletedRegion": {"startLine": e.y + 1, "startColumn": e.x + 1, "endColumn": e.x + 2},
                        "insertedContent": {"text": e.to},
                    }
                    for e in sug.edits
                ],
            }],
        })
    return out


def _describe_fix(sug) -> dict[str, str]:
    return {"text": f"{sug.describe()} (fixes {', '.join(sug.fixes)}; "
                    f"{'verified in the simulator' if sug.verified else 'not verified'})"}


def _binary_fix(source: str, sug) -> dict[str, Any]:
    import base64

    size, data = sug.file_change
    return {
        "description": _describe_fix(sug),
        "artifactChanges": [{
            "artifactLocation": {"uri": artifact_uri(source)},
            "replacements": [{
                "deletedRegion": {"byteOffset": 0, "byteLength": size},
                "insertedContent": {"binary": base64.b64encode(data).decode("ascii")},
            }],
        }],
    }


def _check_result(r, i: int, f) -> dict[str, Any]:
    """One finding of ``check``: its explanation as related locations, and its repair
    suggestions (``--suggest``) as SARIF fixes."""
    out = _finding_result(r.source, f)
    profile = getattr(f, "profile", None)
    if profile is not None:
        # several profiles: the message says which (a code-scanning UI shows only the
        # message), and the property carries it for scripts
        out["message"] = {"text": f"[profile {profile}] {f.message}"}
    repair = r.repair_of(i)
    if repair is not None:
        fx = fixes(r.source, repair)
        if fx:
            out["fixes"] = fx
        out["properties"] = {
            "repair": repair.message,
            "suggestions": [s.to_json() for s in repair.suggestions],
        }
    if profile is not None:
        out.setdefault("properties", {})["profile"] = profile
    return out


def check(results, summary) -> dict[str, Any]:
    """``paastar check``: one result per finding, one notification per file not checked."""
    reports = [r.report for r in results if r.report is not None]
    out = [_check_result(r, i, f) for r in reports for i, f in enumerate(r.findings)]
    notifications = []
    for res in results:
        if res.report is None:
            line, col, _ = split_error(res.path, res.error)
            note = {"level": "error", "message": {"text": res.error}, "locations": [_location(res.path, line, col)]}
            if getattr(res, "profile", None) is not None:
                note["message"] = {"text": f"{res.error} (under profile {res.profile})"}
                note["properties"] = {"profile": res.profile}
            notifications.append(note)
    return _log(out, summary.exit_code, notifications)


def diff(result, exit_code: int) -> dict[str, Any]:
    """``paastar diff``: one result per change, on the new version's file."""
    d = result.diff
    out = [
        _result(
            c.rule.id, f"{c.kind}: {c.message}", [_cell_location(d.new.source, c.cell)],
            level=None if c.kind == "regression" else "note", properties={"kind": c.kind},
        )
        for c in [*d.regressions, *d.improvements]
    ]
    return _log(out, exit_code)


def write(results, summary, out: TextIO) -> None:
    """The reporter protocol (see :mod:`paastar_cli.reporting`)."""
    if summary.command == "check":
        doc = check(results, summary)
    elif summary.command == "path":
        doc = route(results[0].report, summary.exit_code)
    else:
        doc = diff(results[0], summary.exit_code)
    _write(doc, out)
