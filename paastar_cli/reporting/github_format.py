"""``--format github``: GitHub Actions workflow-command annotations, one line per finding.

Each finding becomes ``::error|warning|notice file=PATH,line=ROW,col=COL,title=ID name::message``
(rule level error / warning / note), with ``line`` and ``col`` the 1-based row and column of
the finding's cell (the line and column of a text level; for a PNG, the pixel row and column
of a one-pixel-per-cell image). A file that could not be loaded is one ``::error`` line (with
its line and column when the error names one). ``diff`` prints one annotation per change:
a regression at its rule's level, an improvement as a ``::notice``. Nothing else is printed: a clean run prints
nothing, as linters do; the verdict is the exit code.

Escaping follows GitHub's workflow-command rules: in the message ``%``, CR and LF become
``%25``, ``%0D``, ``%0A``; property values also escape ``:`` and ``,`` (``%3A``, ``%2C``).

>>> escape_property("a,b:c%")
'a%2Cb%3Ac%25'
>>> annotation("warning", "x.txt", "two\\nlines", line=1, col=4, title="PAA003 unreachable-platform")
'::warning file=x.txt,line=1,col=4,title=PAA003 unreachable-platform::two%0Alines'
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import TextIO

from ..analysis.route import RouteReport

_COMMAND = {"error": "error", "warning": "warning", "note": "notice"}

# "path:line:col: message" or "path:line: message", as PaastarError messages are written
_LOCATED = re.compile(r"(?P<line>\d+)(?::(?P<col>\d+))?:\s*(?P<message>.*)\Z", re.DOTALL)


def escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def escape_property(text: str) -> str:
    return escape_data(text).replace(":", "%3A").replace(",", "%2C")


def display_path(source: str) -> str:
    """The path as given, with ``/`` separators; an absolute path under the working
    directory is made relative to it (annotations and SARIF URIs are repository-relative)."""
    p = Path(source)
    if p.is_absolute():
        try:
            p = p.relative_to(Path.cwd())
        except ValueError:
            pass
    return p.as_posix()


def level_location(source: str) -> tuple[str, str | None, bool]:
    """``(file, level, cells_are_lines)``: the file a level lives in, its name inside that
    file (``world.ldtk#Level_0`` -> ``Level_0``; else ``None``), and whether a cell's row and
    column are a place in the file (not for the level editors' JSON and scene files, whose
    annotations are on the file as a whole).

    >>> level_location("maps/world.ldtk#Level_0")
    ('maps/world.ldtk', 'Level_0', False)
    >>> level_location("level.txt")
    ('level.txt', None, True)
    """
    from ..levels import EDITOR_SUFFIXES, split_level_name

    path, ident = split_level_name(source)
    return display_path(str(path)), ident, path.suffix.lower() not in EDITOR_SUFFIXES


def split_error(path: str, message: str) -> tuple[int | None, int | None, str]:
    """``(line, col, message)`` from a load error's one line, its ``path:line:col:`` prefix
    taken off (see :func:`paastar_cli.errors.located`).

    >>> split_error("a.txt", "a.txt:2:3: unknown character 'Z'")
    (2, 3, "unknown character 'Z'")
    >>> split_error("a.png", "a.png: not a PNG image")
    (None, None, 'not a PNG image')
    >>> split_error("a.txt", "something else")
    (None, None, 'something else')
    """
    if message.startswith(path + ":"):
        rest = message[len(path) + 1:]
        m = _LOCATED.match(rest)
        if m:
            col = m.group("col")
            return int(m.group("line")), int(col) if col else None, m.group("message")
        return None, None, rest.strip()
    return None, None, message


def annotation(
    level: str, file: str, message: str, line: int | None = None, col: int | None = None, title: str | None = None
) -> str:
    props = [("file", file)]
    if line is not None:
        props.append(("line", str(line)))
        if col is not None:
            props.append(("col", str(col)))
    if title:
        props.append(("title", title))
    joined = ",".join(f"{k}={escape_property(v)}" for k, v in props)
    return f"::{_COMMAND.get(level, level)} {joined}::{escape_data(message)}"


def route(report: RouteReport, out: TextIO) -> None:
    """``paastar path``: one ``::error`` when no traversable path was found (at the goal)
    or the replay failed (where it left the path); nothing otherwise."""
    file = display_path(report.source)
    for f in report.findings:
        out.write(annotation("error", file, f.message, line=f.cell[1] + 1, col=f.cell[0] + 1,
                             title=f"{f.rule.id} {f.rule.name}") + "\n")


def check(results, summary, out: TextIO) -> None:
    """One annotation per finding, then one ``::error`` per file that could not be checked,
    in the user's file order."""
    lines: list[tuple[int, str]] = []
    for res in results:
        if res.report is None:
            continue
        r = res.report
        file, ident, cells_are_lines = level_location(r.source)
        for i, f in enumerate(r.findings):
            message = f"{ident}: {f.message}" if ident else f.message
            profile = getattr(f, "profile", None)
            if profile is not None:  # several profiles: the message and the title say which
                message = f"[profile {profile}] {message}"
            lines.append((summary.position(r.source), annotation(
                f.rule.level, file, message + suggested_change(r.repair_of(i)),
                line=f.cell[1] + 1 if cells_are_lines else None, col=f.cell[0] + 1,
                title=f"{f.rule.id} {f.rule.name}" + (f" ({profile})" if profile is not None else ""),
            )))
    for res in results:
        if res.report is None:
            line, col, text = split_error(res.path, res.error)
            file, ident, _ = level_location(res.path)
            text = f"{ident}: {text}" if ident and not text.startswith(ident) else text
            if getattr(res, "profile", None) is not None:
                text = f"[profile {res.profile}] {text}"
            lines.append((summary.position(res.path), annotation("error", file, text, line=line, col=col)))
    lines.sort(key=lambda item: item[0])  # stable: the user's file order, findings in order
    for _, text in lines:
        out.write(text + "\n")


def suggested_change(repair) -> str:
    """``--suggest``: the first suggestion as a suggested change appended to the finding's
    message — the edits, and for a text level each edited line as it would read (a
    ```` ```suggestion ```` block, the form GitHub shows as a change to apply)."""
    if repair is None:
        return ""
    if not repair.suggestions:
        return f"\nrepair: {repair.message}"
    s = repair.suggestions[0]
    head = (f"\nsuggested change ({s.cost} tile(s), fixes {', '.join(s.fixes)}, "
            f"{'verified in the simulator' if s.verified else 'not verified'}): {s.describe()}")
    if not s.rows:
        return head
    blocks = "".join(f"\nline {y + 1}:\n```suggestion\n{text}\n```" for y, text in s.rows)
    return head + blocks


def diff(result, out: TextIO) -> None:
    """One annotation per change of ``paastar diff``, on the new version's file."""
    d = result.diff
    file = display_path(d.new.source)
    for c in [*d.regressions, *d.improvements]:
        level = c.rule.level if c.kind == "regression" else "note"
        out.write(annotation(level, file, f"{c.kind}: {c.message}", line=c.cell[1] + 1, col=c.cell[0] + 1,
                             title=f"{c.rule.id} {c.rule.name}") + "\n")


def write(results, summary, out: TextIO) -> None:
    """The reporter protocol (see :mod:`paastar_cli.reporting`)."""
    if summary.command == "check":
        check(results, summary, out)
    elif summary.command == "path":
        route(results[0].report, out)
    else:
        diff(results[0], out)
